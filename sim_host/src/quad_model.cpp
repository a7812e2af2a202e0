#include "sim/quad_model.hpp"

#include <algorithm>
#include <cmath>

namespace sim {

QuadBody::QuadBody(const QuadParams &p) : p_(p), inertia_(p.ixx, p.iyy, p.izz) {
  // Förster's drag is proportional to the rotor-speed sum; at the speeds of indoor exploration
  // the rotors stay near hover, so the sum is taken there once.
  const double omega_hover = p_.omega_b1 * pwm_for_thrust(hover_thrust()) + p_.omega_b0;
  drag_xy_ = p_.drag_xy_per_omega * 4.0 * omega_hover;
  drag_z_ = p_.drag_z_per_omega * 4.0 * omega_hover;
}

double QuadBody::thrust_of_pwm(double pwm) const {
  if (pwm <= 0.0)
    return 0.0;
  return (p_.thrust_a2 * pwm + p_.thrust_a1) * pwm + p_.thrust_a0;
}

double QuadBody::pwm_for_thrust(double f_n) const {
  const double a = p_.thrust_a2, b = p_.thrust_a1, c = p_.thrust_a0 - f_n;
  const double disc = b * b - 4.0 * a * c;
  if (disc <= 0.0)
    return 0.0;
  return std::clamp((-b + std::sqrt(disc)) / (2.0 * a), 0.0, 65535.0);
}

void QuadBody::reset(const Eigen::Vector3d &position, double yaw_rad, double thrust_n) {
  pos = position;
  vel.setZero();
  omega.setZero();
  accel.setZero();
  q = Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()));
  rot = q.toRotationMatrix();
  thrust.fill(thrust_n);
}

void QuadBody::rest_on_floor() {
  const double yaw = std::atan2(rot(1, 0), rot(0, 0));
  q = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  rot = q.toRotationMatrix();
  pos.z() = 0.0;
  vel.setZero();
  omega.setZero();
  accel.setZero();
}

void QuadBody::step(const std::array<double, 4> &pwm, double dt) {
  // Each motor approaches the static thrust of its command, faster up than down.
  if (dt != k_dt_) {
    k_dt_ = dt;
    k_up_ = 1.0 - std::exp(-dt / p_.tau_up_s);
    k_down_ = 1.0 - std::exp(-dt / p_.tau_down_s);
  }
  const double k_up = k_up_, k_down = k_down_;
  for (int i = 0; i < 4; ++i) {
    const double target = thrust_of_pwm(pwm[i]);
    thrust[i] += (target - thrust[i]) * (target > thrust[i] ? k_up : k_down);
  }
  const double f1 = thrust[0], f2 = thrust[1], f3 = thrust[2], f4 = thrust[3];
  const double a = p_.arm_m * 0.70710678118654752;  // X frame: arms at 45 degrees
  const Eigen::Vector3d torque(a * (-f1 - f2 + f3 + f4), a * (-f1 + f2 + f3 - f4),
                               p_.thrust_to_torque_m * (-f1 + f2 - f3 + f4));

  const Eigen::Matrix3d &r = rot;
  const Eigen::Vector3d drag(drag_xy_ * vel.x(), drag_xy_ * vel.y(), drag_z_ * vel.z());
  accel = (r.col(2) * (f1 + f2 + f3 + f4) - drag) / p_.mass_kg;
  accel.z() -= p_.gravity_mps2;
  vel += accel * dt;
  pos += vel * dt;

  const Eigen::Vector3d h = inertia_.cwiseProduct(omega);
  omega += (torque - omega.cross(h)).cwiseQuotient(inertia_) * dt;
  const Eigen::Vector3d half = omega * (0.5 * dt);
  q = q * Eigen::Quaterniond(1.0, half.x(), half.y(), half.z());
  q.normalize();
  rot = q.toRotationMatrix();
}

}  // namespace sim
