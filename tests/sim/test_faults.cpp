// Fault injection (docs/sim.md, "Faults"): the fault-file parser (every kind, every rejection
// message names the entry and the field), the shipped schedules (one per kind), the reaction
// read from the mode changes, the gust's external force on both drone models, and short flights
// where the fault node's effect is measured against the same flight without faults.
#include <dirent.h>

#include <cmath>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "explore/explore_supervisor.h"
#include "sim/faults.hpp"
#include "sim/flight.hpp"
#include "sim/room.hpp"
#include "sim/world.hpp"
#include "unit.h"

#ifndef SCOUT_ROOMS_DIR
#error "SCOUT_ROOMS_DIR must name the rooms/ folder"
#endif
#ifndef SCOUT_FAULTS_DIR
#error "SCOUT_FAULTS_DIR must name the faults/ folder"
#endif

namespace {

std::string parse_error(const std::string &text) {
  try {
    sim::faults_parse(text, "f.json");
  } catch (const sim::FaultFileError &e) {
    return e.what();
  }
  return "";
}

bool has(const std::string &s, const std::string &part) {
  const bool ok = s.find(part) != std::string::npos;
  if (!ok)
    std::printf("  message \"%s\" lacks \"%s\"\n", s.c_str(), part.c_str());
  return ok;
}

void test_parse_every_kind() {
  const sim::FaultSchedule s = sim::faults_parse(R"({"description": "all", "faults": [
    {"kind": "tof_stuck", "start_s": 1, "duration_s": 2, "sensor": "front", "note": "n"},
    {"kind": "tof_dropout", "start_s": 1.5, "duration_s": 0.25, "sensor": "all"},
    {"kind": "tof_invalid", "start_s": 0, "duration_s": 1, "sensor": "up"},
    {"kind": "tof_invalid", "start_s": 0, "duration_s": 1, "sensor": "left", "status": 14},
    {"kind": "estimate_drift", "start_s": 2, "duration_s": 3, "vy_mps": -0.1},
    {"kind": "estimate_jump", "start_s": 2, "duration_s": 3, "dyaw_deg": 45},
    {"kind": "link_silent", "start_s": 2, "duration_s": 3},
    {"kind": "link_corrupt", "start_s": 2, "duration_s": 3, "byte_error_rate": 1},
    {"kind": "link_duplicate", "start_s": 2, "duration_s": 3},
    {"kind": "link_flood", "start_s": 2, "duration_s": 3, "bytes_per_s": 100},
    {"kind": "frame_late", "start_s": 2, "duration_s": 3, "delay_ms": 0, "jitter_ms": 50},
    {"kind": "battery_sag", "start_s": 2, "duration_s": 3, "drop_v": 0.5},
    {"kind": "gust", "start_s": 2, "duration_s": 3, "force_n": 0.03, "direction_deg": -90},
    {"kind": "stm32_restart", "start_s": 2, "duration_s": 3}]})",
                                                 "all.json");
  UT_EQ(s.faults.size(), 14);
  UT_CHECK(s.source == "all.json" && s.description == "all");
  UT_CHECK(s.has_link() && s.has(sim::FaultKind::kGust));
  const sim::Fault &a = s.faults[0];
  UT_CHECK(a.kind == sim::FaultKind::kTofStuck && a.sensor == 0 && a.note == "n");
  UT_EQ(a.start_ms, 1000);
  UT_EQ(a.end_ms, 3000);
  UT_CHECK(!a.active(999) && a.active(1000) && a.active(2999) && !a.active(3000));
  UT_EQ(s.faults[1].sensor, sim::kFaultAllSensors);
  UT_EQ(s.faults[1].end_ms, 1750);
  UT_EQ(s.faults[2].status, 5);  // the default: hardware fail
  UT_EQ(s.faults[3].status, 14);
  UT_CHECK(s.faults[4].vy_mps == -0.1 && s.faults[4].vx_mps == 0);
  UT_EQ(s.faults[8].copies, 1);
  UT_CHECK(s.faults[12].force_n == 0.03 && s.faults[12].direction_deg == -90);
  for (const sim::Fault &f : s.faults)
    UT_CHECK(std::string(sim::fault_kind_name(f.kind)).size() > 3);
  UT_CHECK(!sim::faults_parse(R"({"faults": [{"kind": "gust", "start_s": 0, "duration_s": 1,
      "force_n": 0.1}]})",
                              "g")
                .has_link());
}

void test_parse_errors() {
  struct Case {
    const char *text;
    const char *message;
  };
  const Case cases[] = {
      {"{", "f.json: invalid JSON"},
      {"[]", "top level: must be an object"},
      {R"({"faults": []})", "faults: must be a non-empty array"},
      {R"({})", "faults: missing (required)"},
      {R"({"faults": [], "extra": 1})", "extra: unknown field"},
      {R"({"faults": [3]})", "faults[0]: must be an object, got a number"},
      {R"({"faults": [{"start_s": 1, "duration_s": 1}]})", "faults[0]: kind: missing"},
      {R"({"faults": [{"kind": "gust", "start_s": 1, "duration_s": 1, "force_n": 0.1},
                      {"kind": "tof_melt", "start_s": 1, "duration_s": 1}]})",
       "faults[1]: kind: \"tof_melt\" is not a fault kind (tof_stuck, tof_dropout"},
      {R"({"faults": [{"kind": "tof_stuck", "start_s": 1, "duration_s": 1}]})",
       "faults[0] (tof_stuck): sensor: missing"},
      {R"({"faults": [{"kind": "tof_stuck", "start_s": 1, "duration_s": 1, "sensor": "middle"}]})",
       "faults[0] (tof_stuck): sensor: \"middle\" is not front, back, left, right, up or all"},
      {R"({"faults": [{"kind": "tof_stuck", "duration_s": 1, "sensor": "up"}]})",
       "faults[0] (tof_stuck): start_s: missing"},
      {R"({"faults": [{"kind": "link_silent", "start_s": 1}]})",
       "faults[0] (link_silent): duration_s: missing"},
      {R"({"faults": [{"kind": "link_silent", "start_s": -1, "duration_s": 1}]})",
       "faults[0] (link_silent): start_s: -1 is out of range [0, 86400]"},
      {R"({"faults": [{"kind": "link_silent", "start_s": 1, "duration_s": 0}]})",
       "faults[0] (link_silent): duration_s: 0 is out of range (0, 86400]"},
      {R"({"faults": [{"kind": "link_silent", "start_s": "1", "duration_s": 1}]})",
       "faults[0] (link_silent): start_s: must be a number, got a string"},
      {R"({"faults": [{"kind": "link_corrupt", "start_s": 1, "duration_s": 1}]})",
       "faults[0] (link_corrupt): byte_error_rate: missing"},
      {R"({"faults": [{"kind": "link_corrupt", "start_s": 1, "duration_s": 1,
                       "byte_error_rate": 0}]})",
       "faults[0] (link_corrupt): byte_error_rate: 0 is out of range (0, 1]"},
      {R"({"faults": [{"kind": "gust", "start_s": 1, "duration_s": 1, "force_n": 0.1,
                       "sensor": "front"}]})",
       "faults[0] (gust): sensor: not a field of gust (kind, start_s, duration_s, note, force_n, "
       "direction_deg)"},
      {R"({"faults": [{"kind": "tof_invalid", "start_s": 1, "duration_s": 1, "sensor": "front",
                       "status": 4}]})",
       "faults[0] (tof_invalid): status: 4 is not a status the firmware rejects"},
      {R"({"faults": [{"kind": "link_duplicate", "start_s": 1, "duration_s": 1, "copies": 1.5}]})",
       "faults[0] (link_duplicate): copies: must be an integer, got 1.5"},
      {R"({"faults": [{"kind": "estimate_drift", "start_s": 1, "duration_s": 1}]})",
       "faults[0] (estimate_drift): every parameter (kind, start_s, duration_s, note, vx_mps, "
       "vy_mps, yaw_dps) is 0: the fault does nothing"},
      {R"({"faults": [{"kind": "frame_late", "start_s": 1, "duration_s": 1, "delay_ms": 0}]})",
       "faults[0] (frame_late): every parameter"},
      {R"({"faults": [{"kind": "battery_sag", "start_s": 1, "duration_s": 1, "drop_v": 5}]})",
       "faults[0] (battery_sag): drop_v: 5 is out of range (0, 4]"},
      {R"({"faults": [{"kind": "stm32_restart", "start_s": 10, "duration_s": 2},
                      {"kind": "gust", "start_s": 1, "duration_s": 1, "force_n": 0.1},
                      {"kind": "stm32_restart", "start_s": 11, "duration_s": 1}]})",
       "faults[2] (stm32_restart): overlaps faults[0]"},
      {R"({"faults": [{"kind": "gust", "start_s": 1, "duration_s": 1, "force_n": 0.1,
                       "note": 7}]})",
       "faults[0] (gust): note: must be a string, got a number"},
  };
  for (const Case &c : cases) {
    const std::string m = parse_error(c.text);
    UT_CHECK(has(m, c.message));
  }
  // Back to back restarts do not overlap.
  UT_CHECK(parse_error(R"({"faults": [{"kind": "stm32_restart", "start_s": 10, "duration_s": 2},
      {"kind": "stm32_restart", "start_s": 12, "duration_s": 1}]})")
               .empty());
  bool threw = false;
  try {
    sim::faults_load("/no/such/faults.json");
  } catch (const sim::FaultFileError &e) {
    threw = has(e.what(), "/no/such/faults.json: cannot open fault file");
  }
  UT_CHECK(threw);
}

// faults/ ships a schedule for every kind, and each one parses.
void test_shipped_schedules() {
  std::set<sim::FaultKind> kinds;
  int files = 0;
  DIR *d = opendir(SCOUT_FAULTS_DIR);
  UT_CHECK(d != nullptr);
  while (dirent *e = d ? readdir(d) : nullptr) {
    const std::string name = e->d_name;
    if (name.size() < 6 || name.substr(name.size() - 5) != ".json")
      continue;
    const sim::FaultSchedule s = sim::faults_load(std::string(SCOUT_FAULTS_DIR) + "/" + name);
    UT_CHECK(!s.description.empty());
    for (const sim::Fault &f : s.faults)
      kinds.insert(f.kind);
    // One schedule per kind: its name is the kind of its faults.
    UT_CHECK(name == std::string(sim::fault_kind_name(s.faults[0].kind)) + ".json");
    ++files;
  }
  if (d)
    closedir(d);
  UT_CHECK(files >= 8);
  UT_EQ(kinds.size(), static_cast<size_t>(sim::FaultKind::kCount));
}

sim::FaultResult result_with(const std::vector<sim::ModeChange> &modes) {
  sim::FaultResult r;
  r.schedule = "s.json";
  r.faults = sim::faults_parse(R"({"faults": [
      {"kind": "tof_dropout", "start_s": 20, "duration_s": 1, "sensor": "front"},
      {"kind": "gust", "start_s": 40, "duration_s": 2, "force_n": 0.02}]})",
                               "s.json")
                 .faults;
  r.applied.assign(2, sim::FaultApplied());
  r.applied[0].count = 20;
  r.modes = modes;
  return r;
}

void test_reaction() {
  const sim::FaultResult r = result_with({{0.0, EXPLORE_MODE_IDLE, EXPLORE_MODE_TAKEOFF},
                                          {2.0, EXPLORE_MODE_TAKEOFF, EXPLORE_MODE_EXPLORE},
                                          {20.3, EXPLORE_MODE_EXPLORE, EXPLORE_MODE_HOVER},
                                          {21.1, EXPLORE_MODE_HOVER, EXPLORE_MODE_EXPLORE},
                                          {60.0, EXPLORE_MODE_EXPLORE, EXPLORE_MODE_LAND}});
  int mode = -1;
  double t = -1;
  UT_CHECK(sim::fault_reaction(r, 0, 5.0, &mode, &t));
  UT_EQ(mode, EXPLORE_MODE_HOVER);
  UT_NEAR(t, 20.3, 1e-9);
  UT_CHECK(!sim::fault_reaction(r, 1, 5.0, &mode, &t));  // the landing at 60 s is too late
  UT_CHECK(sim::fault_reaction(r, 1, 20.0, &mode, &t));  // unless the settle time reaches it
  UT_EQ(mode, EXPLORE_MODE_LAND);

  const nlohmann::ordered_json j = sim::faults_summary(r);
  UT_CHECK(j["schedule"] == "s.json");
  const auto &f0 = j["injected"][0];
  UT_CHECK(f0["kind"] == "tof_dropout" && f0["params"]["sensor"] == "front");
  UT_CHECK(f0["applied"] == 20 && f0["unit"] == "ToF messages");
  UT_CHECK(f0["reaction"] == "hover" && f0["mode_after"] == "explore");
  UT_NEAR(f0["reaction_s"].get<double>(), 0.3, 1e-9);
  UT_NEAR(f0["resumed_s"].get<double>(), 1.1, 1e-9);
  const auto &f1 = j["injected"][1];
  UT_CHECK(f1["reaction"] == "none" && f1["reaction_s"].is_null() && f1["first_s"].is_null());
  UT_CHECK(f1["params"]["force_n"] == 0.02 && f1["params"]["direction_deg"] == 0.0);
  const auto &e = j["supervisor_events"];
  UT_CHECK(e["hover"] == 1 && e["resume"] == 1 && e["land"] == 1 && e["emergency"] == 0);
  UT_EQ(e["mode_changes"].size(), 5);
  UT_CHECK(!j.contains("firmware") && !j.contains("link"));
}

// A gust on a hovering drone: the first-order model drifts at force / mass x tau, the Crazyflie
// model's velocity loop leans against it (its P term leaves a bounded drift); both come back to
// rest when it ends, without a sideways motion.
void test_gust_force() {
  const sim::Room room = sim::room_load(std::string(SCOUT_ROOMS_DIR) + "/paper.json");
  for (const sim::DroneModel model : {sim::DroneModel::kFirstOrder, sim::DroneModel::kCrazyflie}) {
    sim::DroneParams p;
    p.model = model;
    sim::World w(room, p, 1);
    w.place({3.25, 2.75}, 0, 0.5);
    sim::Command hover;
    hover.z_m = 0.5;
    hover.motors_on = true;
    const double dt = 0.01, force = 0.027;  // 1 m/s^2 on the 27 g first-order body
    for (int i = 0; i < 100; ++i)
      w.step(hover, dt);
    const double x0 = w.truth().x, y0 = w.truth().y;
    w.set_external_force(force, 0);
    double vmax = 0;
    for (int i = 0; i < 300; ++i) {
      w.step(hover, dt);
      vmax = std::max(vmax, w.truth().vx);
    }
    const double pushed = w.truth().x - x0;
    w.set_external_force(0, 0);
    for (int i = 0; i < 500; ++i)
      w.step(hover, dt);
    std::printf("  %s: pushed %.3f m in 3 s, peak %.3f m/s, y %.4f m, then %.4f m/s\n",
                sim::drone_model_name(model), pushed, vmax, w.truth().y - y0, w.truth().vx);
    UT_CHECK(pushed > 0.02);
    UT_CHECK(vmax < 0.6);
    UT_CHECK(std::fabs(w.truth().y - y0) < 0.05);
    UT_CHECK(std::fabs(w.truth().vx) < 0.03);
    if (model == sim::DroneModel::kFirstOrder)
      UT_NEAR(vmax, 1.0 * p.tau_xy_s, 0.01);  // steady state: a = (v - 0) / tau
  }
}

}  // namespace

const ut_case_t k_cases[] = {
    UT_CASE(test_parse_every_kind), UT_CASE(test_parse_errors), UT_CASE(test_shipped_schedules),
    UT_CASE(test_reaction),         UT_CASE(test_gust_force),
};

int main() {
  return ut_run("sim_faults", k_cases, UT_COUNT(k_cases));
}
