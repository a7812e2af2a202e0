// The simulator's GAP8 node against `scout-nn run`: a frame written as a PGM and run through the
// scout-nn binary gives detections.json; the same frame published on kChanFrame gives link
// bytes on kChanLink whose decoded detections are exactly those, converted as nn_detector.h
// documents (class + 1, score (q16 * 255 + 32768) >> 16 with q16 = round(score * 65536), which
// the 5 decimals of detections.json determine, boxes clipped to the frame). On the committed
// 48x64 tiny SSD and, where build/venv could import it, the 240x320 width-0.5 detector
// (models/ssd_050.tflite, grayscale first layer). Also: bytes time = capture + latency, bad
// frames and models refused with a message.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>
#include <nlohmann/json.hpp>

#include "scout/link.h"
#include "sim/bus.hpp"
#include "sim/gap8_node.hpp"
#include "unit.h"

namespace {

const std::string kOut = SCOUT_TEST_OUT;

struct Collector {
  std::vector<scout_lcm::link_bytes_t> got;
  void on_link(const void *data, int size) {
    scout_lcm::link_bytes_t m;
    if (m.decode(data, 0, size) >= 0)
      got.push_back(m);
  }
};

std::vector<uint8_t> make_frame(int w, int h, uint32_t seed) {
  std::vector<uint8_t> px(static_cast<size_t>(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      seed = seed * 1664525u + 1013904223u;
      int v = (x * 255) / w / 2 + (y * 255) / h / 3 + static_cast<int>(seed >> 27);
      if (x > w / 3 && x < w / 2 && y > h / 4 && y < (3 * h) / 4)
        v = 235;  // a bright upright object
      px[static_cast<size_t>(y) * w + x] = static_cast<uint8_t>(v > 255 ? 255 : v);
    }
  return px;
}

bool write_pgm(const std::string &path, int w, int h, const std::vector<uint8_t> &px) {
  std::ofstream f(path, std::ios::binary);
  f << "P5\n" << w << " " << h << "\n255\n";
  f.write(reinterpret_cast<const char *>(px.data()), static_cast<std::streamsize>(px.size()));
  return static_cast<bool>(f);
}

// scout-nn run on the PGM; its detections.json.
nlohmann::json scout_nn(const std::string &model, const std::string &pgm, const std::string &dir) {
  const std::string cmd = std::string("'") + SCOUT_NN_BIN + "' run '" + model + "' --input '" +
                          pgm + "' --out '" + dir + "' > /dev/null";
  if (!UT_EQ(std::system(cmd.c_str()), 0))
    return nlohmann::json();
  std::ifstream f(dir + "/detections.json");
  return nlohmann::json::parse(f, nullptr, false);
}

// Every link frame of the bytes: the detections messages.
std::vector<link_detections_t> decode(const std::vector<uint8_t> &bytes) {
  std::vector<link_detections_t> out;
  link_decoder_t dec;
  link_decoder_init(&dec);
  for (uint8_t b : bytes) {
    link_packet_t pkt;
    if (link_decoder_feed(&dec, b, &pkt) != SCOUT_OK || pkt.data[0] != LINK_MSG_DETECTIONS)
      continue;
    link_detections_t d;
    if (UT_EQ(link_detections_decode(&pkt, &d), SCOUT_OK))
      out.push_back(d);
  }
  UT_EQ(dec.stats.bad_checksum + dec.stats.bad_length + dec.stats.garbage_bytes, 0);
  return out;
}

int clip(int v, int hi) {
  return v < 0 ? 0 : v > hi ? hi : v;
}

// scout-nn's detections.json -> the link boxes the GAP8 must send.
void expect_same(const nlohmann::json &js, const link_detections_t &got, int w, int h) {
  const auto &dets = js["detections"];
  const size_t n = dets.size() < LINK_MAX_BOXES ? dets.size() : LINK_MAX_BOXES;
  UT_CHECK(n > 0);
  UT_EQ(got.count, n);
  for (size_t k = 0; k < n && k < got.count; ++k) {
    const auto &d = dets[k];
    const int64_t q16 = std::llround(d["score"].get<double>() * 65536.0);
    const link_box_t &b = got.boxes[k];
    UT_EQ(b.class_id, d["class"].get<int>() + 1);
    UT_EQ(b.score, (q16 * 255 + 32768) >> 16);
    const auto &px = d["box_px"];
    UT_EQ(b.ymin, clip(px[0].get<int>(), h));
    UT_EQ(b.xmin, clip(px[1].get<int>(), w));
    UT_EQ(b.ymax, clip(px[2].get<int>(), h));
    UT_EQ(b.xmax, clip(px[3].get<int>(), w));
  }
}

void run_against_scout_nn(const std::string &model, const std::string &tag, int w, int h,
                          int model_id) {
  lcm::LCM lcm("memq://");
  sim::Gap8NodeConfig cfg;
  cfg.model_path = model;
  cfg.model_id = model_id;
  cfg.detector.camera_w = w;
  cfg.detector.camera_h = h;
  cfg.detector.score_threshold = 0;
  cfg.detector.status_every_ms = 0;  // detections only
  sim::Gap8Node node(lcm, cfg);
  Collector col;
  lcm_subscription_t *sub =
      sim::bus_subscribe<Collector, &Collector::on_link>(lcm, sim::kChanLink, &col);
  for (uint32_t seed = 1; seed <= 2; ++seed) {
    const std::vector<uint8_t> px = make_frame(w, h, seed);
    const std::string pgm = kOut + "/gap8_" + tag + "_" + std::to_string(seed) + ".pgm";
    const std::string dir = kOut + "/gap8_" + tag + "_" + std::to_string(seed);
    if (!UT_CHECK(write_pgm(pgm, w, h, px)))
      break;
    const nlohmann::json js = scout_nn(model, pgm, dir);
    if (!UT_CHECK(js.is_object()))
      break;
    scout_lcm::camera_frame_t f;
    f.frame_id = seed - 1;
    f.time_ms = static_cast<int32_t>(1000 * seed);
    f.width = static_cast<int16_t>(w);
    f.height = static_cast<int16_t>(h);
    f.size = w * h;
    f.data = px;
    col.got.clear();
    lcm.publish(sim::kChanFrame, &f);
    while (col.got.empty() && lcm.handleTimeout(200) > 0) {
    }
    if (!UT_EQ(col.got.size(), 1))
      break;
    const scout_lcm::link_bytes_t &m = col.got[0];
    UT_EQ(m.time_ms, f.time_ms + std::lround(node.timing().latency_s(m.size) * 1000.0));
    const std::vector<link_detections_t> d = decode(m.data);
    if (!UT_EQ(d.size(), 1))
      break;
    UT_EQ(d[0].frame_id, seed - 1);
    UT_EQ(d[0].timestamp_ms, 1000 * seed);
    expect_same(js, d[0], w, h);
    UT_CHECK(node.error().empty());
  }
  UT_EQ(node.frames(), 2);
  UT_EQ(node.published(), 2);
  lcm_unsubscribe(lcm.getUnderlyingLCM(), sub);
}

void test_tiny_model_matches_scout_nn() {
  run_against_scout_nn(std::string(SCOUT_MODELS_DIR) + "/ssd_tiny.bin", "tiny", 64, 48, 2);
}

void test_ssd050_matches_scout_nn() {
#ifdef SCOUT_SSD050_BIN
  run_against_scout_nn(SCOUT_SSD050_BIN, "ssd050", 320, 240, 2);
#else
  ut_print("    (models/ssd_050.tflite not imported: build/venv lacks tflite; skipped)\n");
#endif
}

// The reference path split over 3 host threads and the portable kernels give the same bytes.
void test_threads_and_kernels_same_bytes() {
  lcm::LCM lcm("memq://");
  sim::Gap8NodeConfig cfg;
  cfg.model_path = std::string(SCOUT_MODELS_DIR) + "/ssd_tiny.bin";
  cfg.detector.camera_w = 64;
  cfg.detector.camera_h = 48;
  cfg.detector.score_threshold = 0;
  sim::Gap8Node one(lcm, cfg);
  cfg.threads = 3;
  cfg.kernels = NN_KERNELS_REF;
  sim::Gap8Node three(lcm, cfg);
  scout_lcm::camera_frame_t f;
  f.time_ms = 1500;  // a heartbeat is due too
  f.width = 64;
  f.height = 48;
  f.size = 64 * 48;
  f.data = make_frame(64, 48, 9);
  const scout_lcm::link_bytes_t a = one.process(f), b = three.process(f);
  UT_CHECK(a.size > static_cast<int>(5 + LINK_STATUS_SIZE));
  UT_CHECK(a.data == b.data);
  UT_EQ(a.time_ms, b.time_ms);
}

bool throws_with(const sim::Gap8NodeConfig &cfg, const std::string &part) {
  lcm::LCM lcm("memq://");
  try {
    sim::Gap8Node node(lcm, cfg);
  } catch (const sim::Gap8Error &e) {
    const bool ok = std::string(e.what()).find(part) != std::string::npos;
    if (!ok)
      ut_print(e.what());
    return ok;
  }
  return false;
}

void test_bad_frames_and_models() {
  const std::string tiny = std::string(SCOUT_MODELS_DIR) + "/ssd_tiny.bin";
  sim::Gap8NodeConfig cfg;
  cfg.model_path = tiny;  // default camera 320x240: the 64x48 model cannot be fed
  UT_CHECK(throws_with(cfg, "input 64x48 (w x h) is not the camera frame 320x240"));
  cfg.model_path = kOut + "/no-such-model.bin";
  UT_CHECK(throws_with(cfg, "cannot open the model file"));
  cfg.model_path = std::string(SCOUT_ROOMS_DIR) + "/paper.json";
  UT_CHECK(throws_with(cfg, "invalid model"));
  cfg.model_path = tiny;
  cfg.model_id = 3;
  UT_CHECK(throws_with(cfg, "model id 3"));
  // A frame of the wrong size: refused, counted, nothing but the heartbeat goes out.
  lcm::LCM lcm("memq://");
  cfg = sim::Gap8NodeConfig();
  cfg.model_path = tiny;
  cfg.detector.camera_w = 64;
  cfg.detector.camera_h = 48;
  cfg.detector.status_every_ms = 500;
  sim::Gap8Node node(lcm, cfg);
  scout_lcm::camera_frame_t f;
  f.time_ms = 600;
  f.width = 320;
  f.height = 240;
  f.size = 320 * 240;
  f.data.assign(static_cast<size_t>(f.size), 128);
  const scout_lcm::link_bytes_t m = node.process(f);
  UT_CHECK(node.error().find("frame size") != std::string::npos);
  UT_EQ(node.detector().camera_errors, 1);
  UT_EQ(m.size, 5 + LINK_STATUS_SIZE);  // the heartbeat due at 600 ms, no detections
  UT_EQ(decode(m.data).size(), 0);
  f.size = 5;  // inconsistent message
  node.process(f);
  UT_EQ(node.detector().camera_errors, 2);
}

const ut_case_t kCases[] = {
    UT_CASE(test_tiny_model_matches_scout_nn),
    UT_CASE(test_ssd050_matches_scout_nn),
    UT_CASE(test_threads_and_kernels_same_bytes),
    UT_CASE(test_bad_frames_and_models),
};

}  // namespace

int main() {
  return ut_run("sim_gap8_node", kCases, UT_COUNT(kCases));
}
