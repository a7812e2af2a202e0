#include "sim/render.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace sim {
namespace {

constexpr int kMargin = 40;
constexpr double kPi = 3.14159265358979323846;
constexpr int kTop = 36;
const cv::Scalar kWall(255, 255, 255);
const cv::Scalar kText(230, 230, 230);
const cv::Scalar kBg(40, 40, 40);

struct Plot {
  const Room &room;
  double scale;  // px per m
  cv::Point px(Vec2 p) const {
    return {kMargin + static_cast<int>(std::lround((p.x - room.lo.x) * scale)),
            kTop + static_cast<int>(std::lround((room.hi.y - p.y) * scale))};
  }
};

double scale_for(const Room &room) {
  const double w = room.hi.x - room.lo.x, h = room.hi.y - room.lo.y;
  return std::clamp(560.0 / std::max(w, h), 20.0, 200.0);
}

// A perceptual "inferno"-like ramp from dark purple to pale yellow (t in [0, 1]), as BGR.
cv::Scalar ramp(double t) {
  static const double k[6][3] = {{20, 11, 52},  {85, 15, 109},  {158, 41, 98},
                                 {221, 81, 58}, {250, 150, 20}, {252, 255, 164}};
  t = std::clamp(t, 0.0, 1.0) * 5.0;
  const int i = std::min(4, static_cast<int>(t));
  const double f = t - i;
  const double r = k[i][0] + f * (k[i + 1][0] - k[i][0]);
  const double g = k[i][1] + f * (k[i + 1][1] - k[i][1]);
  const double b = k[i][2] + f * (k[i + 1][2] - k[i][2]);
  return cv::Scalar(b, g, r);
}

void draw_room(cv::Mat &img, const Plot &f, bool objects,
               const std::vector<double> *seen = nullptr) {
  for (const auto &line : f.room.walls)
    for (size_t i = 1; i < line.size(); ++i)
      cv::line(img, f.px(line[i - 1]), f.px(line[i]), kWall, 3, cv::LINE_AA);
  for (const auto &o : f.room.obstacles) {
    if (o.kind == Obstacle::Kind::kCircle) {
      cv::circle(img, f.px(o.center), static_cast<int>(std::lround(o.radius * f.scale)),
                 cv::Scalar(150, 150, 150), cv::FILLED, cv::LINE_AA);
      cv::circle(img, f.px(o.center), static_cast<int>(std::lround(o.radius * f.scale)), kWall, 2,
                 cv::LINE_AA);
    } else {
      std::vector<cv::Point> pts;
      for (const Vec2 &c : o.corners())
        pts.push_back(f.px(c));
      cv::fillConvexPoly(img, pts, cv::Scalar(150, 150, 150), cv::LINE_AA);
      cv::polylines(img, pts, true, kWall, 2, cv::LINE_AA);
    }
  }
  if (!objects)
    return;
  for (size_t i = 0; i < f.room.objects.size(); ++i) {
    const auto &o = f.room.objects[i];
    const cv::Point c = f.px(o.pos);
    const int w = seen && i < seen->size() && (*seen)[i] >= 0 ? cv::FILLED : 2;
    if (o.cls == "bottle")
      cv::rectangle(img, c - cv::Point(4, 9), c + cv::Point(4, 9), cv::Scalar(80, 200, 80), w);
    else
      cv::circle(img, c, 7, cv::Scalar(60, 180, 230), w, cv::LINE_AA);
  }
}

void save(const cv::Mat &img, const std::string &path) {
  bool ok = false;
  try {
    ok = cv::imwrite(path, img, {cv::IMWRITE_PNG_COMPRESSION, 6});
  } catch (const cv::Exception &) {
    ok = false;
  }
  if (!ok)
    throw std::runtime_error("cannot write " + path);
}

void text(cv::Mat &img, const std::string &s, cv::Point at, double size = 0.5,
          const cv::Scalar &colour = kText) {
  cv::putText(img, s, at, cv::FONT_HERSHEY_SIMPLEX, size, colour, 1, cv::LINE_AA);
}

}  // namespace

void render_heatmap(const Room &room, const std::vector<double> &occupancy,
                    const std::string &title, const std::string &path) {
  const Plot f{room, scale_for(room)};
  const int w = kMargin * 2 + static_cast<int>(std::lround((room.hi.x - room.lo.x) * f.scale)) + 70;
  const int h = kTop + kMargin + static_cast<int>(std::lround((room.hi.y - room.lo.y) * f.scale));
  cv::Mat img(h, w, CV_8UC3, kBg);
  for (int iy = 0; iy < room.ny; ++iy)
    for (int ix = 0; ix < room.nx; ++ix) {
      const size_t c = static_cast<size_t>(iy) * room.nx + ix;
      const Vec2 lo{room.lo.x + ix * room.cell, room.lo.y + iy * room.cell};
      const Vec2 hi{lo.x + room.cell, lo.y + room.cell};
      cv::Scalar colour;
      if (!room.valid[c])
        colour = cv::Scalar(90, 90, 90);  // not part of the room
      else if (occupancy[c] <= 0)
        colour = cv::Scalar(0, 0, 0);  // never visited
      else
        colour = ramp(occupancy[c] / kHeatmapMaxS);
      cv::rectangle(img, f.px(lo), f.px(hi), colour, cv::FILLED);
      cv::rectangle(img, f.px(lo), f.px(hi), cv::Scalar(60, 60, 60), 1);
    }
  draw_room(img, f, false);
  // Colour scale.
  const int x0 = w - 70 + 10, y0 = kTop, y1 = h - kMargin;
  for (int y = y0; y < y1; ++y)
    cv::line(img, {x0, y}, {x0 + 16, y}, ramp(1.0 - double(y - y0) / (y1 - y0 - 1)));
  for (int s = 0; s <= 18; s += 6) {
    const int y = y1 - 1 - static_cast<int>(std::lround((y1 - y0 - 1) * s / kHeatmapMaxS));
    text(img, std::to_string(s) + " s", {x0 + 20, y + 5}, 0.4);
  }
  text(img, title, {kMargin, 24});
  save(img, path);
}

void render_trajectory(const Room &room, const std::vector<TrajRow> &traj,
                       const std::vector<double> &first_seen, const std::string &title,
                       const std::string &path) {
  const Plot f{room, scale_for(room)};
  const int w = kMargin * 2 + static_cast<int>(std::lround((room.hi.x - room.lo.x) * f.scale));
  const int h = kTop + kMargin + static_cast<int>(std::lround((room.hi.y - room.lo.y) * f.scale));
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(20, 20, 20));
  for (int iy = 0; iy < room.ny; ++iy)
    for (int ix = 0; ix < room.nx; ++ix) {
      if (room.valid[static_cast<size_t>(iy) * room.nx + ix])
        continue;
      const Vec2 lo{room.lo.x + ix * room.cell, room.lo.y + iy * room.cell};
      cv::rectangle(img, f.px(lo), f.px({lo.x + room.cell, lo.y + room.cell}),
                    cv::Scalar(70, 70, 70), cv::FILLED);
    }
  draw_room(img, f, true, &first_seen);
  const double t_end = traj.empty() ? 1.0 : std::max(1e-3, traj.back().t);
  for (size_t i = 1; i < traj.size(); ++i) {
    if (traj[i].z < 0.1 && traj[i - 1].z < 0.1)
      continue;
    cv::line(img, f.px({traj[i - 1].x, traj[i - 1].y}), f.px({traj[i].x, traj[i].y}),
             ramp(0.15 + 0.85 * traj[i].t / t_end), 1, cv::LINE_AA);
  }
  const cv::Point s = f.px(room.start);
  cv::drawMarker(img, s, cv::Scalar(255, 255, 0), cv::MARKER_TRIANGLE_UP, 14, 2);
  text(img, title, {kMargin, 24});
  save(img, path);
}

cv::Mat render_top_view(const Room &room, const std::vector<TrajRow> &traj, size_t rows,
                        const TrajRow &now, double fov_deg, const std::vector<double> &found,
                        const std::vector<TargetReport> &targets, int height) {
  const Plot f{room, scale_for(room)};
  const int w = kMargin * 2 + static_cast<int>(std::lround((room.hi.x - room.lo.x) * f.scale));
  const int h = kTop + kMargin + static_cast<int>(std::lround((room.hi.y - room.lo.y) * f.scale));
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(20, 20, 20));
  draw_room(img, f, true, &found);
  rows = std::min(rows, traj.size());
  for (size_t i = 1; i < rows; ++i)
    cv::line(img, f.px({traj[i - 1].x, traj[i - 1].y}), f.px({traj[i].x, traj[i].y}),
             cv::Scalar(200, 140, 60), 1, cv::LINE_AA);
  const double yaw = now.yaw * kPi / 180.0, half = fov_deg * kPi / 360.0, reach = 1.5;
  const cv::Point c = f.px({now.x, now.y});
  for (double a : {yaw - half, yaw + half})
    cv::line(img, c, f.px({now.x + reach * std::cos(a), now.y + reach * std::sin(a)}),
             cv::Scalar(120, 120, 120), 1, cv::LINE_AA);
  cv::circle(img, c, 6, cv::Scalar(255, 255, 0), cv::FILLED, cv::LINE_AA);
  for (const TargetReport &t : targets)
    cv::drawMarker(img, f.px({t.x, t.y}), cv::Scalar(60, 60, 255), cv::MARKER_CROSS, 14, 2);
  char title[64];
  std::snprintf(title, sizeof title, "t = %.1f s", now.t);
  text(img, title, {kMargin, 24});
  cv::Mat out;
  cv::resize(img, out, cv::Size(std::max(1, w * height / h), height), 0, 0, cv::INTER_AREA);
  return out;
}

void render_side_by_side(const std::vector<std::string> &inputs, const std::string &path) {
  std::vector<cv::Mat> parts;
  for (const auto &in : inputs) {
    cv::Mat m = cv::imread(in, cv::IMREAD_COLOR);
    if (m.empty())
      throw std::runtime_error("cannot read " + in);
    if (!parts.empty() && m.rows != parts.front().rows)
      throw std::runtime_error(in + ": height differs from " + inputs.front());
    parts.push_back(m);
  }
  if (parts.empty())
    return;
  cv::Mat out;
  cv::hconcat(parts, out);
  save(out, path);
}

void render_coverage_bars(const std::vector<CoverageBar> &bars, const std::string &title,
                          const std::string &path) {
  std::vector<std::string> policies;
  std::vector<double> speeds;
  for (const auto &b : bars) {
    if (std::find(policies.begin(), policies.end(), b.policy) == policies.end())
      policies.push_back(b.policy);
    if (std::find(speeds.begin(), speeds.end(), b.speed) == speeds.end())
      speeds.push_back(b.speed);
  }
  const int bw = 34, gap = 40, left = 60, bottom = 70, top = 50, ph = 360;
  const int group = static_cast<int>(speeds.size()) * bw;
  const int w = left + static_cast<int>(policies.size()) * (group + gap) + 150;
  const int h = top + ph + bottom;
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Scalar ink(30, 30, 30);
  auto ypx = [&](double frac) { return top + ph - static_cast<int>(std::lround(frac * ph)); };
  for (int p = 0; p <= 100; p += 20) {
    cv::line(img, {left, ypx(p / 100.0)}, {w - 150, ypx(p / 100.0)}, cv::Scalar(220, 220, 220), 1);
    text(img, std::to_string(p) + "%", {8, ypx(p / 100.0) + 5}, 0.45, ink);
  }
  static const cv::Scalar kSpeedColour[] = {cv::Scalar(232, 191, 140), cv::Scalar(200, 120, 40),
                                            cv::Scalar(120, 50, 10), cv::Scalar(60, 160, 60)};
  for (const auto &b : bars) {
    const int pi =
        static_cast<int>(std::find(policies.begin(), policies.end(), b.policy) - policies.begin());
    const int si =
        static_cast<int>(std::find(speeds.begin(), speeds.end(), b.speed) - speeds.begin());
    const int x = left + gap / 2 + pi * (group + gap) + si * bw;
    cv::rectangle(img, {x + 2, ypx(b.mean)}, {x + bw - 2, ypx(0)}, kSpeedColour[si % 4],
                  cv::FILLED);
    const int xc = x + bw / 2;
    cv::line(img, {xc, ypx(b.lo)}, {xc, ypx(b.hi)}, ink, 1);
    cv::line(img, {xc - 5, ypx(b.lo)}, {xc + 5, ypx(b.lo)}, ink, 1);
    cv::line(img, {xc - 5, ypx(b.hi)}, {xc + 5, ypx(b.hi)}, ink, 1);
    if (b.paper >= 0)
      cv::drawMarker(img, {xc, ypx(b.paper)}, cv::Scalar(0, 0, 220), cv::MARKER_DIAMOND, 12, 2);
  }
  for (size_t pi = 0; pi < policies.size(); ++pi)
    text(img, policies[pi], {left + gap / 2 + static_cast<int>(pi) * (group + gap), top + ph + 22},
         0.55, ink);
  int ly = top + 10;
  for (size_t si = 0; si < speeds.size(); ++si, ly += 22) {
    cv::rectangle(img, {w - 140, ly - 10}, {w - 126, ly + 4}, kSpeedColour[si % 4], cv::FILLED);
    char s[32];
    std::snprintf(s, sizeof s, "%.1f m/s", speeds[si]);
    text(img, s, {w - 118, ly + 3}, 0.45, ink);
  }
  cv::drawMarker(img, {w - 133, ly - 3}, cv::Scalar(0, 0, 220), cv::MARKER_DIAMOND, 12, 2);
  text(img, "paper", {w - 118, ly + 3}, 0.45, ink);
  text(img, "min-max over runs", {w - 140, ly + 25}, 0.38, ink);
  text(img, title, {left, 30}, 0.6, ink);
  save(img, path);
}

}  // namespace sim
