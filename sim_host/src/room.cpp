#include "sim/room.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

namespace sim {
namespace {

using nlohmann::json;
constexpr double kPi = 3.14159265358979323846;
constexpr double kTol = 1e-6;
// The drone's radius plus a margin: the start pose must leave room to take off.
constexpr double kStartClearance = 0.1;

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

class Parser {
 public:
  explicit Parser(std::string source) : src_(std::move(source)) {}

  [[noreturn]] void fail(const std::string &field, const std::string &problem) const {
    throw RoomError(src_ + ":" + field + ": " + problem);
  }

  const json &member(const json &obj, const std::string &path, const char *key,
                     bool required = true) const {
    static const json kNull;
    auto it = obj.find(key);
    if (it == obj.end()) {
      if (required)
        fail(join(path, key), "missing (required)");
      return kNull;
    }
    return *it;
  }

  void only_keys(const json &obj, const std::string &path,
                 std::initializer_list<const char *> keys) const {
    for (auto it = obj.begin(); it != obj.end(); ++it) {
      bool known = false;
      for (const char *k : keys)
        known = known || it.key() == k;
      if (!known)
        fail(join(path, it.key().c_str()), "unknown field");
    }
  }

  void need_object(const json &v, const std::string &path) const {
    if (!v.is_object())
      fail(path, "must be an object, got " + kind(v));
  }

  double number(const json &v, const std::string &path) const {
    if (!v.is_number())
      fail(path, "must be a number, got " + kind(v));
    const double d = v.get<double>();
    if (!std::isfinite(d))
      fail(path, "must be finite");
    return d;
  }

  double positive(const json &v, const std::string &path) const {
    const double d = number(v, path);
    if (!(d > 0))
      fail(path, "must be > 0 (got " + num(d) + ")");
    return d;
  }

  Vec2 point(const json &v, const std::string &path) const {
    if (!v.is_array() || v.size() != 2)
      fail(path,
           "must be a point [x, y], got " +
               (v.is_array() ? "an array of " + std::to_string(v.size()) + " values" : kind(v)));
    return {number(v[0], path + "[0]"), number(v[1], path + "[1]")};
  }

  std::string string(const json &v, const std::string &path) const {
    if (!v.is_string())
      fail(path, "must be a string, got " + kind(v));
    return v.get<std::string>();
  }

  const json &array(const json &v, const std::string &path) const {
    if (!v.is_array())
      fail(path, "must be an array, got " + kind(v));
    return v;
  }

  static std::string join(const std::string &path, const char *key) {
    return path.empty() ? std::string(key) : path + "." + key;
  }
  static std::string at(const std::string &path, size_t i) {
    return path + "[" + std::to_string(i) + "]";
  }

 private:
  static std::string kind(const json &v) {
    switch (v.type()) {
      case json::value_t::null:
        return "null";
      case json::value_t::boolean:
        return "a boolean";
      case json::value_t::string:
        return "a string";
      case json::value_t::array:
        return "an array";
      case json::value_t::object:
        return "an object";
      default:
        return "a number";
    }
  }
  std::string src_;
};

double seg_dist(Vec2 p, Vec2 a, Vec2 b) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double l2 = dx * dx + dy * dy;
  double t = l2 > 0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy) / l2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  const double ex = a.x + t * dx - p.x, ey = a.y + t * dy - p.y;
  return std::sqrt(ex * ex + ey * ey);
}

bool closed(const std::vector<Vec2> &line) {
  return line.size() >= 4 && std::fabs(line.front().x - line.back().x) < kTol &&
         std::fabs(line.front().y - line.back().y) < kTol;
}

// One parse function per section of the file; each fills its part of the room.
class RoomReader {
 public:
  explicit RoomReader(const std::string &source) : p_(source) { room_.source = source; }

  void top_level(const json &doc) {
    if (!doc.is_object())
      p_.fail("(top level)", "must be an object");
    p_.only_keys(doc, "",
                 {"name", "bounds", "cell", "walls", "obstacles", "objects", "start", "ceiling_m",
                  "description", "wall_height_m", "appearance"});
    room_.name = p_.string(p_.member(doc, "", "name"), "name");
    if (room_.name.empty())
      p_.fail("name", "must not be empty");
  }

  void bounds(const json &doc) {
    const json &b = p_.array(p_.member(doc, "", "bounds"), "bounds");
    if (b.size() != 2)
      p_.fail("bounds", "must be [[xmin, ymin], [xmax, ymax]]");
    room_.lo = p_.point(b[0], "bounds[0]");
    room_.hi = p_.point(b[1], "bounds[1]");
    if (!(room_.hi.x > room_.lo.x) || !(room_.hi.y > room_.lo.y))
      p_.fail("bounds", "the second corner must be above and right of the first");
    room_.cell = p_.positive(p_.member(doc, "", "cell"), "cell");
  }

  void walls(const json &doc) {
    const json &walls = p_.array(p_.member(doc, "", "walls"), "walls");
    if (walls.empty())
      p_.fail("walls", "must hold at least one polyline");
    for (size_t i = 0; i < walls.size(); ++i)
      room_.walls.push_back(polyline(walls[i], Parser::at("walls", i)));
    bool any_closed = false;
    for (const auto &w : room_.walls)
      any_closed = any_closed || closed(w);
    if (!any_closed)
      p_.fail("walls",
              "no closed polyline (at least 3 segments, last point = first point): the room "
              "has no inside");
  }

  void obstacles(const json &doc) {
    const json &obs = p_.member(doc, "", "obstacles", false);
    if (obs.is_null())
      return;
    p_.array(obs, "obstacles");
    for (size_t i = 0; i < obs.size(); ++i) {
      const std::string path = Parser::at("obstacles", i);
      p_.need_object(obs[i], path);
      if (obs[i].size() != 1 || (!obs[i].contains("box") && !obs[i].contains("circle")))
        p_.fail(path, "must hold exactly one of \"box\" or \"circle\"");
      room_.obstacles.push_back(obs[i].contains("box")
                                    ? box(obs[i]["box"], path + ".box")
                                    : circle(obs[i]["circle"], path + ".circle"));
    }
  }

  void objects(const json &doc) {
    const json &objs = p_.member(doc, "", "objects", false);
    if (objs.is_null())
      return;
    p_.array(objs, "objects");
    for (size_t i = 0; i < objs.size(); ++i)
      room_.objects.push_back(object(objs[i], Parser::at("objects", i)));
  }

  void heights(const json &doc) {
    const json &ceil = p_.member(doc, "", "ceiling_m", false);
    if (!ceil.is_null())
      room_.ceiling_m = p_.positive(ceil, "ceiling_m");
    const json &wh = p_.member(doc, "", "wall_height_m", false);
    if (!wh.is_null())
      room_.wall_height_m = ranged(wh, "wall_height_m", 0.1, 20.0);
  }

  void appearance(const json &doc) {
    const json &ap = p_.member(doc, "", "appearance", false);
    if (ap.is_null())
      return;
    p_.need_object(ap, "appearance");
    p_.only_keys(ap, "appearance", {"floor", "walls", "ceiling", "light", "seed"});
    Appearance &a = room_.appearance;
    surface(p_.member(ap, "appearance", "floor", false), "appearance.floor", a.floor);
    surface(p_.member(ap, "appearance", "walls", false), "appearance.walls", a.walls);
    surface(p_.member(ap, "appearance", "ceiling", false), "appearance.ceiling", a.ceiling);
    light(p_.member(ap, "appearance", "light", false), "appearance.light");
    const json &seed = p_.member(ap, "appearance", "seed", false);
    if (!seed.is_null())
      a.seed = static_cast<uint32_t>(ranged(seed, "appearance.seed", 0, 4294967295.0));
  }

  void start(const json &doc) {
    const json &st = p_.member(doc, "", "start");
    p_.need_object(st, "start");
    p_.only_keys(st, "start", {"pos", "yaw_deg"});
    room_.start = p_.point(p_.member(st, "start", "pos"), "start.pos");
    const json &yaw = p_.member(st, "start", "yaw_deg", false);
    if (!yaw.is_null())
      room_.start_yaw_deg = p_.number(yaw, "start.yaw_deg");
  }

  Room finish() {
    room_finish(room_);
    if (!room_.free_at(room_.start))
      p_.fail("start.pos", "lies outside the walls or inside an obstacle");
    if (room_.clearance(room_.start) < kStartClearance)
      p_.fail("start.pos", "closer than " + num(kStartClearance) + " m to a wall or obstacle");
    return std::move(room_);
  }

 private:
  void in_bounds(Vec2 v, const std::string &path) const {
    if (v.x < room_.lo.x - kTol || v.x > room_.hi.x + kTol || v.y < room_.lo.y - kTol ||
        v.y > room_.hi.y + kTol)
      p_.fail(path, "(" + num(v.x) + ", " + num(v.y) + ") lies outside the bounds");
  }

  double ranged(const json &v, const std::string &path, double lo, double hi) const {
    const double d = p_.number(v, path);
    if (d < lo || d > hi)
      p_.fail(path, "must lie in [" + num(lo) + ", " + num(hi) + "] (got " + num(d) + ")");
    return d;
  }

  std::vector<Vec2> polyline(const json &v, const std::string &path) const {
    const json &line = p_.array(v, path);
    if (line.size() < 2)
      p_.fail(path, "a polyline needs at least 2 points");
    std::vector<Vec2> pts;
    for (size_t k = 0; k < line.size(); ++k) {
      const std::string pp = Parser::at(path, k);
      Vec2 q = p_.point(line[k], pp);
      in_bounds(q, pp);
      if (!pts.empty() && std::hypot(q.x - pts.back().x, q.y - pts.back().y) < 1e-3)
        p_.fail(pp, "repeats the previous point (zero-length segment)");
      pts.push_back(q);
    }
    return pts;
  }

  void obstacle_height(const json &v, const std::string &path, Obstacle &o) const {
    const json &h = p_.member(v, path, "height_m", false);
    if (!h.is_null())
      o.height_m = ranged(h, path + ".height_m", 0.01, 20.0);
  }

  Obstacle box(const json &bx, const std::string &bp) const {
    p_.need_object(bx, bp);
    p_.only_keys(bx, bp, {"center", "size", "angle_deg", "height_m"});
    Obstacle o;
    o.kind = Obstacle::Kind::kBox;
    o.center = p_.point(p_.member(bx, bp, "center"), bp + ".center");
    o.size = p_.point(p_.member(bx, bp, "size"), bp + ".size");
    if (!(o.size.x > 0) || !(o.size.y > 0))
      p_.fail(bp + ".size", "both sides must be > 0");
    const json &ang = p_.member(bx, bp, "angle_deg", false);
    if (!ang.is_null())
      o.angle_deg = p_.number(ang, bp + ".angle_deg");
    for (const Vec2 &c : o.corners())
      in_bounds(c, bp);
    obstacle_height(bx, bp, o);
    return o;
  }

  Obstacle circle(const json &ci, const std::string &cp) const {
    p_.need_object(ci, cp);
    p_.only_keys(ci, cp, {"center", "radius", "height_m"});
    Obstacle o;
    o.kind = Obstacle::Kind::kCircle;
    o.center = p_.point(p_.member(ci, cp, "center"), cp + ".center");
    o.radius = p_.positive(p_.member(ci, cp, "radius"), cp + ".radius");
    in_bounds({o.center.x - o.radius, o.center.y - o.radius}, cp);
    in_bounds({o.center.x + o.radius, o.center.y + o.radius}, cp);
    obstacle_height(ci, cp, o);
    return o;
  }

  RoomObject object(const json &v, const std::string &path) const {
    p_.need_object(v, path);
    p_.only_keys(v, path, {"class", "pos", "height_m", "diameter_m"});
    RoomObject o;
    o.cls = p_.string(p_.member(v, path, "class"), path + ".class");
    if (o.cls != "bottle" && o.cls != "tin_can")
      p_.fail(path + ".class", "must be \"bottle\" or \"tin_can\" (got \"" + o.cls + "\")");
    o.pos = p_.point(p_.member(v, path, "pos"), path + ".pos");
    in_bounds(o.pos, path + ".pos");
    const json &h = p_.member(v, path, "height_m", false);
    if (!h.is_null())
      o.height_m = ranged(h, path + ".height_m", 0.02, 2.0);
    const json &d = p_.member(v, path, "diameter_m", false);
    if (!d.is_null())
      o.diameter_m = ranged(d, path + ".diameter_m", 0.01, 1.0);
    return o;
  }

  static bool texture_of(const std::string &name, Surface::Texture &t) {
    static const std::pair<const char *, Surface::Texture> kNames[] = {
        {"plain", Surface::Texture::kPlain},
        {"noise", Surface::Texture::kNoise},
        {"tiles", Surface::Texture::kTiles},
        {"planks", Surface::Texture::kPlanks}};
    for (const auto &n : kNames)
      if (name == n.first) {
        t = n.second;
        return true;
      }
    return false;
  }

  void surface(const json &v, const std::string &path, Surface &s) const {
    if (v.is_null())
      return;
    p_.need_object(v, path);
    p_.only_keys(v, path, {"texture", "brightness", "contrast", "scale_m"});
    const json &tex = p_.member(v, path, "texture", false);
    if (!tex.is_null()) {
      const std::string name = p_.string(tex, path + ".texture");
      if (!texture_of(name, s.texture))
        p_.fail(path + ".texture",
                "must be \"plain\", \"noise\", \"tiles\" or \"planks\" (got \"" + name + "\")");
    }
    const json &b = p_.member(v, path, "brightness", false);
    if (!b.is_null())
      s.brightness = ranged(b, path + ".brightness", 0.0, 1.0);
    const json &c = p_.member(v, path, "contrast", false);
    if (!c.is_null())
      s.contrast = ranged(c, path + ".contrast", 0.0, 1.0);
    const json &sc = p_.member(v, path, "scale_m", false);
    if (!sc.is_null())
      s.scale_m = ranged(sc, path + ".scale_m", 0.01, 10.0);
  }

  void light(const json &v, const std::string &path) {
    if (v.is_null())
      return;
    p_.need_object(v, path);
    p_.only_keys(v, path, {"level", "falloff", "pos"});
    Appearance &a = room_.appearance;
    const json &lv = p_.member(v, path, "level", false);
    if (!lv.is_null())
      a.light_level = ranged(lv, path + ".level", 0.05, 5.0);
    const json &fo = p_.member(v, path, "falloff", false);
    if (!fo.is_null())
      a.light_falloff = ranged(fo, path + ".falloff", 0.0, 1.0);
    const json &pos = p_.member(v, path, "pos", false);
    if (!pos.is_null()) {
      a.light_pos = p_.point(pos, path + ".pos");
      in_bounds(a.light_pos, path + ".pos");
      a.light_at_center = false;
    }
  }

  Parser p_;
  Room room_;
};

}  // namespace

bool Obstacle::contains(Vec2 p) const {
  if (kind == Kind::kCircle) {
    const double dx = p.x - center.x, dy = p.y - center.y;
    return dx * dx + dy * dy <= radius * radius;
  }
  const double a = angle_deg * kPi / 180.0;
  const double c = std::cos(a), s = std::sin(a);
  const double dx = p.x - center.x, dy = p.y - center.y;
  const double lx = c * dx + s * dy, ly = -s * dx + c * dy;
  return std::fabs(lx) <= size.x / 2 && std::fabs(ly) <= size.y / 2;
}

std::vector<Vec2> Obstacle::corners() const {
  if (kind == Kind::kCircle)
    return {};
  const double a = angle_deg * kPi / 180.0;
  const double c = std::cos(a), s = std::sin(a);
  const double hx = size.x / 2, hy = size.y / 2;
  const double lx[4] = {-hx, hx, hx, -hx}, ly[4] = {-hy, -hy, hy, hy};
  std::vector<Vec2> out;
  for (int i = 0; i < 4; ++i)
    out.push_back({center.x + c * lx[i] - s * ly[i], center.y + s * lx[i] + c * ly[i]});
  return out;
}

double Room::wall_height() const {
  if (wall_height_m > 0)
    return wall_height_m;
  return ceiling_m > 0 ? ceiling_m : 2.5;
}

int Room::cell_of(Vec2 p) const {
  const double fx = (p.x - lo.x) / cell, fy = (p.y - lo.y) / cell;
  if (!(fx >= 0) || !(fy >= 0))
    return -1;
  const int ix = static_cast<int>(fx), iy = static_cast<int>(fy);
  if (ix >= nx || iy >= ny)
    return -1;
  return iy * nx + ix;
}

Vec2 Room::cell_center(int ix, int iy) const {
  return {lo.x + (ix + 0.5) * cell, lo.y + (iy + 0.5) * cell};
}

bool Room::free_at(Vec2 p) const {
  bool inside = false;
  for (const auto &line : walls) {
    if (!closed(line))
      continue;
    for (size_t i = 0, j = line.size() - 1; i < line.size(); j = i++) {
      const Vec2 a = line[i], b = line[j];
      if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x)
        inside = !inside;
    }
  }
  if (!inside)
    return false;
  for (const auto &o : obstacles)
    if (o.contains(p))
      return false;
  return true;
}

double Room::clearance(Vec2 p) const {
  double best = 1e9;
  for (const auto &line : walls)
    for (size_t i = 1; i < line.size(); ++i)
      best = std::min(best, seg_dist(p, line[i - 1], line[i]));
  for (const auto &o : obstacles) {
    if (o.kind == Obstacle::Kind::kCircle) {
      const double dx = p.x - o.center.x, dy = p.y - o.center.y;
      best = std::min(best, std::sqrt(dx * dx + dy * dy) - o.radius);
    } else {
      const auto c = o.corners();
      for (int i = 0; i < 4; ++i)
        best = std::min(best, seg_dist(p, c[i], c[(i + 1) % 4]));
      if (o.contains(p))
        best = std::min(best, 0.0);
    }
  }
  return best;
}

void room_finish(Room &room) {
  const std::string src = room.source.empty() ? "room" : room.source;
  const double w = room.hi.x - room.lo.x, h = room.hi.y - room.lo.y;
  room.nx = static_cast<int>(std::lround(w / room.cell));
  room.ny = static_cast<int>(std::lround(h / room.cell));
  if (std::fabs(room.nx * room.cell - w) > kTol || std::fabs(room.ny * room.cell - h) > kTol)
    throw RoomError(src + ":cell: " + num(room.cell) + " m does not divide the bounds (" + num(w) +
                    " x " + num(h) + " m) into whole cells");
  if (static_cast<int64_t>(room.nx) * room.ny > 1000000)  // 64 bits: no overflow (fuzz_room)
    throw RoomError(src + ":cell: more than 10^6 cells");
  room.valid.assign(static_cast<size_t>(room.nx) * room.ny, 0);
  room.cells_total = 0;
  for (int iy = 0; iy < room.ny; ++iy)
    for (int ix = 0; ix < room.nx; ++ix)
      if (room.free_at(room.cell_center(ix, iy))) {
        room.valid[static_cast<size_t>(iy) * room.nx + ix] = 1;
        ++room.cells_total;
      }
  if (room.cells_total == 0)
    throw RoomError(src + ":walls: no cell centre lies inside the walls and outside the obstacles");
}

Room room_parse(const std::string &json_text, const std::string &source) {
  json doc;
  try {
    doc = json::parse(json_text);
  } catch (const json::exception &e) {  // parse_error, and out_of_range for 1e999
    throw RoomError(source + ": invalid JSON: " + e.what());
  }
  RoomReader r(source);
  r.top_level(doc);
  r.bounds(doc);
  r.walls(doc);
  r.obstacles(doc);
  r.objects(doc);
  r.heights(doc);
  r.appearance(doc);
  r.start(doc);
  return r.finish();
}

Room room_load(const std::string &path) {
  struct stat st;
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
    throw RoomError(path + ": is a directory, not a room file");
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw RoomError(path + ": cannot open room file: " + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  if (text.str().empty())
    throw RoomError(path + ": empty room file");
  return room_parse(text.str(), path);
}

}  // namespace sim
