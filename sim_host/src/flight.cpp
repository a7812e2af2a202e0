#include "sim/flight.hpp"

#include <chrono>
#include <stdexcept>

#include "sim/explore_api.hpp"
#include "sim/flight_nodes.hpp"

namespace sim {
namespace {

// Policy id for cfg; throws std::invalid_argument for a bad configuration.
int check_config(const FlightConfig &cfg) {
  const int policy = flight_policy_id(cfg.policy);
  if (policy < 0)
    throw std::invalid_argument("unknown policy \"" + cfg.policy + "\"");
  if (!(cfg.speed_mps > 0) || !(cfg.duration_s > 0) || cfg.physics_hz <= 0 ||
      cfg.step_period_ms <= 0 || !(cfg.tof.rate_hz > 0))
    throw std::invalid_argument(
        "speed, duration, physics rate, step period and ToF rate must be > 0");
  return policy;
}

// After the step phase: the firmware has landed by itself after flying.
bool landed(FlightContext &ctx) {
  const scout_lcm::setpoint_t &sp = ctx.sp;
  if (sp.motors_on)
    ctx.flew = true;
  return ctx.flew && (sp.mode == EXPLORE_MODE_LANDED || !sp.motors_on) &&
         !ctx.world.truth().airborne;
}

// The lockstep loop: every phase over every node, in registration order.
void run_steps(FlightContext &ctx) {
  for (ctx.k = 0; ctx.k < ctx.max_steps; ++ctx.k) {
    ctx.t_ms = static_cast<int32_t>(ctx.k * ctx.period_ms);
    for (auto &n : ctx.nodes)
      n->step(ctx);
    if (landed(ctx)) {
      ctx.result.landed = true;
      ++ctx.k;
      break;
    }
    for (auto &n : ctx.nodes)
      n->advance(ctx);
    for (auto &n : ctx.nodes)
      n->after_physics(ctx);
  }
}

}  // namespace

const std::vector<std::string> &flight_policies() {
  static const std::vector<std::string> names = {"random", "wall", "spiral", "rotate"};
  return names;
}

int flight_policy_id(const std::string &name) {
  for (int i = 0; i < EXPLORE_POLICY_COUNT; ++i)
    if (name == explore_policy_name(static_cast<explore_policy_id_t>(i)))
      return i;
  return -1;
}

FlightResult flight_run(const Room &room, const FlightConfig &cfg) {
  FlightContext ctx(room, cfg, check_config(cfg));
  flight_add_nodes(ctx);
  for (auto &n : ctx.nodes)
    n->start(ctx);
  run_steps(ctx);
  for (auto &n : ctx.nodes)
    n->finish(ctx);
  FlightResult &res = ctx.result;
  res.steps = ctx.k;
  res.sim_time_s = ctx.k * ctx.period_ms / 1000.0;
  res.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - ctx.wall0).count();
  return std::move(res);
}

}  // namespace sim
