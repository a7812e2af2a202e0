/// @file quad_model.hpp
/// Rigid-body quadrotor of the Crazyflie 2.1 carrying the Multi-ranger, Flow v2 and AI decks:
/// quaternion attitude, body rates, four motors with a first-order thrust response, the
/// firmware's thrust-to-torque ratio, arm geometry and linear rotor drag. Every value and its
/// source is listed in docs/sim.md ("Crazyflie flight model").
///
/// Frames: world x, y on the floor, z up; body x forward, y left, z up (FLU). Motors in the
/// Crazyflie order: M1 front right, M2 rear right, M3 rear left, M4 front left; M2 and M4 turn
/// the body's reaction torque to +z (the mixer's yaw signs imply it).
#pragma once

#include <array>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace sim {

/// Physical parameters (defaults: docs/sim.md, "Crazyflie flight model").
struct QuadParams {
  double mass_kg = 0.0353;  ///< 27 g Crazyflie 2.1 + 2.3 Multi-ranger + 1.6 Flow v2 + 4.4 AI deck
  /// Principal moments, kg m^2: Förster's Crazyflie 2.0 values scaled by the mass ratio 35.3 / 27.
  double ixx = 1.6572e-5 * 35.3 / 27.0, iyy = 1.6656e-5 * 35.3 / 27.0,
         izz = 2.9262e-5 * 35.3 / 27.0;
  double arm_m = 0.046;  ///< motor axis to centre (firmware ARM_LENGTH), m
  /// Förster's per-motor static thrust F = a2 pwm^2 + a1 pwm + a0 (N, pwm 0..65535).
  double thrust_a2 = 2.130295e-11, thrust_a1 = 1.032633e-6, thrust_a0 = 5.484560e-4;
  /// Förster's rotor speed w = b1 pwm + b0 (rad/s), used only for the drag coefficient.
  double omega_b1 = 0.04076521, omega_b0 = 380.8359;
  /// Yaw torque per N of thrust, m (firmware THRUST2TORQUE, legacy propellers, as Förster's).
  double thrust_to_torque_m = 0.007350862856566459;
  double tau_up_s = 0.0125;   ///< motor spin-up time constant
  double tau_down_s = 0.025;  ///< motor spin-down time constant
  /// Förster's linear aerodynamic drag per unit rotor-speed sum, kg/rad (x, y and z): the drag
  /// force is -k * sum(w) * v with sum(w) taken at hover.
  double drag_xy_per_omega = 9.1785e-7, drag_z_per_omega = 10.311e-7;
  double gravity_mps2 = 9.81;
};

/// The rigid body and its motors, integrated with semi-implicit Euler steps.
class QuadBody {
 public:
  explicit QuadBody(const QuadParams &p = QuadParams());

  /// Advances by dt seconds with the four motor PWM commands (0..65535) held.
  void step(const std::array<double, 4> &pwm, double dt);
  /// Puts the body at rest at `pos` with heading yaw (rad), motors at `thrust_n` each.
  void reset(const Eigen::Vector3d &pos, double yaw_rad, double thrust_n);
  /// On the floor: level, at rest, z = 0 (heading and x, y kept).
  void rest_on_floor();

  /// PWM that makes one motor's static thrust f_n (inverse of the thrust curve, 0..65535).
  double pwm_for_thrust(double f_n) const;
  /// Static thrust of one motor at pwm (0 for pwm <= 0).
  double thrust_of_pwm(double pwm) const;
  /// Total hover thrust per motor, N.
  double hover_thrust() const { return p_.mass_kg * p_.gravity_mps2 / 4.0; }

  Eigen::Vector3d pos{0, 0, 0};                       ///< world, m
  Eigen::Vector3d vel{0, 0, 0};                       ///< world, m/s
  Eigen::Quaterniond q{1, 0, 0, 0};                   ///< body -> world
  Eigen::Matrix3d rot = Eigen::Matrix3d::Identity();  ///< q as a matrix (kept in step with q)
  Eigen::Vector3d omega{0, 0, 0};                     ///< body rates, rad/s
  std::array<double, 4> thrust{};                     ///< per motor, N
  Eigen::Vector3d accel{0, 0, 0};  ///< last world acceleration (what an accelerometer adds g to)

  const QuadParams &params() const { return p_; }

 private:
  QuadParams p_;
  double drag_xy_ = 0, drag_z_ = 0;           ///< kg/s
  double k_dt_ = -1, k_up_ = 0, k_down_ = 0;  ///< motor lag factors for the step k_dt_
  Eigen::Vector3d inertia_;
};

}  // namespace sim
