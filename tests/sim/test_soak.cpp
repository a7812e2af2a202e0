// The soak's per-step checks (soak_check) on made-up trajectories, its failure reasons and the
// replay command of a failing flight.
#include <cmath>
#include <limits>
#include <string>

#include "sim/soak.hpp"
#include "unit.h"

namespace {

// A 4 m x 3 m room with a pillar at (3, 1.5).
sim::Room test_room() {
  return sim::room_parse(
      "{\"name\": \"t\", \"bounds\": [[0, 0], [4, 3]], \"cell\": 0.5, "
      "\"walls\": [[[0, 0], [4, 0], [4, 3], [0, 3], [0, 0]]], "
      "\"obstacles\": [{\"circle\": {\"center\": [3, 1.5], \"radius\": 0.3}}], "
      "\"start\": {\"pos\": [0.5, 0.5]}}",
      "t.json");
}

sim::TrajRow row(double t, double x, double y, int mode) {
  sim::TrajRow r{};
  r.t = t;
  r.x = x, r.y = y, r.z = 0.5;
  r.ex = x, r.ey = y;
  r.mode = mode;
  return r;
}

// n steps of 20 ms in explore mode flying at 0.5 m/s along x from x0 (setpoint and truth).
void fly(sim::FlightResult &res, int n, double x0, double y) {
  for (int i = 0; i < n; ++i) {
    const double t = res.trajectory.size() * 0.02;
    sim::TrajRow r = row(t, x0 + 0.01 * i, y, EXPLORE_MODE_EXPLORE);
    r.vx = 0.5, r.sp_vx = 0.5f;
    res.trajectory.push_back(r);
  }
}

// n steps pushing: the setpoint asks for 0.5 m/s, the drone does not move.
void push(sim::FlightResult &res, int n, double x, double y) {
  for (int i = 0; i < n; ++i) {
    sim::TrajRow r = row(res.trajectory.size() * 0.02, x, y, EXPLORE_MODE_EXPLORE);
    r.sp_vx = 0.5f;
    res.trajectory.push_back(r);
  }
}

void finish(sim::FlightResult &res) {
  res.sim_time_s = res.trajectory.size() * 0.02;
  res.occupancy.assign(48, 0.0);
}

void test_clean_flight() {
  sim::FlightResult res;
  fly(res, 100, 0.5, 0.5);
  finish(res);
  const sim::SoakChecks c = sim::soak_check(test_room(), res);
  UT_EQ(c.non_finite, 0);
  UT_EQ(c.escapes, 0);
  UT_NEAR(c.stuck_s, 0.0, 1e-9);
  UT_NEAR(c.stalled_s, 0.0, 1e-9);
  UT_EQ(c.transitions.size(), 1);
  UT_EQ(c.transitions.count("start->explore"), 1);
  UT_NEAR(c.mode_s[EXPLORE_MODE_EXPLORE], 2.0, 1e-9);
  UT_CHECK(!c.emergency);
}

void test_non_finite_and_escape() {
  sim::FlightResult res;
  fly(res, 10, 0.5, 0.5);
  res.trajectory[3].eyaw = std::numeric_limits<double>::quiet_NaN();
  res.trajectory[4].sp_vy = std::numeric_limits<float>::infinity();
  res.trajectory[5].x = 3.0, res.trajectory[5].y = 1.5;  // inside the pillar
  res.trajectory[6].x = 5.0;                             // through the wall
  finish(res);
  res.min_clearance_m = std::numeric_limits<double>::quiet_NaN();
  const sim::SoakChecks c = sim::soak_check(test_room(), res);
  UT_EQ(c.non_finite, 3);
  UT_EQ(c.escapes, 2);
}

// 1.5 s pushed counts; 0.9 s (shorter than kSoakStuckMinS) does not.
void test_stuck() {
  sim::FlightResult res;
  fly(res, 10, 0.5, 0.5);
  push(res, 75, 0.6, 0.5);
  fly(res, 10, 0.6, 0.5);
  push(res, 45, 0.7, 0.5);
  fly(res, 10, 0.7, 0.5);
  finish(res);
  UT_NEAR(sim::soak_check(test_room(), res).stuck_s, 1.5, 1e-6);
}

// 25 s hovering in explore mode at one spot: two full 10 s windows; then a mode change.
void test_stalled_and_transitions() {
  sim::FlightResult res;
  res.trajectory.push_back(row(0, 0.5, 0.5, EXPLORE_MODE_TAKEOFF));
  for (int i = 1; i <= 1250; ++i)
    res.trajectory.push_back(
        row(i * 0.02, 1.0 + 0.1 * std::sin(i * 0.1), 1.0, EXPLORE_MODE_EXPLORE));
  res.trajectory.push_back(row(25.02, 1.0, 1.0, EXPLORE_MODE_HOVER));
  res.trajectory.push_back(row(25.04, 1.0, 1.0, EXPLORE_MODE_EMERGENCY));
  finish(res);
  const sim::SoakChecks c = sim::soak_check(test_room(), res);
  UT_NEAR(c.stalled_s, 20.0, 1e-6);
  UT_EQ(c.transitions.at("start->takeoff"), 1);
  UT_EQ(c.transitions.at("takeoff->explore"), 1);
  UT_EQ(c.transitions.at("explore->hover"), 1);
  UT_EQ(c.transitions.at("hover->emergency"), 1);
  UT_CHECK(c.emergency);
}

void test_failures_and_command() {
  sim::SoakConfig cfg;
  cfg.out = "out/soak";
  cfg.flight.duration_s = 60;
  sim::SoakFlight f;
  f.room_seed = 7;
  f.policy = "wall";
  f.speed = 0.7;
  f.seed = 3;
  f.landed = true;
  UT_EQ(f.failures().size(), 0);
  f.collisions = 2;
  f.checks.non_finite = 1;
  f.landed = false;
  UT_EQ(f.failures().size(), 3);
  UT_CHECK(f.failures().front() == "2 collisions");
  const std::string cmd = sim::soak_replay_command(cfg, f);
  UT_CHECK(cmd ==
           "scout-sim run --room out/soak/rooms/room_7.json --policy wall --speed 0.7 --seed 3 "
           "--duration 60 --out out/soak/replay/7_wall_0.7_3");
  cfg.flight.drone.model = sim::DroneModel::kCrazyflie;
  UT_CHECK(sim::soak_replay_command(cfg, f).find("--duration 60 --drone crazyflie --out") !=
           std::string::npos);
}

const ut_case_t kCases[] = {UT_CASE(test_clean_flight), UT_CASE(test_non_finite_and_escape),
                            UT_CASE(test_stuck), UT_CASE(test_stalled_and_transitions),
                            UT_CASE(test_failures_and_command)};

}  // namespace

int main() {
  return ut_run("sim_soak", kCases, UT_COUNT(kCases));
}
