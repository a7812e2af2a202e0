#include "sim/report.hpp"

#include <charconv>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace sim {
namespace {

char *put(char *p, double v, int prec) {
  return std::to_chars(p, p + 32, v, std::chars_format::fixed, prec).ptr;
}
char *put(char *p, long v) {
  return std::to_chars(p, p + 24, v).ptr;
}

constexpr int kConfirmSightings = 3;

// The closed loop's figures (FlightResult::detection); a never-found object is null.
void summary_detection(nlohmann::ordered_json &j, const FlightConfig &cfg,
                       const DetectionResult &d) {
  j["detector"] = d.detector;
  if (d.detector == "cnn")
    j["model"] = cfg.detector.model_path;
  if (d.detector == "oracle")
    j["oracle"] = cfg.detector.oracle_path.empty() ? "prior" : cfg.detector.oracle_path;
  j["score_threshold"] = cfg.detector.score_threshold;
  j["frames_processed"] = d.frames_processed;
  j["objects_found"] = d.objects_found;
  j["detection_rate"] = d.objects_total > 0 ? double(d.objects_found) / d.objects_total : 0.0;
  nlohmann::ordered_json first = nlohmann::ordered_json::array();
  for (double t : d.first_detection_s)
    first.push_back(t >= 0 ? nlohmann::ordered_json(t) : nlohmann::ordered_json());
  j["first_detection_s"] = first;
  j["false_positives"] = d.false_positives;
  j["link_frames_ok"] = d.link_frames_ok;
  j["link_frames_dropped"] = d.link_frames_dropped;
  nlohmann::ordered_json targets = nlohmann::ordered_json::array();
  for (const TargetReport &t : d.targets) {
    nlohmann::ordered_json o;
    o["class"] = t.cls;
    o["x"] = t.x;
    o["y"] = t.y;
    o["sightings"] = t.sightings;
    o["error_m"] = t.error_m >= 0 ? nlohmann::ordered_json(t.error_m) : nlohmann::ordered_json();
    targets.push_back(o);
  }
  j["targets"] = targets;
  // A target seen at least kConfirmSightings times (single sightings are mostly false
  // positives); the mean error of those is the map's figure of merit.
  int confirmed = 0;
  double err = 0;
  for (const TargetReport &t : d.targets)
    if (t.sightings >= kConfirmSightings && t.error_m >= 0) {
      ++confirmed;
      err += t.error_m;
    }
  j["targets_confirmed"] = confirmed;
  j["target_mean_error_m"] =
      confirmed ? nlohmann::ordered_json(err / confirmed) : nlohmann::ordered_json();
  j["render_ms"] = d.render_ms;
}

}  // namespace

void report_summary(const std::string &path, const Room &room, const FlightConfig &cfg,
                    const FlightResult &res) {
  nlohmann::ordered_json j;
  j["room"] = room.name;
  j["room_file"] = room.source;
  j["policy"] = cfg.policy;
  j["speed"] = cfg.speed_mps;
  j["seed"] = cfg.seed;
  j["duration_s"] = cfg.duration_s;
  j["coverage"] = res.coverage;
  j["cells_visited"] = res.cells_visited;
  j["cells_total"] = res.cells_total;
  j["collisions"] = res.collisions;
  j["contacts"] = res.contacts;
  j["sim_time_s"] = res.sim_time_s;
  j["airborne_s"] = res.airborne_s;
  j["wall_time_s"] = res.wall_time_s;
  j["real_time_factor"] = res.wall_time_s > 0 ? res.sim_time_s / res.wall_time_s : 0.0;
  j["min_clearance_m"] = res.min_clearance_m;
  j["distance_m"] = res.distance_m;
  j["mean_speed_mps"] = res.mean_speed_mps;
  j["objects_total"] = room.objects.size();
  j["objects_in_view"] = res.objects_seen;
  j["objects_first_in_view_s"] = res.objects_first_seen_s;
  if (cfg.detector.kind != "none")
    summary_detection(j, cfg, res.detection);
  j["landed"] = res.landed;
  j["steps"] = res.steps;
  j["lcm"] = cfg.lcm_url;
  j["tof_rate_hz"] = cfg.tof.rate_hz;
  j["drift"] = cfg.drift.enabled;
  j["drone"] = drone_model_name(cfg.drone.model);
  if (!cfg.faults.empty())
    j["faults"] = faults_summary(res.faults);
  std::ofstream out(path);
  out << j.dump(2) << "\n";
  if (!out)
    throw std::runtime_error("cannot write " + path);
}

void report_trajectory(const std::string &path, const FlightResult &res) {
  std::FILE *f = std::fopen(path.c_str(), "wb");
  if (!f)
    throw std::runtime_error("cannot write " + path);
  std::fputs(
      "t_s,x_m,y_m,z_m,yaw_deg,vx_mps,vy_mps,est_x_m,est_y_m,est_yaw_deg,sp_vx_mps,sp_vy_mps,"
      "sp_yaw_rate_dps,sp_z_m,mode,policy_state,collisions,tof_front_mm,tof_back_mm,"
      "tof_left_mm,tof_right_mm,tof_up_mm\n",
      f);
  char line[512];
  for (const TrajRow &r : res.trajectory) {
    char *p = line;
    const double v[] = {r.x,  r.y,    r.z,     r.yaw,   r.vx,          r.vy,  r.ex,
                        r.ey, r.eyaw, r.sp_vx, r.sp_vy, r.sp_yaw_rate, r.sp_z};
    p = put(p, r.t, 3);
    for (double d : v) {
      *p++ = ',';
      p = put(p, d, 4);
    }
    const long iv[] = {r.mode,   r.policy_state, r.collisions, r.tof[0],
                       r.tof[1], r.tof[2],       r.tof[3],     r.tof[4]};
    for (long d : iv) {
      *p++ = ',';
      p = put(p, d);
    }
    *p++ = '\n';
    std::fwrite(line, 1, static_cast<size_t>(p - line), f);
  }
  if (std::fclose(f) != 0)
    throw std::runtime_error("cannot write " + path);
}

}  // namespace sim
