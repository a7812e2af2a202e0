/// @file room_gen.hpp
/// Random rooms for the soak (docs/rooms.md, "Generated rooms"): an outline (a rectangle, one
/// with notched or chamfered corners, or a convex polygon), partitions with doors, obstacles
/// (pillars, boxes, cabinets against a wall, walled blocks), detection targets on the floor and
/// a start pose. Every gap between two parts of the room is either closed or at least
/// kRoomGenPassageM wide, so that every free part of a room can be flown to from the start.
#pragma once

#include <cstdint>
#include <string>

namespace sim {

/// Version of the generator, written into every generated room's description; bumped whenever
/// the room of some seed changes.
constexpr int kRoomGenVersion = 1;
/// Narrowest passage of a generated room (doors excepted, >= 0.9 m), m.
constexpr double kRoomGenPassageM = 0.8;
/// Least clearance of the start position from every wall and obstacle, m.
constexpr double kRoomGenStartClearanceM = 0.6;

/// Room `seed` as the text of a room file (JSON, docs/rooms.md): the same seed gives the same
/// bytes on every host. The text always passes room_parse (std::logic_error otherwise: a
/// generator bug).
std::string room_generate(uint32_t seed);

/// scout-sim gen-room --seed N [--out FILE.json] (argv[first] is the first option): writes
/// the room (stdout without --out). Returns the exit status; throws CliUsageError (status 2) or
/// std::runtime_error (1).
int cmd_genroom(int argc, char **argv, int first);

}  // namespace sim
