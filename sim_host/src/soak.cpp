// The soak (soak.hpp): generated rooms flown on the sweep's worker threads, every step checked.
#include "sim/soak.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "sim/room_gen.hpp"
#include "sim/sweep.hpp"

namespace sim {
namespace {

using Json = nlohmann::ordered_json;

const char *mode_name(int mode) {
  if (mode < 0 || mode >= EXPLORE_MODE_COUNT)
    return "unknown";
  return explore_mode_name(static_cast<explore_mode_t>(mode));
}

int row_non_finite(const TrajRow &r) {
  const double v[] = {r.x,  r.y,    r.z,     r.yaw,   r.vx,          r.vy,  r.ex,
                      r.ey, r.eyaw, r.sp_vx, r.sp_vy, r.sp_yaw_rate, r.sp_z};
  int n = 0;
  for (double x : v)
    n += std::isfinite(x) ? 0 : 1;
  return n;
}

int result_non_finite(const FlightResult &res) {
  const double v[] = {res.coverage,       res.min_clearance_m, res.distance_m,
                      res.mean_speed_mps, res.airborne_s,      res.sim_time_s};
  int n = 0;
  for (double x : v)
    n += std::isfinite(x) ? 0 : 1;
  for (double x : res.occupancy)
    n += std::isfinite(x) ? 0 : 1;
  return n;
}

// Stretches of steps pushed against something, counted when at least kSoakStuckMinS long.
class StuckScan {
 public:
  void step(const TrajRow &r, double dt) {
    const double cmd = std::hypot(r.sp_vx, r.sp_vy), v = std::hypot(r.vx, r.vy);
    if (cmd >= kSoakStuckCommandMps && v < kSoakStuckSpeedMps) {
      run_s_ += dt;
      return;
    }
    end();
  }
  void end() {
    if (run_s_ >= kSoakStuckMinS)
      total_s_ += run_s_;
    run_s_ = 0;
  }
  double total() const { return total_s_; }

 private:
  double run_s_ = 0, total_s_ = 0;
};

// kSoakStallWindowS windows in explore mode that stay within kSoakStallRadiusM of their start.
class StallScan {
 public:
  void step(const TrajRow &r) {
    if (r.mode != EXPLORE_MODE_EXPLORE) {
      open_ = false;
      return;
    }
    if (!open_) {
      open_ = true;
      t0_ = r.t, x0_ = r.x, y0_ = r.y, far_ = 0;
    }
    far_ = std::max(far_, std::hypot(r.x - x0_, r.y - y0_));
    if (r.t - t0_ < kSoakStallWindowS - 1e-6)  // step times are sums of 0.02 s
      return;
    if (far_ < kSoakStallRadiusM)
      total_s_ += kSoakStallWindowS;
    open_ = false;
  }
  double total() const { return total_s_; }

 private:
  bool open_ = false;
  double t0_ = 0, x0_ = 0, y0_ = 0, far_ = 0, total_s_ = 0;
};

void mode_step(SoakChecks &c, int prev, int mode, double dt) {
  if (mode >= 0 && mode < EXPLORE_MODE_COUNT)
    c.mode_s[static_cast<size_t>(mode)] += dt;
  if (mode == EXPLORE_MODE_EMERGENCY)
    c.emergency = true;
  if (prev != mode)  // prev < 0: the first step
    ++c.transitions[std::string(prev < 0 ? "start" : mode_name(prev)) + "->" + mode_name(mode)];
}

}  // namespace

SoakChecks soak_check(const Room &room, const FlightResult &res) {
  SoakChecks c;
  c.non_finite = result_non_finite(res);
  StuckScan stuck;
  StallScan stall;
  int prev = -1;
  const std::vector<TrajRow> &rows = res.trajectory;
  for (size_t i = 0; i < rows.size(); ++i) {
    const TrajRow &r = rows[i];
    const double dt = i + 1 < rows.size() ? rows[i + 1].t - r.t : res.sim_time_s - r.t;
    c.non_finite += row_non_finite(r);
    if (std::isfinite(r.x) && std::isfinite(r.y) && !room.free_at({r.x, r.y}))
      ++c.escapes;
    stuck.step(r, dt);
    stall.step(r);
    mode_step(c, prev, r.mode, dt);
    prev = r.mode;
  }
  stuck.end();
  c.stuck_s = stuck.total();
  c.stalled_s = stall.total();
  return c;
}

std::vector<std::string> SoakFlight::failures() const {
  std::vector<std::string> out;
  if (!error.empty())
    out.push_back("error: " + error);
  if (collisions > 0)
    out.push_back(std::to_string(collisions) + " collisions");
  if (checks.non_finite > 0)
    out.push_back(std::to_string(checks.non_finite) + " non-finite values");
  if (checks.escapes > 0)
    out.push_back(std::to_string(checks.escapes) + " steps outside the room");
  if (checks.emergency)
    out.push_back("emergency");
  if (error.empty() && !landed)
    out.push_back("did not land");
  return out;
}

namespace {

void make_dirs(const std::string &dir) {
  std::string path;
  for (size_t i = 0; i <= dir.size(); ++i) {
    if ((i == dir.size() || dir[i] == '/') && !path.empty() && ::mkdir(path.c_str(), 0755) != 0 &&
        errno != EEXIST)
      throw std::runtime_error("cannot create directory " + path + ": " + std::strerror(errno));
    if (i < dir.size())
      path += dir[i];
  }
}

std::string room_path(const SoakConfig &cfg, uint32_t seed) {
  return cfg.out + "/rooms/room_" + std::to_string(seed) + ".json";
}

// The shortest decimal text that reads back as v.
std::string exact(double v) {
  char b[32];
  for (int prec = 6; prec <= 17; ++prec) {
    std::snprintf(b, sizeof b, "%.*g", prec, v);
    if (std::strtod(b, nullptr) == v)
      break;
  }
  return b;
}

Room write_room(const SoakConfig &cfg, uint32_t seed) {
  const std::string text = room_generate(seed), path = room_path(cfg, seed);
  std::ofstream f(path, std::ios::binary);
  f << text;
  f.close();
  if (!f)
    throw std::runtime_error("cannot write " + path);
  return room_parse(text, path);
}

SoakFlight soak_flight(const Room &room, uint32_t room_seed, const SweepRun &run) {
  SoakFlight f;
  f.room_seed = room_seed;
  f.policy = run.policy;
  f.speed = run.speed;
  f.seed = run.seed;
  const FlightResult &r = run.result;
  f.collisions = r.collisions;
  f.contacts = r.contacts;
  f.coverage = r.coverage;
  f.cells_visited = r.cells_visited;
  f.min_clearance_m = r.min_clearance_m;
  f.sim_time_s = r.sim_time_s;
  f.landed = r.landed;
  f.checks = soak_check(room, r);
  return f;
}

// Every flight of one room; a flight that throws stops the room (one entry with the error).
void fly_room(const SoakConfig &cfg, const Room &room, uint32_t room_seed,
              std::vector<SoakFlight> &out) {
  SweepConfig sc;
  sc.policies = cfg.policies;
  sc.speeds = cfg.speeds;
  sc.runs = cfg.runs;
  sc.jobs = cfg.jobs;
  sc.seed = cfg.seed;
  sc.progress = false;
  sc.record = true;
  sc.flight = cfg.flight;
  try {
    const SweepResult res = sweep_run(room, sc);
    for (const SweepRun &run : res.runs)
      out.push_back(soak_flight(room, room_seed, run));
  } catch (const std::exception &e) {
    SoakFlight f;
    f.room_seed = room_seed;
    f.error = e.what();
    out.push_back(f);
  }
}

void show_progress(const SoakConfig &cfg, int k, const std::vector<SoakFlight> &flights) {
  if (!cfg.progress || ((k + 1) % std::max(1, cfg.rooms / 10) != 0 && k + 1 != cfg.rooms))
    return;
  int failed = 0;
  for (const SoakFlight &f : flights)
    failed += f.failures().empty() ? 0 : 1;
  std::fprintf(stderr, "soak: %d/%d rooms, %zu flights, %d failing\n", k + 1, cfg.rooms,
               flights.size(), failed);
}

}  // namespace

SoakResult soak_run(const SoakConfig &cfg) {
  make_dirs(cfg.out + "/rooms");
  SoakResult res;
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < cfg.rooms; ++k) {
    const uint32_t seed = cfg.seed + static_cast<uint32_t>(k);
    fly_room(cfg, write_room(cfg, seed), seed, res.flights);
    show_progress(cfg, k, res.flights);
  }
  res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

std::string soak_replay_command(const SoakConfig &cfg, const SoakFlight &f) {
  const FlightConfig &fc = cfg.flight;
  std::string opts = " --duration " + exact(fc.duration_s);
  if (fc.drone.model != DroneParams().model)
    opts += std::string(" --drone ") + drone_model_name(fc.drone.model);
  if (fc.tof.rays != TofParams().rays)
    opts += " --tof-rays " + std::to_string(fc.tof.rays);
  if (f.policy.empty()) {  // the room's flights threw: the sweep of that room
    std::string pols, sps;
    for (const std::string &p : cfg.policies)
      pols += (pols.empty() ? "" : ",") + p;
    for (double s : cfg.speeds)
      sps += (sps.empty() ? "" : ",") + exact(s);
    return "scout-sim sweep --room " + room_path(cfg, f.room_seed) + " --policies " + pols +
           " --speeds " + sps + " --runs " + std::to_string(cfg.runs) + " --seed " +
           std::to_string(cfg.seed) + opts + " --out " + cfg.out + "/replay/room_" +
           std::to_string(f.room_seed);
  }
  const std::string tag = std::to_string(f.room_seed) + "_" + f.policy + "_" + exact(f.speed) +
                          "_" + std::to_string(f.seed);
  return "scout-sim run --room " + room_path(cfg, f.room_seed) + " --policy " + f.policy +
         " --speed " + exact(f.speed) + " --seed " + std::to_string(f.seed) + opts + " --out " +
         cfg.out + "/replay/" + tag;
}

namespace {

// Sums over a set of flights.
struct Totals {
  int flights = 0, failed = 0, collisions = 0, collision_flights = 0, contacts = 0;
  int non_finite = 0, escapes = 0, emergency = 0, not_landed = 0, errors = 0;
  int stuck_flights = 0, stalled_flights = 0;
  double stuck_s = 0, stuck_max_s = 0, stalled_s = 0, coverage_sum = 0, coverage_min = 1;
  double min_clearance_m = 1e9;
  std::map<std::string, int> transitions;
  std::array<double, EXPLORE_MODE_COUNT> mode_s{};

  void add_checks(const SoakChecks &c) {
    non_finite += c.non_finite;
    escapes += c.escapes;
    emergency += c.emergency ? 1 : 0;
    stuck_s += c.stuck_s;
    stuck_max_s = std::max(stuck_max_s, c.stuck_s);
    stuck_flights += c.stuck_s > 0 ? 1 : 0;
    stalled_s += c.stalled_s;
    stalled_flights += c.stalled_s > 0 ? 1 : 0;
    for (const auto &t : c.transitions)
      transitions[t.first] += t.second;
    for (size_t m = 0; m < mode_s.size(); ++m)
      mode_s[m] += c.mode_s[m];
  }

  void add(const SoakFlight &f) {
    if (!f.error.empty()) {
      ++errors;
      ++failed;
      return;
    }
    ++flights;
    failed += f.failures().empty() ? 0 : 1;
    collisions += f.collisions;
    collision_flights += f.collisions > 0 ? 1 : 0;
    contacts += f.contacts;
    not_landed += f.landed ? 0 : 1;
    coverage_sum += f.coverage;
    coverage_min = std::min(coverage_min, f.coverage);
    min_clearance_m = std::min(min_clearance_m, f.min_clearance_m);
    add_checks(f.checks);
  }
};

Json stuck_json(const Totals &t) {
  Json j;
  j["definition"] = "time in stretches of at least " + exact(kSoakStuckMinS) +
                    " s in which the setpoint asks for >= " + exact(kSoakStuckCommandMps) +
                    " m/s and the drone moves slower than " + exact(kSoakStuckSpeedMps) + " m/s";
  j["total_s"] = t.stuck_s;
  j["flights"] = t.stuck_flights;
  j["max_s"] = t.stuck_max_s;
  return j;
}

Json stalled_json(const Totals &t) {
  Json j;
  j["definition"] = exact(kSoakStallWindowS) + " s windows in explore mode within " +
                    exact(kSoakStallRadiusM) + " m of their start (turning on the spot)";
  j["total_s"] = t.stalled_s;
  j["flights"] = t.stalled_flights;
  return j;
}

Json supervisor_json(const Totals &t) {
  Json j, tr = Json::object(), ms = Json::object();
  for (const auto &x : t.transitions)
    tr[x.first] = x.second;
  for (int m = 0; m < EXPLORE_MODE_COUNT; ++m)
    ms[mode_name(m)] = t.mode_s[static_cast<size_t>(m)];
  j["transitions"] = tr;
  j["mode_time_s"] = ms;
  j["emergency_flights"] = t.emergency;
  j["not_landed_flights"] = t.not_landed;
  return j;
}

Json policy_json(const Totals &t) {
  Json j;
  j["flights"] = t.flights;
  j["coverage_mean"] = t.flights > 0 ? t.coverage_sum / t.flights : 0.0;
  j["coverage_min"] = t.coverage_min;
  j["collisions"] = t.collisions;
  j["min_clearance_m"] = t.min_clearance_m;
  j["stuck_s"] = t.stuck_s;
  j["stalled_s"] = t.stalled_s;
  j["hover_s"] = t.mode_s[EXPLORE_MODE_HOVER];
  return j;
}

Json flight_json(const SoakConfig &cfg, const SoakFlight &f) {
  Json j;
  j["room"] = room_path(cfg, f.room_seed);
  if (!f.policy.empty()) {
    j["policy"] = f.policy;
    j["speed"] = f.speed;
    j["seed"] = f.seed;
  }
  j["failures"] = f.failures();
  j["stuck_s"] = f.checks.stuck_s;
  j["stalled_s"] = f.checks.stalled_s;
  j["command"] = soak_replay_command(cfg, f);
  return j;
}

// The n flights with the largest get(f) > 0, largest first.
Json worst(const SoakConfig &cfg, const SoakResult &res, double (*get)(const SoakFlight &),
           size_t n) {
  std::vector<const SoakFlight *> v;
  for (const SoakFlight &f : res.flights)
    if (get(f) > 0)
      v.push_back(&f);
  std::stable_sort(v.begin(), v.end(),
                   [get](const SoakFlight *a, const SoakFlight *b) { return get(*a) > get(*b); });
  Json j = Json::array();
  for (size_t i = 0; i < v.size() && i < n; ++i)
    j.push_back(flight_json(cfg, *v[i]));
  return j;
}

double get_stuck(const SoakFlight &f) {
  return f.checks.stuck_s;
}
double get_stalled(const SoakFlight &f) {
  return f.checks.stalled_s;
}

Json config_json(const SoakConfig &cfg) {
  Json j;
  j["rooms"] = cfg.rooms;
  j["room_seeds"] = {cfg.seed, cfg.seed + static_cast<uint32_t>(cfg.rooms) - 1};
  j["generator_version"] = kRoomGenVersion;
  j["policies"] = cfg.policies;
  j["speeds"] = cfg.speeds;
  j["runs"] = cfg.runs;
  j["flight_seeds"] = {cfg.seed, cfg.seed + static_cast<uint32_t>(cfg.runs) - 1};
  j["duration_s"] = cfg.flight.duration_s;
  j["drone"] = drone_model_name(cfg.flight.drone.model);
  j["tof_rays"] = cfg.flight.tof.rays;
  j["jobs"] = cfg.jobs;
  return j;
}

void totals_json(Json &j, const Totals &t) {
  j["flights"] = t.flights;
  j["failed_flights"] = t.failed;
  j["collisions"] = t.collisions;
  j["flights_with_collisions"] = t.collision_flights;
  j["contacts"] = t.contacts;
  j["non_finite"] = t.non_finite;
  j["escapes"] = t.escapes;
  j["errors"] = t.errors;
  j["min_clearance_m"] = t.min_clearance_m;
  j["coverage_mean"] = t.flights > 0 ? t.coverage_sum / t.flights : 0.0;
  j["stuck"] = stuck_json(t);
  j["stalled"] = stalled_json(t);
  j["supervisor"] = supervisor_json(t);
}

Json summary_json(const SoakConfig &cfg, const SoakResult &res) {
  Json j = config_json(cfg);
  Totals all;
  std::map<std::string, Totals> per;
  Json failures = Json::array();
  for (const SoakFlight &f : res.flights) {
    all.add(f);
    if (!f.policy.empty())
      per[f.policy].add(f);
    if (!f.failures().empty())
      failures.push_back(flight_json(cfg, f));
  }
  totals_json(j, all);
  Json pol;
  for (const std::string &p : cfg.policies)
    pol[p] = policy_json(per[p]);
  j["per_policy"] = pol;
  j["wall_time_s"] = res.wall_time_s;
  j["failures"] = failures;
  j["most_stuck"] = worst(cfg, res, get_stuck, 5);
  j["most_stalled"] = worst(cfg, res, get_stalled, 5);
  return j;
}

void write_csv(const std::string &path, const SoakResult &res) {
  std::ofstream csv(path);
  csv << "room_seed,policy,speed_mps,seed,coverage,cells_visited,collisions,contacts,non_finite,"
         "escapes,"
         "stuck_s,stalled_s,hover_s,min_clearance_m,landed,emergency,sim_time_s\n";
  for (const SoakFlight &f : res.flights) {
    char line[256];
    std::snprintf(line, sizeof line,
                  "%u,%s,%s,%u,%.4f,%d,%d,%d,%d,%d,%.2f,%.2f,%.2f,%.4f,%d,%d,%.2f\n", f.room_seed,
                  f.policy.c_str(), exact(f.speed).c_str(), f.seed, f.coverage, f.cells_visited,
                  f.collisions, f.contacts, f.checks.non_finite, f.checks.escapes, f.checks.stuck_s,
                  f.checks.stalled_s, f.checks.mode_s[EXPLORE_MODE_HOVER], f.min_clearance_m,
                  f.landed ? 1 : 0, f.checks.emergency ? 1 : 0, f.sim_time_s);
    csv << line;
  }
  if (!csv)
    throw std::runtime_error("cannot write " + path);
}

}  // namespace

void soak_write(const SoakConfig &cfg, const SoakResult &res) {
  const std::string path = cfg.out + "/summary.json";
  std::ofstream f(path);
  f << summary_json(cfg, res).dump(2) << "\n";
  if (!f)
    throw std::runtime_error("cannot write " + path);
  write_csv(cfg.out + "/flights.csv", res);
}

}  // namespace sim
