// The fault node: the schedule of FlightConfig::faults applied where each fault happens on the
// drone (faults_node.hpp), and every mode change of the firmware recorded.
#include "sim/faults_node.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "scout_lcm/link_bytes_t.hpp"
#include "sim/explore_api.hpp"
#include "sim/stm32_node.hpp"

namespace sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
// The Crazyflie commander's watchdog (crazyflie-firmware commander.h): without setpoints it
// keeps the last one this long, then levels the drone, and cuts the motors after the second.
constexpr int64_t kWatchdogStabilizeMs = 500;
constexpr int64_t kWatchdogShutdownMs = 2000;

// A sensor's reading as the fault holds it.
struct HeldTof {
  int32_t range_mm = 32767;
  int16_t status = 255;
  int32_t measured_ms = -1;
};

// What one fault of the schedule keeps between steps.
struct Live {
  bool seen = false;  // it acted at least once (the held readings are set)
  HeldTof held[kTofCount];
  double ox = 0, oy = 0, oyaw = 0;  // estimate_drift: the offset integrated so far
  double flood_carry = 0;           // link_flood: fraction of a byte owed
  bool restarted = false;           // stm32_restart: the new mission was started
};

bool is_tof(FaultKind k) {
  return k == FaultKind::kTofStuck || k == FaultKind::kTofDropout || k == FaultKind::kTofInvalid;
}

class FaultNode final : public FaultInjector {
 public:
  explicit FaultNode(FlightContext &ctx)
      : ctx_(ctx),
        faults_(ctx.cfg.faults.faults),
        live_(faults_.size()),
        rng_link_(ctx.cfg.seed, 0xFA171),
        rng_flood_(ctx.cfg.seed, 0xFA172) {
    FaultResult &r = ctx.result.faults;
    r.schedule = ctx.cfg.faults.source;
    r.faults = faults_;
    r.applied.assign(faults_.size(), FaultApplied());
    if (ctx.cfg.faults.has_link()) {
      if (ctx.cfg.detector.kind == "none")
        throw std::invalid_argument(
            "link faults need a detector on the GAP8 (--detector oracle or cnn)");
      ctx.link_tx = kChanLinkTx;
    }
    ctx.faults = this;
  }

  void start(FlightContext &ctx) override {
    if (ctx.cfg.faults.has_link())
      sub_ = bus_subscribe<FaultNode, &FaultNode::on_tx>(ctx.bus.lcm(), kChanLinkTx, this);
  }

  void step(FlightContext &ctx) override {
    if (firmware_down(ctx))
      watchdog(ctx);
    else
      track_mode(ctx);
    drift(ctx);
    gust(ctx);
  }

  void after_physics(FlightContext &ctx) override { flood(ctx); }

  void finish(FlightContext &ctx) override {
    if (sub_ != nullptr)
      lcm_unsubscribe(ctx.bus.lcm().getUnderlyingLCM(), sub_);
    sub_ = nullptr;
    ctx.world.set_external_force(0, 0);
    if (ctx.stm32 != nullptr)
      report_firmware(ctx);
    ctx.faults = nullptr;
  }

  ~FaultNode() override {
    if (sub_ != nullptr)
      lcm_unsubscribe(ctx_.bus.lcm().getUnderlyingLCM(), sub_);
    if (ctx_.faults == this)
      ctx_.faults = nullptr;
  }

  void on_tof(const FlightContext &ctx, scout_lcm::tof_t &msg) override {
    const scout_lcm::tof_t raw = msg;
    for (size_t i = 0; i < faults_.size(); ++i) {
      const Fault &f = faults_[i];
      if (!is_tof(f.kind) || !f.active(ctx.t_ms))
        continue;
      for (int s = 0; s < kTofCount; ++s)
        if (f.sensor == kFaultAllSensors || f.sensor == s)
          tof_sensor(i, s, raw, msg);
      live_[i].seen = true;
      applied(i, ctx.t_ms);
    }
    last_tof_ = msg;
    have_tof_ = true;
  }

  void on_state(const FlightContext &ctx, scout_lcm::state_t &msg) override {
    double dx = 0, dy = 0, dyaw = 0;
    for (size_t i = 0; i < faults_.size(); ++i) {
      const Fault &f = faults_[i];
      const bool on = f.active(ctx.t_ms);
      if (f.kind == FaultKind::kEstimateDrift) {
        live_[i].seen = live_[i].seen || on;
        dx += live_[i].ox, dy += live_[i].oy, dyaw += live_[i].oyaw;  // a drift stays
        msg.vx += on ? static_cast<float>(f.vx_mps) : 0.0f;
        msg.vy += on ? static_cast<float>(f.vy_mps) : 0.0f;
      } else if (f.kind == FaultKind::kEstimateJump && on) {
        dx += f.dx_m, dy += f.dy_m, dyaw += f.dyaw_deg;
      } else if (f.kind == FaultKind::kBatterySag && on) {
        battery(i, ctx.t_ms, msg);
      }
    }
    note_offset(ctx.t_ms, std::hypot(dx, dy));
    if (dx == 0 && dy == 0 && dyaw == 0)
      return;  // no offset: the message stays bit for bit
    msg.x = static_cast<float>(msg.x + dx);
    msg.y = static_cast<float>(msg.y + dy);
    msg.yaw_deg = static_cast<float>(wrap_deg(msg.yaw_deg + dyaw));
  }

  bool firmware_down(const FlightContext &ctx) const override { return down_fault(ctx.t_ms) >= 0; }

  double take_restart(const FlightContext &ctx) override {
    for (size_t i = 0; i < faults_.size(); ++i) {
      const Fault &f = faults_[i];
      if (f.kind != FaultKind::kStm32Restart || live_[i].restarted || ctx.t_ms < f.end_ms)
        continue;
      live_[i].restarted = true;
      applied(i, ctx.t_ms);
      FaultResult &r = ctx_.result.faults;
      ++r.restarts;
      // The node comes back in idle; its first step of the new mission follows.
      r.modes.push_back(ModeChange{ctx.t_ms / 1000.0, last_mode_, EXPLORE_MODE_IDLE});
      last_mode_ = EXPLORE_MODE_IDLE;
      const double flown = first_on_s_ >= 0 ? ctx.t_ms / 1000.0 - first_on_s_ : 0.0;
      return std::max(1.0, ctx.cfg.duration_s - flown);
    }
    return 0;
  }

 private:
  void applied(size_t i, int64_t t_ms, int64_t n = 1) {
    FaultApplied &a = ctx_.result.faults.applied[i];
    const double t = t_ms / 1000.0;
    if (a.count == 0)
      a.first_s = t;
    a.last_s = t;
    a.count += n;
  }

  // One sensor of one ToF fault, from the unperturbed message `raw` into `msg`.
  void tof_sensor(size_t i, int s, const scout_lcm::tof_t &raw, scout_lcm::tof_t &msg) {
    const Fault &f = faults_[i];
    HeldTof &h = live_[i].held[s];
    if (!live_[i].seen) {
      if (f.kind == FaultKind::kTofStuck) {  // the value of now, frozen
        h = HeldTof{raw.range_mm[s], raw.status[s], raw.measured_ms[s]};
        if (f.sensor == s || (f.sensor == kFaultAllSensors && s == 0))
          ctx_.result.faults.applied[i].extreme = h.range_mm;
      } else if (f.kind == FaultKind::kTofDropout && have_tof_)  // the last sample, ageing
        h = HeldTof{last_tof_.range_mm[s], last_tof_.status[s], last_tof_.measured_ms[s]};
    }
    switch (f.kind) {
      case FaultKind::kTofStuck:
        msg.range_mm[s] = h.range_mm;
        msg.status[s] = h.status;
        break;
      case FaultKind::kTofDropout:
        msg.range_mm[s] = h.range_mm;
        msg.status[s] = h.status;
        msg.measured_ms[s] = h.measured_ms;
        break;
      default:
        msg.status[s] = static_cast<int16_t>(f.status);
        break;
    }
  }

  void battery(size_t i, int64_t t_ms, scout_lcm::state_t &msg) {
    const Fault &f = faults_[i];
    const double in_s = (t_ms - f.start_ms) / 1000.0;
    const double k = f.ramp_s > 0 ? std::min(1.0, in_s / f.ramp_s) : 1.0;
    msg.battery_v = static_cast<float>(msg.battery_v - k * f.drop_v);
    FaultApplied &a = ctx_.result.faults.applied[i];
    a.extreme = a.count == 0 ? msg.battery_v : std::min<double>(a.extreme, msg.battery_v);
    applied(i, t_ms);
  }

  // The estimate faults count the state messages they changed and their largest offset.
  void note_offset(int64_t t_ms, double offset_m) {
    for (size_t i = 0; i < faults_.size(); ++i) {
      const Fault &f = faults_[i];
      const bool est = f.kind == FaultKind::kEstimateDrift || f.kind == FaultKind::kEstimateJump;
      if (!est || !f.active(t_ms))
        continue;
      FaultApplied &a = ctx_.result.faults.applied[i];
      a.extreme = std::max(a.extreme, offset_m);
      applied(i, t_ms);
    }
  }

  // estimate_drift: the bias integrated over the step just exchanged.
  void drift(const FlightContext &ctx) {
    const double dt = ctx.period_ms / 1000.0;
    for (size_t i = 0; i < faults_.size(); ++i) {
      const Fault &f = faults_[i];
      if (f.kind != FaultKind::kEstimateDrift || !f.active(ctx.t_ms))
        continue;
      Live &l = live_[i];
      l.ox += f.vx_mps * dt;
      l.oy += f.vy_mps * dt;
      l.oyaw += f.yaw_dps * dt;
    }
  }

  // gust: the sum of the active forces, held over the coming physics steps.
  void gust(FlightContext &ctx) {
    double fx = 0, fy = 0;
    for (size_t i = 0; i < faults_.size(); ++i) {
      const Fault &f = faults_[i];
      if (f.kind != FaultKind::kGust || !f.active(ctx.t_ms))
        continue;
      fx += f.force_n * std::cos(f.direction_deg * kPi / 180.0);
      fy += f.force_n * std::sin(f.direction_deg * kPi / 180.0);
      applied(i, ctx.t_ms);
    }
    ctx.world.set_external_force(fx, fy);
  }

  int down_fault(int64_t t_ms) const {
    for (size_t i = 0; i < faults_.size(); ++i)
      if (faults_[i].kind == FaultKind::kStm32Restart && faults_[i].active(t_ms))
        return static_cast<int>(i);
    return -1;
  }

  // No setpoint from the node: the commander keeps the last one, then levels (here: zero
  // velocity at the last height, see docs/sim.md), then cuts the motors.
  void watchdog(FlightContext &ctx) {
    const Fault &f = faults_[static_cast<size_t>(down_fault(ctx.t_ms))];
    const int64_t silent = ctx.t_ms - f.start_ms;
    if (silent >= kWatchdogShutdownMs) {
      ctx.cmd.motors_on = false;
      ctx.sp.motors_on = false;
    } else if (silent >= kWatchdogStabilizeMs) {
      ctx.cmd.vx = ctx.cmd.vy = ctx.cmd.yaw_rate_dps = 0;
      ctx.sp.vx = ctx.sp.vy = ctx.sp.yaw_rate_dps = 0;
    }
  }

  void track_mode(const FlightContext &ctx) {
    if (ctx.sp.motors_on && first_on_s_ < 0)
      first_on_s_ = ctx.t_ms / 1000.0;
    const int mode = ctx.sp.mode;
    if (mode == last_mode_)
      return;
    ModeChange m;
    m.t_s = ctx.t_ms / 1000.0;
    m.from = last_mode_;
    m.to = mode;
    ctx_.result.faults.modes.push_back(m);
    last_mode_ = mode;
  }

  // A chunk from the GAP8 side on its way to the STM32: through every active link fault (in
  // schedule order, at the chunk's arrival time), then on at the earliest after the previous
  // chunk (a UART keeps the order of its bytes).
  void on_tx(const void *data, int size) {
    scout_lcm::link_bytes_t m;
    if (m.decode(data, 0, size) < 0 || m.size < 0 || static_cast<size_t>(m.size) != m.data.size())
      return;
    const int64_t t = m.time_ms;
    int copies = 1;
    for (size_t i = 0; i < faults_.size(); ++i) {
      const Fault &f = faults_[i];
      if (!fault_kind_is_link(f.kind) || !f.active(t))
        continue;
      if (f.kind == FaultKind::kLinkSilent) {
        applied(i, t);
        return;
      }
      copies += link_fault(i, m);
    }
    send(m, copies);
  }

  // One link fault on chunk m; returns the extra copies to send.
  int link_fault(size_t i, scout_lcm::link_bytes_t &m) {
    const Fault &f = faults_[i];
    const int64_t t = m.time_ms;
    switch (f.kind) {
      case FaultKind::kLinkCorrupt: {
        int64_t flipped = 0;
        for (uint8_t &b : m.data)
          if (rng_link_.uniform() < f.byte_error_rate) {
            b = static_cast<uint8_t>(b ^ (1u << (rng_link_.next_u64() % 8u)));
            ++flipped;
          }
        if (flipped > 0)
          applied(i, t, flipped);
        return 0;
      }
      case FaultKind::kLinkDuplicate:
        applied(i, t);
        return f.copies;
      case FaultKind::kFrameLate: {
        const double jitter = f.jitter_ms > 0 ? rng_link_.uniform() * f.jitter_ms : 0.0;
        m.time_ms = static_cast<int32_t>(m.time_ms + std::llround(f.delay_ms + jitter));
        applied(i, t);
        return 0;
      }
      default:
        return 0;  // link_flood sends its own chunks
    }
  }

  void send(scout_lcm::link_bytes_t &m, int copies) {
    m.time_ms = std::max(m.time_ms, last_arrival_ms_);
    last_arrival_ms_ = m.time_ms;
    for (int c = 0; c < copies; ++c)
      ctx_.bus.publish(kChanLink, m, int64_t(m.time_ms) * 1000);
  }

  // link_flood: random bytes, every step, arriving at the step's end.
  void flood(FlightContext &ctx) {
    const int32_t t_end = ctx.t_ms + ctx.period_ms;
    for (size_t i = 0; i < faults_.size(); ++i) {
      const Fault &f = faults_[i];
      if (f.kind != FaultKind::kLinkFlood || !f.active(ctx.t_ms))
        continue;
      Live &l = live_[i];
      l.flood_carry += f.bytes_per_s * ctx.period_ms / 1000.0;
      const int64_t n = static_cast<int64_t>(std::floor(l.flood_carry));
      if (n <= 0)
        continue;
      l.flood_carry -= static_cast<double>(n);
      scout_lcm::link_bytes_t m;
      m.data.resize(static_cast<size_t>(n));
      for (uint8_t &b : m.data)
        b = static_cast<uint8_t>(rng_flood_.next_u64() >> 56);
      m.size = static_cast<int32_t>(n);
      m.time_ms = t_end;
      send(m, 1);
      applied(i, ctx.t_ms, n);
    }
  }

  void report_firmware(const FlightContext &ctx) {
    FaultResult &r = ctx_.result.faults;
    const explore_counters_t &c = ctx.stm32->explore().counters;
    r.firmware = true;
    r.hovers = c.hovers;
    r.input_faults = c.input_faults;
    r.time_faults = c.time_faults;
    r.guard = c.guard;
    if (ctx.cfg.detector.kind == "none")
      return;
    const Stm32LinkStats s = ctx.stm32->link_stats();
    r.link = true;
    r.chunks = s.chunks;
    r.frames_ok = s.frames_ok;
    r.bad_checksum = s.bad_checksum;
    r.bad_length = s.bad_length;
    r.bad_header = s.bad_header;
    r.garbage_bytes = s.garbage_bytes;
    r.decode_errors = s.decode_errors;
    r.heartbeats = s.heartbeats;
    r.gap8_reboots = s.gap8_reboots;
    r.gap8_stale_events = s.gap8_stale_events;
    r.gap8_stale = s.gap8_stale;
    r.boxes = s.boxes;
    r.boxes_mapped = s.boxes_mapped;
    r.no_pose = ctx.stm32->target_map().counters.no_pose;
  }

  FlightContext &ctx_;
  const std::vector<Fault> &faults_;
  std::vector<Live> live_;
  Rng rng_link_, rng_flood_;
  lcm_subscription_t *sub_ = nullptr;
  scout_lcm::tof_t last_tof_{};
  bool have_tof_ = false;
  int last_mode_ = EXPLORE_MODE_IDLE;
  double first_on_s_ = -1;
  int32_t last_arrival_ms_ = 0;
};

}  // namespace

std::unique_ptr<FlightNode> make_fault_node(FlightContext &ctx) {
  if (ctx.cfg.faults.empty())
    return nullptr;
  return std::make_unique<FaultNode>(ctx);
}

}  // namespace sim
