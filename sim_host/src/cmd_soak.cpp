// scout-sim soak: generated rooms x policies x speeds x runs, every step checked (soak.hpp).
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "sim/cmd_camera.hpp"
#include "sim/soak.hpp"

namespace sim {
namespace {

std::vector<std::string> split(const std::string &s) {
  std::vector<std::string> out;
  std::string cur;
  std::istringstream in(s);
  while (std::getline(in, cur, ','))
    if (!cur.empty())
      out.push_back(cur);
  return out;
}

// all (the paper's four) | all5 (and frontier) | P,P,...
std::vector<std::string> soak_policies(const std::string &text) {
  std::vector<std::string> out = flight_policies();
  if (text == "all")
    return out;
  if (text == "all5") {
    out.push_back("frontier");
    return out;
  }
  out = split(text);
  if (out.empty())
    throw CliUsageError("--policies: empty list");
  for (const std::string &p : out)
    if (flight_policy_id(p) < 0)
      throw CliUsageError("unknown policy \"" + p +
                          "\" (random, wall, spiral, rotate or frontier)");
  return out;
}

std::vector<double> soak_speeds(const std::string &text) {
  std::vector<double> out;
  for (const std::string &s : split(text)) {
    char *end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (*end != '\0' || !(v >= 0.01 && v <= 1.2))
      throw CliUsageError("--speeds: \"" + s + "\" is not a speed in [0.01, 1.2] m/s");
    out.push_back(v);
  }
  if (out.empty())
    throw CliUsageError("--speeds: empty list");
  return out;
}

SoakConfig soak_config(const CliArgs &a) {
  if (!a.positional().empty())
    throw CliUsageError("soak: unexpected argument " + a.positional()[0]);
  SoakConfig c;
  c.rooms = static_cast<int>(a.integer("--rooms", 10, 1, 100000));
  c.seed = static_cast<uint32_t>(a.integer("--seed", 1, 0, 0xffffffffL));
  c.runs = static_cast<int>(a.integer("--runs", 1, 1, 1000));
  if (static_cast<uint64_t>(c.seed) + static_cast<uint64_t>(std::max(c.rooms, c.runs)) - 1 >
      0xffffffffull)
    throw CliUsageError("--seed: the seeds of the rooms and runs pass 2^32 - 1");
  c.policies = soak_policies(a.str("--policies", "all"));
  c.speeds = soak_speeds(a.str("--speeds", "0.5,1.0"));
  c.jobs = static_cast<int>(a.integer("--jobs", 2, 1, 64));
  c.flight.duration_s = a.num("--duration", 180.0, 1.0, 3600.0);
  c.flight.tof.rays = static_cast<int>(a.integer("--tof-rays", c.flight.tof.rays, 1, 9));
  const std::string drone = a.str("--drone", drone_model_name(c.flight.drone.model));
  if (!drone_model_parse(drone, &c.flight.drone.model))
    throw CliUsageError("--drone: \"" + drone + "\" is not first-order or crazyflie");
  c.progress = !a.flag("--no-progress");
  c.out = a.str("--out", "soak-out");
  return c;
}

void print_result(const SoakConfig &cfg, const SoakResult &res) {
  int collisions = 0, non_finite = 0, escapes = 0;
  double stuck = 0;
  std::vector<const SoakFlight *> failed;
  for (const SoakFlight &f : res.flights) {
    collisions += f.collisions;
    non_finite += f.checks.non_finite;
    escapes += f.checks.escapes;
    stuck += f.checks.stuck_s;
    if (!f.failures().empty())
      failed.push_back(&f);
  }
  std::printf(
      "soak: %zu flights over %d rooms in %.1f s: %d collisions, %d non-finite values, %d steps "
      "outside the room, %.1f s stuck, %zu failing flights; wrote %s/summary.json "
      "%s/flights.csv %s/rooms/\n",
      res.flights.size(), cfg.rooms, res.wall_time_s, collisions, non_finite, escapes, stuck,
      failed.size(), cfg.out.c_str(), cfg.out.c_str(), cfg.out.c_str());
  for (size_t i = 0; i < failed.size() && i < 10; ++i)
    std::printf("  failing (%s): %s\n", failed[i]->failures().front().c_str(),
                soak_replay_command(cfg, *failed[i]).c_str());
}

}  // namespace

int cmd_soak(int argc, char **argv, int first) {
  const CliArgs a(argc, argv, first,
                  {"--rooms", "--policies", "--speeds", "--runs", "--seed", "--jobs", "--duration",
                   "--drone", "--tof-rays", "--out"},
                  {"--no-progress"});
  const SoakConfig cfg = soak_config(a);
  const SoakResult res = soak_run(cfg);
  soak_write(cfg, res);
  print_result(cfg, res);
  for (const SoakFlight &f : res.flights)
    if (!f.failures().empty())
      return 4;
  return 0;
}

}  // namespace sim
