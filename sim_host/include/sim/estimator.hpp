/// @file estimator.hpp
/// State estimate seen by the firmware: ground truth, or with the optional Flow-deck-like drift
/// model, a random-walk velocity bias integrated into the position and a random-walk yaw error.
/// The metrics always use ground truth. With the Crazyflie model the truth carries the Flow
/// deck's onboard estimate (flow_deck.hpp), which is passed on as is (DriftParams unused).
#pragma once

#include <cstdint>

#include "sim/rng.hpp"
#include "sim/world.hpp"

namespace sim {

struct DriftParams {
  bool enabled = false;
  double vel_bias_walk = 0.01;  ///< velocity-bias random walk, (m/s)/sqrt(s)
  double vel_bias_max = 0.05;   ///< bias magnitude cap per axis, m/s
  double yaw_walk_dps = 0.3;    ///< yaw-error random walk, deg/sqrt(s)
  double vel_noise_mps = 0.01;  ///< white noise on the velocity estimate, m/s (1 sigma)
};

struct Estimate {
  double x = 0, y = 0, z = 0, yaw_deg = 0, vx = 0, vy = 0;
};

class Estimator {
 public:
  Estimator(const DriftParams &params, uint64_t seed);
  /// Advances by dt seconds following the ground truth.
  void update(const Truth &truth, double dt);
  const Estimate &estimate() const { return est_; }

 private:
  DriftParams p_;
  Rng rng_;
  bool init_ = false;
  double bx_ = 0, by_ = 0, yaw_err_ = 0;
  Estimate est_;
};

}  // namespace sim
