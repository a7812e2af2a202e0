/// @file flow_deck.hpp
/// The Flow deck v2's state estimate as the Crazyflie's Kalman filter forms it, reduced to its
/// horizontal-velocity channel: PMW3901 flow counts (100 Hz, the firmware's noise figure,
/// integer counts) decoded with the VL53L1x height (40 Hz, the firmware's range noise model) and
/// the gyro, fused with the accelerometer by a scalar Kalman update per axis with the firmware's
/// process and measurement noise; the velocity estimate is integrated into the position the
/// firmware sees, so the position drifts as on the drone. Heading: gyro integration with the
/// BMI088's angle random walk. Parameters and sources: docs/sim.md ("Crazyflie flight model").
#pragma once

#include <cstdint>

#include "sim/quad_model.hpp"
#include "sim/rng.hpp"

namespace sim {

struct FlowDeckParams {
  double flow_hz = 100;          ///< flowdeck task period 10 ms
  double npix = 35;              ///< PMW3901 pixels across (mm_flow.c)
  double thetapix = 0.71674;     ///< aperture term of mm_flow.c, rad
  double resolution = 0.10;      ///< counts -> motion pixels (FLOW_RESOLUTION)
  double flow_std_counts = 2.0;  ///< flowStdFixed, counts (1 sigma)
  int outlier_counts = 100;      ///< OULIER_LIMIT
  double min_height_m = 0.1;     ///< mm_flow.c height saturation
  double tof_hz = 40;            ///< zranger2 period 25 ms
  double tof_std_a_m = 0.0025;   ///< zranger2 expStdA at expPointA
  double tof_point_a_m = 2.5, tof_point_b_m = 4.0;
  double tof_std_b_m = 0.2;     ///< zranger2 expStdB at expPointB
  double acc_noise_xy = 0.5;    ///< Kalman procNoiseAcc_xy, m/s^2
  double init_vel_std = 0.01;   ///< Kalman stdDevInitialVelocity, m/s
  double yaw_walk_dps = 0.014;  ///< BMI088 gyro noise density, deg/s/sqrt(Hz)
};

/// The onboard estimate, world frame except where noted.
struct FlowEstimate {
  double x = 0, y = 0, z = 0;  ///< m
  double yaw_deg = 0;
  double roll_deg = 0, pitch_deg = 0;  ///< attitude (pitch positive nose up)
  double vx = 0, vy = 0;               ///< world, m/s
  double vz = 0;                       ///< m/s
  double body_vx = 0, body_vy = 0;     ///< in the estimated yaw frame, m/s
};

class FlowDeck {
 public:
  FlowDeck(const FlowDeckParams &p, uint64_t seed);
  /// Starts the estimate at the body's true state (the Kalman filter's reset at take-off).
  void reset(const QuadBody &body);
  /// Advances by dt with the body's state after its step. The estimate changes at the flow
  /// rate (the Kalman filter's 100 Hz prediction) and with each height reading.
  void update(const QuadBody &body, double dt);
  const FlowEstimate &estimate() const { return est_; }
  const FlowDeckParams &params() const { return p_; }
  /// Flow samples used / rejected as outliers so far.
  int64_t samples() const { return samples_; }

 private:
  void tof_sample(const QuadBody &body, const Eigen::Matrix3d &r);
  void flow_sample(const QuadBody &body, const Eigen::Matrix3d &r);
  void predict(const QuadBody &body, double dt);

  FlowDeckParams p_;
  Rng rng_;
  double t_s_ = 0, next_flow_s_ = 0, next_tof_s_ = 0;
  double tof_coeff_ = 0;
  double p_var_ = 0;  ///< velocity variance per axis, (m/s)^2
  double yaw_err_deg_ = 0;
  double dv_x_ = 0, dv_y_ = 0;  ///< world velocity change since the last prediction
  int64_t samples_ = 0;
  FlowEstimate est_;
};

}  // namespace sim
