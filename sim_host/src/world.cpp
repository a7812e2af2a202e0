#include "sim/world.hpp"

#include <algorithm>
#include <cmath>

#include <box2d/box2d.h>

#include "sim/cf_controller.hpp"
#include "sim/flow_deck.hpp"
#include "sim/quad_model.hpp"

namespace sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
// Distance beyond one step's travel within which Box2D does the stepping (m): more than the
// broad-phase AABB margin (0.1 m in Box2D 2.4), so contacts are found before they begin.
constexpr double kFreeMargin = 0.15;

class RayClosest : public b2RayCastCallback {
 public:
  explicit RayClosest(const b2Body *ignore) : ignore_(ignore) {}
  float ReportFixture(b2Fixture *fixture, const b2Vec2 &, const b2Vec2 &, float fraction) override {
    if (fixture->GetBody() == ignore_)
      return -1.0f;
    if (fraction < best_)
      best_ = fraction;
    return fraction;
  }
  float best_ = 2.0f;

 private:
  const b2Body *ignore_;
};

}  // namespace

class World::Listener : public b2ContactListener {
 public:
  explicit Listener(World *w) : w_(w) {}
  void BeginContact(b2Contact *) override { w_->on_contact_begin(); }

 private:
  World *w_;
};

// The Crazyflie model's parts: the rigid body, the firmware's controller, the Flow deck.
struct World::Crazyflie {
  explicit Crazyflie(uint64_t seed) : flow(FlowDeckParams(), seed) {}

  // What the controller reads: the gyro (true) every tick, attitude, velocity and height from
  // the estimate (attitude true up to the heading error, at the estimator's 100 Hz).
  CfState state() const {
    const FlowEstimate &e = flow.estimate();
    CfState s;
    s.roll_deg = e.roll_deg;
    s.pitch_deg = e.pitch_deg;
    s.yaw_deg = e.yaw_deg;
    s.gyro_x_dps = body.omega.x() / kDeg;
    s.gyro_y_dps = body.omega.y() / kDeg;
    s.gyro_z_dps = body.omega.z() / kDeg;
    s.vx = e.vx;
    s.vy = e.vy;
    s.z_m = e.z;
    s.vz_mps = e.vz;
    return s;
  }

  QuadBody body;
  CfController ctrl;
  FlowDeck flow;
  bool motors_were_on = false;
};

const char *drone_model_name(DroneModel m) {
  return m == DroneModel::kCrazyflie ? "crazyflie" : "first-order";
}

bool drone_model_parse(const std::string &name, DroneModel *out) {
  if (name == "crazyflie")
    *out = DroneModel::kCrazyflie;
  else if (name == "first-order")
    *out = DroneModel::kFirstOrder;
  else
    return false;
  return true;
}

double wrap_deg(double deg) {
  deg = std::fmod(deg, 360.0);
  if (deg > 180.0)
    deg -= 360.0;
  if (deg <= -180.0)
    deg += 360.0;
  return deg;
}

World::World(const Room &room, const DroneParams &params, uint64_t seed)
    : room_(room), p_(params), world_(std::make_unique<b2World>(b2Vec2(0.0f, 0.0f))) {
  listener_ = std::make_unique<Listener>(this);
  world_->SetContactListener(listener_.get());
  world_->SetContinuousPhysics(true);

  b2BodyDef sdef;
  b2Body *walls = world_->CreateBody(&sdef);
  for (const auto &line : room_.walls) {
    // Separate two-sided edges: a chain in Box2D 2.4 collides on one side only.
    for (size_t i = 1; i < line.size(); ++i) {
      b2EdgeShape e;
      e.SetTwoSided(b2Vec2(static_cast<float>(line[i - 1].x), static_cast<float>(line[i - 1].y)),
                    b2Vec2(static_cast<float>(line[i].x), static_cast<float>(line[i].y)));
      walls->CreateFixture(&e, 0.0f);
    }
  }
  for (const auto &o : room_.obstacles) {
    if (o.kind == Obstacle::Kind::kCircle) {
      b2CircleShape c;
      c.m_p.Set(static_cast<float>(o.center.x), static_cast<float>(o.center.y));
      c.m_radius = static_cast<float>(o.radius);
      walls->CreateFixture(&c, 0.0f);
    } else {
      b2PolygonShape poly;
      poly.SetAsBox(static_cast<float>(o.size.x / 2), static_cast<float>(o.size.y / 2),
                    b2Vec2(static_cast<float>(o.center.x), static_cast<float>(o.center.y)),
                    static_cast<float>(o.angle_deg * kDeg));
      walls->CreateFixture(&poly, 0.0f);
    }
  }

  b2BodyDef ddef;
  ddef.type = b2_dynamicBody;
  ddef.bullet = true;
  ddef.fixedRotation = true;  // yaw is integrated here; a disc's collisions do not depend on it
  ddef.allowSleep = false;
  ddef.position.Set(static_cast<float>(room_.start.x), static_cast<float>(room_.start.y));
  drone_ = world_->CreateBody(&ddef);
  b2CircleShape disc;
  disc.m_radius = static_cast<float>(p_.radius_m);
  b2FixtureDef fd;
  fd.shape = &disc;
  fd.density = 27.0f / (1000.0f * static_cast<float>(kPi * p_.radius_m * p_.radius_m));  // 27 g
  fd.friction = 0.0f;
  fd.restitution = 0.0f;  // one push against a wall is one contact, not a bounce series
  drone_->CreateFixture(&fd);
  truth_.x = room_.start.x;
  truth_.y = room_.start.y;
  truth_.yaw_deg = wrap_deg(room_.start_yaw_deg);
  if (p_.model == DroneModel::kCrazyflie) {
    cf_ = std::make_unique<Crazyflie>(seed);
    cf_->body.reset(Eigen::Vector3d(room_.start.x, room_.start.y, 0.0), room_.start_yaw_deg * kDeg,
                    0.0);
    cf_->flow.reset(cf_->body);
    crazyflie_truth();
  }
}

World::~World() = default;

const QuadBody *World::quad_body() const {
  return cf_ ? &cf_->body : nullptr;
}

const CfController *World::cf_controller() const {
  return cf_ ? &cf_->ctrl : nullptr;
}

const FlowDeck *World::flow_deck() const {
  return cf_ ? &cf_->flow : nullptr;
}

void World::on_contact_begin() {
  ++contacts_;
  if (truth_.airborne)
    ++collisions_;
}

void World::place(Vec2 pos, double yaw_deg, double z_m) {
  drone_->SetTransform(b2Vec2(static_cast<float>(pos.x), static_cast<float>(pos.y)), 0.0f);
  drone_->SetLinearVelocity(b2Vec2(0.0f, 0.0f));
  truth_ = Truth();
  truth_.x = pos.x;
  truth_.y = pos.y;
  truth_.z = z_m;
  truth_.yaw_deg = wrap_deg(yaw_deg);
  truth_.airborne = z_m > p_.airborne_z_m;
  if (cf_) {
    QuadBody &b = cf_->body;
    const double hover = z_m > 0.0 ? b.hover_thrust() : 0.0;
    b.reset(Eigen::Vector3d(pos.x, pos.y, z_m), yaw_deg * kDeg, hover);
    cf_->flow.reset(b);
    cf_->ctrl.reset(cf_->state());
    cf_->ctrl.preset_hover(b.pwm_for_thrust(hover));
    cf_->motors_were_on = z_m > 0.0;
    crazyflie_truth();
  }
}

void World::step(const Command &cmd, double dt) {
  if (cf_)
    step_crazyflie(cmd, dt);
  else
    step_first_order(cmd, dt);
}

void World::step_crazyflie(const Command &cmd, double dt) {
  Crazyflie &c = *cf_;
  const int n = std::max(1, static_cast<int>(std::lround(dt * p_.crazyflie_hz)));
  const double h = dt / n;
  const double x0 = c.body.pos.x(), y0 = c.body.pos.y();
  CfSetpoint sp;
  sp.vx = cmd.vx;
  sp.vy = cmd.vy;
  sp.yaw_rate_dps = cmd.yaw_rate_dps;
  sp.z_m = std::max(0.0, cmd.z_m);
  for (int i = 0; i < n; ++i) {
    std::array<double, 4> pwm{};
    if (cmd.motors_on) {
      const CfState s = c.state();
      if (!c.motors_were_on)
        c.ctrl.reset(s);  // the firmware re-initialises on a setpoint mode change
      pwm = c.ctrl.update(sp, s);
    }
    c.motors_were_on = cmd.motors_on;
    c.body.step(pwm, h);
    if (ext_fx_ != 0.0 || ext_fy_ != 0.0) {  // a gust (set_external_force)
      c.body.vel.x() += ext_fx_ / c.body.params().mass_kg * h;
      c.body.vel.y() += ext_fy_ / c.body.params().mass_kg * h;
    }
    if (c.body.pos.z() <= 0.0)
      c.body.rest_on_floor();
    c.flow.update(c.body, h);
  }
  // The disc moves as the rigid body did over the step; whatever a contact took off the disc's
  // velocity is taken off the rigid body's too, and the disc's position is the body's.
  const double vx = (c.body.pos.x() - x0) / dt, vy = (c.body.pos.y() - y0) / dt;
  move_disc(vx, vy, dt);
  c.body.vel.x() += truth_.vx - static_cast<double>(static_cast<float>(vx));
  c.body.vel.y() += truth_.vy - static_cast<double>(static_cast<float>(vy));
  c.body.pos.x() = truth_.x;
  c.body.pos.y() = truth_.y;
  crazyflie_truth();
}

void World::crazyflie_truth() {
  const QuadBody &b = cf_->body;
  const Eigen::Matrix3d &r = b.rot;
  truth_.x = b.pos.x();
  truth_.y = b.pos.y();
  truth_.z = b.pos.z();
  truth_.vx = b.vel.x();
  truth_.vy = b.vel.y();
  truth_.yaw_deg = wrap_deg(std::atan2(r(1, 0), r(0, 0)) / kDeg);
  truth_.yaw_rate_dps = (r * b.omega).z() / kDeg;
  truth_.roll_deg = std::atan2(r(2, 1), r(2, 2)) / kDeg;
  truth_.pitch_deg = std::asin(std::clamp(r(2, 0), -1.0, 1.0)) / kDeg;
  truth_.airborne = truth_.z > p_.airborne_z_m;
  const FlowEstimate &e = cf_->flow.estimate();
  truth_.has_onboard = true;
  truth_.est_x = e.x;
  truth_.est_y = e.y;
  truth_.est_z = e.z;
  truth_.est_yaw_deg = e.yaw_deg;
  truth_.est_vx = e.vx;
  truth_.est_vy = e.vy;
}

void World::step_first_order(const Command &cmd, double dt) {
  // Height: first-order toward the target with a climb-rate limit; motors off = it drops.
  const double vz = cmd.motors_on ? std::clamp((std::max(0.0, cmd.z_m) - truth_.z) / p_.tau_z_s,
                                               -p_.vz_max_mps, p_.vz_max_mps)
                                  : -p_.vz_max_mps;
  truth_.z = std::max(0.0, truth_.z + vz * dt);
  truth_.airborne = truth_.z > p_.airborne_z_m;
  const bool flying = cmd.motors_on && truth_.z > 0.02;

  // Yaw rate: first-order with an acceleration limit (gyro-based, so the true heading follows).
  const double r_target = flying ? cmd.yaw_rate_dps : 0.0;
  const double alpha = std::clamp((r_target - truth_.yaw_rate_dps) / p_.tau_yaw_s,
                                  -p_.yaw_accel_max_dps2, p_.yaw_accel_max_dps2);
  truth_.yaw_rate_dps += alpha * dt;
  truth_.yaw_deg = wrap_deg(truth_.yaw_deg + truth_.yaw_rate_dps * dt);

  // Velocity: the body-frame command turned into the world frame by the true heading. The
  // current velocity is read back from Box2D so that contacts act on it.
  const b2Vec2 v = drone_->GetLinearVelocity();
  double vx = v.x, vy = v.y, tx = 0, ty = 0;
  if (flying) {
    const double c = std::cos(truth_.yaw_deg * kDeg), s = std::sin(truth_.yaw_deg * kDeg);
    tx = c * cmd.vx - s * cmd.vy;
    ty = s * cmd.vx + c * cmd.vy;
  }
  double ax = (tx - vx) / p_.tau_xy_s, ay = (ty - vy) / p_.tau_xy_s;
  const double an = std::sqrt(ax * ax + ay * ay);
  if (an > p_.accel_max_mps2) {
    ax *= p_.accel_max_mps2 / an;
    ay *= p_.accel_max_mps2 / an;
  }
  vx += ax * dt;
  vy += ay * dt;
  if ((ext_fx_ != 0.0 || ext_fy_ != 0.0) && truth_.z > 0.0) {  // a gust (set_external_force)
    const double m = static_cast<double>(drone_->GetMass());
    vx += ext_fx_ / m * dt;
    vy += ext_fy_ / m * dt;
  }
  if (truth_.z <= 0.0)
    vx = vy = 0.0;  // sitting on the floor
  move_disc(vx, vy, dt);
}

void World::move_disc(double vx, double vy, double dt) {
  const b2Vec2 v_new(static_cast<float>(vx), static_cast<float>(vy));
  drone_->SetLinearVelocity(v_new);
  // Far from everything (no contact can begin within this step) the motion is the same
  // semi-implicit Euler step that Box2D would take, without the cost of a world step; near a
  // wall, or with a contact pending, Box2D steps (continuous collision included).
  const double reach = std::sqrt(vx * vx + vy * vy) * dt + kFreeMargin;
  if (p_.free_steps && drone_->GetContactList() == nullptr &&
      room_.clearance({truth_.x, truth_.y}) - p_.radius_m > reach) {
    const b2Vec2 p0 = drone_->GetPosition();
    const float h = static_cast<float>(dt);
    drone_->SetTransform(b2Vec2(p0.x + h * v_new.x, p0.y + h * v_new.y), 0.0f);
    ++free_steps_;
  } else {
    world_->Step(static_cast<float>(dt), 6, 2);
  }

  const b2Vec2 pos = drone_->GetPosition();
  const b2Vec2 vel = drone_->GetLinearVelocity();
  truth_.x = pos.x;
  truth_.y = pos.y;
  truth_.vx = vel.x;
  truth_.vy = vel.y;
}

double World::raycast(Vec2 from, double dx, double dy, double max_m) const {
  RayClosest cb(drone_);
  const b2Vec2 a(static_cast<float>(from.x), static_cast<float>(from.y));
  const b2Vec2 b(static_cast<float>(from.x + dx * max_m), static_cast<float>(from.y + dy * max_m));
  world_->RayCast(&cb, a, b);
  if (cb.best_ > 1.0f)
    return -1.0;
  return static_cast<double>(cb.best_) * max_m;
}

}  // namespace sim
