// scout-sim: command-line front end of the host simulator (docs/sim.md).
#include <sys/stat.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <initializer_list>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/bus.hpp"
#include "sim/cmd_camera.hpp"
#include "sim/cmd_replay.hpp"
#include "sim/flight.hpp"
#include "sim/qemu_node.hpp"
#include "sim/render.hpp"
#include "sim/report.hpp"
#include "sim/room.hpp"
#include "sim/room_gen.hpp"
#include "sim/soak.hpp"
#include "sim/sweep.hpp"

namespace {

constexpr const char *kUdpmDefault = "udpm://239.255.76.67:7667?ttl=0";

constexpr const char *kUsage =
    "usage:\n"
    "  scout-sim run   [--room FILE] [--policy random|wall|spiral|rotate|frontier]\n"
    "                  [--speed M/S]\n"
    "                  [--duration S] [--seed N] [--out DIR] [--lcm memq|udpm|URL] [--log FILE]\n"
    "                  [--node host|qemu|process] [--qemu-image FILE.elf] [--qemu-bin PATH]\n"
    "                  [--pace X] [--connect-timeout-ms MS]\n"
    "                  [--setpoint-timeout-ms MS] [--no-pictures] [--quiet] [MODEL OPTIONS]\n"
    "                  [DETECTOR OPTIONS] [--frames DIR] [--video FILE.mp4]\n"
    "                  [--faults FILE.json]   (a fault schedule, faults/*.json)\n"
    "  scout-sim sweep [--room FILE] [--policies all|all5|P,P,...] [--speeds V,V,...]\n"
    "                  [--runs N]\n"
    "                  [--jobs N] [--seed N] [--duration S] [--out DIR] [--no-progress]\n"
    "                  [MODEL OPTIONS] [DETECTOR OPTIONS] [--models M1,M2 [--model-ids 0,1]]\n"
    "  scout-sim replay --frames DIR --model FILE.bin [--model-id N] [--threshold S]\n"
    "                  [--out DIR] [--pictures]   (recorded frames through the GAP8 node)\n"
    "  scout-sim check-room FILE...\n"
    "  scout-sim gen-room --seed N [--out FILE.json] [--quiet]   (a random room)\n"
    "  scout-sim soak  [--rooms N] [--policies all|all5|P,P,...] [--speeds V,V,...] [--runs N]\n"
    "                  [--seed N] [--jobs N] [--duration S] [--drone M] [--tof-rays N]\n"
    "                  [--out DIR] [--no-progress]   (generated rooms, every step checked;\n"
    "                  exit 4 on a failing flight)\n"
    "  scout-sim help\n"
    "model options: [--tof-rate HZ] [--tof-latency MS] [--tof-rays N] [--drift]\n"
    "               [--drone-tau S] [--drone-accel M/S2] [--drone first-order|crazyflie]\n"
    "detector options: [--detector none|oracle|cnn] [--model FILE.bin] [--model-id 0|1|2]\n"
    "               [--oracle PARAMS.json] [--threshold S] [--detector-threads N]\n"
    "defaults: --room rooms/paper.json --policy random --speed 0.5 --duration 180 --seed 1\n"
    "          --out sim-out (run) / sweep-out (sweep) --lcm memq --policies all (the paper's\n"
    "          four; all5 adds frontier)\n"
    "          --speeds 0.1,0.5,1.0 --runs 5 --jobs 2 --tof-rate 20 --tof-latency 20\n"
    "          --tof-rays 3 --drone-tau 0.15 --drone-accel 3 (no drift) --detector none\n"
    "          --model-id 0 --threshold 0.3 --detector-threads 2; --detector cnn without\n"
    "          --model flies the shipped width-1.0 model, models/ssd_100.bin, and\n"
    "          --detector oracle without --oracle its fit, models/oracle_ssd_100.json (from\n"
    "          the working directory, else from the source tree; $SCOUT_DEFAULT_MODEL and\n"
    "          $SCOUT_DEFAULT_ORACLE override)\n"
    "exit status: 0 ok, 2 bad arguments or fault file, 3 bad room file, 1 other failure\n";

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// --name value / --flag parser with a fixed set of known options per command (the one the
// camera commands use too).
using Args = sim::CliArgs;

std::vector<std::string> split(const std::string &s) {
  std::vector<std::string> out;
  std::string cur;
  std::istringstream in(s);
  while (std::getline(in, cur, ','))
    if (!cur.empty())
      out.push_back(cur);
  return out;
}

void make_dir(const std::string &dir) {
  std::string path;
  for (size_t i = 0; i <= dir.size(); ++i) {
    if (i == dir.size() || dir[i] == '/') {
      if (!path.empty() && ::mkdir(path.c_str(), 0755) != 0 && errno != EEXIST)
        throw std::runtime_error("cannot create directory " + path + ": " + std::strerror(errno));
    }
    if (i < dir.size())
      path += dir[i];
  }
}

// A shipped file (the default detector models/ssd_100.bin, card models/ssd_100.md, and the
// oracle's fit to it, models/oracle_ssd_100.json): $ENV_VAR if set, else `rel` in the working
// directory (the repository root, where the README's commands run), else in the source tree this
// binary was built from. Empty when none exists.
std::string shipped_file(const char *env_var, const std::string &rel) {
  struct stat st;
  if (const char *env = std::getenv(env_var))
    return ::stat(env, &st) == 0 ? std::string(env) : std::string();
  if (::stat(rel.c_str(), &st) == 0)
    return rel;
#ifdef SCOUT_SOURCE_DIR
  const std::string src = std::string(SCOUT_SOURCE_DIR) + "/" + rel;
  if (::stat(src.c_str(), &st) == 0)
    return src;
#endif
  return "";
}

// --detector none|oracle|cnn, --model, --model-id, --oracle, --threshold (run and sweep).
void detector_options(const Args &a, sim::FlightConfig &fc) {
  sim::DetectorConfig &d = fc.detector;
  d.kind = a.str("--detector", "none");
  if (d.kind != "none" && d.kind != "oracle" && d.kind != "cnn")
    throw UsageError("--detector: \"" + d.kind + "\" is not none, oracle or cnn");
  d.model_path = a.str("--model", "");
  if (!d.model_path.empty() && d.kind != "cnn")
    throw UsageError("--model needs --detector cnn");
  if (d.kind == "cnn" && d.model_path.empty() && a.str("--models", "").empty()) {
    d.model_path = shipped_file("SCOUT_DEFAULT_MODEL", "models/ssd_100.bin");
    if (d.model_path.empty())
      throw UsageError(
          "--detector cnn needs --model FILE.bin: the default model models/ssd_100.bin was not "
          "found (run from the repository root, or set SCOUT_DEFAULT_MODEL)");
  }
  d.model_id = static_cast<int>(a.integer("--model-id", 0, 0, 2));
  d.threads = static_cast<int>(a.integer("--detector-threads", 2, 1, 8));
  d.score_threshold = static_cast<float>(a.num("--threshold", 0.3, 0.0, 1.0));
  std::string oracle = a.str("--oracle", "");
  if (!oracle.empty() && d.kind != "oracle")
    throw UsageError("--oracle needs --detector oracle");
  if (oracle.empty() && d.kind == "oracle")  // the fit to the default model, where it ships
    oracle = shipped_file("SCOUT_DEFAULT_ORACLE", "models/oracle_ssd_100.json");
  if (!oracle.empty()) {
    d.oracle = sim::oracle_params_load(oracle);
    d.oracle_path = oracle;
  }
}

void common_flight(const Args &a, sim::FlightConfig &fc) {
  fc.duration_s = a.num("--duration", 180.0, 1.0, 3600.0);
  fc.tof.rate_hz = a.num("--tof-rate", 20.0, 1.0, 100.0);
  fc.tof.latency_ms = a.num("--tof-latency", 20.0, 0.0, 200.0);
  fc.tof.rays = static_cast<int>(a.integer("--tof-rays", 3, 1, 9));
  fc.drone.tau_xy_s = a.num("--drone-tau", fc.drone.tau_xy_s, 0.02, 2.0);
  fc.drone.accel_max_mps2 = a.num("--drone-accel", fc.drone.accel_max_mps2, 0.1, 20.0);
  fc.drift.enabled = a.flag("--drift");
  detector_options(a, fc);
  const std::string drone = a.str("--drone", sim::drone_model_name(fc.drone.model));
  if (!sim::drone_model_parse(drone, &fc.drone.model))
    throw UsageError("--drone: \"" + drone + "\" is not first-order or crazyflie");
}

void check_policy(const std::string &p) {
  if (sim::flight_policy_id(p) < 0)
    throw UsageError("unknown policy \"" + p + "\" (random, wall, spiral, rotate or frontier)");
}

// --lcm memq | udpm | URL -> the provider URL.
std::string lcm_url(const std::string &lcm) {
  if (lcm == "memq")
    return "memq://";
  if (lcm == "udpm")
    return kUdpmDefault;
  if (lcm.rfind("memq://", 0) == 0 || lcm.rfind("udpm://", 0) == 0)
    return lcm;
  throw UsageError("--lcm: \"" + lcm + "\" is not memq, udpm or a memq:// / udpm:// URL");
}

// --node qemu: the processor-in-the-loop image (this build's unless --qemu-image) and QEMU.
void qemu_options(const Args &a, bool qemu, sim::FlightConfig &fc) {
  if (!qemu) {
    if (a.has("--qemu-image") || a.has("--qemu-bin"))
      throw UsageError("--qemu-image and --qemu-bin need --node qemu");
    return;
  }
  fc.qemu_image = a.str("--qemu-image", sim::qemu_default_image());
  if (fc.qemu_image.empty())
    throw UsageError(
        "--node qemu: this build has no processor-in-the-loop image (arm-none-eabi-gcc was not "
        "found at configure time); pass --qemu-image FILE.elf");
  fc.qemu_bin = a.str("--qemu-bin", "qemu-system-arm");
}

// --lcm, --node, --log, --pace and the link timeouts.
void link_options(const Args &a, sim::FlightConfig &fc) {
  fc.lcm_url = lcm_url(a.str("--lcm", "memq"));
  const bool memq = fc.lcm_url.rfind("memq://", 0) == 0;
  const std::string node = a.str("--node", memq ? "inproc" : "process");
  if (node != "inproc" && node != "host" && node != "qemu" && node != "process")
    throw UsageError("--node: \"" + node + "\" is not host (= inproc), qemu or process");
  if (memq && node == "process")
    throw UsageError("--node process needs --lcm udpm (memq:// does not leave the process)");
  fc.in_process_node = node != "process";
  qemu_options(a, node == "qemu", fc);
  fc.log_path = a.str("--log", "");
  fc.pace = a.num("--pace", 0.0, 0.0, 1000.0);
  fc.connect_timeout_ms = static_cast<int>(a.integer("--connect-timeout-ms", 5000, 1, 600000));
  fc.setpoint_timeout_ms = static_cast<int>(a.integer("--setpoint-timeout-ms", 2000, 1, 600000));
}

sim::FlightConfig run_config(const Args &a) {
  if (!a.positional().empty())
    throw UsageError("unexpected argument " + a.positional()[0]);
  sim::FlightConfig fc;
  fc.policy = a.str("--policy", "random");
  check_policy(fc.policy);
  fc.speed_mps = a.num("--speed", 0.5, 0.01, 1.2);
  fc.seed = static_cast<uint32_t>(a.integer("--seed", 1, 0, 0xffffffffL));
  common_flight(a, fc);
  link_options(a, fc);
  fc.detector.frames_dir = a.str("--frames", "");
  fc.detector.video_path = a.str("--video", "");
  if ((!fc.detector.frames_dir.empty() || !fc.detector.video_path.empty()) &&
      fc.detector.kind == "none")
    throw UsageError("--frames and --video need --detector oracle or cnn");
  if (a.has("--faults")) {
    fc.faults = sim::faults_load(a.str("--faults", ""));
    if (fc.faults.has_link() && fc.detector.kind == "none")
      throw UsageError("--faults " + fc.faults.source +
                       ": link faults need --detector oracle or cnn (the GAP8 sends nothing)");
  }
  return fc;
}

void run_pictures(const std::string &out, const sim::Room &room, const sim::FlightConfig &fc,
                  const sim::FlightResult &res) {
  char title[160];
  std::snprintf(title, sizeof title, "%s %.1f m/s seed %u: coverage %.0f%% (%d/%d)",
                fc.policy.c_str(), fc.speed_mps, fc.seed, 100 * res.coverage, res.cells_visited,
                res.cells_total);
  sim::render_heatmap(room, res.occupancy, title, out + "/heatmap.png");
  // Objects drawn filled: found by the detector in the closed loop, else in the camera's view.
  const std::vector<double> &found =
      fc.detector.kind != "none" ? res.detection.first_detection_s : res.objects_first_seen_s;
  sim::render_trajectory(room, res.trajectory, found, title, out + "/trajectory.png");
}

void run_print(const std::string &out, const sim::Room &room, const sim::FlightConfig &fc,
               const sim::FlightResult &res, bool pictures) {
  std::printf(
      "%s on %s at %.2f m/s, seed %u: coverage %.1f%% (%d/%d cells), %d collisions, "
      "min clearance %.3f m, %.1f m flown, %.1f s simulated in %.3f s (x%.0f real time)\n",
      fc.policy.c_str(), room.name.c_str(), fc.speed_mps, fc.seed, 100 * res.coverage,
      res.cells_visited, res.cells_total, res.collisions, res.min_clearance_m, res.distance_m,
      res.sim_time_s, res.wall_time_s,
      res.wall_time_s > 0 ? res.sim_time_s / res.wall_time_s : 0.0);
  const sim::DetectionResult &d = res.detection;
  if (fc.detector.kind != "none")
    std::printf(
        "detector %s: %d frames, %d/%d objects found, %d false positives, %zu targets on "
        "the STM32, link %u frames ok / %u dropped\n",
        d.detector.c_str(), d.frames_processed, d.objects_found, d.objects_total, d.false_positives,
        d.targets.size(), d.link_frames_ok, d.link_frames_dropped);
  std::printf("wrote %s/summary.json %s/trajectory.csv", out.c_str(), out.c_str());
  if (pictures)
    std::printf(" %s/heatmap.png %s/trajectory.png", out.c_str(), out.c_str());
  if (!fc.log_path.empty())
    std::printf(" %s", fc.log_path.c_str());
  std::printf("\n");
}

int cmd_run(const Args &a) {
  sim::FlightConfig fc = run_config(a);
  const std::string out = a.str("--out", "sim-out");
  const sim::Room room = sim::room_load(a.str("--room", "rooms/paper.json"));
  make_dir(out);
  if (fc.detector.kind != "none")
    fc.detector.samples_path = out + "/detector_samples.csv";
  const sim::FlightResult res = sim::flight_run(room, fc);
  sim::report_summary(out + "/summary.json", room, fc, res);
  sim::report_trajectory(out + "/trajectory.csv", res);
  const bool pictures = !a.flag("--no-pictures");
  if (pictures)
    run_pictures(out, room, fc, res);
  if (!a.flag("--quiet"))
    run_print(out, room, fc, res, pictures);
  return 0;
}

// --models M1,M2 [--model-ids I1,I2]: the closed-loop sweep flies every configuration with
// each model; ids default to 0, 1, 2 in order (SSD 1.0x, 0.75x, 0.5x: timing and paper rows).
void sweep_models(const Args &a, sim::SweepConfig &sc) {
  const std::vector<std::string> paths = split(a.str("--models", ""));
  const std::vector<std::string> ids = split(a.str("--model-ids", ""));
  if (paths.empty() && ids.empty())
    return;
  if (sc.flight.detector.kind != "cnn" || !sc.flight.detector.model_path.empty())
    throw UsageError("--models needs --detector cnn (and no --model)");
  if (paths.size() > 3 || (!ids.empty() && ids.size() != paths.size()))
    throw UsageError("--models: one to three files, and as many --model-ids");
  for (size_t i = 0; i < paths.size(); ++i) {
    sim::SweepModel m;
    m.path = paths[i];
    m.id = static_cast<int>(i);
    if (!ids.empty()) {
      if (ids[i] != "0" && ids[i] != "1" && ids[i] != "2")
        throw UsageError("--model-ids: \"" + ids[i] + "\" is not 0, 1 or 2");
      m.id = ids[i][0] - '0';
    }
    sc.models.push_back(m);
  }
}

int cmd_sweep(const Args &a) {
  if (!a.positional().empty())
    throw UsageError("unexpected argument " + a.positional()[0]);
  sim::SweepConfig sc;
  const std::string pol = a.str("--policies", "all");
  if (pol == "all5") {
    sc.policies.push_back("frontier");
  } else if (pol != "all") {
    sc.policies = split(pol);
    if (sc.policies.empty())
      throw UsageError("--policies: empty list");
    for (const auto &p : sc.policies)
      check_policy(p);
  }
  const std::string sp = a.str("--speeds", "0.1,0.5,1.0");
  sc.speeds.clear();
  for (const auto &s : split(sp)) {
    char *end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (*end != '\0' || !(v >= 0.01 && v <= 1.2))
      throw UsageError("--speeds: \"" + s + "\" is not a speed in [0.01, 1.2] m/s");
    sc.speeds.push_back(v);
  }
  if (sc.speeds.empty())
    throw UsageError("--speeds: empty list");
  sc.runs = static_cast<int>(a.integer("--runs", 5, 1, 1000));
  sc.jobs = static_cast<int>(a.integer("--jobs", 2, 1, 64));
  sc.seed = static_cast<uint32_t>(a.integer("--seed", 1, 0, 0xffffffffL));
  sc.progress = !a.flag("--no-progress");
  common_flight(a, sc.flight);
  sweep_models(a, sc);
  const std::string out = a.str("--out", "sweep-out");
  const sim::Room room = sim::room_load(a.str("--room", "rooms/paper.json"));
  make_dir(out);
  const sim::SweepResult res = sim::sweep_run(room, sc);
  sim::sweep_write(out, room, sc, res);
  std::printf(
      "%zu flights in %.2f s wall time; wrote %s/sweep.csv %s/sweep.md %s/coverage.png "
      "%s/heatmap_*.png %s/heatmaps_*.png\n",
      res.runs.size(), res.wall_time_s, out.c_str(), out.c_str(), out.c_str(), out.c_str(),
      out.c_str());
  return 0;
}

int cmd_check(const Args &a) {
  if (a.positional().empty())
    throw UsageError("check-room needs at least one room file");
  for (const auto &f : a.positional()) {
    const sim::Room r = sim::room_load(f);
    std::printf(
        "%s: room \"%s\" ok: %d x %d grid of %.2f m cells, %d cells count for coverage, "
        "%zu obstacles, %zu objects\n",
        f.c_str(), r.name.c_str(), r.nx, r.ny, r.cell, r.cells_total, r.obstacles.size(),
        r.objects.size());
  }
  return 0;
}

// Value options and flags every flight command takes.
const std::set<std::string> &flight_values() {
  static const std::set<std::string> v = {
      "--room",        "--duration",    "--seed",      "--out",
      "--tof-rate",    "--tof-latency", "--tof-rays",  "--drone-tau",
      "--drone-accel", "--drone",       "--detector",  "--model",
      "--model-id",    "--oracle",      "--threshold", "--detector-threads"};
  return v;
}

std::set<std::string> flight_values_and(std::initializer_list<std::string> more) {
  std::set<std::string> v = flight_values();
  v.insert(more);
  return v;
}

int main_run(int argc, char **argv, int first) {
  static const std::set<std::string> values =
      flight_values_and({"--policy", "--speed", "--lcm", "--log", "--node", "--connect-timeout-ms",
                         "--setpoint-timeout-ms", "--pace", "--frames", "--video", "--faults",
                         "--qemu-image", "--qemu-bin"});
  return cmd_run(Args(argc, argv, first, values, {"--drift", "--no-pictures", "--quiet"}));
}

int main_sweep(int argc, char **argv, int first) {
  static const std::set<std::string> values =
      flight_values_and({"--policies", "--speeds", "--runs", "--jobs", "--models", "--model-ids"});
  return cmd_sweep(Args(argc, argv, first, values, {"--drift", "--no-progress"}));
}

int main_check(int argc, char **argv, int first) {
  return cmd_check(Args(argc, argv, first, {}, {}));
}

int main_help(int, char **, int) {
  std::fputs(kUsage, stdout);
  std::fputs(sim::kCameraUsage, stdout);
  return 0;
}

// The subcommands: name -> entry point (argv[first] is its first option). Adding a command is
// one line here; it throws UsageError or sim::CliUsageError (status 2), sim::RoomError (3) or
// any std::exception (1).
struct CommandSpec {
  const char *name;
  int (*run)(int argc, char **argv, int first);
};
constexpr CommandSpec kCommands[] = {
    {"run", main_run},
    {"sweep", main_sweep},
    {"check-room", main_check},
    {"frame", sim::cmd_frame},
    {"dataset", sim::cmd_dataset},
    {"replay", sim::cmd_replay},
    {"gen-room", sim::cmd_genroom},
    {"soak", sim::cmd_soak},
    {"help", main_help},
    {"--help", main_help},
    {"-h", main_help},
};

int dispatch(int argc, char **argv) {
  const std::string cmd = argc > 1 ? argv[1] : "";
  for (const CommandSpec &c : kCommands)
    if (cmd == c.name)
      return c.run(argc, argv, 2);
  throw UsageError(cmd.empty() ? "missing command" : "unknown command \"" + cmd + "\"");
}

int usage_error(const char *what) {
  std::fprintf(stderr, "scout-sim: %s\n%s%s", what, kUsage, sim::kCameraUsage);
  return 2;
}

}  // namespace

int main(int argc, char **argv) {
  try {
    return dispatch(argc, argv);
  } catch (const UsageError &e) {
    return usage_error(e.what());
  } catch (const sim::CliUsageError &e) {
    return usage_error(e.what());
  } catch (const sim::RoomError &e) {
    std::fprintf(stderr, "scout-sim: bad room file: %s\n", e.what());
    return 3;
  } catch (const sim::FaultFileError &e) {
    std::fprintf(stderr, "scout-sim: bad fault file: %s\n", e.what());
    return 2;
  } catch (const std::exception &e) {
    std::fprintf(stderr, "scout-sim: %s\n", e.what());
    return 1;
  }
}
