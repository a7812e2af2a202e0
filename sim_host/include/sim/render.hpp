/// @file render.hpp
/// Pictures of a flight or a sweep (PNG through OpenCV): the paper's Fig. 6 occupancy heatmap
/// (seconds per cell on a 0..18 s scale, black = never visited, walls and obstacles drawn), the
/// trajectory plot and the Fig. 4 coverage bar chart.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "sim/flight.hpp"
#include "sim/room.hpp"

namespace sim {

/// Upper end of the heatmap colour scale, s (the paper's Fig. 6).
constexpr double kHeatmapMaxS = 18.0;

/// Writes the occupancy heatmap; `title` goes above it. Throws std::runtime_error on I/O failure.
void render_heatmap(const Room &room, const std::vector<double> &occupancy,
                    const std::string &title, const std::string &path);
/// Writes the ground-truth path over the room (colour = time), objects and start marked;
/// objects with first_seen[i] >= 0 (in the camera's view at some frame) are drawn filled.
void render_trajectory(const Room &room, const std::vector<TrajRow> &traj,
                       const std::vector<double> &first_seen, const std::string &title,
                       const std::string &path);

/// Top view of a flight in progress (the video's left half): the room, the path flown so far
/// (traj[0..rows)), the drone and its camera's field of view at `now`, the room's objects
/// (filled once found, found[i] >= 0) and the STM32's targets (crosses). `height` in pixels.
cv::Mat render_top_view(const Room &room, const std::vector<TrajRow> &traj, size_t rows,
                        const TrajRow &now, double fov_deg, const std::vector<double> &found,
                        const std::vector<TargetReport> &targets, int height);

/// Writes the PNG files `inputs` side by side (same height) into `path` (Fig. 6 as one picture).
void render_side_by_side(const std::vector<std::string> &inputs, const std::string &path);

/// One bar of the coverage chart.
struct CoverageBar {
  std::string policy;
  double speed;
  double mean, lo, hi;  ///< coverage fractions (mean, min, max over the runs)
  double paper;         ///< the paper's mean, < 0 when the paper gives no value
};
/// Writes the Fig. 4 style grouped bar chart (groups = policies, bars = speeds).
void render_coverage_bars(const std::vector<CoverageBar> &bars, const std::string &title,
                          const std::string &path);

}  // namespace sim
