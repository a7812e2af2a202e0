/// @file flight.hpp
/// One simulated mission in lockstep: every firmware step the simulator publishes the ToF
/// readings (when new), the state estimate and the clock; the STM32 node answers with the
/// setpoint of that step, which the physics then follows for the step's duration.
/// The loop runs over the flight's nodes (flight_nodes.hpp; docs/sim.md, "Flight nodes").
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sim/camera.hpp"
#include "sim/estimator.hpp"
#include "sim/room.hpp"
#include "sim/tof.hpp"
#include "sim/world.hpp"

namespace sim {

struct FlightConfig {
  std::string policy = "random";  ///< random | wall | spiral | rotate
  double speed_mps = 0.5;
  uint32_t seed = 1;
  double duration_s = 180.0;  ///< mission time given to the firmware
  std::string lcm_url = "memq://";
  bool in_process_node = true;     ///< false: a scout-stm32-node process answers over udpm
  std::string log_path;            ///< LCM event log of the run ("" = none)
  int physics_hz = 100;            ///< physics steps per second (a multiple of the firmware rate)
  int step_period_ms = 20;         ///< firmware step (50 Hz)
  int setpoint_timeout_ms = 2000;  ///< udpm: longest wait for the node's answer
  int connect_timeout_ms = 5000;   ///< udpm: longest wait for the node to acknowledge the mission
  double landing_grace_s = 20.0;   ///< the flight is cut this long after the mission time
  bool record = true;              ///< keep the trajectory rows
  double pace = 0;                 ///< > 0: hold simulated time to pace x wall time (1 = real time)
  DroneParams drone;
  TofParams tof;
  DriftParams drift;
  CameraParams camera;
};

/// One row of trajectory.csv (one per firmware step).
struct TrajRow {
  double t;
  double x, y, z, yaw, vx, vy;  ///< ground truth
  double ex, ey, eyaw;          ///< estimate seen by the firmware
  float sp_vx, sp_vy, sp_yaw_rate, sp_z;
  int mode, policy_state, collisions;
  uint16_t tof[kTofCount];
};

struct FlightResult {
  double coverage = 0;
  int cells_visited = 0, cells_total = 0;
  int collisions = 0, contacts = 0;
  double sim_time_s = 0, wall_time_s = 0, airborne_s = 0;
  double min_clearance_m = 0, distance_m = 0, mean_speed_mps = 0;
  bool landed = false;  ///< the firmware landed by itself before the cut
  int64_t steps = 0;
  std::vector<double> occupancy;             ///< s per cell (iy * nx + ix)
  int objects_seen = 0;                      ///< room objects in the camera's view at least once
  std::vector<double> objects_first_seen_s;  ///< per object, s; negative = never
  std::vector<TrajRow> trajectory;
};

/// Policy name -> explore_policy_id_t, -1 when unknown.
int flight_policy_id(const std::string &name);
/// The four policy names in the paper's order.
const std::vector<std::string> &flight_policies();

/// Flies one mission. Throws LinkError when the node does not answer, std::invalid_argument for
/// a bad configuration.
FlightResult flight_run(const Room &room, const FlightConfig &cfg);

}  // namespace sim
