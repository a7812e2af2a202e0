#include "sim/cf_controller.hpp"

#include <algorithm>
#include <cmath>

namespace sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

double cap_angle(double deg) {
  while (deg > 180.0)
    deg -= 360.0;
  while (deg < -180.0)
    deg += 360.0;
  return deg;
}

// The rate PIDs' outputs are int16 in the firmware.
double saturate_i16(double v) {
  return std::trunc(std::clamp(v, -32767.0, 32767.0));
}

}  // namespace

double CfController::Pid::update(double desired, double measured, bool yaw_angle) {
  double error = desired - measured;
  double delta = -(measured - prev);
  if (yaw_angle) {
    error = cap_angle(error);
    delta = cap_angle(delta);
  }
  double out = g.kp * error + g.kd * delta / dt;
  integ += error * dt;
  if (g.i_limit != 0.0)
    integ = std::clamp(integ, -g.i_limit, g.i_limit);
  out += g.ki * integ;
  if (g.out_limit != 0.0)
    out = std::clamp(out, -g.out_limit, g.out_limit);
  prev = measured;
  return out;
}

void CfController::Pid::reset(double measured) {
  integ = 0.0;
  prev = measured;
}

CfController::CfController(const CfControllerParams &p) : p_(p) {
  ticks_per_position_ = std::max(1, p_.attitude_hz / std::max(1, p_.position_hz));
  const double dt_pos = 1.0 / p_.position_hz, dt_att = 1.0 / p_.attitude_hz;
  vx_ = {p_.vel_xy, dt_pos};
  vy_ = {p_.vel_xy, dt_pos};
  vz_ = {p_.vel_z, dt_pos};
  z_ = {p_.pos_z, dt_pos};
  roll_ = {p_.att_rp, dt_att};
  pitch_ = {p_.att_rp, dt_att};
  yaw_ = {p_.att_yaw, dt_att};
  roll_rate_ = {p_.rate_rp, dt_att};
  pitch_rate_ = {p_.rate_rp, dt_att};
  yaw_rate_ = {p_.rate_yaw, dt_att};
}

void CfController::reset(const CfState &s) {
  const double c = std::cos(s.yaw_deg * kPi / 180.0), sn = std::sin(s.yaw_deg * kPi / 180.0);
  vx_.reset(s.vx * c + s.vy * sn);
  vy_.reset(-s.vx * sn + s.vy * c);
  vz_.reset(s.vz_mps);
  z_.reset(s.z_m);
  roll_.reset(s.roll_deg);
  pitch_.reset(s.pitch_deg);
  yaw_.reset(s.yaw_deg);
  roll_rate_.reset(0.0);
  pitch_rate_.reset(0.0);
  yaw_rate_.reset(0.0);
  roll_des_ = s.roll_deg;
  pitch_des_ = s.pitch_deg;
  yaw_des_ = s.yaw_deg;
  thrust_ = 0.0;
  tick_ = 0;
}

void CfController::preset_hover(double hover_pwm) {
  vz_.integ = (hover_pwm - p_.thrust_base) / p_.thrust_scale / p_.vel_z.ki;
}

// positionController + velocityController: height and body-frame velocity -> tilt and thrust.
void CfController::velocity_loop(const CfSetpoint &sp, const CfState &s) {
  const double c = std::cos(s.yaw_deg * kPi / 180.0), sn = std::sin(s.yaw_deg * kPi / 180.0);
  const double body_vx = s.vx * c + s.vy * sn;
  const double body_vy = -s.vx * sn + s.vy * c;
  const double vz_sp = z_.update(sp.z_m, s.z_m, false);
  pitch_des_ = std::clamp(-vx_.update(sp.vx, body_vx, false), -p_.rp_limit_deg, p_.rp_limit_deg);
  roll_des_ = std::clamp(-vy_.update(sp.vy, body_vy, false), -p_.rp_limit_deg, p_.rp_limit_deg);
  const double raw = vz_.update(vz_sp, s.vz_mps, false);
  thrust_ =
      std::clamp(std::max(raw * p_.thrust_scale + p_.thrust_base, p_.thrust_min), 0.0, 65535.0);
}

// Attitude and rate PIDs, then the legacy mixer with its upper cap.
std::array<double, 4> CfController::attitude_loop(const CfSetpoint &, const CfState &s) {
  const double roll_rate_sp = roll_.update(roll_des_, s.roll_deg, false);
  const double pitch_rate_sp = pitch_.update(pitch_des_, s.pitch_deg, false);
  const double yaw_rate_sp = yaw_.update(yaw_des_, s.yaw_deg, true);
  const double roll_out = saturate_i16(roll_rate_.update(roll_rate_sp, s.gyro_x_dps, false));
  const double pitch_out = saturate_i16(pitch_rate_.update(pitch_rate_sp, -s.gyro_y_dps, false));
  const double yaw_out = -saturate_i16(yaw_rate_.update(yaw_rate_sp, s.gyro_z_dps, false));
  const double r = std::trunc(roll_out / 2.0), p = std::trunc(pitch_out / 2.0);
  std::array<double, 4> m = {thrust_ - r + p + yaw_out, thrust_ - r - p - yaw_out,
                             thrust_ + r - p + yaw_out, thrust_ + r + p - yaw_out};
  const double highest = std::max(std::max(m[0], m[1]), std::max(m[2], m[3]));
  const double reduction = highest > 65535.0 ? highest - 65535.0 : 0.0;
  for (double &v : m)
    v = std::max(0.0, std::trunc(v) - reduction);
  return m;
}

std::array<double, 4> CfController::update(const CfSetpoint &sp, const CfState &s) {
  // Rate-controlled yaw moves the yaw angle setpoint (controller_pid.c, yaw in velocity mode).
  yaw_des_ = cap_angle(yaw_des_ + sp.yaw_rate_dps / p_.attitude_hz);
  if (tick_ % ticks_per_position_ == 0)
    velocity_loop(sp, s);
  ++tick_;
  const std::array<double, 4> m = attitude_loop(sp, s);
  if (thrust_ <= 0.0)
    return {0.0, 0.0, 0.0, 0.0};
  return m;
}

}  // namespace sim
