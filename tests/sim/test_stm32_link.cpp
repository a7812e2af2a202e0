// The STM32 node's end of the GAP8 link over memq://: link_bytes_t chunks on SCOUT_LINK (UART
// frames, split across chunks, one corrupted, one that is not a link_bytes_t at all) go through
// the firmware's decoder and target map; the pose comes from the node's own steps. The mapped
// bottle lands where it stands, the counters say what was dropped, a new mission starts empty.
#include <cmath>
#include <cstring>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "scout/link.h"
#include "scout_lcm/link_bytes_t.hpp"
#include "scout_lcm/mission_t.hpp"
#include "scout_lcm/sim_clock_t.hpp"
#include "scout_lcm/state_t.hpp"
#include "scout_lcm/tof_t.hpp"
#include "sim/bus.hpp"
#include "sim/stm32_node.hpp"
#include "unit.h"

namespace {

template <class M>
void publish(lcm::LCM &lcm, const char *channel, const M &msg) {
  std::vector<uint8_t> buf(static_cast<size_t>(msg.getEncodedSize()));
  msg.encode(buf.data(), 0, static_cast<int>(buf.size()));
  lcm.publish(channel, buf.data(), static_cast<unsigned>(buf.size()));
  while (lcm.handleTimeout(0) > 0) {
  }
}

constexpr double kPi = 3.14159265358979323846;
constexpr double kDroneX = 1.0, kDroneY = 1.0, kDroneZ = 0.5, kDroneYaw = 30.0;
constexpr double kBottleX = 2.5, kBottleY = 1.8, kBottleH = 0.25, kBottleR = 0.035;

// The simulator camera's defaults (320x240, 87 deg edge to edge, k1 -0.05, 0.03 m ahead, level),
// projected here in double precision.
struct Cam {
  double f, cx = 159.5, cy = 119.5, k1 = -0.05;
  double x, y, z, c, s;
  Cam() {
    const double t = std::tan(43.5 * kPi / 180);
    f = 160 / (t * (1 + k1 * t * t));
    c = std::cos(kDroneYaw * kPi / 180);
    s = std::sin(kDroneYaw * kPi / 180);
    x = kDroneX + 0.03 * c;
    y = kDroneY + 0.03 * s;
    z = kDroneZ;
  }
  void pixel(double wx, double wy, double wz, double lateral, double &u, double &v) const {
    const double fwd = c * (wx - x) + s * (wy - y);
    const double left = -s * (wx - x) + c * (wy - y) + lateral;
    const double xu = -left / fwd, yu = -(wz - z) / fwd;
    const double k = 1 + k1 * (xu * xu + yu * yu);
    u = cx + f * xu * k;
    v = cy + f * yu * k;
  }
};

link_box_t bottle_box() {
  const Cam cam;
  const double d = std::hypot(kBottleX - cam.x, kBottleY - cam.y);
  const double ux = (kBottleX - cam.x) / d, uy = (kBottleY - cam.y) / d;
  double ul, ur, uc, vb, vt1, vt2, tmp;
  cam.pixel(kBottleX - kBottleR * ux, kBottleY - kBottleR * uy, 0, 0, uc, vb);
  cam.pixel(kBottleX - kBottleR * ux, kBottleY - kBottleR * uy, 0, kBottleR, ul, tmp);
  cam.pixel(kBottleX - kBottleR * ux, kBottleY - kBottleR * uy, 0, -kBottleR, ur, tmp);
  cam.pixel(kBottleX - kBottleR * ux, kBottleY - kBottleR * uy, kBottleH, 0, tmp, vt1);
  cam.pixel(kBottleX + kBottleR * ux, kBottleY + kBottleR * uy, kBottleH, 0, tmp, vt2);
  link_box_t b{};
  b.class_id = 1;
  b.score = 210;
  b.xmin = static_cast<uint16_t>(std::lround(ul));
  b.xmax = static_cast<uint16_t>(std::lround(ur));
  b.ymin = static_cast<uint16_t>(std::lround(std::min(vt1, vt2)));
  b.ymax = static_cast<uint16_t>(std::lround(vb));
  return b;
}

std::vector<uint8_t> frame_of(const link_packet_t &pkt) {
  std::vector<uint8_t> out(LINK_FRAME_MAX);
  size_t n = 0;
  UT_EQ(link_frame_encode(&pkt, out.data(), out.size(), &n), SCOUT_OK);
  out.resize(n);
  return out;
}

std::vector<uint8_t> heartbeat_frame(uint32_t uptime_ms) {
  link_status_t hb{};
  hb.state = LINK_DETECTOR_RUNNING;
  hb.uptime_ms = uptime_ms;
  link_packet_t pkt;
  UT_EQ(link_status_encode(&hb, &pkt), SCOUT_OK);
  return frame_of(pkt);
}

std::vector<uint8_t> detection_frame(uint32_t frame_id, uint32_t capture_ms) {
  link_detections_t det{};
  det.frame_id = frame_id;
  det.timestamp_ms = capture_ms;
  det.count = 1;
  det.boxes[0] = bottle_box();
  link_packet_t pkt;
  UT_EQ(link_detections_encode(&det, &pkt), SCOUT_OK);
  return frame_of(pkt);
}

void send_bytes(lcm::LCM &lcm, int32_t t_ms, const std::vector<uint8_t> &bytes) {
  scout_lcm::link_bytes_t m;
  m.time_ms = t_ms;
  m.size = static_cast<int32_t>(bytes.size());
  m.data = bytes;
  publish(lcm, sim::kChanLink, m);
}

void start(lcm::LCM &lcm, int32_t mission_id) {
  scout_lcm::mission_t m{};
  m.command = scout_lcm::mission_t::START;
  m.mission_id = mission_id;
  m.policy = 0;
  m.speed_mps = 0.5f;
  m.seed = 1;
  m.mission_time_s = 60;
  m.step_period_ms = 20;
  publish(lcm, sim::kChanMission, m);
}

void step(lcm::LCM &lcm, int64_t k) {
  const int32_t t = static_cast<int32_t>(20 * k);
  scout_lcm::state_t st{};
  st.time_ms = t;
  st.x = static_cast<float>(kDroneX);
  st.y = static_cast<float>(kDroneY);
  st.z = static_cast<float>(kDroneZ);
  st.yaw_deg = static_cast<float>(kDroneYaw);
  st.battery_v = 4.1f;
  publish(lcm, sim::kChanState, st);
  scout_lcm::tof_t tof{};
  tof.time_ms = t;
  for (int i = 0; i < 5; ++i) {
    tof.range_mm[i] = 3000;
    tof.measured_ms[i] = t;
  }
  publish(lcm, sim::kChanTof, tof);
  scout_lcm::sim_clock_t clk{};
  clk.step = k;
  clk.time_ms = t;
  publish(lcm, sim::kChanClock, clk);
}

void test_link_to_targets() {
  lcm::LCM lcm("memq://");
  UT_CHECK(lcm.good());
  sim::Stm32Node node(lcm);
  start(lcm, 7);
  UT_CHECK(node.running());
  // GAP8 clock = mission clock - 600 ms; the bytes arrive with the step they are due at.
  const std::vector<uint8_t> hb = heartbeat_frame(400);
  const std::vector<uint8_t> det1 = detection_frame(1, 500);  // captured at 1100, arrives 1200
  const std::vector<uint8_t> det2 = detection_frame(2, 900);  // captured at 1500, arrives 1600
  std::vector<uint8_t> bad = detection_frame(3, 1000);
  bad[12] ^= 0x10;  // one flipped bit in the data: a checksum mismatch
  for (int64_t k = 0; k <= 100; ++k) {
    step(lcm, k);
    const int32_t t = static_cast<int32_t>(20 * k);
    if (t == 1000)
      send_bytes(lcm, t, hb);
    if (t == 1200) {  // one frame split over two chunks
      send_bytes(lcm, t - 10, std::vector<uint8_t>(det1.begin(), det1.begin() + 7));
      send_bytes(lcm, t, std::vector<uint8_t>(det1.begin() + 7, det1.end()));
    }
    if (t == 1600) {
      std::vector<uint8_t> two = bad;
      two.insert(two.end(), det2.begin(), det2.end());
      send_bytes(lcm, t, two);
      const uint8_t junk[5] = {1, 2, 3, 4, 5};  // not a link_bytes_t message
      lcm.publish(sim::kChanLink, junk, sizeof junk);
      while (lcm.handleTimeout(0) > 0) {
      }
    }
  }
  const std::vector<target_map_target_t> tg = node.targets();
  UT_EQ(tg.size(), 1);
  if (tg.size() == 1) {
    UT_EQ(tg[0].class_id, 1);
    UT_EQ(tg[0].sightings, 2);
    UT_EQ(tg[0].first_seen_ms, 1100);
    UT_EQ(tg[0].last_seen_ms, 1500);
    const double err = std::hypot(tg[0].x - kBottleX, tg[0].y - kBottleY);
    UT_CHECK(err < 0.05);
    ut_print("    bottle mapped at ");
    ut_print_f(tg[0].x, 3);
    ut_print(", ");
    ut_print_f(tg[0].y, 3);
    ut_print(" m (error ");
    ut_print_f(static_cast<float>(err), 4);
    ut_print(" m)\n");
  }
  const sim::Stm32LinkStats s = node.link_stats();
  UT_EQ(s.chunks, 4);
  UT_EQ(s.bad_chunks, 1);
  UT_EQ(s.bytes, hb.size() + det1.size() + bad.size() + det2.size());
  UT_EQ(s.frames_ok, 3);
  UT_EQ(s.bad_checksum, 1);
  UT_EQ(s.bad_length + s.bad_header + s.garbage_bytes + s.decode_errors + s.ignored, 0);
  UT_EQ(s.heartbeats, 1);
  UT_EQ(s.detections, 2);
  UT_EQ(s.boxes, 2);
  UT_EQ(s.boxes_mapped, 2);
  UT_EQ(s.boxes_rejected, 0);
  UT_CHECK(s.clock_valid);
  UT_EQ(s.clock_offset_ms, 600);

  // A new mission forgets the old map and counters.
  start(lcm, 8);
  UT_EQ(node.targets().size(), 0);
  UT_EQ(node.link_stats().frames_ok, 0);
}

// Bytes before any pose (the node not stepped yet): counted, rejected for want of a pose, no crash.
void test_link_without_pose() {
  lcm::LCM lcm("memq://");
  sim::Stm32Node node(lcm);
  start(lcm, 9);
  send_bytes(lcm, 0, heartbeat_frame(0));
  send_bytes(lcm, 0, detection_frame(1, 0));
  UT_EQ(node.targets().size(), 0);
  const sim::Stm32LinkStats s = node.link_stats();
  UT_EQ(s.frames_ok, 2);
  UT_EQ(s.boxes, 1);
  UT_EQ(s.boxes_rejected, 1);
  UT_EQ(node.target_map().counters.no_pose, 1);
}

const ut_case_t k_cases[] = {
    UT_CASE(test_link_to_targets),
    UT_CASE(test_link_without_pose),
};

}  // namespace

int main() {
  return ut_run("sim_stm32_link", k_cases, UT_COUNT(k_cases));
}
