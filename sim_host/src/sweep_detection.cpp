// Closed-loop sweep outputs: the paper's Table III (detection rate per model, speed and policy)
// beside ours, per-run detection figures, and one bar chart per model.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "sim/render.hpp"
#include "sim/sweep.hpp"

namespace sim {
namespace {

std::string speed_tag(double s) {
  char b[16];
  std::snprintf(b, sizeof b, "%.1f", s);
  return b;
}

// One configuration's detection figures over its runs.
struct DetStats {
  double mean = 0, lo = 1, hi = 0;  // detection rate
  double first_s = 0;               // mean time of the first detection (runs that found one)
  double fp = 0, target_err = 0;    // mean false positives, mean confirmed-target error
  int n = 0, n_first = 0, n_err = 0;
};

double mean_target_error(const DetectionResult &d, int *count) {
  double e = 0;
  int n = 0;
  for (const TargetReport &t : d.targets)
    if (t.sightings >= 3 && t.error_m >= 0) {
      e += t.error_m;
      ++n;
    }
  *count = n;
  return n ? e / n : 0.0;
}

void add_run(DetStats &s, const DetectionResult &d) {
  const double rate = d.objects_total ? double(d.objects_found) / d.objects_total : 0.0;
  s.mean += rate;
  s.lo = std::min(s.lo, rate);
  s.hi = std::max(s.hi, rate);
  s.fp += d.false_positives;
  double first = -1;
  for (double t : d.first_detection_s)
    if (t >= 0 && (first < 0 || t < first))
      first = t;
  if (first >= 0) {
    s.first_s += first;
    ++s.n_first;
  }
  int ne = 0;
  const double e = mean_target_error(d, &ne);
  if (ne) {
    s.target_err += e;
    ++s.n_err;
  }
  ++s.n;
}

DetStats det_stats(const SweepResult &res, int model, const std::string &policy, double speed) {
  DetStats s;
  for (const SweepRun &r : res.runs)
    if (r.model == model && r.policy == policy && r.speed == speed)
      add_run(s, r.result.detection);
  if (s.n) {
    s.mean /= s.n;
    s.fp /= s.n;
  }
  if (s.n_first)
    s.first_s /= s.n_first;
  if (s.n_err)
    s.target_err /= s.n_err;
  return s;
}

bool paper_room(const Room &room) {
  return room.name == "paper" && room.cells_total == 143;
}

// Model indices of the sweep (-1 alone when it flies the template's detector).
std::vector<int> model_indices(const SweepConfig &cfg) {
  std::vector<int> m;
  for (size_t i = 0; i < cfg.models.size(); ++i)
    m.push_back(static_cast<int>(i));
  if (m.empty())
    m.push_back(-1);
  return m;
}

int model_id(const SweepConfig &cfg, int model) {
  return model >= 0 ? cfg.models[static_cast<size_t>(model)].id : cfg.flight.detector.model_id;
}

std::string model_label(const SweepConfig &cfg, int model) {
  if (cfg.flight.detector.kind == "oracle")
    return "oracle";
  static const char *widths[3] = {"SSD 1.0x", "SSD 0.75x", "SSD 0.5x"};
  const int id = model_id(cfg, model);
  const std::string path =
      model >= 0 ? cfg.models[static_cast<size_t>(model)].path : cfg.flight.detector.model_path;
  return std::string(id >= 0 && id < 3 ? widths[id] : "model") + " (" + path + ")";
}

void write_detection_csv(const std::string &path, const SweepConfig &cfg, const SweepResult &res) {
  std::ofstream csv(path);
  csv << "model,policy,speed_mps,seed,frames,objects_found,objects_total,detection_rate,"
         "false_positives,link_frames_ok,link_frames_dropped,targets_confirmed,target_error_m\n";
  for (const SweepRun &r : res.runs) {
    const DetectionResult &d = r.result.detection;
    int ne = 0;
    const double e = mean_target_error(d, &ne);
    char line[256];
    std::snprintf(line, sizeof line, "%s,%s,%.1f,%u,%d,%d,%d,%.4f,%d,%u,%u,%d,%.4f\n",
                  model_label(cfg, r.model).c_str(), r.policy.c_str(), r.speed, r.seed,
                  d.frames_processed, d.objects_found, d.objects_total,
                  d.objects_total ? double(d.objects_found) / d.objects_total : 0.0,
                  d.false_positives, d.link_frames_ok, d.link_frames_dropped, ne, e);
    csv << line;
  }
  if (!csv)
    throw std::runtime_error("cannot write " + path);
}

// Table III: one row per model and speed, per policy ours | the paper's.
void md_table3_rows(std::ostream &md, const Room &room, const SweepConfig &cfg,
                    const SweepResult &res, int model) {
  const int id = model_id(cfg, model);
  for (double s : cfg.speeds) {
    md << "| " << model_label(cfg, model) << " | " << speed_tag(s) << " |";
    for (const auto &p : cfg.policies) {
      const DetStats d = det_stats(res, model, p, s);
      const double paper = paper_room(room) && cfg.flight.detector.kind == "cnn"
                               ? sweep_paper_detection(id, p, s)
                               : -1.0;
      char cell[96];
      std::snprintf(cell, sizeof cell, " %.0f%% [%.0f, %.0f] |", 100 * d.mean, 100 * d.lo,
                    100 * d.hi);
      md << cell;
      if (paper >= 0)
        std::snprintf(cell, sizeof cell, " %.0f%% |", 100 * paper);
      else
        std::snprintf(cell, sizeof cell, " - |");
      md << cell;
    }
    md << "\n";
  }
}

void md_table3(std::ostream &md, const Room &room, const SweepConfig &cfg, const SweepResult &res) {
  md << "# Closed-loop sweep: " << room.name << " (" << room.objects.size() << " objects, "
     << cfg.runs << " runs per configuration, " << cfg.flight.duration_s << " s missions)\n\n"
     << "Detection rate (objects found by a detection scored >= "
     << cfg.flight.detector.score_threshold
     << " matching the ground truth with IoU >= 0.5 in some frame): mean [min, max] over the "
        "runs | the paper's Table III (CNN on the paper's room only).\n\n| model | speed |";
  for (const auto &p : cfg.policies)
    md << " " << p << " | paper |";
  md << "\n|---|---|";
  for (size_t i = 0; i < cfg.policies.size(); ++i)
    md << "---|---|";
  md << "\n";
  for (int m : model_indices(cfg))
    md_table3_rows(md, room, cfg, res, m);
}

void md_details(std::ostream &md, const SweepConfig &cfg, const SweepResult &res) {
  md << "\n| model | policy | speed | first detection (mean, s) | false positives (mean) | "
        "confirmed-target error (mean, m) |\n|---|---|---|---|---|---|\n";
  for (int m : model_indices(cfg))
    for (const auto &p : cfg.policies)
      for (double s : cfg.speeds) {
        const DetStats d = det_stats(res, m, p, s);
        char line[256];
        std::snprintf(line, sizeof line, "| %s | %s | %.1f | %.1f | %.1f | %.3f |\n",
                      model_label(cfg, m).c_str(), p.c_str(), s, d.first_s, d.fp, d.target_err);
        md << line;
      }
}

void write_detection_bars(const std::string &dir, const Room &room, const SweepConfig &cfg,
                          const SweepResult &res) {
  for (int m : model_indices(cfg)) {
    std::vector<CoverageBar> bars;
    for (const auto &p : cfg.policies)
      for (double s : cfg.speeds) {
        const DetStats d = det_stats(res, m, p, s);
        const double paper = paper_room(room) && cfg.flight.detector.kind == "cnn"
                                 ? sweep_paper_detection(model_id(cfg, m), p, s)
                                 : -1.0;
        bars.push_back({p, s, d.mean, d.lo, d.hi, paper});
      }
    const std::string tag = m >= 0 ? std::to_string(m) : cfg.flight.detector.kind;
    render_coverage_bars(bars, "Detection rate: " + model_label(cfg, m),
                         dir + "/detection_" + tag + ".png");
  }
}

}  // namespace

double sweep_paper_detection(int model_id, const std::string &policy, double speed) {
  // REFERENCE 1 / the paper's Table III: 6 objects, 5 runs, 3 min; SSD 1.0x and 0.75x.
  static const char *names[4] = {"random", "wall", "spiral", "rotate"};
  static const double speeds[3] = {0.1, 0.5, 1.0};
  static const double rate[2][4][3] = {
      {{0.27, 0.90, 0.83}, {0.63, 0.50, 0.53}, {0.67, 0.73, 0.70}, {0.53, 0.53, 0.47}},
      {{0.27, 0.80, 0.37}, {0.50, 0.37, 0.27}, {0.33, 0.43, 0.43}, {0.47, 0.50, 0.33}}};
  if (model_id < 0 || model_id > 1)
    return -1.0;
  for (int p = 0; p < 4; ++p)
    for (int i = 0; i < 3; ++i)
      if (policy == names[p] && std::fabs(speed - speeds[i]) < 1e-9)
        return rate[model_id][p][i];
  return -1.0;
}

void sweep_write_detection(const std::string &dir, const Room &room, const SweepConfig &cfg,
                           const SweepResult &res) {
  if (cfg.flight.detector.kind == "none")
    return;
  write_detection_csv(dir + "/detection.csv", cfg, res);
  std::ofstream md(dir + "/detection.md");
  md_table3(md, room, cfg, res);
  md_details(md, cfg, res);
  if (!md)
    throw std::runtime_error("cannot write " + dir + "/detection.md");
  write_detection_bars(dir, room, cfg, res);
}

}  // namespace sim
