// scout-sim gen-room: one random room file (room_gen.hpp, docs/rooms.md "Generated rooms").
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>

#include "sim/cmd_camera.hpp"
#include "sim/room.hpp"
#include "sim/room_gen.hpp"

namespace sim {

int cmd_genroom(int argc, char **argv, int first) {
  const CliArgs a(argc, argv, first, {"--seed", "--out"}, {"--quiet"});
  if (!a.positional().empty())
    throw CliUsageError("gen-room: unexpected argument " + a.positional()[0]);
  if (!a.has("--seed"))
    throw CliUsageError("gen-room needs --seed N");
  const uint32_t seed = static_cast<uint32_t>(a.integer("--seed", 1, 0, 0xffffffffL));
  const std::string text = room_generate(seed);
  const std::string out = a.str("--out", "");
  if (out.empty()) {
    std::fputs(text.c_str(), stdout);
    return 0;
  }
  std::ofstream f(out, std::ios::binary);
  f << text;
  f.close();
  if (!f)
    throw std::runtime_error("cannot write " + out);
  if (!a.flag("--quiet")) {
    const Room r = room_parse(text, out);
    std::printf(
        "wrote %s: room \"%s\", %d x %d grid, %d cells count for coverage, %zu obstacles, "
        "%zu objects\n",
        out.c_str(), r.name.c_str(), r.nx, r.ny, r.cells_total, r.obstacles.size(),
        r.objects.size());
  }
  return 0;
}

}  // namespace sim
