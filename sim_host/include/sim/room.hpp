/// @file room.hpp
/// Room description (docs/rooms.md): bounds, coverage grid, wall polylines, obstacles, objects
/// and the start pose, loaded from JSON with validation. Units: metres, degrees.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace sim {

struct Vec2 {
  double x = 0.0, y = 0.0;
};

/// A rejected room file; what() is "file:field: problem".
class RoomError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Obstacle {
  enum class Kind { kBox, kCircle };
  Kind kind = Kind::kBox;
  Vec2 center;
  Vec2 size;             ///< box: full width (x) and height (y) before rotation, m
  double angle_deg = 0;  ///< box: rotation, counter-clockwise
  double radius = 0;     ///< circle: m
  /// Height seen by the camera, m (> 0); 0 = up to the wall height. The 2-D physics and the ToF
  /// model treat every obstacle as full height (the drone flies above none of them).
  double height_m = 0;
  /// True when p lies inside (boundary included).
  bool contains(Vec2 p) const;
  /// Box corners, counter-clockwise (empty for a circle).
  std::vector<Vec2> corners() const;
};

struct RoomObject {
  std::string cls;  ///< "bottle" or "tin_can"
  Vec2 pos;
  double height_m = 0;    ///< m (0.02..2); 0 = class default (bottle 0.25, tin can 0.12)
  double diameter_m = 0;  ///< m (0.01..1); 0 = class default (bottle 0.07, tin can 0.066)
};

/// Procedural texture of a room surface, as the camera renderer draws it (docs/rooms.md).
struct Surface {
  enum class Texture { kPlain, kNoise, kTiles, kPlanks };
  Texture texture = Texture::kNoise;
  double brightness = 0.5;  ///< mean reflectance, 0..1
  double contrast = 0.2;    ///< texture amplitude relative to the brightness, 0..1
  double scale_m = 0.3;     ///< feature size: noise blob, tile edge or plank width, m (> 0)
};

/// How the room looks to the camera: surfaces and one ceiling light. Defaults: a plank floor,
/// matt off-white walls, a plain ceiling, one light at the centre of the bounds.
struct Appearance {
  Surface floor{Surface::Texture::kPlanks, 0.40, 0.25, 0.15};
  Surface walls{Surface::Texture::kNoise, 0.70, 0.08, 0.5};
  Surface ceiling{Surface::Texture::kPlain, 0.80, 0.0, 1.0};
  double light_level = 1.0;     ///< illumination scale (1 = a lit office), 0.05..5
  double light_falloff = 0.3;   ///< 0 = uniform light, 1 = strong inverse-square falloff
  bool light_at_center = true;  ///< light above the centre of the bounds (else light_pos)
  Vec2 light_pos;               ///< m, when !light_at_center
  uint32_t seed = 0;            ///< seed of the procedural textures
};

struct Room {
  std::string name;
  std::string source;                    ///< file it came from ("" when built in code)
  Vec2 lo, hi;                           ///< bounds, m
  double cell = 0.5;                     ///< cell edge, m
  int nx = 0, ny = 0;                    ///< grid size (cells along x and y)
  std::vector<std::vector<Vec2>> walls;  ///< polylines; closed when first == last
  std::vector<Obstacle> obstacles;
  std::vector<RoomObject> objects;
  Vec2 start;
  double start_yaw_deg = 0;
  double ceiling_m = 0;      ///< ceiling height seen by the up sensor; 0 = none (open sky)
  double wall_height_m = 0;  ///< m; 0 = ceiling_m, or 2.5 without a ceiling (camera only)
  Appearance appearance;     ///< camera renderer only
  std::vector<char> valid;   ///< per cell (iy * nx + ix): 1 = counts for coverage
  int cells_total = 0;       ///< number of valid cells

  /// Height of the walls the camera sees: wall_height_m, else ceiling_m, else 2.5 m.
  double wall_height() const;
  /// Cell index of a point, -1 outside the grid.
  int cell_of(Vec2 p) const;
  Vec2 cell_center(int ix, int iy) const;
  /// Inside the walls (even-odd over the closed polylines) and outside every obstacle.
  bool free_at(Vec2 p) const;
  /// Distance from p to the nearest wall segment or obstacle boundary, m.
  double clearance(Vec2 p) const;
};

/// Parses and validates a room; `source` names it in messages. Throws RoomError.
Room room_parse(const std::string &json_text, const std::string &source);
/// Reads and parses a room file. Throws RoomError (unreadable file included).
Room room_load(const std::string &path);
/// Computes the grid, the valid cells and cells_total (called by room_parse; for rooms built in
/// code). Throws RoomError when the room is inconsistent.
void room_finish(Room &room);

}  // namespace sim
