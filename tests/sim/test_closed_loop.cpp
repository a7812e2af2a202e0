// The closed loop: detection scoring (IoU, greedy matching, false positives), the oracle
// detector, and whole flights in which detections cross the link into the STM32's target map.
#include <cmath>
#include <string>
#include <vector>

#include "sim/detection.hpp"
#include "sim/flight.hpp"
#include "sim/room.hpp"
#include "unit.h"

#ifndef SCOUT_ROOMS_DIR
#error "SCOUT_ROOMS_DIR must name the rooms/ folder"
#endif
#ifndef SCOUT_TEST_ROOMS
#error "SCOUT_TEST_ROOMS must name tests/sim/rooms"
#endif

namespace {

sim::GtBox gt(int object, const char *cls, float x, float y, float w, float h, float visible = 1.0f,
              float dist = 2.0f) {
  sim::GtBox g;
  g.object = object;
  g.cls = cls;
  g.bbox = {x, y, w, h};
  g.bbox_full = g.bbox;
  g.visible = visible;
  g.area_px = static_cast<int>(w * h);
  g.distance_m = dist;
  return g;
}

sim::Detection det(int cls, float score, float x, float y, float w, float h) {
  sim::Detection d;
  d.class_id = cls;
  d.score = score;
  d.bbox = {x, y, w, h};
  return d;
}

void test_iou() {
  UT_NEAR(sim::box_iou({0, 0, 10, 10}, {0, 0, 10, 10}), 1.0, 1e-6);
  UT_NEAR(sim::box_iou({0, 0, 10, 10}, {5, 0, 10, 10}), 50.0 / 150.0, 1e-6);
  UT_NEAR(sim::box_iou({0, 0, 10, 10}, {20, 20, 5, 5}), 0.0, 1e-9);
  UT_NEAR(sim::box_iou({0, 0, 0, 10}, {0, 0, 0, 10}), 0.0, 1e-9);
}

void test_scorer_matching() {
  sim::DetectionScorer s(3);
  const std::vector<sim::GtBox> truth = {gt(0, "bottle", 100, 100, 10, 30),
                                         gt(2, "tin_can", 200, 120, 12, 16)};
  // Frame 1: a good bottle, a can below the score threshold, a wrong-class box on the can.
  std::vector<char> m = s.add_frame(1.5, truth,
                                    {det(1, 0.8f, 101, 101, 10, 30), det(2, 0.2f, 200, 120, 12, 16),
                                     det(1, 0.9f, 200, 120, 12, 16)});
  UT_EQ(m.size(), 2u);
  UT_CHECK(m[0] && !m[1]);
  UT_EQ(s.objects_found(), 1);
  UT_EQ(s.false_positives(), 1);  // the bottle on the can
  // Frame 2: two detections on the same can: the better one matches, the other is a false
  // positive; an IoU under 0.5 does not count.
  m = s.add_frame(2.0, truth,
                  {det(2, 0.5f, 200, 120, 12, 16), det(2, 0.7f, 201, 121, 12, 16),
                   det(1, 0.9f, 106, 100, 10, 30)});
  UT_CHECK(!m[0] && m[1]);
  UT_EQ(s.objects_found(), 2);
  UT_EQ(s.false_positives(), 3);
  UT_EQ(s.frames(), 2);
  const std::vector<double> &first = s.first_detection_s();
  UT_NEAR(first[0], 1.5, 1e-12);
  UT_CHECK(first[1] < 0);
  UT_NEAR(first[2], 2.0, 1e-12);
}

void test_link_conversion() {
  link_detections_t msg{};
  msg.count = 1;
  msg.boxes[0] = {2, 255, 10, 20, 30, 60};
  const std::vector<sim::Detection> d = sim::detections_from_link(msg);
  UT_EQ(d.size(), 1u);
  UT_EQ(d[0].class_id, 2);
  UT_NEAR(d[0].score, 1.0, 1e-6);
  UT_NEAR(d[0].bbox[2], 20.0, 1e-6);
  UT_NEAR(d[0].bbox[3], 40.0, 1e-6);
}

void test_oracle() {
  const sim::OracleParams p;
  const sim::OracleDetector o(p, 7);
  const sim::GtBox near_big = gt(0, "bottle", 150, 100, 12, 60, 1.0f, 0.8f);
  const sim::GtBox far_small = gt(1, "bottle", 150, 120, 3, 9, 1.0f, 4.0f);
  UT_CHECK(o.probability(near_big, 0) > 0.9f);
  UT_CHECK(o.probability(far_small, 0) < o.probability(near_big, 0));
  UT_CHECK(o.probability(near_big, 20) < o.probability(near_big, 0));  // blur
  UT_CHECK(o.probability(gt(0, "bottle", 0, 0, 3, 4), 0) == 0.0f);     // under min_height_px
  // Deterministic per (seed, frame); another frame draws other noise.
  const std::vector<sim::GtBox> truth = {near_big, far_small};
  const auto a = o.detect(truth, 1.0f, 3), b = o.detect(truth, 1.0f, 3);
  UT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size() && i < b.size(); ++i)
    UT_CHECK(a[i].bbox == b[i].bbox && a[i].score == b[i].score);
  int found = 0, differ = 0;
  for (uint64_t f = 0; f < 200; ++f) {
    const auto d = o.detect(truth, 1.0f, f);
    for (const auto &x : d)
      found += x.class_id == 1 && sim::box_iou(x.bbox, near_big.bbox) >= 0.5f;
    differ += !d.empty() && !a.empty() && d[0].bbox != a[0].bbox;
  }
  UT_CHECK(found > 180);  // p > 0.9, with box jitter small enough to keep IoU >= 0.5
  UT_CHECK(differ > 100);
}

// The oracle's truth-only render gives the full render's boxes, bit for bit.
void test_truth_only_render() {
  const sim::Room room = sim::room_load(std::string(SCOUT_ROOMS_DIR) + "/paper.json");
  sim::FrameRenderer r(room);
  const float poses[][3] = {
      {1.0f, 2.9f, 0}, {0.8f, 0.8f, -135}, {5.5f, 4.5f, 45}, {3.3f, 1.2f, 95}};
  size_t boxes = 0;
  for (const auto &p : poses) {
    sim::DronePose pose;
    pose.x = p[0], pose.y = p[1], pose.yaw_deg = p[2];
    sim::Frame full;
    r.render(pose, sim::FrameMotion(), 3, full);
    std::vector<sim::GtBox> truth;
    r.render_truth(pose, truth);
    UT_EQ(truth.size(), full.boxes.size());
    for (size_t i = 0; i < truth.size() && i < full.boxes.size(); ++i) {
      UT_EQ(truth[i].object, full.boxes[i].object);
      UT_CHECK(truth[i].bbox == full.boxes[i].bbox && truth[i].visible == full.boxes[i].visible &&
               truth[i].area_px == full.boxes[i].area_px);
    }
    boxes += truth.size();
  }
  UT_CHECK(boxes >= 6);
}

sim::FlightConfig oracle_flight(const char *policy, double duration_s, uint32_t seed) {
  sim::FlightConfig cfg;
  cfg.policy = policy;
  cfg.duration_s = duration_s;
  cfg.seed = seed;
  cfg.record = false;
  cfg.detector.kind = "oracle";
  return cfg;
}

// Paper room, oracle: the detections reach the STM32, which maps them within 0.3 m.
void test_paper_room_targets() {
  const sim::Room room = sim::room_load(std::string(SCOUT_ROOMS_DIR) + "/paper.json");
  const sim::FlightResult r = sim::flight_run(room, oracle_flight("random", 120, 1));
  const sim::DetectionResult &d = r.detection;
  UT_CHECK(d.detector == "oracle");
  UT_CHECK(d.frames_processed > 150);  // 1.6 FPS over about two minutes airborne
  UT_CHECK(d.objects_found >= 4);
  UT_EQ(d.objects_total, 6);
  UT_EQ(d.link_frames_dropped, 0u);
  UT_CHECK(d.link_frames_ok >= static_cast<uint32_t>(d.frames_processed));
  int confirmed = 0;
  for (const sim::TargetReport &t : d.targets) {
    if (t.sightings < 3)
      continue;
    ++confirmed;
    if (!(t.error_m >= 0 && t.error_m < 0.3))
      UT_CHECK(t.error_m >= 0 && t.error_m < 0.3);
  }
  UT_CHECK(confirmed >= d.objects_found - 1);
  // Same seed, same closed loop.
  const sim::FlightResult again = sim::flight_run(room, oracle_flight("random", 120, 1));
  UT_EQ(again.detection.frames_processed, d.frames_processed);
  UT_EQ(again.detection.false_positives, d.false_positives);
  UT_CHECK(again.detection.first_detection_s == d.first_detection_s);
  UT_EQ(again.detection.targets.size(), d.targets.size());
}

// One bottle straight ahead of the start: found within seconds of take-off, mapped in place.
void test_object_in_front() {
  const sim::Room room = sim::room_load(std::string(SCOUT_TEST_ROOMS) + "/front_object.json");
  const sim::FlightResult r = sim::flight_run(room, oracle_flight("rotate", 8, 2));
  const sim::DetectionResult &d = r.detection;
  UT_EQ(d.objects_found, 1);
  UT_CHECK(d.first_detection_s.size() == 1 && d.first_detection_s[0] >= 0 &&
           d.first_detection_s[0] < 6);
  bool mapped = false;
  for (const sim::TargetReport &t : d.targets)
    mapped |= t.cls == "bottle" && t.sightings >= 2 && t.error_m < 0.2;
  UT_CHECK(mapped);
}

const ut_case_t kCases[] = {UT_CASE(test_iou),
                            UT_CASE(test_scorer_matching),
                            UT_CASE(test_link_conversion),
                            UT_CASE(test_oracle),
                            UT_CASE(test_truth_only_render),
                            UT_CASE(test_paper_room_targets),
                            UT_CASE(test_object_in_front)};

}  // namespace

int main() {
  return ut_run("sim_closed_loop", kCases, UT_COUNT(kCases));
}
