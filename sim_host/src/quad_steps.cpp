#include "sim/quad_steps.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "sim/room.hpp"

namespace sim {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

const Room &empty_room() {
  static const Room room = room_parse(
      "{\"name\": \"steps\", \"bounds\": [[0, 0], [20, 20]], \"cell\": 0.5, \"ceiling_m\": 2.0, "
      "\"walls\": [[[0, 0], [20, 0], [20, 20], [0, 20], [0, 0]]], \"obstacles\": [], "
      "\"start\": {\"pos\": [10, 10], \"yaw_deg\": 0}}",
      "steps");
  return room;
}

// One seed's response: hover 1 s at 0.5 m, then the step.
std::vector<double> one_response(const StepSpec &spec, uint64_t seed, size_t n) {
  DroneParams dp;
  dp.model = spec.model;
  World w(empty_room(), dp, seed);
  w.place({10, 10}, 0, 0.5);
  Command c;
  c.z_m = 0.5;
  c.motors_on = true;
  for (int i = 0; i < static_cast<int>(std::lround(1.0 / spec.dt_s)); ++i)
    w.step(c, spec.dt_s);
  (spec.yaw ? c.yaw_rate_dps : c.vx) = spec.target;
  std::vector<double> v(n);
  for (size_t k = 0; k < n; ++k) {
    w.step(c, spec.dt_s);
    const Truth &t = w.truth();
    const double yaw = t.yaw_deg * kDeg;
    v[k] = spec.yaw ? t.yaw_rate_dps : t.vx * std::cos(yaw) + t.vy * std::sin(yaw);
  }
  return v;
}

void measure(const StepSpec &spec, StepResult &r) {
  const double tgt = spec.target;
  double t10 = -1, t90 = -1, peak = 0;
  size_t last_out = r.value.size();
  for (size_t k = 0; k < r.value.size(); ++k) {
    const double v = r.value[k];
    if (t10 < 0 && v >= 0.1 * tgt)
      t10 = r.t_s[k];
    if (t90 < 0 && v >= 0.9 * tgt)
      t90 = r.t_s[k];
    peak = std::max(peak, v);
    if (std::fabs(v - tgt) > spec.settle_band * std::fabs(tgt))
      last_out = k;
  }
  r.rise_s = t10 >= 0 && t90 >= 0 ? t90 - t10 : -1;
  r.overshoot = std::max(0.0, peak / tgt - 1.0);
  if (last_out == r.value.size())
    r.settling_s = 0.0;
  else if (last_out + 1 < r.value.size())
    r.settling_s = r.t_s[last_out + 1];
  const size_t tail = std::min(r.value.size(), static_cast<size_t>(0.5 / spec.dt_s));
  double sum = 0;
  for (size_t k = r.value.size() - tail; k < r.value.size(); ++k)
    sum += r.value[k];
  r.final_value = tail ? sum / static_cast<double>(tail) : 0.0;
}

}  // namespace

StepResult step_response(const StepSpec &spec) {
  const size_t n = static_cast<size_t>(std::lround(spec.duration_s / spec.dt_s));
  const int seeds = spec.model == DroneModel::kFirstOrder ? 1 : std::max(1, spec.seeds);
  StepResult r;
  r.value.assign(n, 0.0);
  r.t_s.resize(n);
  for (size_t k = 0; k < n; ++k)
    r.t_s[k] = static_cast<double>(k + 1) * spec.dt_s;
  for (int s = 1; s <= seeds; ++s) {
    const std::vector<double> v = one_response(spec, static_cast<uint64_t>(s), n);
    for (size_t k = 0; k < n; ++k)
      r.value[k] += v[k] / seeds;
  }
  measure(spec, r);
  return r;
}

namespace {

constexpr int kW = 520, kH = 340, kMargin = 48;

void draw_curve(cv::Mat &img, const cv::Rect &box, const StepResult &r, double t_max, double y_max,
                const cv::Scalar &colour) {
  std::vector<cv::Point> pts;
  for (size_t k = 0; k < r.t_s.size(); ++k) {
    const int x = box.x + static_cast<int>(r.t_s[k] / t_max * box.width);
    const int y = box.y + box.height - static_cast<int>(r.value[k] / y_max * box.height);
    pts.emplace_back(x, std::clamp(y, box.y, box.y + box.height));
  }
  cv::polylines(img, pts, false, colour, 2, cv::LINE_AA);
}

void text(cv::Mat &img, const std::string &s, cv::Point at, double scale = 0.45) {
  cv::putText(img, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
}

void draw_panel(cv::Mat &img, int col, int row, const StepPanel &p) {
  const cv::Rect box(col * kW + kMargin, row * kH + 30, kW - kMargin - 16, kH - 30 - 40);
  const double t_max = p.crazyflie.t_s.empty() ? 1.0 : p.crazyflie.t_s.back();
  const double y_max = 1.4 * p.target;
  cv::rectangle(img, box, cv::Scalar(0, 0, 0), 1);
  for (int i = 1; i < 4; ++i) {
    const int x = box.x + box.width * i / 4;
    cv::line(img, {x, box.y}, {x, box.y + box.height}, cv::Scalar(220, 220, 220), 1);
  }
  const int yt = box.y + box.height - static_cast<int>(p.target / y_max * box.height);
  cv::line(img, {box.x, yt}, {box.x + box.width, yt}, cv::Scalar(0, 0, 200), 1);
  draw_curve(img, box, p.first_order, t_max, y_max, cv::Scalar(150, 150, 150));
  draw_curve(img, box, p.crazyflie, t_max, y_max, cv::Scalar(200, 90, 0));
  text(img, p.title, {box.x, box.y - 10}, 0.55);
  char buf[160];
  for (int i = 0; i <= 4; ++i) {
    std::snprintf(buf, sizeof buf, "%.2g", t_max * i / 4);
    text(img, buf, {box.x + box.width * i / 4 - 8, box.y + box.height + 16});
  }
  std::snprintf(buf, sizeof buf, "%.3g", p.target);
  text(img, buf, {box.x - 44, yt + 4});
  std::snprintf(buf, sizeof buf, "crazyflie: rise %.2f s, overshoot %.0f %%, settle %.2f s",
                p.crazyflie.rise_s, 100 * p.crazyflie.overshoot, p.crazyflie.settling_s);
  text(img, buf, {box.x + 6, box.y + box.height - 26}, 0.4);
  std::snprintf(buf, sizeof buf, "first-order: rise %.2f s, overshoot %.0f %%, settle %.2f s",
                p.first_order.rise_s, 100 * p.first_order.overshoot, p.first_order.settling_s);
  text(img, buf, {box.x + 6, box.y + box.height - 8}, 0.4);
}

}  // namespace

void step_plot(const std::vector<StepPanel> &panels, const std::string &path) {
  const int cols = 2, rows = static_cast<int>((panels.size() + 1) / 2);
  cv::Mat img(rows * kH + 24, cols * kW, CV_8UC3, cv::Scalar(255, 255, 255));
  for (size_t i = 0; i < panels.size(); ++i)
    draw_panel(img, static_cast<int>(i % 2), static_cast<int>(i / 2), panels[i]);
  text(img,
       "time after the step, s   (blue: crazyflie model, mean of 10 seeds; grey: first-order; "
       "red: setpoint)",
       {12, rows * kH + 16}, 0.42);
  if (!cv::imwrite(path, img))
    throw std::runtime_error("cannot write " + path);
}

}  // namespace sim
