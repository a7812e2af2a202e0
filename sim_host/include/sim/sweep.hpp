/// @file sweep.hpp
/// The paper's exploration study (Sec. IV-B): policies x speeds x runs flights on worker threads,
/// run r of every configuration using seed base + r, aggregated into sweep.csv, sweep.md (beside
/// the paper's numbers), a Fig. 4 coverage chart and Fig. 6 mean-occupancy heatmaps.
#pragma once

#include <string>
#include <vector>

#include "sim/flight.hpp"
#include "sim/room.hpp"

namespace sim {

/// One detector model of a closed-loop sweep (scout-sim sweep --detector cnn --models ...).
struct SweepModel {
  std::string path;  ///< scout model file
  int id = 0;        ///< link model id (0 SSD 1.0, 1 0.75, 2 0.5): timing, the paper's row
};

struct SweepConfig {
  std::vector<std::string> policies = flight_policies();
  std::vector<double> speeds = {0.1, 0.5, 1.0};
  int runs = 5;
  int jobs = 2;
  uint32_t seed = 1;     ///< run r uses seed + r
  bool progress = true;  ///< progress bar on stderr
  bool record = false;   ///< keep every flight's trajectory (the soak checks each step)
  FlightConfig flight;   ///< template (policy, speed, seed are overwritten)
  /// Closed loop with several models: every configuration is flown with each (empty: the
  /// template's detector alone).
  std::vector<SweepModel> models;
};

struct SweepRun {
  std::string policy;
  double speed;
  uint32_t seed;
  FlightResult result;  ///< trajectory not recorded
  int model = -1;       ///< index into SweepConfig::models, -1 = the template's detector
};

struct SweepResult {
  std::vector<SweepRun> runs;
  double wall_time_s = 0;
};

/// The paper's mean coverage for a policy and speed (fraction), < 0 when it gives none.
double sweep_paper_coverage(const std::string &policy, double speed);

/// Runs every flight. Throws what flight_run throws.
SweepResult sweep_run(const Room &room, const SweepConfig &cfg);
/// The paper's detection rate (Table III, fraction) of a link model id (0 = SSD 1.0x,
/// 1 = 0.75x), policy and speed; < 0 where it gives none.
double sweep_paper_detection(int model_id, const std::string &policy, double speed);

/// Closed-loop sweeps: writes detection.csv, detection.md (Table III beside the paper's) and
/// detection_<model>.png into dir. Does nothing when the detector is none.
void sweep_write_detection(const std::string &dir, const Room &room, const SweepConfig &cfg,
                           const SweepResult &res);

/// Writes sweep.csv, sweep.md, coverage.png, heatmap_<policy>_<speed>.png and
/// heatmaps_<speed>.png (the policies side by side) into dir.
void sweep_write(const std::string &dir, const Room &room, const SweepConfig &cfg,
                 const SweepResult &res);

}  // namespace sim
