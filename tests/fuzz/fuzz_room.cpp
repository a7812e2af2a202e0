// Arbitrary bytes as a room file (docs/rooms.md): room_parse returns a room that keeps the
// documented invariants or throws RoomError. Any other exception or a broken invariant aborts,
// so libFuzzer reports it as a crash.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "sim/room.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

namespace {

void check(bool ok) {
  if (!ok)
    std::abort();
}

bool in_unit(double v) {
  return v >= 0.0 && v <= 1.0;
}

void check_grid(const sim::Room &r) {
  check(r.cell > 0 && r.hi.x > r.lo.x && r.hi.y > r.lo.y);
  check(r.nx > 0 && r.ny > 0 && static_cast<int64_t>(r.nx) * r.ny <= 1000000);
  check(r.valid.size() == static_cast<size_t>(r.nx) * static_cast<size_t>(r.ny));
  int n = 0;
  for (char v : r.valid)
    n += v ? 1 : 0;
  check(n == r.cells_total && n > 0);
}

bool closed(const std::vector<sim::Vec2> &line) {
  return line.size() >= 4 && std::fabs(line.front().x - line.back().x) < 1e-6 &&
         std::fabs(line.front().y - line.back().y) < 1e-6;
}

void check_walls(const sim::Room &r) {
  bool any_closed = false;
  for (const auto &line : r.walls) {
    check(line.size() >= 2);
    any_closed = any_closed || closed(line);
  }
  check(any_closed);
}

void check_parts(const sim::Room &r) {
  for (const sim::Obstacle &o : r.obstacles) {
    check(std::isfinite(o.center.x) && std::isfinite(o.center.y));
    check(o.kind == sim::Obstacle::Kind::kCircle ? o.radius > 0 : o.size.x > 0 && o.size.y > 0);
    check(o.height_m == 0 || (o.height_m >= 0.01 && o.height_m <= 20));
  }
  for (const sim::RoomObject &o : r.objects)
    check(o.cls == "bottle" || o.cls == "tin_can");
  const sim::Appearance &a = r.appearance;
  check(in_unit(a.floor.brightness) && in_unit(a.walls.contrast) && in_unit(a.light_falloff));
  check(a.light_level >= 0.05 && a.light_level <= 5);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  const std::string text(reinterpret_cast<const char *>(data), size);
  try {
    const sim::Room r = sim::room_parse(text, "fuzz.json");
    check(!r.name.empty());
    check_grid(r);
    check_walls(r);
    check_parts(r);
    check(r.free_at(r.start) && r.clearance(r.start) >= 0.1 && r.cell_of(r.start) >= 0);
  } catch (const sim::RoomError &e) {
    check(std::string(e.what()).rfind("fuzz.json", 0) == 0);
  }
  return 0;
}
