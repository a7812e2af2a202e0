// scout-sim replay: recorded camera frames (a folder of PGM/PNG, optional COCO annotations)
// through the same path as the closed loop: the GAP8 node runs the int8 detector on each frame,
// its link bytes are decoded as the STM32 decodes them, and the detections are scored against
// the annotations (docs/sim.md, "Closed loop").
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "sim/cmd_replay.hpp"
#include "sim/detection.hpp"
#include "sim/flight_media.hpp"
#include "sim/frame_source.hpp"
#include "sim/gap8_node.hpp"

namespace sim {
namespace {

struct ReplayJob {
  std::string dir, out, model;
  int model_id = 0;
  float threshold = 0.3f;
  bool pictures = false;
};

ReplayJob replay_job(int argc, char **argv, int first) {
  const CliArgs a(argc, argv, first, {"--frames", "--model", "--model-id", "--threshold", "--out"},
                  {"--pictures"});
  if (!a.positional().empty())
    throw CliUsageError("unexpected argument " + a.positional()[0]);
  ReplayJob j;
  j.dir = a.str("--frames", "");
  j.model = a.str("--model", "");
  if (j.dir.empty() || j.model.empty())
    throw CliUsageError("replay needs --frames DIR and --model FILE.bin");
  j.model_id = static_cast<int>(a.integer("--model-id", 0, 0, 2));
  j.threshold = static_cast<float>(a.num("--threshold", 0.3, 0.0, 1.0));
  j.out = a.str("--out", "replay-out");
  j.pictures = a.flag("--pictures");
  return j;
}

// The link bytes of one frame -> the detections they carry.
std::vector<Detection> decode_link(link_decoder_t &dec, const scout_lcm::link_bytes_t &m) {
  std::vector<Detection> out;
  for (uint8_t byte : m.data) {
    link_packet_t pkt;
    link_detections_t det;
    if (link_decoder_feed(&dec, byte, &pkt) == SCOUT_OK &&
        link_detections_decode(&pkt, &det) == SCOUT_OK) {
      const std::vector<Detection> d = detections_from_link(det);
      out.insert(out.end(), d.begin(), d.end());
    }
  }
  return out;
}

nlohmann::ordered_json detection_json(const Detection &d) {
  nlohmann::ordered_json o;
  o["class"] = detection_class_name(d.class_id);
  o["score"] = d.score;
  o["bbox"] = d.bbox;
  return o;
}

// Running totals over the annotated frames.
struct ReplayTotals {
  int frames = 0, annotated = 0, boxes = 0, found = 0, detections = 0, false_positives = 0;
};

nlohmann::ordered_json score_frame(const SourceFrame &f, const std::vector<Detection> &det,
                                   float threshold, ReplayTotals &t) {
  nlohmann::ordered_json o;
  o["file"] = f.name;
  o["detections"] = nlohmann::ordered_json::array();
  int over = 0;
  for (const Detection &d : det) {
    o["detections"].push_back(detection_json(d));
    over += d.score >= threshold;
  }
  t.detections += over;
  if (!f.has_truth)
    return o;
  std::vector<GtBox> truth = f.boxes;
  for (size_t i = 0; i < truth.size(); ++i)
    truth[i].object = static_cast<int>(i);  // per-frame index for the matching
  DetectionScorer s(truth.size(), threshold);
  const std::vector<char> matched = s.add_frame(0.0, truth, det);
  int found = 0;
  for (char m : matched)
    found += m != 0;
  ++t.annotated;
  t.boxes += static_cast<int>(truth.size());
  t.found += found;
  t.false_positives += s.false_positives();
  o["truth"] = truth.size();
  o["matched"] = found;
  return o;
}

void write_summary(const ReplayJob &j, const ReplayTotals &t, nlohmann::ordered_json frames) {
  nlohmann::ordered_json s;
  s["frames_dir"] = j.dir;
  s["model"] = j.model;
  s["score_threshold"] = j.threshold;
  s["frames"] = t.frames;
  s["annotated_frames"] = t.annotated;
  s["boxes_total"] = t.boxes;
  s["boxes_found"] = t.found;
  s["recall"] = t.boxes ? double(t.found) / t.boxes : 0.0;
  s["detections"] = t.detections;
  s["false_positives"] = t.false_positives;
  s["per_frame"] = std::move(frames);
  std::ofstream out(j.out + "/replay.json");
  out << s.dump(2) << "\n";
  if (!out)
    throw std::runtime_error("cannot write " + j.out + "/replay.json");
}

}  // namespace

int cmd_replay(int argc, char **argv, int first) {
  const ReplayJob j = replay_job(argc, argv, first);
  ReplaySource src(j.dir);
  std::error_code ec;
  std::filesystem::create_directories(j.out + (j.pictures ? "/frames" : ""), ec);
  if (ec)
    throw std::runtime_error("cannot create " + j.out + ": " + ec.message());
  lcm::LCM lcm("memq://");
  Gap8NodeConfig g;
  g.model_path = j.model;
  g.model_id = j.model_id;
  Gap8Node node(lcm, g);
  link_decoder_t dec;
  link_decoder_init(&dec);
  ReplayTotals t;
  nlohmann::ordered_json frames = nlohmann::ordered_json::array();
  SourceFrame f;
  for (CaptureRequest req; src.next(req, f); ++req.frame_index) {
    scout_lcm::camera_frame_t m;
    m.frame_id = static_cast<int64_t>(req.frame_index);
    m.time_ms = static_cast<int32_t>(std::lround(node.timing().frame_time_s(m.frame_id) * 1000));
    m.width = static_cast<int16_t>(f.image.cols);
    m.height = static_cast<int16_t>(f.image.rows);
    m.size = m.width * m.height;
    m.data.assign(f.image.data, f.image.data + m.size);
    const std::vector<Detection> det = decode_link(dec, node.process(m));
    if (!node.error().empty())
      throw std::runtime_error(j.dir + "/" + f.name + ": " + node.error());
    ++t.frames;
    frames.push_back(score_frame(f, det, j.threshold, t));
    if (j.pictures)
      frame_write_image(j.out + "/frames/" + std::filesystem::path(f.name).stem().string() + ".png",
                        draw_frame_boxes(f.image, f.boxes, det));
  }
  write_summary(j, t, std::move(frames));
  std::printf("%d frames (%d annotated): %d/%d boxes found, %d false positives; wrote %s\n",
              t.frames, t.annotated, t.found, t.boxes, t.false_positives,
              (j.out + "/replay.json").c_str());
  return 0;
}

}  // namespace sim
