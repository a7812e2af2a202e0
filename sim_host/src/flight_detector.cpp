// The closed loop as one flight node: the AI-deck camera renders a frame whenever the GAP8 is
// ready for one (its timing model), the detector looks at it (the GAP8 node with the int8
// engine, or the oracle), its link bytes reach the STM32 node over SCOUT_LINK, and the
// detections that crossed the link are scored against the frame's ground truth.
#include "sim/flight_detector.hpp"

#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <stdexcept>

#include "scout_lcm/camera_frame_t.hpp"
#include "scout_lcm/link_bytes_t.hpp"
#include "sim/flight_media.hpp"
#include "sim/frame_render.hpp"
#include "sim/gap8_node.hpp"
#include "sim/gap8_timing.hpp"
#include "sim/stm32_node.hpp"

namespace sim {
namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// A frame whose detections have not come back over the link yet.
struct Pending {
  double t_s = 0;
  uint64_t index = 0;
  std::vector<GtBox> truth;
  std::vector<float> blur_px;  // per truth box
  cv::Mat image;               // kept only for the frame dump and the video
};

// Oracle detections -> link bytes, as the GAP8 application would send them.
std::vector<uint8_t> oracle_link_bytes(const std::vector<Detection> &det, uint32_t frame_id,
                                       uint32_t capture_ms) {
  link_detections_t msg{};
  msg.frame_id = frame_id;
  msg.timestamp_ms = capture_ms;
  for (const Detection &d : det) {
    if (msg.count >= LINK_MAX_BOXES)
      break;
    link_box_t &b = msg.boxes[msg.count++];
    b.class_id = static_cast<uint8_t>(d.class_id);
    b.score = static_cast<uint8_t>(std::lround(std::clamp(d.score, 0.0f, 1.0f) * 255.0f));
    b.xmin = static_cast<uint16_t>(std::lround(d.bbox[0]));
    b.ymin = static_cast<uint16_t>(std::lround(d.bbox[1]));
    b.xmax = static_cast<uint16_t>(std::lround(d.bbox[0] + d.bbox[2]));
    b.ymax = static_cast<uint16_t>(std::lround(d.bbox[1] + d.bbox[3]));
  }
  link_packet_t pkt;
  std::vector<uint8_t> out(LINK_FRAME_MAX);
  size_t n = 0;
  if (link_detections_encode(&msg, &pkt) != SCOUT_OK ||
      link_frame_encode(&pkt, out.data(), out.size(), &n) != SCOUT_OK)
    throw std::logic_error("oracle detections do not encode");
  out.resize(n);
  return out;
}

// The GAP8's heartbeat as the oracle's stand-in sends it: it is what the STM32 maps the GAP8
// clock with (target_map.h), so the oracle must send it as the real application does.
std::vector<uint8_t> oracle_status_bytes(uint32_t uptime_ms, uint32_t frames, int model_id,
                                         double fps) {
  link_status_t st{};
  st.model_id = static_cast<uint8_t>(model_id);
  st.state = LINK_DETECTOR_RUNNING;
  st.score_threshold = 77;
  st.frames = frames;
  st.fps_x100 = static_cast<uint16_t>(std::lround(fps * 100.0));
  st.uptime_ms = uptime_ms;
  link_packet_t pkt;
  std::vector<uint8_t> out(LINK_FRAME_MAX);
  size_t n = 0;
  if (link_status_encode(&st, &pkt) != SCOUT_OK ||
      link_frame_encode(&pkt, out.data(), out.size(), &n) != SCOUT_OK)
    throw std::logic_error("oracle status does not encode");
  out.resize(n);
  return out;
}

class DetectorNode : public FlightNode {
 public:
  explicit DetectorNode(FlightContext &ctx)
      : cfg_(ctx.cfg.detector),
        renderer_(ctx.room, cfg_.rig),
        scorer_(ctx.room.objects.size(), cfg_.score_threshold),
        media_(ctx.room, cfg_),
        samples_(cfg_.samples_path) {
    if (cfg_.kind == "cnn")
      make_gap8(ctx);
    else
      timing_ = std::make_unique<Gap8Timing>(gap8_timing_table2(cfg_.model_id));
    if (cfg_.kind == "oracle")
      oracle_ = std::make_unique<OracleDetector>(cfg_.oracle, ctx.cfg.seed, cfg_.rig.width,
                                                 cfg_.rig.height);
    link_decoder_init(&dec_);
  }

  void start(FlightContext &ctx) override {
    sub_ = bus_subscribe<DetectorNode, &DetectorNode::on_link>(ctx.bus.lcm(), kChanLink, this);
  }

  void after_physics(FlightContext &ctx) override {
    const double t_end = (ctx.t_ms + ctx.period_ms) / 1000.0;
    while (timing_->frame_time_s(next_frame_) <= t_end) {
      capture(ctx, timing_->frame_time_s(next_frame_));
      ++next_frame_;
    }
    media_.step(ctx, scorer_.first_detection_s());
  }

  void finish(FlightContext &ctx) override {
    lcm_unsubscribe(ctx.bus.lcm().getUnderlyingLCM(), sub_);
    DetectionResult &r = ctx.result.detection;
    r.detector = cfg_.kind;
    r.frames_processed = scorer_.frames();
    r.objects_found = scorer_.objects_found();
    r.objects_total = static_cast<int>(ctx.room.objects.size());
    r.first_detection_s = scorer_.first_detection_s();
    r.false_positives = scorer_.false_positives();
    r.render_ms = render_ms_;
    if (ctx.stm32)
      report_stm32(ctx, r);
    media_.finish();
  }

  uint64_t published() const override { return gap8_ ? gap8_->published() : 0; }

 private:
  void make_gap8(FlightContext &ctx) {
    if (cfg_.model_path.empty())
      throw std::invalid_argument(
          "--detector cnn needs --model FILE.bin (tools/nn/import_tflite.py converts a "
          ".tflite)");
    Gap8NodeConfig g;
    g.model_path = cfg_.model_path;
    g.model_id = cfg_.model_id;
    g.threads = cfg_.threads;
    g.detector.camera_w = cfg_.rig.width;
    g.detector.camera_h = cfg_.rig.height;
    g.link_channel = ctx.link_tx;
    gap8_ = std::make_unique<Gap8Node>(ctx.bus.lcm(), g);
    timing_ = std::make_unique<Gap8Timing>(gap8_->timing().params());
  }

  void capture(FlightContext &ctx, double t_s) {
    const Truth &t = ctx.world.truth();
    if (!t.airborne)
      return;  // the deck's camera runs, but frames on the ground see nothing useful
    const auto t0 = Clock::now();
    DronePose pose;
    pose.x = static_cast<float>(t.x), pose.y = static_cast<float>(t.y);
    pose.z = static_cast<float>(t.z), pose.yaw_deg = static_cast<float>(t.yaw_deg);
    FrameMotion motion;
    motion.vx = static_cast<float>(t.vx), motion.vy = static_cast<float>(t.vy);
    motion.yaw_rate_dps = static_cast<float>(t.yaw_rate_dps);
    Frame frame;
    // The oracle needs only the ground truth, unless the frames are kept for pictures.
    if (gap8_ || media_.wants_images())
      renderer_.render(pose, motion, next_frame_, frame);
    else
      renderer_.render_truth(pose, frame.boxes);
    render_ms_ += ms_since(t0);
    const uint32_t capture_ms = static_cast<uint32_t>(std::lround(t_s * 1000.0));
    Pending p;
    p.t_s = t_s;
    p.index = next_frame_;
    p.truth = frame.boxes;
    const float speed = static_cast<float>(std::hypot(t.vx, t.vy));
    for (const GtBox &b : p.truth)
      p.blur_px.push_back(motion_blur_px(speed, motion.yaw_rate_dps, cfg_.rig.exposure_ms,
                                         renderer_.camera().fx(), b.distance_m));
    if (media_.wants_images())
      p.image = frame.image.clone();
    if (gap8_)
      send_frame(ctx, frame, capture_ms);
    else
      send_oracle(ctx, p, capture_ms);
    pending_[capture_ms] = std::move(p);
  }

  void send_frame(FlightContext &ctx, const Frame &frame, uint32_t capture_ms) {
    scout_lcm::camera_frame_t m;
    m.frame_id = static_cast<int64_t>(next_frame_);
    m.time_ms = static_cast<int32_t>(capture_ms);
    m.width = static_cast<int16_t>(frame.image.cols);
    m.height = static_cast<int16_t>(frame.image.rows);
    m.size = m.width * m.height;
    m.data.assign(frame.image.data, frame.image.data + m.size);
    ctx.bus.publish(kChanFrame, m, int64_t(capture_ms) * 1000);
  }

  void send_oracle(FlightContext &ctx, const Pending &p, uint32_t capture_ms) {
    float blur = 0;
    for (float b : p.blur_px)
      blur = std::max(blur, b);
    const std::vector<Detection> det = oracle_->detect(p.truth, blur, p.index);
    scout_lcm::link_bytes_t m;
    m.data = oracle_link_bytes(det, static_cast<uint32_t>(p.index), capture_ms);
    ++oracle_frames_;
    if (capture_ms >= next_status_ms_) {  // a heartbeat after the detections, one a second
      const double sent_s = p.t_s + timing_->latency_s(0);  // inference done, GAP8 clock
      const std::vector<uint8_t> st =
          oracle_status_bytes(static_cast<uint32_t>(std::lround(sent_s * 1000.0)), oracle_frames_,
                              cfg_.model_id, 1.0 / timing_->period_s());
      m.data.insert(m.data.end(), st.begin(), st.end());
      next_status_ms_ = capture_ms + 1000;
    }
    m.size = static_cast<int32_t>(m.data.size());
    m.time_ms = static_cast<int32_t>(std::lround((p.t_s + timing_->latency_s(m.size)) * 1000.0));
    ctx.bus.publish(ctx.link_tx, m, int64_t(m.time_ms) * 1000);
  }

  // Every link chunk also reaches this node: it decodes what crossed the link (as the STM32
  // does) and scores the detections against the frame they came from.
  void on_link(const void *data, int size) {
    scout_lcm::link_bytes_t m;
    if (m.decode(data, 0, size) < 0 || static_cast<size_t>(m.size) != m.data.size())
      return;
    for (uint8_t byte : m.data) {
      link_packet_t pkt;
      if (link_decoder_feed(&dec_, byte, &pkt) != SCOUT_OK)
        continue;
      link_detections_t det;
      if (link_detections_decode(&pkt, &det) == SCOUT_OK)
        score(det);
    }
  }

  void score(const link_detections_t &msg) {
    auto it = pending_.find(msg.timestamp_ms);
    if (it == pending_.end())
      return;  // not a frame of this flight (a corrupted timestamp)
    Pending &p = it->second;
    const std::vector<Detection> det = detections_from_link(msg);
    const std::vector<char> matched = scorer_.add_frame(p.t_s, p.truth, det);
    samples_.add(p.truth, p.blur_px, matched);
    media_.frame(p.index, p.image, p.truth, det);
    pending_.erase(it);
  }

  void report_stm32(FlightContext &ctx, DetectionResult &r) const {
    const Stm32LinkStats s = ctx.stm32->link_stats();
    r.link_frames_ok = s.frames_ok;
    r.link_frames_dropped = s.bad_checksum + s.bad_length + s.bad_header + s.decode_errors +
                            static_cast<uint32_t>(s.bad_chunks);
    for (const target_map_target_t &t : ctx.stm32->targets()) {
      TargetReport tr;
      tr.cls = detection_class_name(t.class_id);
      tr.x = t.x, tr.y = t.y;
      tr.sightings = static_cast<int>(t.sightings);
      for (const RoomObject &o : ctx.room.objects) {
        if (o.cls != tr.cls)
          continue;
        const double e = std::hypot(o.pos.x - tr.x, o.pos.y - tr.y);
        if (tr.error_m < 0 || e < tr.error_m)
          tr.error_m = e;
      }
      r.targets.push_back(tr);
    }
  }

  const DetectorConfig &cfg_;
  FrameRenderer renderer_;
  DetectionScorer scorer_;
  FlightMedia media_;
  DetectorSamples samples_;
  std::unique_ptr<Gap8Node> gap8_;
  std::unique_ptr<Gap8Timing> timing_;
  std::unique_ptr<OracleDetector> oracle_;
  link_decoder_t dec_{};
  lcm_subscription_t *sub_ = nullptr;
  std::map<uint32_t, Pending> pending_;
  uint64_t next_frame_ = 0;
  uint32_t oracle_frames_ = 0, next_status_ms_ = 0;
  double render_ms_ = 0;
};

}  // namespace

std::unique_ptr<FlightNode> make_detector_node(FlightContext &ctx) {
  if (ctx.cfg.detector.kind == "none")
    return nullptr;
  if (ctx.cfg.detector.kind != "oracle" && ctx.cfg.detector.kind != "cnn")
    throw std::invalid_argument("unknown detector \"" + ctx.cfg.detector.kind +
                                "\" (none, oracle, cnn)");
  return std::make_unique<DetectorNode>(ctx);
}

}  // namespace sim
