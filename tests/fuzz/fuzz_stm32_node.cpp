// The LCM messages the STM32 node decodes (sim_host/src/stm32_node.cpp; scout-stm32-node takes
// them off the network): mission, ToF, state, clock and GAP8 link bytes, published on memq://
// and handled by a fresh node per input. The input is a list of records
//
//   [kind: 1 byte][length: 2 bytes, little endian][payload: length bytes]
//
// kind & 7 picks the channel (0 mission, 1 ToF, 2 state, 3 and 5..7 clock, 4 link bytes). With
// kind & 0x80 the payload is published as it is (the decoders must reject what does not
// decode); otherwise it fills the fields of a well-formed message (the node must take any
// value: NaN speeds, negative sizes, time running backwards). Every setpoint the node answers
// must be for the clock step just sent, of its mission, in range and finite; a crash, a
// sanitizer report or a broken invariant aborts.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "sim/bus.hpp"
#include "sim/stm32_node.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

namespace {

void check(bool ok) {
  if (!ok)
    std::abort();
}

// Field values from the payload; zeros once it is used up.
class Reader {
 public:
  Reader(const uint8_t *p, size_t n) : p_(p), n_(n) {}
  template <class T>
  T get() {
    T v{};
    const size_t k = std::min(sizeof v, n_);
    std::memcpy(&v, p_, k);
    p_ += k;
    n_ -= k;
    return v;
  }
  const uint8_t *rest(size_t *n) const {
    *n = n_;
    return p_;
  }

 private:
  const uint8_t *p_;
  size_t n_;
};

// The setpoints the node publishes, checked as they arrive.
struct Watch {
  int64_t want_step = -2;  // clock step of the last clock message sent; -2: none
  int answers = 0;
  const sim::Stm32Node *node = nullptr;

  static void on_setpoint(const lcm_recv_buf_t *rb, const char *, void *user) {
    Watch &w = *static_cast<Watch *>(user);
    scout_lcm::setpoint_t sp;
    check(sp.decode(rb->data, 0, static_cast<int>(rb->data_size)) >= 0);
    check(sp.mission_id == w.node->mission_id());
    ++w.answers;
    if (sp.step == -1)
      return;  // acknowledges a mission message
    check(sp.step == w.want_step);
    check(std::isfinite(sp.vx) && std::isfinite(sp.vy) && std::isfinite(sp.yaw_rate_dps) &&
          std::isfinite(sp.z_m));
    check(std::fabs(sp.vx) <= 1.2f && std::fabs(sp.vy) <= 1.2f && std::fabs(sp.z_m) <= 1.5f);
    check(sp.mode >= 0 && sp.mode < EXPLORE_MODE_COUNT);
  }
};

template <class M>
void publish(lcm::LCM &lcm, const char *chan, const M &m) {
  std::vector<uint8_t> buf(static_cast<size_t>(m.getEncodedSize()));
  check(m.encode(buf.data(), 0, static_cast<int>(buf.size())) == static_cast<int>(buf.size()));
  lcm.publish(chan, buf.data(), static_cast<unsigned>(buf.size()));
}

void mission(lcm::LCM &lcm, Reader &r) {
  scout_lcm::mission_t m;
  const uint8_t cmd = r.get<uint8_t>();
  m.command = static_cast<int8_t>(cmd % 4);  // 0 and 3: unknown commands
  m.mission_id = r.get<int32_t>();
  m.policy = static_cast<int8_t>(r.get<uint8_t>() % 7);  // 5, 6: out of range
  m.speed_mps = r.get<float>();
  m.seed = r.get<int64_t>();
  m.mission_time_s = r.get<float>();
  m.step_period_ms = r.get<int32_t>();
  publish(lcm, sim::kChanMission, m);
}

void tof(lcm::LCM &lcm, Reader &r) {
  scout_lcm::tof_t m;
  m.time_ms = r.get<int32_t>();
  for (int i = 0; i < 5; ++i) {
    m.range_mm[i] = r.get<int16_t>();  // the sensor's range and beyond, negative included
    m.status[i] = r.get<int16_t>();
    m.measured_ms[i] = r.get<int32_t>();
  }
  publish(lcm, sim::kChanTof, m);
}

void state(lcm::LCM &lcm, Reader &r) {
  scout_lcm::state_t m;
  m.time_ms = r.get<int32_t>();
  m.x = r.get<float>();
  m.y = r.get<float>();
  m.z = r.get<float>();
  m.yaw_deg = r.get<float>();
  m.vx = r.get<float>();
  m.vy = r.get<float>();
  m.battery_v = r.get<float>();
  publish(lcm, sim::kChanState, m);
}

void clock(lcm::LCM &lcm, Reader &r, Watch &w) {
  scout_lcm::sim_clock_t m;
  m.step = r.get<int64_t>();
  m.time_ms = r.get<int32_t>();
  w.want_step = m.step;
  publish(lcm, sim::kChanClock, m);
}

void link(lcm::LCM &lcm, Reader &r) {
  scout_lcm::link_bytes_t m;
  m.time_ms = r.get<int32_t>();
  size_t n = 0;
  const uint8_t *p = r.rest(&n);
  m.data.assign(p, p + n);
  m.size = static_cast<int32_t>(n);
  publish(lcm, sim::kChanLink, m);
}

const char *channel(uint8_t kind) {
  static const char *const kChans[8] = {sim::kChanMission, sim::kChanTof,  sim::kChanState,
                                        sim::kChanClock,   sim::kChanLink, sim::kChanClock,
                                        sim::kChanClock,   sim::kChanClock};
  return kChans[kind & 7];
}

void record(lcm::LCM &lcm, uint8_t kind, const uint8_t *p, size_t n, Watch &w) {
  if (kind & 0x80) {
    scout_lcm::sim_clock_t c;
    if (channel(kind) == sim::kChanClock && c.decode(p, 0, static_cast<int>(n)) >= 0)
      w.want_step = c.step;  // raw bytes that happen to decode
    lcm.publish(channel(kind), p, static_cast<unsigned>(n));
    return;
  }
  Reader r(p, n);
  switch (kind & 7) {
    case 0:
      mission(lcm, r);
      break;
    case 1:
      tof(lcm, r);
      break;
    case 2:
      state(lcm, r);
      break;
    case 4:
      link(lcm, r);
      break;
    default:
      clock(lcm, r, w);
  }
}

// Dispatches every message published so far (memq:// handle() blocks when the queue is empty).
void drain(lcm::LCM &lcm, const sim::Stm32Node &node, uint64_t sent, uint64_t &handled) {
  while (handled < sent + node.published()) {
    check(lcm.handle() == 0);
    ++handled;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  static lcm::LCM lcm("memq://");
  check(lcm.good());
  Watch w;
  sim::Stm32Node node(lcm);
  w.node = &node;
  lcm_subscription_t *sub =
      lcm_subscribe(lcm.getUnderlyingLCM(), sim::kChanSetpoint, &Watch::on_setpoint, &w);
  uint64_t sent = 0, handled = 0;
  size_t at = 0;
  while (at + 3 <= size) {
    const uint8_t kind = data[at];
    const size_t len = std::min<size_t>(data[at + 1] | (data[at + 2] << 8), size - at - 3);
    record(lcm, kind, data + at + 3, len, w);
    ++sent;
    drain(lcm, node, sent, handled);
    at += 3 + len;
  }
  check(static_cast<uint64_t>(w.answers) == node.published());
  lcm_unsubscribe(lcm.getUnderlyingLCM(), sub);
  return 0;
}
