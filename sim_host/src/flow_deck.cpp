#include "sim/flow_deck.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

double wrap180(double deg) {
  deg = std::fmod(deg, 360.0);
  if (deg > 180.0)
    deg -= 360.0;
  if (deg <= -180.0)
    deg += 360.0;
  return deg;
}

}  // namespace

FlowDeck::FlowDeck(const FlowDeckParams &p, uint64_t seed)
    : p_(p),
      rng_(seed, 0xF10D),
      tof_coeff_(std::log(p.tof_std_b_m / p.tof_std_a_m) / (p.tof_point_b_m - p.tof_point_a_m)) {}

void FlowDeck::reset(const QuadBody &body) {
  const Eigen::Matrix3d &r = body.rot;
  const double yaw = std::atan2(r(1, 0), r(0, 0));
  yaw_err_deg_ = 0.0;
  dv_x_ = dv_y_ = 0.0;
  p_var_ = p_.init_vel_std * p_.init_vel_std;
  est_ = FlowEstimate();
  est_.x = body.pos.x();
  est_.y = body.pos.y();
  est_.z = body.pos.z();
  est_.yaw_deg = wrap180(yaw / kDeg);
  const double c = std::cos(yaw), s = std::sin(yaw);
  est_.body_vx = c * body.vel.x() + s * body.vel.y();
  est_.body_vy = -s * body.vel.x() + c * body.vel.y();
  est_.vx = body.vel.x();
  est_.vy = body.vel.y();
  next_flow_s_ = t_s_ + 1.0 / p_.flow_hz;
  next_tof_s_ = t_s_ + 1.0 / p_.tof_hz;
}

// VL53L1x: range along the body z axis with zranger2's noise model, tilt-corrected (mm_tof.c).
void FlowDeck::tof_sample(const QuadBody &body, const Eigen::Matrix3d &r) {
  const double r22 = std::max(0.1, r(2, 2));
  const double d = std::max(0.0, body.pos.z()) / r22;
  const double sd = p_.tof_std_a_m * (1.0 + std::exp(tof_coeff_ * (d - p_.tof_point_a_m)));
  est_.z = std::max(0.0, (d + sd * rng_.gauss()) * r22);
}

// PMW3901: accumulated integer counts of the true flow plus noise, decoded with the estimated
// height and the gyro as mm_flow.c predicts them, then one scalar Kalman update per axis.
void FlowDeck::flow_sample(const QuadBody &body, const Eigen::Matrix3d &r) {
  const double dtf = 1.0 / p_.flow_hz;
  yaw_err_deg_ += p_.yaw_walk_dps * std::sqrt(dtf) * rng_.gauss();
  p_var_ += (p_.acc_noise_xy * dtf) * (p_.acc_noise_xy * dtf);
  const Eigen::Vector3d vb = r.transpose() * body.vel;
  const double r22 = std::max(0.1, r(2, 2));
  const double z_true = std::max(p_.min_height_m, body.pos.z());
  const double scale = dtf * p_.npix / p_.thetapix;  // motion pixels per rad of flow
  const double wx = body.omega.x(), wy = body.omega.y();
  const double nx = scale * (vb.x() * r22 / z_true - wy);
  const double ny = scale * (vb.y() * r22 / z_true + wx);
  const double cx = std::round(nx / p_.resolution + p_.flow_std_counts * rng_.gauss());
  const double cy = std::round(ny / p_.resolution + p_.flow_std_counts * rng_.gauss());
  ++samples_;
  if (std::fabs(cx) >= p_.outlier_counts || std::fabs(cy) >= p_.outlier_counts)
    return;
  const double z_est = std::max(p_.min_height_m, est_.z);
  const double to_v = z_est / r22;
  const double mx = (cx * p_.resolution / scale + wy) * to_v;
  const double my = (cy * p_.resolution / scale - wx) * to_v;
  const double sd_v = p_.flow_std_counts * p_.resolution / scale * to_v;
  const double k = p_var_ / (p_var_ + sd_v * sd_v);
  est_.body_vx += k * (mx - est_.body_vx);
  est_.body_vy += k * (my - est_.body_vy);
  p_var_ *= 1.0 - k;
}

// The Kalman filter predicts at 100 Hz (PREDICT_RATE) from the IMU samples accumulated since
// the last prediction; attitude, velocity and position change only then, and on measurements.
void FlowDeck::predict(const QuadBody &body, double dt) {
  const Eigen::Matrix3d &r = body.rot;
  const double yaw_true_deg = std::atan2(r(1, 0), r(0, 0)) / kDeg;
  est_.yaw_deg = wrap180(yaw_true_deg + yaw_err_deg_);
  est_.roll_deg = std::atan2(r(2, 1), r(2, 2)) / kDeg;
  est_.pitch_deg = std::asin(std::clamp(r(2, 0), -1.0, 1.0)) / kDeg;  // nose up positive
  const double psi = est_.yaw_deg * kDeg;
  const double c = std::cos(psi), s = std::sin(psi);
  est_.body_vx += c * dv_x_ + s * dv_y_;
  est_.body_vy += -s * dv_x_ + c * dv_y_;
  dv_x_ = dv_y_ = 0.0;
  est_.vx = c * est_.body_vx - s * est_.body_vy;
  est_.vy = s * est_.body_vx + c * est_.body_vy;
  est_.x += est_.vx * dt;
  est_.y += est_.vy * dt;
}

void FlowDeck::update(const QuadBody &body, double dt) {
  // The accelerometer's velocity change since the last prediction (true acceleration).
  dv_x_ += body.accel.x() * dt;
  dv_y_ += body.accel.y() * dt;
  est_.vz = body.vel.z();
  est_.z = std::max(0.0, est_.z + est_.vz * dt);
  t_s_ += dt;
  if (t_s_ >= next_tof_s_ - 1e-9) {
    tof_sample(body, body.rot);
    next_tof_s_ += 1.0 / p_.tof_hz;
  }
  if (t_s_ >= next_flow_s_ - 1e-9) {
    flow_sample(body, body.rot);
    predict(body, 1.0 / p_.flow_hz);
    next_flow_s_ += 1.0 / p_.flow_hz;
  }
}

}  // namespace sim
