// Random rooms (room_gen.hpp). Every length is an integer number of millimetres and every angle
// a multiple of 5 degrees with an integer cosine table, so no floating-point result reaches the
// text: a seed gives the same bytes on every host. Floating point only checks the gaps.
#include "sim/room_gen.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/rng.hpp"
#include "sim/room.hpp"

namespace sim {
namespace {

constexpr long kPassageMm = 800;   // = kRoomGenPassageM
constexpr long kMinSideMm = 2000;  // narrowest part of an outline
constexpr long kWallGapMm = 1500;  // partition to a parallel wall
constexpr long kJambMm = 500;      // shortest piece of a partition
constexpr double kTolMm = 1e-3;    // the parser's bounds tolerance (1e-6 m)

struct Pt {
  long x = 0, y = 0;  // mm
};

// The seed's draws: integers only.
class Draw {
 public:
  explicit Draw(uint32_t seed) : rng_(seed, 0x524f4f4dull) {}
  // Uniform in [lo, hi] (hi >= lo).
  long in(long lo, long hi) {
    return lo + static_cast<long>(rng_.next_u64() % static_cast<uint64_t>(hi - lo + 1));
  }
  // Uniform in {lo, lo + s, ...} up to hi.
  long step(long lo, long hi, long s) { return lo + s * in(0, (hi - lo) / s); }
  bool chance(long percent) { return in(0, 99) < percent; }

 private:
  Rng rng_;
};

// cos(5 k deg) * 10000 for k = 0..18.
constexpr long kCos5[19] = {10000, 9962, 9848, 9659, 9397, 9063, 8660, 8192, 7660, 7071,
                            6428,  5736, 5000, 4226, 3420, 2588, 1736, 872,  0};

// cos(deg) * 10000 for a multiple of 5 degrees.
long cos_e4(long deg) {
  deg = ((deg % 360) + 360) % 360;
  if (deg <= 90)
    return kCos5[deg / 5];
  if (deg <= 180)
    return -kCos5[(180 - deg) / 5];
  if (deg <= 270)
    return -kCos5[(deg - 180) / 5];
  return kCos5[(360 - deg) / 5];
}
long sin_e4(long deg) {
  return cos_e4(90 - deg);
}

// ---- gap geometry (mm, double) ----

struct V {
  double x = 0, y = 0;
};
struct Seg {
  V a, b;
};
// A part of the room for the gap checks: the edges of a polygon, or a circle (r >= 0).
struct Shape {
  std::vector<Seg> segs;
  V c;
  double r = -1;
};

double pt_seg(V p, Seg s) {
  const double dx = s.b.x - s.a.x, dy = s.b.y - s.a.y;
  const double l2 = dx * dx + dy * dy;
  double t = l2 > 0 ? ((p.x - s.a.x) * dx + (p.y - s.a.y) * dy) / l2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(s.a.x + t * dx - p.x, s.a.y + t * dy - p.y);
}

double orient(V a, V b, V c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

bool crosses(Seg s, Seg t) {
  const double d1 = orient(s.a, s.b, t.a), d2 = orient(s.a, s.b, t.b);
  const double d3 = orient(t.a, t.b, s.a), d4 = orient(t.a, t.b, s.b);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0));
}

double seg_seg(Seg s, Seg t) {
  if (crosses(s, t))
    return 0;
  return std::min(std::min(pt_seg(s.a, t), pt_seg(s.b, t)),
                  std::min(pt_seg(t.a, s), pt_seg(t.b, s)));
}

double circle_dist(V c, double r, const Shape &o) {
  if (o.r >= 0)
    return std::hypot(c.x - o.c.x, c.y - o.c.y) - r - o.r;
  double best = 1e18;
  for (const Seg &s : o.segs)
    best = std::min(best, pt_seg(c, s) - r);
  return best;
}

double shape_dist(const Shape &a, const Shape &b) {
  if (a.r >= 0)
    return circle_dist(a.c, a.r, b);
  if (b.r >= 0)
    return circle_dist(b.c, b.r, a);
  double best = 1e18;
  for (const Seg &s : a.segs)
    for (const Seg &t : b.segs)
      best = std::min(best, seg_seg(s, t));
  return best;
}

Shape polygon_shape(const std::vector<V> &pts) {
  Shape s;
  for (size_t i = 0; i < pts.size(); ++i)
    s.segs.push_back({pts[i], pts[(i + 1) % pts.size()]});
  for (const V &p : pts)
    s.c = {s.c.x + p.x / pts.size(), s.c.y + p.y / pts.size()};
  return s;
}

// ---- the room being generated ----

struct GenObstacle {
  enum class Kind { kPartition, kPillar, kBox, kCabinet, kBlock };
  Kind kind = Kind::kBox;
  Pt c;               // centre; a block's lower-left corner
  long w = 0, h = 0;  // box sides before rotation / block sides, mm
  long angle = 0;     // box rotation, deg
  long r = 0;         // pillar radius, mm
};

struct GenObject {
  bool bottle = true;
  Pt pos;
  long height = 0, diameter = 0;  // mm; 0 = class default
};

struct Gen {
  explicit Gen(uint32_t s) : seed(s), d(s) {}
  uint32_t seed;
  Draw d;
  long w = 0, h = 0;        // bounds [0, w] x [0, h], mm
  std::vector<Pt> outline;  // counter-clockwise, first point not repeated
  bool axis_aligned = true;
  std::string shape;  // the outline in words
  std::vector<GenObstacle> obstacles;
  std::vector<Shape> shapes;  // the outline's edges (index = edge), then every obstacle
  int partitions = 0, doors = 0;
  std::vector<GenObject> objects;
  Pt start;
  long yaw = 0;
  long ceiling = 0;        // mm; 0 = open sky
  std::string appearance;  // JSON member text, "" = defaults
};

V mm_v(Pt p) {
  return {static_cast<double>(p.x), static_cast<double>(p.y)};
}
Vec2 m_v(Pt p) {
  return {p.x / 1000.0, p.y / 1000.0};
}

std::vector<V> box_corners(const GenObstacle &o) {
  const double c = cos_e4(o.angle) / 1e4, s = sin_e4(o.angle) / 1e4;
  const double hx = o.w / 2.0, hy = o.h / 2.0;
  const double lx[4] = {-hx, hx, hx, -hx}, ly[4] = {-hy, -hy, hy, hy};
  std::vector<V> out;
  for (int i = 0; i < 4; ++i)
    out.push_back({o.c.x + c * lx[i] - s * ly[i], o.c.y + s * lx[i] + c * ly[i]});
  return out;
}

std::vector<Pt> block_corners(const GenObstacle &o) {
  return {o.c, {o.c.x + o.w, o.c.y}, {o.c.x + o.w, o.c.y + o.h}, {o.c.x, o.c.y + o.h}};
}

Shape obstacle_shape(const GenObstacle &o) {
  if (o.kind == GenObstacle::Kind::kPillar) {
    Shape s;
    s.c = mm_v(o.c);
    s.r = static_cast<double>(o.r);
    return s;
  }
  if (o.kind == GenObstacle::Kind::kBlock) {
    std::vector<V> pts;
    for (Pt p : block_corners(o))
      pts.push_back(mm_v(p));
    return polygon_shape(pts);
  }
  return polygon_shape(box_corners(o));
}

// The room so far in metres (Room::free_at and Room::clearance).
Room to_room(const Gen &g) {
  Room r;
  r.hi = {g.w / 1000.0, g.h / 1000.0};
  std::vector<Vec2> line;
  for (Pt p : g.outline)
    line.push_back(m_v(p));
  line.push_back(line.front());
  r.walls.push_back(line);
  for (const GenObstacle &o : g.obstacles) {
    Obstacle ob;
    if (o.kind == GenObstacle::Kind::kBlock) {
      std::vector<Vec2> b;
      for (Pt p : block_corners(o))
        b.push_back(m_v(p));
      b.push_back(b.front());
      r.walls.push_back(b);
      continue;
    }
    ob.center = m_v(o.c);
    if (o.kind == GenObstacle::Kind::kPillar) {
      ob.kind = Obstacle::Kind::kCircle;
      ob.radius = o.r / 1000.0;
    } else {
      ob.size = {o.w / 1000.0, o.h / 1000.0};
      ob.angle_deg = static_cast<double>(o.angle);
    }
    r.obstacles.push_back(ob);
  }
  return r;
}

// ---- outline ----

// One corner cut out of the rectangle: a notch (an a x b rectangle) or a chamfer (a diagonal
// wall); a runs along the edge to the previous corner, b along the edge to the next.
struct Cut {
  bool notch = false;
  long a = 0, b = 0;
};

void cut_corner(Gen &g, std::array<Cut, 4> &cuts, const long len[4], int i) {
  const int prev = (i + 3) % 4, next = (i + 1) % 4;
  const long max_a = len[prev] - cuts[prev].b - kMinSideMm;
  const long max_b = len[i] - cuts[next].a - kMinSideMm;
  Cut c;
  c.notch = g.d.chance(60);
  const long s = c.notch ? 500 : 250;
  if (max_a < 1000 || max_b < 1000)
    return;
  c.a = g.d.step(1000, max_a, s);
  c.b = g.d.step(1000, max_b, s);
  cuts[static_cast<size_t>(i)] = c;
}

long sign(long v) {
  return (v > 0) - (v < 0);
}

// The rectangle with one or two neighbouring corners notched or chamfered.
void outline_cuts(Gen &g) {
  const Pt corner[4] = {{0, 0}, {g.w, 0}, {g.w, g.h}, {0, g.h}};
  const long len[4] = {g.w, g.h, g.w, g.h};  // edge i runs from corner i to corner i + 1
  std::array<Cut, 4> cuts{};
  const long first = g.d.in(0, 3), n = g.d.in(1, 2);
  for (long k = 0; k < n; ++k)
    cut_corner(g, cuts, len, static_cast<int>((first + k) % 4));
  int notches = 0, chamfers = 0;
  for (int i = 0; i < 4; ++i) {
    const Cut &c = cuts[static_cast<size_t>(i)];
    const Pt v = corner[i], p = corner[(i + 3) % 4], q = corner[(i + 1) % 4];
    if (c.a == 0) {
      g.outline.push_back(v);
      continue;
    }
    const Pt dp{sign(p.x - v.x), sign(p.y - v.y)}, dn{sign(q.x - v.x), sign(q.y - v.y)};
    g.outline.push_back({v.x + c.a * dp.x, v.y + c.a * dp.y});
    if (c.notch)
      g.outline.push_back({v.x + c.a * dp.x + c.b * dn.x, v.y + c.a * dp.y + c.b * dn.y});
    g.outline.push_back({v.x + c.b * dn.x, v.y + c.b * dn.y});
    ++(c.notch ? notches : chamfers);
  }
  g.axis_aligned = chamfers == 0;
  g.shape = notches + chamfers == 0
                ? "rectangle"
                : "rectangle with " + std::to_string(notches) + " notched and " +
                      std::to_string(chamfers) + " chamfered corners";
}

// Five to eight corners near the ellipse inscribed in the bounds, at increasing angles (a
// polygon that is star-shaped about the centre, so simple); every edge is longer than 0.5 m.
bool outline_polygon(Gen &g) {
  const long n = g.d.in(5, 8), phase = g.d.step(0, 355, 5);
  const long cx = g.w / 2, cy = g.h / 2;
  std::vector<Pt> pts;
  for (long k = 0; k < n; ++k) {
    const long deg = phase + 360 * k / n / 5 * 5 + g.d.step(-10, 10, 5);
    const long rs = g.d.in(850, 1000);  // radius, per mille of the semi-axis
    const long x = cx + cx * rs / 1000 * cos_e4(deg) / 10000;
    const long y = cy + cy * rs / 1000 * sin_e4(deg) / 10000;
    pts.push_back(
        {std::clamp((x + 25) / 50 * 50, 0L, g.w), std::clamp((y + 25) / 50 * 50, 0L, g.h)});
  }
  for (size_t i = 0; i < pts.size(); ++i) {
    const Pt a = pts[i], b = pts[(i + 1) % pts.size()];
    if (std::hypot(double(b.x - a.x), double(b.y - a.y)) < 500)
      return false;
  }
  g.outline = pts;
  g.axis_aligned = false;
  g.shape = std::to_string(n) + "-sided polygon";
  return true;
}

void gen_outline(Gen &g) {
  g.w = 500 * g.d.in(8, 20);
  g.h = 500 * g.d.in(4, 16);
  const long kind = g.d.in(0, 99);
  if (kind >= 65 && g.w >= 4000 && g.h >= 4000 && outline_polygon(g))
    return;
  if (kind >= 30) {
    outline_cuts(g);
    return;
  }
  g.outline = {{0, 0}, {g.w, 0}, {g.w, g.h}, {0, g.h}};
  g.shape = "rectangle";
}

// One shape per outline edge: shapes[i] is edge i (a cabinet skips the edge it stands on).
void add_outline_shapes(Gen &g) {
  for (size_t i = 0; i < g.outline.size(); ++i) {
    Shape s;
    s.segs.push_back({mm_v(g.outline[i]), mm_v(g.outline[(i + 1) % g.outline.size()])});
    g.shapes.push_back(s);
  }
}

// ---- partitions ----

long across(Pt p, bool vertical) {
  return vertical ? p.x : p.y;
}
long along(Pt p, bool vertical) {
  return vertical ? p.y : p.x;
}

// Where the line (vertical: x = c, else y = c) crosses the outline, sorted along it.
std::vector<long> crossings(const Gen &g, bool vertical, long c) {
  std::vector<long> out;
  for (size_t i = 0; i < g.outline.size(); ++i) {
    const Pt p = g.outline[i], q = g.outline[(i + 1) % g.outline.size()];
    if (along(p, vertical) != along(q, vertical))
      continue;
    const long lo = std::min(across(p, vertical), across(q, vertical));
    const long hi = std::max(across(p, vertical), across(q, vertical));
    if (lo < c && c < hi)
      out.push_back(along(p, vertical));
  }
  std::sort(out.begin(), out.end());
  return out;
}

void add_piece(Gen &g, bool vertical, long c, long s0, long s1, long t) {
  GenObstacle o;
  o.kind = GenObstacle::Kind::kPartition;
  const long mid = (s0 + s1) / 2;
  o.c = vertical ? Pt{c, mid} : Pt{mid, c};
  o.w = vertical ? t : s1 - s0;
  o.h = vertical ? s1 - s0 : t;
  g.obstacles.push_back(o);
  g.shapes.push_back(obstacle_shape(o));
}

// A partition across [u0, u1] on the line c: jambs of at least 0.5 m around one or two doors.
void partition_span(Gen &g, bool vertical, long c, long u0, long u1) {
  const long len = u1 - u0, t = g.d.step(100, 200, 50);
  const int doors = len >= 6000 && g.d.chance(50) ? 2 : 1;
  long width[2] = {g.d.step(900, 1300, 50), g.d.step(900, 1300, 50)};
  long spare = len - width[0] - (doors == 2 ? width[1] : 0) - (doors + 1) * kJambMm;
  if (spare < 0)
    return;
  std::vector<long> jamb(static_cast<size_t>(doors) + 1, kJambMm);
  for (; spare > 0; spare -= 50)
    jamb[static_cast<size_t>(g.d.in(0, doors))] += 50;
  long pos = u0;
  for (int j = 0; j <= doors; ++j) {
    add_piece(g, vertical, c, pos, pos + jamb[static_cast<size_t>(j)], t);
    pos += jamb[static_cast<size_t>(j)] + (j < doors ? width[j] : 0);
  }
  ++g.partitions;
  g.doors += doors;
}

bool partition_line_ok(const Gen &g, bool vertical, long c, const std::vector<long> &taken) {
  for (Pt v : g.outline)
    if (std::labs(across(v, vertical) - c) < kWallGapMm)
      return false;
  for (long o : taken)
    if (std::labs(o - c) < kMinSideMm)
      return false;
  return true;
}

// Up to two parallel partitions across an axis-aligned outline.
void gen_partitions(Gen &g) {
  if (!g.axis_aligned)
    return;
  const long n = g.d.in(0, 4) / 2;  // 0, 1 or 2 (weights 2:2:1)
  const bool vertical = g.d.chance(50);
  const long span = vertical ? g.w : g.h;
  std::vector<long> taken;
  for (int tries = 0; tries < 10 && static_cast<long>(taken.size()) < n; ++tries) {
    if (span < 2 * kWallGapMm)
      return;
    const long c = g.d.step(kWallGapMm, span - kWallGapMm, 500);
    if (!partition_line_ok(g, vertical, c, taken))
      continue;
    taken.push_back(c);
    const std::vector<long> x = crossings(g, vertical, c);
    for (size_t i = 0; i + 1 < x.size(); i += 2)
      if (x[i + 1] - x[i] >= 2500)
        partition_span(g, vertical, c, x[i], x[i + 1]);
  }
}

// ---- obstacles ----

bool in_bounds(const Gen &g, const Shape &s) {
  if (s.r >= 0)
    return s.c.x - s.r >= -kTolMm && s.c.y - s.r >= -kTolMm && s.c.x + s.r <= g.w + kTolMm &&
           s.c.y + s.r <= g.h + kTolMm;
  for (const Seg &e : s.segs)
    if (e.a.x < -kTolMm || e.a.y < -kTolMm || e.a.x > g.w + kTolMm || e.a.y > g.h + kTolMm)
      return false;
  return true;
}

// Adds o when it lies inside the bounds and the walls, at least a passage away from everything
// but the outline edge `host` (-1: none) that it stands against.
bool place(Gen &g, const GenObstacle &o, int host) {
  const Shape s = obstacle_shape(o);
  if (!in_bounds(g, s) || !to_room(g).free_at({s.c.x / 1000.0, s.c.y / 1000.0}))
    return false;
  for (size_t i = 0; i < g.shapes.size(); ++i)
    if (static_cast<int>(i) != host && shape_dist(s, g.shapes[i]) < kPassageMm)
      return false;
  g.obstacles.push_back(o);
  g.shapes.push_back(s);
  return true;
}

Pt any_point(Gen &g) {
  return {g.d.step(0, g.w, 50), g.d.step(0, g.h, 50)};
}

bool try_pillar(Gen &g) {
  GenObstacle o;
  o.kind = GenObstacle::Kind::kPillar;
  o.r = g.d.step(100, 350, 25);
  o.c = any_point(g);
  return place(g, o, -1);
}

bool try_box(Gen &g) {
  GenObstacle o;
  o.kind = GenObstacle::Kind::kBox;
  o.w = g.d.step(200, 1200, 50);
  o.h = g.d.step(200, 1200, 50);
  o.angle = g.d.step(0, 175, 5);
  o.c = any_point(g);
  return place(g, o, -1);
}

// A cabinet: a box with its back on an axis-aligned outline edge, 0.8 m from the edge's ends.
bool try_cabinet(Gen &g) {
  const size_t e = static_cast<size_t>(g.d.in(0, static_cast<long>(g.outline.size()) - 1));
  const Pt a = g.outline[e], b = g.outline[(e + 1) % g.outline.size()];
  const long len = std::labs(b.x - a.x) + std::labs(b.y - a.y);
  const long l = g.d.step(400, 1500, 50), depth = g.d.step(300, 700, 50);
  if ((a.x != b.x && a.y != b.y) || len < l + 2 * kPassageMm)
    return false;
  const Pt dir{sign(b.x - a.x), sign(b.y - a.y)}, in{-dir.y, dir.x};  // inward: to the left
  const long off = g.d.step(kPassageMm, len - kPassageMm - l, 50) + l / 2;
  GenObstacle o;
  o.kind = GenObstacle::Kind::kCabinet;
  o.c = {a.x + dir.x * off + in.x * depth / 2, a.y + dir.y * off + in.y * depth / 2};
  o.w = dir.x != 0 ? l : depth;
  o.h = dir.x != 0 ? depth : l;
  return place(g, o, static_cast<int>(e));
}

// A block: a closed wall polyline inside the room (a hole in its inside).
bool try_block(Gen &g) {
  GenObstacle o;
  o.kind = GenObstacle::Kind::kBlock;
  o.w = g.d.step(600, 1500, 50);
  o.h = g.d.step(600, 1500, 50);
  o.c = any_point(g);
  return place(g, o, -1);
}

double outline_area_m2(const Gen &g) {
  double a = 0;
  for (size_t i = 0; i < g.outline.size(); ++i) {
    const Pt p = g.outline[i], q = g.outline[(i + 1) % g.outline.size()];
    a += double(p.x) * q.y - double(q.x) * p.y;
  }
  return a / 2e6;
}

void gen_obstacles(Gen &g) {
  const long n = g.d.in(0, std::min(6L, static_cast<long>(outline_area_m2(g) / 6)));
  for (long k = 0; k < n; ++k) {
    const long kind = g.d.in(0, 99);
    bool (*attempt)(Gen &) = kind < 30   ? try_pillar
                             : kind < 60 ? try_box
                             : kind < 80 ? try_cabinet
                                         : try_block;
    for (int tries = 0; tries < 50 && !attempt(g); ++tries) {
    }
  }
}

// ---- start, objects, looks ----

void gen_start(Gen &g) {
  const Room r = to_room(g);
  std::vector<Pt> ok;
  for (long y = 125; y < g.h; y += 250)
    for (long x = 125; x < g.w; x += 250) {
      const Vec2 p{x / 1000.0, y / 1000.0};
      if (r.free_at(p) && r.clearance(p) >= kRoomGenStartClearanceM)
        ok.push_back({x, y});
    }
  if (ok.empty())
    throw std::logic_error("gen-room: seed " + std::to_string(g.seed) + ": no start position");
  g.start = ok[static_cast<size_t>(g.d.in(0, static_cast<long>(ok.size()) - 1))];
  g.yaw = g.d.step(-180, 165, 15);
}

void gen_objects(Gen &g) {
  const Room r = to_room(g);
  const long n = g.d.in(0, 6);
  for (long k = 0; k < n; ++k)
    for (int tries = 0; tries < 50; ++tries) {
      GenObject o;
      o.bottle = g.d.chance(50);
      o.pos = {g.d.step(50, g.w - 50, 50), g.d.step(50, g.h - 50, 50)};
      if (!r.free_at(m_v(o.pos)) || r.clearance(m_v(o.pos)) < 0.15)
        continue;
      if (g.d.chance(25)) {
        o.height = o.bottle ? g.d.step(180, 320, 10) : g.d.step(90, 150, 10);
        o.diameter = o.bottle ? g.d.step(60, 90, 5) : g.d.step(55, 80, 5);
      }
      g.objects.push_back(o);
      break;
    }
}

// "1.875" for 1875 (mm -> m, or per mille -> fraction), "-0.25", "3".
std::string num(long v) {
  std::string s = v < 0 ? "-" : "";
  const long a = std::labs(v);
  s += std::to_string(a / 1000);
  if (a % 1000 != 0) {
    char b[8];
    std::snprintf(b, sizeof b, ".%03ld", a % 1000);
    std::string f = b;
    while (f.back() == '0')
      f.pop_back();
    s += f;
  }
  return s;
}

std::string pt(Pt p) {
  return "[" + num(p.x) + ", " + num(p.y) + "]";
}

// One draw per statement: the operands of a + chain have no defined order of evaluation.
std::string surface(Gen &g, const char *name) {
  static const char *const kTex[4] = {"plain", "noise", "tiles", "planks"};
  std::string s = std::string("\"") + name + "\": {\"texture\": \"" + kTex[g.d.in(0, 3)];
  s += "\", \"brightness\": " + num(g.d.step(200, 900, 50));
  s += ", \"contrast\": " + num(g.d.step(0, 400, 50));
  s += ", \"scale_m\": " + num(g.d.step(50, 1000, 50));
  return s + "}";
}

void gen_looks(Gen &g) {
  if (g.d.chance(80))
    g.ceiling = g.d.step(2200, 3500, 100);
  if (!g.d.chance(70))
    return;
  const char *const sep = ",\n                 ";
  std::string a = "{" + surface(g, "floor");
  a += sep + surface(g, "walls");
  a += sep + surface(g, "ceiling");
  a += std::string(sep) + "\"light\": {\"level\": " + num(g.d.step(500, 2000, 100));
  a += ", \"falloff\": " + num(g.d.step(0, 800, 100));
  if (g.d.chance(50))
    a += ", \"pos\": " + pt(any_point(g));
  a += "},\n                 \"seed\": " + std::to_string(g.d.in(0, 4294967295L)) + "}";
  g.appearance = a;
}

// ---- text ----

std::string polyline(const std::vector<Pt> &pts) {
  std::string s = "[";
  for (Pt p : pts)
    s += pt(p) + ", ";
  return s + pt(pts.front()) + "]";
}

std::string obstacle_json(const GenObstacle &o) {
  if (o.kind == GenObstacle::Kind::kPillar)
    return "{\"circle\": {\"center\": " + pt(o.c) + ", \"radius\": " + num(o.r) + "}}";
  std::string s = "{\"box\": {\"center\": " + pt(o.c) + ", \"size\": " + pt({o.w, o.h});
  if (o.angle != 0)
    s += ", \"angle_deg\": " + std::to_string(o.angle);
  if (o.kind == GenObstacle::Kind::kBox && o.w <= 1000 && o.h <= 1000)
    s += ", \"height_m\": 0.75";  // a table to the camera; a full-height box to the ToF
  return s + "}}";
}

std::string object_json(const GenObject &o) {
  std::string s = std::string("{\"class\": \"") + (o.bottle ? "bottle" : "tin_can") +
                  "\", \"pos\": " + pt(o.pos);
  if (o.height > 0)
    s += ", \"height_m\": " + num(o.height) + ", \"diameter_m\": " + num(o.diameter);
  return s + "}";
}

// Joins items as the lines of a JSON array, indented by four spaces.
std::string lines(const std::vector<std::string> &items) {
  std::string s = "[";
  for (size_t i = 0; i < items.size(); ++i)
    s += std::string(i ? ",\n    " : "\n    ") + items[i];
  return s + (items.empty() ? "]" : "\n  ]");
}

std::string description(const Gen &g, size_t obstacles) {
  return "scout-sim gen-room v" + std::to_string(kRoomGenVersion) + " seed " +
         std::to_string(g.seed) + ": " + g.shape + ", " + std::to_string(g.partitions) +
         " partitions with " + std::to_string(g.doors) + " doors, " + std::to_string(obstacles) +
         " obstacles, " + std::to_string(g.objects.size()) + " objects";
}

std::string to_json(const Gen &g) {
  std::vector<std::string> walls{polyline(g.outline)}, obs, objs;
  for (const GenObstacle &o : g.obstacles) {
    if (o.kind == GenObstacle::Kind::kBlock)
      walls.push_back(polyline(block_corners(o)));
    else if (o.kind != GenObstacle::Kind::kPartition)
      obs.push_back(obstacle_json(o));
  }
  std::vector<std::string> all;  // partitions first, in the order they were made
  for (const GenObstacle &o : g.obstacles)
    if (o.kind == GenObstacle::Kind::kPartition)
      all.push_back(obstacle_json(o));
  const size_t n_obstacles = obs.size() + walls.size() - 1;
  all.insert(all.end(), obs.begin(), obs.end());
  for (const GenObject &o : g.objects)
    objs.push_back(object_json(o));
  std::string s = "{\n  \"name\": \"gen-" + std::to_string(g.seed) + "\",\n";
  s += "  \"description\": \"" + description(g, n_obstacles) + "\",\n";
  s += "  \"bounds\": [[0, 0], " + pt({g.w, g.h}) + "],\n  \"cell\": 0.5,\n";
  if (g.ceiling > 0)
    s += "  \"ceiling_m\": " + num(g.ceiling) + ",\n";
  s += "  \"walls\": " + lines(walls) + ",\n  \"obstacles\": " + lines(all) + ",\n";
  s += "  \"objects\": " + lines(objs) + ",\n";
  s += "  \"start\": {\"pos\": " + pt(g.start) + ", \"yaw_deg\": " + std::to_string(g.yaw) + "}";
  if (!g.appearance.empty())
    s += ",\n  \"appearance\": " + g.appearance;
  return s + "\n}\n";
}

}  // namespace

std::string room_generate(uint32_t seed) {
  Gen g(seed);
  gen_outline(g);
  add_outline_shapes(g);
  gen_partitions(g);
  gen_obstacles(g);
  gen_start(g);
  gen_objects(g);
  gen_looks(g);
  const std::string text = to_json(g);
  try {
    room_parse(text, "gen-room seed " + std::to_string(seed));
  } catch (const RoomError &e) {
    throw std::logic_error(std::string("gen-room produced a room the parser rejects: ") + e.what());
  }
  return text;
}

}  // namespace sim
