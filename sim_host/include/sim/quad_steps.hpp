/// @file quad_steps.hpp
/// Step responses of a drone model (docs/sim.md, "Crazyflie flight model"): the drone hovers at
/// 0.5 m in an empty 20 m x 20 m room, then the setpoint steps (body-frame forward velocity, or
/// the yaw rate); the true response is sampled every physics step and averaged over seeds (the
/// Crazyflie model's Flow-deck noise differs per seed), and rise time, overshoot and settling
/// time are read off the mean.
#pragma once

#include <string>
#include <vector>

#include "sim/world.hpp"

namespace sim {

struct StepSpec {
  DroneModel model = DroneModel::kCrazyflie;
  bool yaw = false;     ///< false: forward velocity step (m/s); true: yaw-rate step (deg/s)
  double target = 0.5;  ///< step size
  double duration_s = 3.0;
  double dt_s = 0.01;         ///< physics step (the flight loop's 100 Hz)
  int seeds = 10;             ///< responses averaged (seeds 1..seeds)
  double settle_band = 0.05;  ///< settling: within +- this fraction of the step from then on
};

struct StepResult {
  std::vector<double> t_s, value;  ///< mean true response (m/s or deg/s)
  double rise_s = -1;              ///< 10 % -> 90 % of the step; < 0: never reached
  double overshoot = 0;            ///< (max - step) / step, >= 0
  double settling_s = -1;          ///< last entry into the band; < 0: not settled
  double final_value = 0;          ///< mean over the last 0.5 s
};

/// Runs one step response.
StepResult step_response(const StepSpec &spec);

/// Writes a picture of step responses (one panel per entry of `panels`, each comparing the
/// Crazyflie and first-order models) to `path` (PNG). Throws std::runtime_error on failure.
struct StepPanel {
  std::string title;
  double target;
  StepResult crazyflie, first_order;
};
void step_plot(const std::vector<StepPanel> &panels, const std::string &path);

}  // namespace sim
