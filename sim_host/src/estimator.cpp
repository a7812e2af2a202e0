#include "sim/estimator.hpp"

#include <algorithm>
#include <cmath>

namespace sim {

Estimator::Estimator(const DriftParams &params, uint64_t seed) : p_(params), rng_(seed, 0xE57) {}

void Estimator::update(const Truth &t, double dt) {
  if (t.has_onboard) {
    // The Crazyflie model carries the Flow deck's own estimate; its drift is the sensors'.
    est_ = Estimate{t.est_x, t.est_y, t.est_z, t.est_yaw_deg, t.est_vx, t.est_vy};
    init_ = true;
    return;
  }
  if (!p_.enabled || !init_) {
    est_ = Estimate{t.x, t.y, t.z, t.yaw_deg, t.vx, t.vy};
    init_ = true;
    if (!p_.enabled)
      return;
  }
  // Optical flow only sees motion while airborne; on the ground the estimate stands still.
  if (t.airborne) {
    const double sq = std::sqrt(dt);
    bx_ = std::clamp(bx_ + p_.vel_bias_walk * sq * rng_.gauss(), -p_.vel_bias_max, p_.vel_bias_max);
    by_ = std::clamp(by_ + p_.vel_bias_walk * sq * rng_.gauss(), -p_.vel_bias_max, p_.vel_bias_max);
    yaw_err_ += p_.yaw_walk_dps * sq * rng_.gauss();
    // Flow is measured in the body frame and turned by the estimated heading, so the heading
    // error also rotates the estimated velocity.
    const double e = yaw_err_ * 3.14159265358979323846 / 180.0;
    const double c = std::cos(e), s = std::sin(e);
    est_.vx = c * t.vx - s * t.vy + bx_ + p_.vel_noise_mps * rng_.gauss();
    est_.vy = s * t.vx + c * t.vy + by_ + p_.vel_noise_mps * rng_.gauss();
    est_.x += est_.vx * dt;
    est_.y += est_.vy * dt;
  } else {
    est_.vx = est_.vy = 0.0;
  }
  est_.z = t.z;  // the Flow deck's down-looking ToF: height is accurate
  est_.yaw_deg = wrap_deg(t.yaw_deg + yaw_err_);
}

}  // namespace sim
