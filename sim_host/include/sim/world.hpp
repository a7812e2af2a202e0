/// @file world.hpp
/// Box2D 2.4 physics of one flight: static walls and obstacles, the drone as a dynamic disc, and
/// every contact recorded. The drone's motion comes from one of two models (DroneParams::model):
///  - first-order: velocity and yaw rate follow the commanded setpoint through a first-order
///    response with acceleration limits, a first-order height model for takeoff and landing;
///  - crazyflie: the rigid-body Crazyflie (quad_model.hpp) flown by the firmware's cascaded PID
///    (cf_controller.hpp) on the Flow deck's estimate (flow_deck.hpp); its horizontal velocity
///    drives the Box2D disc, and a contact's change of the disc's velocity goes back into the
///    rigid body (a wall strike stops the motion into the wall).
/// Ground truth lives here; sensors and estimator read it.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "sim/room.hpp"

class b2World;
class b2Body;
class b2Fixture;

namespace sim {

class QuadBody;
class CfController;
class FlowDeck;

/// Which drone model World flies.
enum class DroneModel { kFirstOrder, kCrazyflie };

/// "first-order" / "crazyflie".
const char *drone_model_name(DroneModel m);
/// Parses a model name; false when unknown.
bool drone_model_parse(const std::string &name, DroneModel *out);

/// Drone dynamics parameters (defaults: Crazyflie 2.1 with the Flow deck's velocity controller).
/// The tau/accel/yaw/z fields are those of the first-order model; the Crazyflie model's own
/// parameters are QuadParams, CfControllerParams and FlowDeckParams (their defaults).
struct DroneParams {
  DroneModel model = DroneModel::kFirstOrder;
  int crazyflie_hz = 500;            ///< Crazyflie model: rigid-body and attitude-loop rate, Hz
  double radius_m = 0.05;            ///< collision disc (the 10 cm frame diameter)
  double tau_xy_s = 0.15;            ///< velocity time constant
  double accel_max_mps2 = 3.0;       ///< horizontal acceleration limit
  double tau_yaw_s = 0.08;           ///< yaw-rate time constant
  double yaw_accel_max_dps2 = 1500;  ///< yaw acceleration limit, deg/s^2
  double tau_z_s = 0.35;             ///< height time constant
  double vz_max_mps = 0.5;           ///< climb / descent rate limit
  double airborne_z_m = 0.1;         ///< above this height the drone counts as flying
  bool free_steps = true;  ///< far from everything, integrate without a Box2D world step (speed)
};

/// A setpoint as the commander receives it.
struct Command {
  double vx = 0, vy = 0;    ///< body frame, m/s
  double yaw_rate_dps = 0;  ///< deg/s
  double z_m = 0;           ///< absolute target height, m
  bool motors_on = false;
};

/// Ground-truth state.
struct Truth {
  double x = 0, y = 0, z = 0;  ///< m
  double yaw_deg = 0;          ///< (-180, 180]
  double vx = 0, vy = 0;       ///< world frame, m/s
  double yaw_rate_dps = 0;
  bool airborne = false;
  double roll_deg = 0, pitch_deg = 0;  ///< Crazyflie model (pitch positive nose up); else 0
  /// Crazyflie model: the Flow deck's onboard estimate (what the firmware sees) is valid.
  bool has_onboard = false;
  double est_x = 0, est_y = 0, est_z = 0, est_yaw_deg = 0, est_vx = 0, est_vy = 0;
};

class World {
 public:
  /// `seed` drives the Crazyflie model's sensor noise (unused by the first-order model).
  World(const Room &room, const DroneParams &params = DroneParams(), uint64_t seed = 0);
  ~World();
  World(const World &) = delete;
  World &operator=(const World &) = delete;

  /// Advances the physics by dt seconds with the command held constant.
  void step(const Command &cmd, double dt);
  /// An external horizontal force on the drone (a gust), world frame, N; held until changed
  /// (0, 0 = none). It accelerates the body by force / mass on top of the model's response.
  void set_external_force(double fx_n, double fy_n) {
    ext_fx_ = fx_n;
    ext_fy_ = fy_n;
  }
  const Truth &truth() const { return truth_; }
  /// Contact begin events between the drone and the room while airborne.
  int collisions() const { return collisions_; }
  /// All contact begin events (on the ground too).
  int contacts() const { return contacts_; }
  /// Steps integrated without a Box2D world step (far from every wall and obstacle).
  int64_t free_steps() const { return free_steps_; }
  /// Closest hit of the ray from `from` along the unit direction (dx, dy), ignoring the drone
  /// itself; returns the distance in m, or a negative value when nothing lies within max_m.
  double raycast(Vec2 from, double dx, double dy, double max_m) const;
  const Room &room() const { return room_; }
  const DroneParams &params() const { return p_; }
  /// Teleports the drone (tests): position, yaw, zero velocity, height. The Crazyflie model
  /// starts there hovering (motors at hover thrust, the height integrator preset).
  void place(Vec2 pos, double yaw_deg, double z_m);
  /// The Crazyflie model's parts (nullptr for the first-order model).
  const QuadBody *quad_body() const;
  const CfController *cf_controller() const;
  const FlowDeck *flow_deck() const;

  // Box2D contact listener hook.
  void on_contact_begin();

 private:
  class Listener;
  struct Crazyflie;
  void step_first_order(const Command &cmd, double dt);
  void step_crazyflie(const Command &cmd, double dt);
  void move_disc(double vx, double vy, double dt);
  void crazyflie_truth();
  const Room &room_;
  DroneParams p_;
  std::unique_ptr<b2World> world_;
  std::unique_ptr<Listener> listener_;
  b2Body *drone_ = nullptr;
  Truth truth_;
  int collisions_ = 0;
  int contacts_ = 0;
  int64_t free_steps_ = 0;
  double ext_fx_ = 0, ext_fy_ = 0;  ///< set_external_force, N
  std::unique_ptr<Crazyflie> cf_;
};

/// Wraps an angle to (-180, 180] degrees.
double wrap_deg(double deg);

}  // namespace sim
