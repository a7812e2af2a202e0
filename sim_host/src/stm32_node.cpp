#include "sim/stm32_node.hpp"

#include <algorithm>
#include <cstring>

#include "scout_lcm/link_bytes_t.hpp"
#include "sim/bus.hpp"

namespace sim {

// The Crazyflie app's frozen-driver rule (port/crazyflie/src/scout_app.c, read_ranger): a range
// that has not changed for EXPLORE_TOF_FROZEN_MS is an old one, whatever its time stamp says.
constexpr int32_t kFrozenMs = static_cast<int32_t>(EXPLORE_TOF_FROZEN_MS);

Stm32Node::Stm32Node(lcm::LCM &lcm) : lcm_(lcm), buf_(128) {
  reset_targets();
  subs_.push_back(bus_subscribe<Stm32Node, &Stm32Node::on_mission>(lcm_, kChanMission, this));
  subs_.push_back(bus_subscribe<Stm32Node, &Stm32Node::on_tof>(lcm_, kChanTof, this));
  subs_.push_back(bus_subscribe<Stm32Node, &Stm32Node::on_state>(lcm_, kChanState, this));
  subs_.push_back(bus_subscribe<Stm32Node, &Stm32Node::on_clock>(lcm_, kChanClock, this));
  subs_.push_back(bus_subscribe<Stm32Node, &Stm32Node::on_link>(lcm_, kChanLink, this));
}

void Stm32Node::reset_targets() {
  target_map_config_t cfg;
  target_map_config_default(&cfg);
  target_map_init(&map_, &cfg);
  target_link_init(&link_);
  link_chunks_ = link_bytes_ = link_bad_chunks_ = 0;
  in_flight_.clear();
  clock_ms_ = -1;
  gap8_stale_ = true;
  gap8_stale_events_ = 0;
}

std::vector<target_map_target_t> Stm32Node::targets() const {
  std::vector<target_map_target_t> out;
  for (uint32_t i = 0; i < target_map_count(&map_); ++i)
    out.push_back(*target_map_get(&map_, i));
  return out;
}

Stm32LinkStats link_stats_of(const target_link_t &link, const target_map_t &map) {
  Stm32LinkStats s;
  const link_decoder_stats_t &d = link.decoder.stats;
  s.frames_ok = d.frames_ok;
  s.bad_checksum = d.bad_checksum;
  s.bad_length = d.bad_length;
  s.bad_header = d.bad_header;
  s.garbage_bytes = d.garbage_bytes;
  const target_link_counters_t &p = link.counters;
  s.decode_errors = p.decode_errors;
  s.ignored = p.ignored;
  s.detections = p.detections;
  s.heartbeats = p.statuses;
  s.gap8_reboots = p.gap8_reboots;
  const target_map_counters_t &m = map.counters;
  s.boxes = m.boxes;
  s.boxes_mapped = m.created + m.merged;
  s.boxes_rejected = m.bad_box + m.low_score + m.no_pose + m.no_range;
  s.map_full = m.map_full;
  s.tof_used = m.tof_used;
  s.clock_valid = map.clock.valid;
  s.clock_offset_ms = static_cast<int32_t>(map.clock.offset_ms);
  return s;
}

Stm32LinkStats Stm32Node::link_stats() const {
  Stm32LinkStats s = link_stats_of(link_, map_);
  s.chunks = link_chunks_;
  s.bytes = link_bytes_;
  s.bad_chunks = link_bad_chunks_;
  s.gap8_stale = gap8_stale_;
  s.gap8_stale_events = gap8_stale_events_;
  return s;
}

void Stm32Node::on_link(const void *data, int size) {
  scout_lcm::link_bytes_t m;
  if (m.decode(data, 0, size) < 0 || m.size < 0 || static_cast<size_t>(m.size) != m.data.size()) {
    ++link_bad_chunks_;
    return;
  }
  ++link_chunks_;
  link_bytes_ += m.data.size();
  // time_ms is when the last byte reaches the STM32, on the mission clock the steps run on:
  // a chunk still on the wire waits for the first clock step at or after it (before the first
  // clock step there is no time to compare with: it is taken at once).
  if (clock_ms_ >= 0 && m.time_ms > clock_ms_)
    in_flight_.push_back(std::move(m));
  else
    feed_link(m);
}

void Stm32Node::feed_link(const scout_lcm::link_bytes_t &m) {
  target_link_feed(&link_, &map_, m.data.data(), m.data.size(), static_cast<uint32_t>(m.time_ms));
}

void Stm32Node::deliver_link(int32_t now_ms) {
  clock_ms_ = now_ms;
  while (!in_flight_.empty() && in_flight_.front().time_ms <= now_ms) {
    feed_link(in_flight_.front());
    in_flight_.pop_front();
  }
  // The app's view of the GAP8: a GAP8 heard from that goes quiet is counted once per silence.
  const bool stale = target_link_gap8_stale(&link_, static_cast<uint32_t>(now_ms));
  if (stale && !gap8_stale_ && link_.have_status)
    ++gap8_stale_events_;
  gap8_stale_ = stale;
}

Stm32Node::~Stm32Node() {
  for (auto *s : subs_)
    lcm_unsubscribe(lcm_.getUnderlyingLCM(), s);
}

void Stm32Node::send(const scout_lcm::setpoint_t &sp) {
  const int n = sp.getEncodedSize();
  if (buf_.size() < static_cast<size_t>(n))
    buf_.resize(static_cast<size_t>(n));
  sp.encode(buf_.data(), 0, n);
  lcm_.publish(kChanSetpoint, buf_.data(), static_cast<unsigned>(n));
  ++published_;
}

void Stm32Node::on_mission(const void *data, int size) {
  scout_lcm::mission_t m;
  if (m.decode(data, 0, size) < 0)
    return;
  if (m.command == scout_lcm::mission_t::QUIT) {
    quit_ = true;
    running_ = false;
    return;
  }
  if (m.command != scout_lcm::mission_t::START)
    return;
  if (running_ && m.mission_id == mission_id_) {
    // A repeated START (the simulator retries until it sees the acknowledgement).
  } else {
    explore_config_t cfg;
    explore_config_default(&cfg);
    cfg.policy = static_cast<explore_policy_id_t>(m.policy);
    cfg.speed_mps = m.speed_mps;
    cfg.seed = static_cast<uint32_t>(m.seed);
    cfg.mission_time_s = m.mission_time_s;
    if (m.step_period_ms > 0)
      cfg.step_period_ms = static_cast<uint32_t>(m.step_period_ms);
    const char *field = nullptr;
    error_.clear();
    if (m.policy < 0 || m.policy >= EXPLORE_POLICY_COUNT ||
        explore_config_check(&cfg, &field) != SCOUT_OK) {
      error_ = std::string("bad mission configuration: ") + (field ? field : "policy");
      running_ = false;
    } else {
      explore_init(&ex_, &cfg);
      explore_start(&ex_);
      running_ = true;
      reset_targets();
    }
    mission_id_ = m.mission_id;
    finished_ = flew_ = have_tof_ = false;
    for (int32_t &t : frozen_since_ms_)
      t = -1;
    steps_ = 0;
  }
  scout_lcm::setpoint_t ack{};
  ack.step = -1;
  ack.mission_id = mission_id_;
  ack.mode = static_cast<int8_t>(running_ ? EXPLORE_MODE_IDLE : EXPLORE_MODE_EMERGENCY);
  send(ack);
}

void Stm32Node::on_tof(const void *data, int size) {
  if (tof_.decode(data, 0, size) >= 0)
    have_tof_ = true;
}

void Stm32Node::on_state(const void *data, int size) {
  state_.decode(data, 0, size);
}

void Stm32Node::tof_inputs(int32_t now_ms, explore_tof_reading_t *out) {
  for (int i = 0; i < EXPLORE_TOF_COUNT; ++i) {
    explore_tof_reading_t &r = out[i];
    if (!have_tof_ || tof_.measured_ms[i] < 0 || tof_.measured_ms[i] > now_ms) {
      r.range_mm = EXPLORE_RANGE_NO_READING;
      r.status = EXPLORE_RANGE_STATUS_NONE;
      r.age_ms = UINT32_MAX;
      continue;
    }
    r.range_mm = static_cast<uint16_t>(tof_.range_mm[i]);
    r.status = static_cast<uint8_t>(tof_.status[i]);
    r.age_ms = static_cast<uint32_t>(now_ms - tof_.measured_ms[i]);
    if (frozen_since_ms_[i] < 0 || r.range_mm != frozen_mm_[i]) {
      frozen_mm_[i] = r.range_mm;
      frozen_since_ms_[i] = now_ms;
    }
    const int32_t same = now_ms - frozen_since_ms_[i];
    if (r.range_mm != EXPLORE_RANGE_NO_READING && same > kFrozenMs)
      r.age_ms = std::max(r.age_ms, static_cast<uint32_t>(same));
  }
}

void Stm32Node::on_clock(const void *data, int size) {
  scout_lcm::sim_clock_t clk;
  if (clk.decode(data, 0, size) < 0 || !running_)
    return;
  deliver_link(clk.time_ms);
  explore_input_t in;
  std::memset(&in, 0, sizeof in);
  tof_inputs(clk.time_ms, in.tof);
  in.state.x = state_.x;
  in.state.y = state_.y;
  in.state.z = state_.z;
  in.state.yaw_deg = state_.yaw_deg;
  in.state.vx = state_.vx;
  in.state.vy = state_.vy;
  in.battery_v = state_.battery_v;
  in.time_ms = static_cast<uint32_t>(clk.time_ms);
  target_map_push_pose(&map_, in.time_ms, &in.state, &in.tof[EXPLORE_TOF_FRONT]);
  const explore_output_t out = explore_step(&ex_, &in);
  ++steps_;
  if (out.motors_on)
    flew_ = true;
  if (flew_ && (out.mode == EXPLORE_MODE_LANDED || !out.motors_on))
    finished_ = true;

  scout_lcm::setpoint_t sp;
  sp.step = clk.step;
  sp.time_ms = clk.time_ms;
  sp.vx = out.vx;
  sp.vy = out.vy;
  sp.yaw_rate_dps = out.yaw_rate_dps;
  sp.z_m = out.z_m;
  sp.mode = static_cast<int8_t>(out.mode);
  sp.policy_state = static_cast<int8_t>(out.policy_state);
  sp.motors_on = out.motors_on;
  sp.mission_id = mission_id_;
  send(sp);
}

}  // namespace sim
