/// @file cf_controller.hpp
/// The controller the Crazyflie runs in the Flow deck's hover mode (crazyflie-firmware 2026.08,
/// controller "PID"): body-frame velocity and absolute height in, four motor PWM out, as the
/// cascade velocity -> attitude -> attitude rate -> legacy mixer, with the firmware's default
/// gains, limits and loop rates (docs/sim.md, "Crazyflie flight model"). Written here from the
/// firmware's published structure and gains.
///
/// Conventions as in the firmware: roll right-hand about body x (deg), pitch positive nose up
/// (deg), yaw right-hand about z (deg); rates in deg/s.
#pragma once

#include <array>

namespace sim {

/// One PID as the firmware's pid.c: P on the error, D on the measurement (no filter at these
/// defaults), I clamped to +-i_limit, output clamped to +-out_limit (0 = no clamp).
struct CfPidGains {
  double kp = 0, ki = 0, kd = 0;
  double i_limit = 5000;  ///< firmware DEFAULT_PID_INTEGRATION_LIMIT
  double out_limit = 0;
};

/// Default gains and limits: platform_defaults_cf2.h, position_controller_pid.c,
/// attitude_pid_controller.c (2026.08).
struct CfControllerParams {
  int attitude_hz = 500;  ///< ATTITUDE_RATE: attitude and rate PIDs, mixer
  int position_hz = 100;  ///< POSITION_RATE: height and velocity PIDs
  CfPidGains vel_xy{25.0, 1.0, 0.0, 5000.0, 20.0 * 1.1};  ///< deg of tilt per m/s
  CfPidGains vel_z{25.0, 15.0, 0.0, 5000.0, 65535.0 / 2.0 / 1000.0};
  CfPidGains pos_z{2.0, 0.5, 0.0, 5000.0, 1.0 * 1.1};  ///< m/s per m
  CfPidGains att_rp{6.0, 3.0, 0.0, 20.0, 0.0};         ///< deg/s per deg
  CfPidGains att_yaw{6.0, 1.0, 0.35, 360.0, 0.0};
  CfPidGains rate_rp{250.0, 500.0, 2.5, 33.3, 0.0};  ///< PWM units per deg/s
  CfPidGains rate_yaw{120.0, 16.7, 0.0, 166.7, 0.0};
  double rp_limit_deg = 20.0;  ///< PID_VEL_ROLL_MAX / PID_VEL_PITCH_MAX
  double thrust_base = 36000;  ///< PID_VEL_THRUST_BASE
  double thrust_min = 20000;   ///< PID_VEL_THRUST_MIN
  double thrust_scale = 1000;  ///< vz PID output -> PWM
};

/// The hover setpoint (what the Flow deck's hover commander sends).
struct CfSetpoint {
  double vx = 0, vy = 0;    ///< body-yaw frame, m/s
  double yaw_rate_dps = 0;  ///< deg/s
  double z_m = 0;           ///< absolute height, m
};

/// What the controller reads from the estimator and the gyro.
struct CfState {
  double roll_deg = 0, pitch_deg = 0, yaw_deg = 0;
  double gyro_x_dps = 0, gyro_y_dps = 0, gyro_z_dps = 0;  ///< body FLU rates
  double vx = 0, vy = 0;  ///< world frame, m/s (turned into the yaw frame here)
  double z_m = 0, vz_mps = 0;
};

class CfController {
 public:
  explicit CfController(const CfControllerParams &p = CfControllerParams());

  /// Zeroes the integrators and takes the measurements as the previous ones (the firmware's
  /// controllerPidReinitialize); the yaw setpoint starts at the current heading.
  void reset(const CfState &s);
  /// Presets the vertical-velocity integrator so that the base thrust is `hover_pwm` (a drone
  /// placed in the air as if it had been hovering).
  void preset_hover(double hover_pwm);
  /// One attitude-loop tick (1 / attitude_hz s); the velocity loop runs every
  /// attitude_hz / position_hz ticks. Returns the four motor PWM commands (M1..M4, 0..65535).
  std::array<double, 4> update(const CfSetpoint &sp, const CfState &s);

  const CfControllerParams &params() const { return p_; }
  double roll_desired_deg() const { return roll_des_; }
  double pitch_desired_deg() const { return pitch_des_; }
  double thrust() const { return thrust_; }

 private:
  struct Pid {
    CfPidGains g;
    double dt = 0, integ = 0, prev = 0;
    double update(double desired, double measured, bool yaw_angle);
    void reset(double measured);
  };
  void velocity_loop(const CfSetpoint &sp, const CfState &s);
  std::array<double, 4> attitude_loop(const CfSetpoint &sp, const CfState &s);

  CfControllerParams p_;
  Pid vx_, vy_, vz_, z_, roll_, pitch_, yaw_, roll_rate_, pitch_rate_, yaw_rate_;
  int ticks_per_position_ = 5;
  int tick_ = 0;
  double roll_des_ = 0, pitch_des_ = 0, yaw_des_ = 0, thrust_ = 0;
};

}  // namespace sim
