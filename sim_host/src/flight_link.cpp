// The firmware side of a flight: the in-process STM32 node and the simulator's end of the link.
#include <chrono>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>

#include "scout_lcm/mission_t.hpp"
#include "scout_lcm/setpoint_t.hpp"
#include "scout_lcm/sim_clock_t.hpp"
#include "scout_lcm/state_t.hpp"
#include "scout_lcm/tof_t.hpp"
#include "sim/explore_api.hpp"
#include "sim/faults_node.hpp"
#include "sim/flight_nodes.hpp"
#include "sim/stm32_node.hpp"

namespace sim {
namespace {

class Stm32InprocNode : public FlightNode {
 public:
  explicit Stm32InprocNode(FlightContext &ctx) : node_(ctx.bus.lcm()) { ctx.stm32 = &node_; }
  uint64_t published() const override { return node_.published(); }

 private:
  Stm32Node node_;
};

// Receives the node's setpoints on the simulator side.
struct SetpointSink {
  Bus *bus = nullptr;
  int32_t mission_id = 0;
  int64_t want_step = -1;
  bool got = false;
  int64_t t_us = 0;
  scout_lcm::setpoint_t sp{};
  void on(const void *data, int size) {
    scout_lcm::setpoint_t m;
    if (m.decode(data, 0, size) < 0)
      return;
    if (m.mission_id != mission_id || m.step != want_step)
      return;  // stale or foreign
    bus->log(kChanSetpoint, data, size, t_us);
    sp = m;
    got = true;
  }
};

// Battery: 4.15 V full, about 1.2 mV per second of flight (a 7-minute pack).
double battery_v(double airborne_s) {
  return 4.15 - 0.0012 * airborne_s;
}

int32_t mission_id_for(const FlightConfig &cfg) {
  // Distinct per run so that a node never mixes two missions; not part of any output.
  const auto now = std::chrono::steady_clock::now().time_since_epoch().count();
  return static_cast<int32_t>((static_cast<uint64_t>(now) ^ (uint64_t(cfg.seed) << 20)) &
                              0x7fffffff);
}

std::string step_suffix(int64_t step) {
  return step >= 0 ? " " + std::to_string(step) : std::string();
}

class FirmwareLinkNode : public FlightNode {
 public:
  explicit FirmwareLinkNode(FlightContext &ctx) {
    lcm_ = ctx.bus.lcm().getUnderlyingLCM();
    sink_.bus = &ctx.bus;
    sink_.mission_id = mission_id_for(ctx.cfg);
    sub_ = bus_subscribe<SetpointSink, &SetpointSink::on>(ctx.bus.lcm(), kChanSetpoint, &sink_);
  }

  void start(FlightContext &ctx) override {
    sink_.want_step = -1;
    sink_.got = false;
    if (ctx.memq)
      start_memq(ctx);
    else
      start_udpm(ctx);
    if (sink_.sp.mode == EXPLORE_MODE_EMERGENCY)
      throw std::invalid_argument("the STM32 node rejected the mission configuration");
  }

  void step(FlightContext &ctx) override {
    const int64_t t_us = int64_t(ctx.t_ms) * 1000;
    if (ctx.faults != nullptr && !fault_exchange(ctx))
      return;  // the STM32 node is down (stm32_restart): no exchange this step
    if (ctx.tof_fresh) {
      publish_tof(ctx, t_us);
      ctx.tof_fresh = false;
    }
    if (ctx.cfg.pace > 0)  // for watching a run live (lcm-spy): never ahead of the wall clock
      std::this_thread::sleep_until(
          ctx.wall0 + std::chrono::microseconds(static_cast<int64_t>(t_us / ctx.cfg.pace)));
    publish_state(ctx, t_us);
    cmsg_.step = ctx.k;
    cmsg_.time_ms = ctx.t_ms;
    sink_.got = false;
    sink_.want_step = ctx.k;
    sink_.t_us = t_us;
    ctx.bus.publish(kChanClock, cmsg_, t_us);
    await(ctx, ctx.cfg.setpoint_timeout_ms, "clock of step", ctx.k);
    take_setpoint(ctx);
  }

  void finish(FlightContext &ctx) override {
    scout_lcm::mission_t quit{};
    quit.command = scout_lcm::mission_t::QUIT;
    quit.mission_id = sink_.mission_id;
    ctx.bus.publish(kChanMission, quit, int64_t(ctx.k) * ctx.period_ms * 1000);
    if (ctx.memq)
      drain(ctx);
    lcm_unsubscribe(lcm_, sub_);
    sub_ = nullptr;
  }

  ~FirmwareLinkNode() override {
    if (sub_ != nullptr)
      lcm_unsubscribe(lcm_, sub_);
  }

 private:
  // Faults: false while the STM32 node is down; a node back from a restart gets a new mission
  // (a new id: what it knew is gone) with the mission time that was left.
  bool fault_exchange(FlightContext &ctx) {
    if (ctx.faults->firmware_down(ctx))
      return false;
    const double mission_s = ctx.faults->take_restart(ctx);
    if (mission_s > 0) {
      sink_.mission_id = (sink_.mission_id + 1) & 0x7fffffff;
      mission_s_ = mission_s;
      start(ctx);
    }
    return true;
  }

  scout_lcm::mission_t mission_msg(const FlightContext &ctx) const {
    scout_lcm::mission_t mission{};
    mission.command = scout_lcm::mission_t::START;
    mission.mission_id = sink_.mission_id;
    mission.policy = static_cast<int8_t>(ctx.policy);
    mission.speed_mps = static_cast<float>(ctx.cfg.speed_mps);
    mission.seed = ctx.cfg.seed;
    mission.mission_time_s = static_cast<float>(mission_s_ > 0 ? mission_s_ : ctx.cfg.duration_s);
    mission.step_period_ms = ctx.cfg.step_period_ms;
    return mission;
  }

  void start_memq(FlightContext &ctx) {
    ctx.bus.publish(kChanMission, mission_msg(ctx), 0);
    await(ctx, 0, "mission start", -1);
  }

  // Over udpm the mission start is repeated until the node acknowledges it.
  void start_udpm(FlightContext &ctx) {
    const scout_lcm::mission_t mission = mission_msg(ctx);
    const FlightConfig &cfg = ctx.cfg;
    const auto deadline =
        std::chrono::steady_clock::now() + std::chrono::milliseconds(cfg.connect_timeout_ms);
    while (!sink_.got && std::chrono::steady_clock::now() < deadline) {
      ctx.bus.publish(kChanMission, mission, 0);
      ctx.bus.lcm().handleTimeout(200);
    }
    if (!sink_.got)
      throw LinkError("no STM32 node acknowledged the mission within " +
                      std::to_string(cfg.connect_timeout_ms) + " ms on " + cfg.lcm_url +
                      ": start `scout-stm32-node --lcm '" + cfg.lcm_url +
                      "'` first; on loopback multicast needs `ip link set lo multicast on` and "
                      "`ip route add 224.0.0.0/4 dev lo`");
  }

  void publish_tof(FlightContext &ctx, int64_t t_us) {
    tmsg_.time_ms = ctx.t_ms;
    const TofReading *r = ctx.tof.readings();
    for (int i = 0; i < kTofCount; ++i) {
      tmsg_.range_mm[i] = r[i].range_mm;
      tmsg_.status[i] = r[i].status;
      tmsg_.measured_ms[i] = r[i].measured_ms;
    }
    if (ctx.faults != nullptr)
      ctx.faults->on_tof(ctx, tmsg_);
    ctx.bus.publish(kChanTof, tmsg_, t_us);
  }

  void publish_state(FlightContext &ctx, int64_t t_us) {
    const Estimate &e = ctx.est.estimate();
    smsg_.time_ms = ctx.t_ms;
    smsg_.x = static_cast<float>(e.x);
    smsg_.y = static_cast<float>(e.y);
    smsg_.z = static_cast<float>(e.z);
    smsg_.yaw_deg = static_cast<float>(e.yaw_deg);
    smsg_.vx = static_cast<float>(e.vx);
    smsg_.vy = static_cast<float>(e.vy);
    smsg_.battery_v = static_cast<float>(battery_v(ctx.metrics.airborne_time()));
    if (ctx.faults != nullptr)
      ctx.faults->on_state(ctx, smsg_);
    ctx.bus.publish(kChanState, smsg_, t_us);
  }

  void take_setpoint(FlightContext &ctx) const {
    const scout_lcm::setpoint_t &sp = sink_.sp;
    ctx.sp = sp;
    ctx.cmd.vx = sp.vx;
    ctx.cmd.vy = sp.vy;
    ctx.cmd.yaw_rate_dps = sp.yaw_rate_dps;
    ctx.cmd.z_m = sp.z_m;
    ctx.cmd.motors_on = sp.motors_on;
  }

  // Dispatches every queued message. In memq mode every queued message is known (ours and the
  // in-process nodes'), so handle() never blocks.
  void drain(FlightContext &ctx) {
    while (handled_ < ctx.published()) {
      ctx.bus.lcm().handle();
      ++handled_;
    }
  }

  // Dispatches until the sink has the wanted setpoint; over udpm with a deadline.
  void await(FlightContext &ctx, int timeout_ms, const char *what, int64_t step) {
    if (ctx.memq) {
      while (!sink_.got && handled_ < ctx.published()) {
        ctx.bus.lcm().handle();
        ++handled_;
      }
      if (!sink_.got)
        throw LinkError(std::string("the in-process STM32 node did not answer the ") + what +
                        step_suffix(step));
      return;
    }
    await_udpm(ctx, timeout_ms);
    if (!sink_.got)
      throw LinkError("no answer from the STM32 node to the " + std::string(what) +
                      step_suffix(step) + " within " + std::to_string(timeout_ms) + " ms on " +
                      ctx.cfg.lcm_url + " (is scout-stm32-node running with the same --lcm URL?)");
  }

  void await_udpm(FlightContext &ctx, int timeout_ms) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    while (!sink_.got) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                            deadline - std::chrono::steady_clock::now())
                            .count();
      if (left <= 0)
        break;
      if (ctx.bus.lcm().handleTimeout(static_cast<int>(left)) < 0)
        throw LinkError("LCM receive failed");
    }
  }

  SetpointSink sink_;
  lcm_subscription_t *sub_ = nullptr;
  lcm_t *lcm_ = nullptr;
  uint64_t handled_ = 0;
  double mission_s_ = 0;  ///< mission time of a restarted mission, s (0: cfg.duration_s)
  scout_lcm::tof_t tmsg_{};
  scout_lcm::state_t smsg_{};
  scout_lcm::sim_clock_t cmsg_{};
};

}  // namespace

std::unique_ptr<FlightNode> make_stm32_inproc_node(FlightContext &ctx) {
  return std::make_unique<Stm32InprocNode>(ctx);
}

std::unique_ptr<FlightNode> make_firmware_link_node(FlightContext &ctx) {
  return std::make_unique<FirmwareLinkNode>(ctx);
}

}  // namespace sim
