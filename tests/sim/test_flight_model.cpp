// The Crazyflie flight model (rigid body + the firmware's cascaded PID + the Flow deck's
// estimate) against the bounds documented in docs/sim.md ("Crazyflie flight model"): hover,
// velocity and yaw steps, ground and wall contact, the estimate's drift over a 180 s mission,
// determinism per seed, and the four policies on the paper's room with zero collisions.
#include <cmath>
#include <string>

#include "sim/cf_controller.hpp"
#include "sim/flight.hpp"
#include "sim/flow_deck.hpp"
#include "sim/quad_model.hpp"
#include "sim/quad_steps.hpp"
#include "sim/room.hpp"
#include "sim/world.hpp"
#include "unit.h"

namespace {

sim::Room box_room(double w, double h) {
  const std::string W = std::to_string(w), H = std::to_string(h);
  return sim::room_parse("{\"name\": \"box\", \"bounds\": [[0, 0], [" + W + ", " + H +
                             "]], \"cell\": 0.5, \"ceiling_m\": 2.0, \"walls\": [[[0, 0], [" + W +
                             ", 0], [" + W + ", " + H + "], [0, " + H +
                             "], [0, 0]]], \"obstacles\": [], \"start\": {\"pos\": [1, 1], "
                             "\"yaw_deg\": 0}}",
                         "box");
}

sim::DroneParams crazyflie() {
  sim::DroneParams p;
  p.model = sim::DroneModel::kCrazyflie;
  return p;
}

sim::Command hover_cmd(double vx, double yaw_rate, double z) {
  sim::Command c;
  c.vx = vx;
  c.yaw_rate_dps = yaw_rate;
  c.z_m = z;
  c.motors_on = true;
  return c;
}

constexpr double kDt = 0.01;

// Hover: placed at 0.5 m, zero setpoint for 20 s. Height within +-2 cm after the first second,
// horizontal position within 0.2 m of the start, level within 2 degrees (docs/sim.md).
void test_hover_holds() {
  const sim::Room room = box_room(20, 20);
  for (uint64_t seed = 1; seed <= 3; ++seed) {
    sim::World w(room, crazyflie(), seed);
    w.place({10, 10}, 30, 0.5);
    double max_dz = 0, max_dxy = 0, max_tilt = 0;
    for (int i = 0; i < 2000; ++i) {
      w.step(hover_cmd(0, 0, 0.5), kDt);
      const sim::Truth &t = w.truth();
      if (i >= 100)
        max_dz = std::fmax(max_dz, std::fabs(t.z - 0.5));
      max_dxy = std::fmax(max_dxy, std::hypot(t.x - 10, t.y - 10));
      max_tilt = std::fmax(max_tilt, std::fmax(std::fabs(t.roll_deg), std::fabs(t.pitch_deg)));
    }
    UT_CHECK(max_dz < 0.02);
    UT_CHECK(max_dxy < 0.2);
    UT_CHECK(max_tilt < 2.0);
    UT_NEAR(w.truth().yaw_deg, 30, 1.0);
    UT_CHECK(w.truth().airborne);
    UT_EQ(w.collisions(), 0);
  }
}

// Velocity steps: the mean response of 10 seeds rises (10 -> 90 %) in 0.32 s +- 0.06 and
// overshoots 8..16 % at 0.5 and 1.0 m/s (docs/sim.md, step-response table).
void test_velocity_step() {
  for (double v : {0.5, 1.0}) {
    sim::StepSpec s;
    s.target = v;
    const sim::StepResult r = sim::step_response(s);
    UT_NEAR(r.rise_s, 0.33, 0.06);
    UT_CHECK(r.overshoot > 0.08 && r.overshoot < 0.16);
    UT_CHECK(r.settling_s > 0.5 && r.settling_s < 2.5);
    UT_NEAR(r.final_value, v, 0.06 * v);  // the drag the velocity PID's small I leaves
  }
  sim::StepSpec s;  // the first-order model keeps its own response
  s.model = sim::DroneModel::kFirstOrder;
  const sim::StepResult r = sim::step_response(s);
  UT_NEAR(r.overshoot, 0.0, 1e-9);
  UT_NEAR(r.final_value, 0.5, 1e-3);
}

// 90 deg/s yaw step through the yaw-angle PID (the setpoint integrates the rate).
void test_yaw_step() {
  sim::StepSpec s;
  s.yaw = true;
  s.target = 90;
  s.duration_s = 1.5;
  const sim::StepResult r = sim::step_response(s);
  UT_NEAR(r.rise_s, 0.34, 0.06);
  UT_CHECK(r.overshoot < 0.08);
  UT_NEAR(r.final_value, 90, 5);
}

// Motors off: it falls and sits on the floor; motors on again: it takes off to the setpoint
// and is within 3 cm of it after 10 s.
void test_ground_and_takeoff() {
  const sim::Room room = box_room(6, 6);
  sim::World w(room, crazyflie(), 1);
  w.place({3, 3}, 0, 0.5);
  sim::Command off;
  for (int i = 0; i < 100; ++i)
    w.step(off, kDt);
  UT_NEAR(w.truth().z, 0.0, 1e-12);
  UT_CHECK(!w.truth().airborne);
  UT_NEAR(w.truth().vx, 0.0, 1e-12);
  double peak = 0;
  for (int i = 0; i < 1000; ++i) {
    w.step(hover_cmd(0, 0, 0.4), kDt);
    peak = std::fmax(peak, w.truth().z);
  }
  UT_CHECK(peak < 0.6);  // the integrators wound up on the floor: an overshoot, bounded
  UT_NEAR(w.truth().z, 0.4, 0.03);
  UT_CHECK(w.truth().airborne);
  UT_EQ(w.collisions(), 0);
}

// A wall strike at 1 m/s: one collision, no tunnelling, the motion into the wall stops.
void test_wall_strike() {
  const sim::Room room = box_room(4, 4);
  sim::World w(room, crazyflie(), 1);
  w.place({2, 2}, 0, 0.5);
  double min_gap = 1e9;
  for (int i = 0; i < 400; ++i) {
    w.step(hover_cmd(1.0, 0, 0.5), kDt);
    min_gap = std::fmin(min_gap, 4.0 - w.truth().x);
  }
  UT_EQ(w.collisions(), 1);
  UT_CHECK(min_gap > 0.05 - 0.01);  // the disc's radius, Box2D's linear slop
  UT_CHECK(w.truth().x < 4.0 - 0.04);
  UT_CHECK(std::fabs(w.truth().vx) < 0.05);
}

sim::FlightConfig cf_flight(const std::string &policy, uint32_t seed, double duration_s) {
  sim::FlightConfig fc;
  fc.policy = policy;
  fc.speed_mps = 0.5;
  fc.seed = seed;
  fc.duration_s = duration_s;
  fc.drone.model = sim::DroneModel::kCrazyflie;
  return fc;
}

const sim::Room &paper_room() {
  static const sim::Room room = sim::room_load(std::string(SCOUT_ROOMS_DIR) + "/paper.json");
  return room;
}

// The estimate the firmware sees drifts from the truth: after 180 s the distance is, as a mean
// over seeds 1..3, in the documented band 0.1..0.7 m (a Rayleigh mean of 0.34 m; docs/sim.md).
void test_estimate_drift_180s() {
  double sum = 0;
  for (uint32_t seed = 1; seed <= 3; ++seed) {
    const sim::FlightResult r = sim::flight_run(paper_room(), cf_flight("random", seed, 180));
    const sim::TrajRow *at = nullptr;
    for (const sim::TrajRow &row : r.trajectory)
      if (row.t <= 180.0)
        at = &row;
    UT_CHECK(at != nullptr);
    if (!at)
      return;
    const double err = std::hypot(at->x - at->ex, at->y - at->ey);
    UT_CHECK(err > 0.0 && err < 1.0);
    sum += err;
  }
  UT_CHECK(sum / 3 > 0.1 && sum / 3 < 0.7);
}

// Same seed, same trajectory; another seed, another one.
void test_determinism() {
  const sim::FlightResult a = sim::flight_run(paper_room(), cf_flight("spiral", 7, 30));
  const sim::FlightResult b = sim::flight_run(paper_room(), cf_flight("spiral", 7, 30));
  const sim::FlightResult c = sim::flight_run(paper_room(), cf_flight("spiral", 8, 30));
  UT_EQ(a.trajectory.size(), b.trajectory.size());
  bool same = a.trajectory.size() == b.trajectory.size(), differ = false;
  for (size_t i = 0; same && i < a.trajectory.size(); ++i)
    same = a.trajectory[i].x == b.trajectory[i].x && a.trajectory[i].y == b.trajectory[i].y &&
           a.trajectory[i].z == b.trajectory[i].z && a.trajectory[i].ex == b.trajectory[i].ex;
  for (size_t i = 0; !differ && i < a.trajectory.size() && i < c.trajectory.size(); ++i)
    differ = a.trajectory[i].ex != c.trajectory[i].ex;
  UT_CHECK(same);
  UT_CHECK(differ);
}

// The policy tests of the first-order model, on the Crazyflie model: seed 1 at 0.5 m/s on the
// paper's room lands by itself with zero collisions, coverage inside the band of the 5-seed
// sweep widened by 10 points (docs/results.md).
void test_policies_on_paper_room() {
  struct Band {
    const char *policy;
    double lo, hi;
  };
  const Band bands[] = {
      {"random", 0.42, 0.73}, {"wall", 0.35, 0.59}, {"spiral", 0.52, 0.80}, {"rotate", 0.08, 0.31}};
  for (const Band &b : bands) {
    const sim::FlightResult r = sim::flight_run(paper_room(), cf_flight(b.policy, 1, 180));
    UT_EQ(r.collisions, 0);
    UT_CHECK(r.landed);
    UT_CHECK(r.coverage >= b.lo && r.coverage <= b.hi);
  }
}

const ut_case_t kCases[] = {UT_CASE(test_hover_holds), UT_CASE(test_velocity_step),
                            UT_CASE(test_yaw_step),    UT_CASE(test_ground_and_takeoff),
                            UT_CASE(test_wall_strike), UT_CASE(test_estimate_drift_180s),
                            UT_CASE(test_determinism), UT_CASE(test_policies_on_paper_room)};

}  // namespace

int main() {
  return ut_run("sim_flight_model", kCases, UT_COUNT(kCases));
}
