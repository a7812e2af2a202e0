#include "sim/flight_media.hpp"

#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "sim/render.hpp"
#include "sim/stm32_node.hpp"

namespace sim {
namespace {

const cv::Scalar kTruth(80, 220, 80);
const cv::Scalar kDet(60, 60, 255);

cv::Rect rect_of(const std::array<float, 4> &b) {
  return cv::Rect(cvRound(b[0]), cvRound(b[1]), std::max(1, cvRound(b[2])),
                  std::max(1, cvRound(b[3])));
}

void label(cv::Mat &img, const std::string &s, cv::Point at, const cv::Scalar &colour) {
  cv::putText(img, s, at, cv::FONT_HERSHEY_SIMPLEX, 0.35, colour, 1, cv::LINE_AA);
}

std::vector<TargetReport> live_targets(const FlightContext &ctx) {
  std::vector<TargetReport> out;
  if (!ctx.stm32)
    return out;
  for (const target_map_target_t &t : ctx.stm32->targets()) {
    TargetReport r;
    r.x = t.x, r.y = t.y;
    out.push_back(r);
  }
  return out;
}

}  // namespace

cv::Mat draw_frame_boxes(const cv::Mat &gray, const std::vector<GtBox> &truth,
                         const std::vector<Detection> &det) {
  cv::Mat img;
  cv::cvtColor(gray, img, cv::COLOR_GRAY2BGR);
  for (const GtBox &g : truth) {
    cv::rectangle(img, rect_of(g.bbox), kTruth, 1);
    char s[32];
    std::snprintf(s, sizeof s, "%s %.0f%%", g.cls == "bottle" ? "B" : "C", 100.0 * g.visible);
    label(img, s, {cvRound(g.bbox[0]), cvRound(g.bbox[1] + g.bbox[3]) + 10}, kTruth);
  }
  for (const Detection &d : det) {
    const cv::Rect r = rect_of(d.bbox);
    cv::rectangle(img, r, kDet, 1);
    char s[32];
    std::snprintf(s, sizeof s, "%s %.2f", d.class_id == 1 ? "bottle" : "can", d.score);
    label(img, s, {r.x, std::max(8, r.y - 2)}, kDet);
  }
  return img;
}

FlightMedia::FlightMedia(const Room &room, const DetectorConfig &cfg)
    : room_(room),
      fov_deg_(cfg.rig.hfov_deg),
      frames_dir_(cfg.frames_dir),
      video_path_(cfg.video_path) {
  if (!frames_dir_.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(frames_dir_, ec);
    if (ec || !std::filesystem::is_directory(frames_dir_))
      throw std::runtime_error("cannot create the frames folder " + frames_dir_);
  }
  camera_view_ = cv::Mat(cfg.rig.height, cfg.rig.width, CV_8UC3, cv::Scalar(0, 0, 0));
  if (!video_path_.empty()) {
    const cv::Mat top =
        render_top_view(room_, {}, 0, TrajRow{}, fov_deg_, {}, {}, camera_view_.rows * 2);
    const cv::Size size(top.cols + camera_view_.cols * 2, camera_view_.rows * 2);
    video_ = std::make_unique<cv::VideoWriter>();
    if (!video_->open(video_path_, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), kVideoFps, size))
      throw std::runtime_error("cannot write the video " + video_path_ +
                               " (OpenCV has no MPEG-4 encoder for it?)");
  }
}

FlightMedia::~FlightMedia() = default;

void FlightMedia::frame(uint64_t index, const cv::Mat &image, const std::vector<GtBox> &truth,
                        const std::vector<Detection> &det) {
  if (image.empty())
    return;
  camera_view_ = draw_frame_boxes(image, truth, det);
  if (frames_dir_.empty())
    return;
  char name[32];
  std::snprintf(name, sizeof name, "/frame_%05llu.png", static_cast<unsigned long long>(index));
  const std::string path = frames_dir_ + name;
  bool ok = false;
  try {
    ok = cv::imwrite(path, camera_view_);
  } catch (const cv::Exception &) {
    ok = false;
  }
  if (!ok)
    throw std::runtime_error("cannot write " + path);
}

void FlightMedia::step(const FlightContext &ctx, const std::vector<double> &found) {
  const int64_t now_ms = ctx.t_ms + ctx.period_ms;
  if (!video_ || now_ms < next_video_ms_ || ctx.result.trajectory.empty())
    return;
  next_video_ms_ += 1000 / kVideoFps;
  const auto &traj = ctx.result.trajectory;
  const cv::Mat top = render_top_view(room_, traj, traj.size(), traj.back(), fov_deg_, found,
                                      live_targets(ctx), camera_view_.rows * 2);
  cv::Mat cam, out;
  cv::resize(camera_view_, cam, cv::Size(camera_view_.cols * 2, camera_view_.rows * 2), 0, 0,
             cv::INTER_NEAREST);
  cv::hconcat(top, cam, out);
  video_->write(out);
}

void FlightMedia::finish() {
  if (video_)
    video_->release();
}

DetectorSamples::DetectorSamples(const std::string &path) : on_(!path.empty()) {
  if (!on_)
    return;
  out_.open(path);
  if (!out_)
    throw std::runtime_error("cannot write " + path);
  out_ << "class,height_px,distance_m,blur_px,visible,detected\n";
}

void DetectorSamples::add(const std::vector<GtBox> &truth, const std::vector<float> &blur_px,
                          const std::vector<char> &matched) {
  if (!on_)
    return;
  char line[160];
  for (size_t i = 0; i < truth.size(); ++i) {
    const GtBox &g = truth[i];
    std::snprintf(line, sizeof line, "%s,%.2f,%.3f,%.2f,%.3f,%d\n", g.cls.c_str(), g.bbox[3],
                  g.distance_m, blur_px[i], g.visible, matched[i] ? 1 : 0);
    out_ << line;
  }
}

}  // namespace sim
