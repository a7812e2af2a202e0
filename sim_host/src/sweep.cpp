#include "sim/sweep.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <fstream>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <thread>

#include <unistd.h>

#include "sim/render.hpp"

namespace sim {
namespace {

std::string speed_tag(double s) {
  char b[16];
  std::snprintf(b, sizeof b, "%.1f", s);
  return b;
}

struct Stats {
  double mean = 0, sd = 0, lo = 1, hi = 0;
  int n = 0;
};

Stats stats(const SweepResult &res, const std::string &policy, double speed,
            double (*get)(const FlightResult &)) {
  Stats s;
  double sum = 0, sq = 0;
  for (const auto &r : res.runs) {
    if (r.policy != policy || r.speed != speed)
      continue;
    const double v = get(r.result);
    sum += v;
    sq += v * v;
    s.lo = std::min(s.lo, v);
    s.hi = std::max(s.hi, v);
    ++s.n;
  }
  if (s.n == 0)
    return s;
  s.mean = sum / s.n;
  s.sd = s.n > 1 ? std::sqrt(std::max(0.0, (sq - s.n * s.mean * s.mean) / (s.n - 1))) : 0.0;
  return s;
}

double get_coverage(const FlightResult &r) {
  return r.coverage;
}
double get_collisions(const FlightResult &r) {
  return r.collisions;
}
double get_clearance(const FlightResult &r) {
  return r.min_clearance_m;
}
double get_seen(const FlightResult &r) {
  return r.objects_first_seen_s.empty() ? 0.0
                                        : double(r.objects_seen) / r.objects_first_seen_s.size();
}

// The paper's detection rate with SSD 1.0x (REFERENCE 1), fraction; < 0 when not given.
double paper_detection(const std::string &policy, double speed) {
  const double speeds[3] = {0.1, 0.5, 1.0};
  const char *names[4] = {"random", "wall", "spiral", "rotate"};
  const double rate[4][3] = {
      {0.27, 0.90, 0.83}, {0.63, 0.50, 0.53}, {0.67, 0.73, 0.70}, {0.53, 0.53, 0.47}};
  for (int p = 0; p < 4; ++p)
    for (int i = 0; i < 3; ++i)
      if (policy == names[p] && std::fabs(speed - speeds[i]) < 1e-9)
        return rate[p][i];
  return -1.0;
}

}  // namespace

double sweep_paper_coverage(const std::string &policy, double speed) {
  // REFERENCE 1 / paper Sec. IV-B: only these absolute means are given in the text.
  const double speeds[3] = {0.1, 0.5, 1.0};
  const double random[3] = {0.35, 0.74, 0.80}, spiral[3] = {0.35, 0.82, 0.83};
  for (int i = 0; i < 3; ++i) {
    if (std::fabs(speed - speeds[i]) > 1e-9)
      continue;
    if (policy == "random")
      return random[i];
    if (policy == "spiral")
      return spiral[i];
  }
  return -1.0;
}

namespace {

// The flights of cfg in output order: policy, speed, run.
std::vector<SweepRun> sweep_plan(const SweepConfig &cfg) {
  std::vector<SweepRun> runs;
  const int models = std::max<int>(1, static_cast<int>(cfg.models.size()));
  for (int m = 0; m < models; ++m)
    for (const auto &p : cfg.policies)
      for (double s : cfg.speeds)
        for (int r = 0; r < cfg.runs; ++r)
          runs.push_back({p, s, cfg.seed + static_cast<uint32_t>(r), FlightResult(),
                          cfg.models.empty() ? -1 : m});
  return runs;
}

// The progress bar on stderr: on a terminal one redrawn line, in a log every tenth of the way.
class ProgressBar {
 public:
  ProgressBar(bool enabled, size_t total)
      : enabled_(enabled), tty_(isatty(2) != 0), total_(total) {}
  void show(size_t n) const {
    if (!enabled_)
      return;
    if (!tty_ && n != total_ && n % std::max<size_t>(1, total_ / 10) != 0)
      return;
    const int width = 40;
    const int fill = static_cast<int>(width * n / std::max<size_t>(1, total_));
    std::fprintf(stderr, "%s[%.*s%*s] %zu/%zu flights%s", tty_ ? "\r" : "", fill,
                 "########################################", width - fill, "", n, total_,
                 tty_ ? "" : "\n");
    if (tty_ && n == total_)
      std::fputc('\n', stderr);
    std::fflush(stderr);
  }

 private:
  bool enabled_, tty_;
  size_t total_;
};

// Work shared by the worker threads: the next flight to take, the first error.
struct SweepWork {
  const Room &room;
  const SweepConfig &cfg;
  std::vector<SweepRun> &runs;
  ProgressBar bar;
  std::atomic<size_t> next{0};
  std::atomic<size_t> done{0};
  std::mutex mu{};
  std::exception_ptr error{};
};

FlightConfig flight_config_for(const SweepConfig &cfg, const SweepRun &run) {
  FlightConfig fc = cfg.flight;
  fc.policy = run.policy;
  fc.speed_mps = run.speed;
  fc.seed = run.seed;
  fc.record = cfg.record;
  fc.log_path.clear();
  if (run.model >= 0) {
    fc.detector.model_path = cfg.models[static_cast<size_t>(run.model)].path;
    fc.detector.model_id = cfg.models[static_cast<size_t>(run.model)].id;
  }
  fc.detector.frames_dir.clear();
  fc.detector.video_path.clear();
  fc.detector.samples_path.clear();
  return fc;
}

// Flies runs until none is left or one fails (then the others stop taking new ones).
void sweep_worker(SweepWork &w) {
  for (;;) {
    const size_t i = w.next++;
    if (i >= w.runs.size())
      return;
    SweepRun &run = w.runs[i];
    try {
      run.result = flight_run(w.room, flight_config_for(w.cfg, run));
    } catch (...) {
      std::lock_guard<std::mutex> lock(w.mu);
      if (!w.error)
        w.error = std::current_exception();
      w.next = w.runs.size();
      return;
    }
    const size_t n = ++w.done;
    std::lock_guard<std::mutex> lock(w.mu);
    w.bar.show(n);
  }
}

void sweep_fly(SweepWork &w) {
  w.bar.show(0);
  const int jobs = std::max(1, std::min<int>(w.cfg.jobs, static_cast<int>(w.runs.size())));
  std::vector<std::thread> pool;
  for (int j = 0; j < jobs; ++j)
    pool.emplace_back(sweep_worker, std::ref(w));
  for (auto &t : pool)
    t.join();
  if (w.error)
    std::rethrow_exception(w.error);
}

}  // namespace

SweepResult sweep_run(const Room &room, const SweepConfig &cfg) {
  SweepResult res;
  res.runs = sweep_plan(cfg);
  const auto t0 = std::chrono::steady_clock::now();
  SweepWork work{room, cfg, res.runs, ProgressBar(cfg.progress, res.runs.size())};
  sweep_fly(work);
  res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

namespace {

// The paper's numbers belong to its room only.
bool is_paper_room(const Room &room) {
  return room.name == "paper" && room.cells_total == 143;
}

void write_csv(const std::string &path, const SweepResult &res) {
  std::ofstream csv(path);
  csv << "policy,speed_mps,run,seed,coverage,cells_visited,cells_total,collisions,"
         "min_clearance_m,distance_m,mean_speed_mps,sim_time_s,wall_time_s,objects_in_view\n";
  int run = 0;
  std::string last;
  for (const auto &r : res.runs) {
    const std::string key = r.policy + speed_tag(r.speed);
    run = key == last ? run + 1 : 0;
    last = key;
    char line[256];
    std::snprintf(line, sizeof line, "%s,%.1f,%d,%u,%.4f,%d,%d,%d,%.4f,%.3f,%.4f,%.2f,%.4f,%d\n",
                  r.policy.c_str(), r.speed, run, r.seed, r.result.coverage, r.result.cells_visited,
                  r.result.cells_total, r.result.collisions, r.result.min_clearance_m,
                  r.result.distance_m, r.result.mean_speed_mps, r.result.sim_time_s,
                  r.result.wall_time_s, r.result.objects_seen);
    csv << line;
  }
  if (!csv)
    throw std::runtime_error("cannot write " + path);
}

// Mean coverage per policy and speed (with the paper's numbers), in the table's order.
std::vector<CoverageBar> coverage_bars(const Room &room, const SweepConfig &cfg,
                                       const SweepResult &res) {
  std::vector<CoverageBar> bars;
  const bool paper_room = is_paper_room(room);
  for (const auto &p : cfg.policies)
    for (double s : cfg.speeds) {
      const Stats c = stats(res, p, s, get_coverage);
      const double paper = paper_room ? sweep_paper_coverage(p, s) : -1.0;
      bars.push_back({p, s, c.mean, c.lo, c.hi, paper});
    }
  return bars;
}

void md_header(std::ostream &md, const Room &room, const SweepConfig &cfg) {
  md << "# Coverage sweep: " << room.name << " (" << room.cells_total << " cells, " << cfg.runs
     << " runs per configuration, seeds " << cfg.seed << ".."
     << cfg.seed + static_cast<uint32_t>(cfg.runs) - 1 << ", " << cfg.flight.duration_s
     << " s missions)\n\n";
}

void md_coverage(std::ostream &md, const Room &room, const SweepConfig &cfg,
                 const SweepResult &res) {
  const bool paper_room = is_paper_room(room);
  md << "Coverage: simulated mean +/- standard deviation [min, max] | the paper's mean "
        "(Sec. IV-B; only pseudo-random and spiral are given as numbers there).\n\n";
  md << "| policy |";
  for (double s : cfg.speeds)
    md << " " << speed_tag(s) << " m/s sim | paper |";
  md << "\n|---|";
  for (size_t i = 0; i < cfg.speeds.size(); ++i)
    md << "---|---|";
  md << "\n";
  for (const auto &p : cfg.policies) {
    md << "| " << p << " |";
    for (double s : cfg.speeds) {
      const Stats c = stats(res, p, s, get_coverage);
      const double paper = paper_room ? sweep_paper_coverage(p, s) : -1.0;
      char cell[128];
      std::snprintf(cell, sizeof cell, " %.1f%% +/- %.1f [%.0f, %.0f] |", 100 * c.mean, 100 * c.sd,
                    100 * c.lo, 100 * c.hi);
      md << cell;
      if (paper >= 0)
        std::snprintf(cell, sizeof cell, " %.0f%% |", 100 * paper);
      else
        std::snprintf(cell, sizeof cell, paper_room && p != "frontier" ? " (Fig. 4) |" : " - |");
      md << cell;
    }
    md << "\n";
  }
  md << "\nPaper, in words: wall-following +17 points and rotate-and-measure +14 points from 0.1 "
        "to 0.5 m/s, then +2 and -1 at 1.0 m/s.\n\n";
}

void md_safety(std::ostream &md, const SweepConfig &cfg, const SweepResult &res) {
  md << "| policy | speed | collisions (mean) | min clearance (worst run, m) "
        "|\n|---|---|---|---|\n";
  for (const auto &p : cfg.policies)
    for (double s : cfg.speeds) {
      const Stats col = stats(res, p, s, get_collisions);
      const Stats cl = stats(res, p, s, get_clearance);
      char line[160];
      std::snprintf(line, sizeof line, "| %s | %.1f | %.1f | %.3f |\n", p.c_str(), s, col.mean,
                    cl.lo);
      md << line;
    }
}

// One row of the objects table: mean share in view per speed (and the paper's rate).
void md_objects_row(std::ostream &md, const std::string &p, bool paper_room, const SweepConfig &cfg,
                    const SweepResult &res) {
  md << "| " << p << " |";
  for (double s : cfg.speeds) {
    char cell[64];
    std::snprintf(cell, sizeof cell, " %.0f%% |", 100 * stats(res, p, s, get_seen).mean);
    md << cell;
    if (paper_room) {
      const double d = paper_detection(p, s);
      if (d >= 0)
        std::snprintf(cell, sizeof cell, " %.0f%% |", 100 * d);
      else
        std::snprintf(cell, sizeof cell, " - |");
      md << cell;
    }
  }
  md << "\n";
}

void md_objects(std::ostream &md, const Room &room, const SweepConfig &cfg,
                const SweepResult &res) {
  if (room.objects.empty())
    return;
  const bool paper_room = is_paper_room(room);
  md << "\nObjects in the camera's view at least once (a geometric upper bound of detection: "
        "range "
     << cfg.flight.camera.range_m << " m, " << cfg.flight.camera.fov_deg << " deg, "
     << cfg.flight.camera.frame_hz << " frames/s, line of sight), mean over runs"
     << (paper_room ? " | the paper's detection rate with SSD 1.0x (Sec. IV-C)" : "") << ".\n\n";
  md << "| policy |";
  for (double s : cfg.speeds)
    md << " " << speed_tag(s) << " m/s" << (paper_room ? " | paper |" : " |");
  md << "\n|---|";
  for (size_t i = 0; i < cfg.speeds.size(); ++i)
    md << (paper_room ? "---|---|" : "---|");
  md << "\n";
  for (const auto &p : cfg.policies)
    md_objects_row(md, p, paper_room, cfg, res);
}

void write_md(const std::string &path, const Room &room, const SweepConfig &cfg,
              const SweepResult &res) {
  std::ofstream md(path);
  md_header(md, room, cfg);
  md_coverage(md, room, cfg, res);
  md_safety(md, cfg, res);
  md_objects(md, room, cfg, res);
  char wall[96];
  std::snprintf(wall, sizeof wall, "\n%zu flights in %.2f s wall time (%d jobs).\n",
                res.runs.size(), res.wall_time_s, cfg.jobs);
  md << wall;
  if (!md)
    throw std::runtime_error("cannot write " + path);
}

// Mean occupancy over the runs of one policy and speed, s per cell; n = number of runs.
std::vector<double> mean_occupancy(const Room &room, const SweepResult &res, const std::string &p,
                                   double s, int &n) {
  std::vector<double> occ(room.valid.size(), 0.0);
  n = 0;
  for (const auto &r : res.runs) {
    if (r.policy != p || r.speed != s)
      continue;
    for (size_t c = 0; c < occ.size(); ++c)
      occ[c] += r.result.occupancy[c];
    ++n;
  }
  for (double &v : occ)
    v /= std::max(1, n);
  return occ;
}

void write_heatmaps(const std::string &dir, const Room &room, const SweepConfig &cfg,
                    const SweepResult &res) {
  for (double s : cfg.speeds) {
    std::vector<std::string> row;
    for (const auto &p : cfg.policies) {
      int n = 0;
      const std::vector<double> occ = mean_occupancy(room, res, p, s, n);
      const std::string path = dir + "/heatmap_" + p + "_" + speed_tag(s) + ".png";
      render_heatmap(room, occ,
                     p + " " + speed_tag(s) + " m/s, mean of " + std::to_string(n) + " runs", path);
      row.push_back(path);
    }
    render_side_by_side(row, dir + "/heatmaps_" + speed_tag(s) + ".png");
  }
}

}  // namespace

void sweep_write(const std::string &dir, const Room &room, const SweepConfig &cfg,
                 const SweepResult &res) {
  write_csv(dir + "/sweep.csv", res);
  write_md(dir + "/sweep.md", room, cfg, res);
  render_coverage_bars(coverage_bars(room, cfg, res),
                       "Coverage after " + speed_tag(cfg.flight.duration_s) + " s: " + room.name,
                       dir + "/coverage.png");
  write_heatmaps(dir, room, cfg, res);
  sweep_write_detection(dir, room, cfg, res);
}

}  // namespace sim
