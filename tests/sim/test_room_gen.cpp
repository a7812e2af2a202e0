// Generated rooms (room_gen.hpp): 200 seeds parse, repeat byte for byte, differ from each
// other, vary in shape, and leave every part of the room open to a drone flying from the start.
#include <cmath>
#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "sim/room.hpp"
#include "sim/room_gen.hpp"
#include "unit.h"

namespace {

constexpr uint32_t kSeeds = 200;
// FNV-1a over the text of seeds 1..200: a change of any generated room must bump
// kRoomGenVersion (and this value), so that soak figures name the rooms they flew.
constexpr uint64_t kGoldenHash = 15968337728020991665ull;

uint64_t fnv1a(const std::string &s, uint64_t h) {
  for (unsigned char c : s) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return h;
}

void test_parse_and_repeat() {
  std::set<std::string> texts;
  uint64_t h = 0xcbf29ce484222325ull;
  int bad = 0;
  for (uint32_t s = 1; s <= kSeeds; ++s) {
    const std::string text = sim::room_generate(s);
    try {
      sim::room_parse(text, "gen");
    } catch (const sim::RoomError &e) {
      ++bad;
      ut_print(e.what());
      ut_print("\n");
    }
    bad += text == sim::room_generate(s) ? 0 : 1;
    texts.insert(text);
    h = fnv1a(text, h);
  }
  UT_EQ(bad, 0);
  UT_EQ(texts.size(), kSeeds);
  if (!UT_CHECK(h == kGoldenHash)) {
    ut_print("    hash of seeds 1..200: ");
    ut_print_u64(h);
    ut_print("\n");
  }
}

// Every kind of part shows up among the seeds.
void test_variety() {
  int polygons = 0, cut = 0, partitioned = 0, blocks = 0, obstacles = 0, objects = 0;
  int rotated = 0, ceilings = 0;
  for (uint32_t s = 1; s <= kSeeds; ++s) {
    const std::string text = sim::room_generate(s);
    const sim::Room r = sim::room_parse(text, "gen");
    polygons += text.find("-sided polygon") != std::string::npos;
    cut += text.find("notched and") != std::string::npos;
    partitioned += text.find(": rectangle") != std::string::npos &&
                   text.find(" 0 partitions") == std::string::npos;
    blocks += r.walls.size() > 1;
    obstacles += !r.obstacles.empty();
    objects += !r.objects.empty();
    rotated += text.find("angle_deg") != std::string::npos;
    ceilings += r.ceiling_m > 0;
  }
  UT_CHECK(polygons >= 20);
  UT_CHECK(cut >= 20);
  UT_CHECK(partitioned >= 20);
  UT_CHECK(blocks >= 10);
  UT_CHECK(obstacles >= 100);
  UT_CHECK(objects >= 100);
  UT_CHECK(rotated >= 20);
  UT_CHECK(ceilings >= 100 && ceilings < static_cast<int>(kSeeds));
}

// Flood fill over a 5 cm grid of the points that a drone (radius 5 cm) reaches without its
// collision guard firing (0.25 m): 0.3 m from every wall and obstacle. Every cell that counts
// for coverage with such a point at its centre must be reached from the start.
int unreachable_cells(const sim::Room &r) {
  const double step = 0.05, need = 0.3;
  const int nx = static_cast<int>(std::lround((r.hi.x - r.lo.x) / step)) + 1;
  const int ny = static_cast<int>(std::lround((r.hi.y - r.lo.y) / step)) + 1;
  auto open = [&](int ix, int iy) {
    const sim::Vec2 p{r.lo.x + ix * step, r.lo.y + iy * step};
    return r.free_at(p) && r.clearance(p) >= need;
  };
  std::vector<char> seen(static_cast<size_t>(nx) * ny, 0);
  std::vector<std::pair<int, int>> todo;
  const int sx = static_cast<int>(std::lround((r.start.x - r.lo.x) / step));
  const int sy = static_cast<int>(std::lround((r.start.y - r.lo.y) / step));
  todo.push_back({sx, sy});
  seen[static_cast<size_t>(sy) * nx + sx] = 1;
  while (!todo.empty()) {
    const auto [x, y] = todo.back();
    todo.pop_back();
    for (int d = 0; d < 8; ++d) {
      const int dx[8] = {1, -1, 0, 0, 1, 1, -1, -1}, dy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
      const int u = x + dx[d], v = y + dy[d];
      if (u < 0 || v < 0 || u >= nx || v >= ny || seen[static_cast<size_t>(v) * nx + u])
        continue;
      seen[static_cast<size_t>(v) * nx + u] = 1;
      if (open(u, v))
        todo.push_back({u, v});
      else
        seen[static_cast<size_t>(v) * nx + u] = 2;
    }
  }
  int missing = 0;
  for (int iy = 0; iy < r.ny; ++iy)
    for (int ix = 0; ix < r.nx; ++ix) {
      const sim::Vec2 c = r.cell_center(ix, iy);
      const int gx = static_cast<int>(std::lround((c.x - r.lo.x) / step));
      const int gy = static_cast<int>(std::lround((c.y - r.lo.y) / step));
      if (r.valid[static_cast<size_t>(iy) * r.nx + ix] && r.clearance(c) >= need &&
          seen[static_cast<size_t>(gy) * nx + gx] != 1)
        ++missing;
    }
  return missing;
}

void test_flyable() {
  int closed_off = 0, tight_start = 0;
  for (uint32_t s = 1; s <= kSeeds; ++s) {
    const sim::Room r = sim::room_parse(sim::room_generate(s), "gen");
    tight_start += r.clearance(r.start) < sim::kRoomGenStartClearanceM - 1e-9;
    const int n = unreachable_cells(r);
    if (n > 0) {
      ++closed_off;
      ut_print("    seed ");
      ut_print_u64(s);
      ut_print(": cells closed off from the start: ");
      ut_print_i64(n);
      ut_print("\n");
    }
  }
  UT_EQ(closed_off, 0);
  UT_EQ(tight_start, 0);
}

// Objects stand on the free floor, clear of obstacles.
void test_objects() {
  int bad = 0;
  for (uint32_t s = 1; s <= kSeeds; ++s) {
    const sim::Room r = sim::room_parse(sim::room_generate(s), "gen");
    for (const sim::RoomObject &o : r.objects)
      bad += !r.free_at(o.pos) || r.clearance(o.pos) < 0.15 - 1e-9;
  }
  UT_EQ(bad, 0);
}

const ut_case_t kCases[] = {UT_CASE(test_parse_and_repeat), UT_CASE(test_variety),
                            UT_CASE(test_flyable), UT_CASE(test_objects)};

}  // namespace

int main() {
  return ut_run("sim_room_gen", kCases, UT_COUNT(kCases));
}
