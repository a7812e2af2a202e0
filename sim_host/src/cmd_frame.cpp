// scout-sim frame: one rendered AI-deck frame and its ground truth (docs/sim.md, "Camera").
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>

#include "sim/cmd_camera.hpp"
#include "sim/frame_render.hpp"
#include "sim/room.hpp"

namespace sim {

const char *const kCameraUsage =
    "  scout-sim frame --pose X,Y,YAW_DEG --out FILE.png|FILE.pgm [--room FILE] [--z M]\n"
    "                  [--seed N] [--index N] [--velocity VX,VY] [--yaw-rate DPS] [--bench N]\n"
    "                  [CAMERA OPTIONS]   (writes FILE.json beside: the ground-truth boxes)\n"
    "  scout-sim dataset --rooms FILE... --n N --out DIR [--seed N] [--split train|test]\n"
    "                  [--domain train|shifted] [--min-visible F] [--min-area PX]\n"
    "                  [CAMERA OPTIONS]   (DIR/annotations.json, COCO)\n"
    "camera options: [--hfov DEG] [--pitch DEG] [--exposure MS] [--gain G]\n";

CliArgs::CliArgs(int argc, char **argv, int first, const std::set<std::string> &with_value,
                 const std::set<std::string> &flags, const std::set<std::string> &multi) {
  for (int i = first; i < argc; ++i) {
    std::string a = argv[i];
    if (a.rfind("--", 0) != 0) {
      positional_.push_back(a);
      continue;
    }
    std::string val;
    const size_t eq = a.find('=');
    const bool has_eq = eq != std::string::npos;
    if (has_eq) {
      val = a.substr(eq + 1);
      a = a.substr(0, eq);
    }
    if (flags.count(a)) {
      if (has_eq)
        throw CliUsageError(a + " takes no value");
      flags_.insert(a);
    } else if (multi.count(a)) {
      auto &vs = values_[a];
      if (has_eq)
        vs.push_back(val);
      while (i + 1 < argc && std::string(argv[i + 1]).rfind("--", 0) != 0)
        vs.push_back(argv[++i]);
      if (vs.empty())
        throw CliUsageError(a + " needs at least one value");
    } else if (with_value.count(a)) {
      if (!has_eq) {
        if (i + 1 >= argc)
          throw CliUsageError(a + " needs a value");
        val = argv[++i];
      }
      values_[a] = {val};
    } else {
      throw CliUsageError("unknown option " + a);
    }
  }
}

std::string CliArgs::str(const std::string &k, const std::string &def) const {
  auto it = values_.find(k);
  return it == values_.end() ? def : it->second.front();
}

std::vector<std::string> CliArgs::list(const std::string &k) const {
  auto it = values_.find(k);
  return it == values_.end() ? std::vector<std::string>() : it->second;
}

double CliArgs::num(const std::string &k, double def, double lo, double hi) const {
  if (!has(k))
    return def;
  const std::string s = str(k, "");
  char *end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0' || errno != 0 || !std::isfinite(v))
    throw CliUsageError(k + ": \"" + s + "\" is not a number");
  if (v < lo || v > hi) {
    std::ostringstream o;
    o << k << ": " << v << " is out of range [" << lo << ", " << hi << "]";
    throw CliUsageError(o.str());
  }
  return v;
}

long CliArgs::integer(const std::string &k, long def, long lo, long hi) const {
  if (!has(k))
    return def;
  const std::string s = str(k, "");
  char *end = nullptr;
  errno = 0;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (s.empty() || *end != '\0' || errno != 0)
    throw CliUsageError(k + ": \"" + s + "\" is not an integer");
  if (v < lo || v > hi)
    throw CliUsageError(k + ": " + std::to_string(v) + " is out of range [" + std::to_string(lo) +
                        ", " + std::to_string(hi) + "]");
  return v;
}

std::vector<double> cli_numbers(const std::string &text, size_t n, const std::string &what) {
  std::vector<double> out;
  std::string cur;
  std::istringstream in(text);
  while (std::getline(in, cur, ',')) {
    char *end = nullptr;
    errno = 0;
    const double v = std::strtod(cur.c_str(), &end);
    if (cur.empty() || *end != '\0' || errno != 0 || !std::isfinite(v))
      throw CliUsageError(what + ": \"" + text + "\" must be " + std::to_string(n) +
                          " comma-separated numbers (\"" + cur + "\" is not a number)");
    out.push_back(v);
  }
  if (out.size() != n || (!text.empty() && text.back() == ','))
    throw CliUsageError(what + ": \"" + text + "\" must be " + std::to_string(n) +
                        " comma-separated numbers");
  return out;
}

CameraRigParams cli_rig(const CliArgs &a) {
  CameraRigParams p;
  p.hfov_deg = static_cast<float>(a.num("--hfov", p.hfov_deg, 20, 150));
  p.pitch_deg = static_cast<float>(a.num("--pitch", p.pitch_deg, -30, 30));
  p.exposure_ms = static_cast<float>(a.num("--exposure", p.exposure_ms, 0.1, 100));
  p.gain = static_cast<float>(a.num("--gain", p.gain, 1, 8));
  p.seed = static_cast<uint64_t>(a.integer("--seed", 1, 0, 0x7fffffffL));
  return p;
}

namespace {

struct FrameJob {
  std::string out, json_path;
  DronePose pose;
  FrameMotion motion;
  uint64_t index = 0;
  long bench = 0;
};

std::string json_path_for(const std::string &out) {
  const size_t slash = out.find_last_of('/');
  const size_t dot = out.find_last_of('.');
  const std::string lower = dot == std::string::npos ? "" : out.substr(dot);
  std::string ext = lower;
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash) ||
      (ext != ".png" && ext != ".pgm"))
    throw CliUsageError("--out: \"" + out + "\" must name a .png or .pgm file");
  return out.substr(0, dot) + ".json";
}

FrameJob parse_job(const CliArgs &a) {
  if (!a.positional().empty())
    throw CliUsageError("unexpected argument " + a.positional()[0]);
  FrameJob j;
  if (!a.has("--pose"))
    throw CliUsageError("frame needs --pose X,Y,YAW_DEG");
  if (!a.has("--out") && !a.has("--bench"))
    throw CliUsageError("frame needs --out FILE.png");
  const std::vector<double> p = cli_numbers(a.str("--pose", ""), 3, "--pose");
  j.pose.x = static_cast<float>(p[0]);
  j.pose.y = static_cast<float>(p[1]);
  j.pose.yaw_deg = static_cast<float>(p[2]);
  j.pose.z = static_cast<float>(a.num("--z", 0.5, 0.02, 20));
  if (a.has("--velocity")) {
    const std::vector<double> v = cli_numbers(a.str("--velocity", ""), 2, "--velocity");
    j.motion.vx = static_cast<float>(v[0]);
    j.motion.vy = static_cast<float>(v[1]);
  }
  j.motion.yaw_rate_dps = static_cast<float>(a.num("--yaw-rate", 0, -2000, 2000));
  j.index = static_cast<uint64_t>(a.integer("--index", 0, 0, 0x7fffffffL));
  j.bench = a.integer("--bench", 0, 0, 100000);
  j.out = a.str("--out", "");
  if (!j.out.empty())
    j.json_path = json_path_for(j.out);
  return j;
}

void write_text(const std::string &path, const std::string &text) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f)
    throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  f << text;
  f.close();
  if (!f)
    throw std::runtime_error("cannot write " + path + ": write failed");
}

void bench(FrameRenderer &r, const FrameJob &j) {
  Frame f;
  RenderStats st;
  std::vector<double> each;
  r.render(j.pose, j.motion, 0, f);  // warm up (allocations)
  timespec c0{}, c1{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c0);
  for (long i = 0; i < j.bench; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    r.render(j.pose, j.motion, static_cast<uint64_t>(i), f, &st);
    each.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c1);
  const double cpu_ms = static_cast<double>(c1.tv_sec - c0.tv_sec) * 1e3 +
                        static_cast<double>(c1.tv_nsec - c0.tv_nsec) * 1e-6;
  std::sort(each.begin(), each.end());
  double sum = 0;
  for (double e : each)
    sum += e;
  const double n = static_cast<double>(each.size());
  std::printf(
      "frame bench: %ld frames %dx%d: mean %.3f ms, median %.3f ms, min %.3f ms, max %.3f ms\n",
      j.bench, r.camera().params().width, r.camera().params().height, sum / n,
      each[each.size() / 2], each.front(), each.back());
  std::printf("  thread CPU time per frame %.3f ms\n", cpu_ms / n);
  std::printf(
      "  per stage (mean ms): trace %.3f shade %.3f motion-blur %.3f lens+optics %.3f "
      "sensor %.3f truth %.3f\n",
      st.trace_ms / n, st.shade_ms / n, st.blur_ms / n, st.remap_ms / n, st.sensor_ms / n,
      st.truth_ms / n);
}

}  // namespace

std::string frame_truth_json(const Frame &f) {
  nlohmann::json boxes = nlohmann::json::array();
  for (const GtBox &b : f.boxes) {
    auto r3 = [](float v) { return std::round(static_cast<double>(v) * 1000.0) / 1000.0; };
    boxes.push_back(
        {{"class", b.cls},
         {"object", b.object},
         {"bbox", {r3(b.bbox[0]), r3(b.bbox[1]), r3(b.bbox[2]), r3(b.bbox[3])}},
         {"bbox_full",
          {r3(b.bbox_full[0]), r3(b.bbox_full[1]), r3(b.bbox_full[2]), r3(b.bbox_full[3])}},
         {"visible", r3(b.visible)},
         {"area", b.area_px},
         {"distance_m", r3(b.distance_m)}});
  }
  return nlohmann::json{{"boxes", boxes}}.dump(1) + "\n";
}

void frame_write_image(const std::string &path, const cv::Mat &img) {
  bool ok = false;
  std::string why;
  try {
    ok = cv::imwrite(path, img);
  } catch (const cv::Exception &e) {
    why = std::string(": ") + e.what();
  }
  if (!ok)
    throw std::runtime_error("cannot write " + path + why);
}

int cmd_frame(int argc, char **argv, int first) {
  const CliArgs a(argc, argv, first,
                  {"--room", "--pose", "--z", "--seed", "--out", "--index", "--velocity",
                   "--yaw-rate", "--bench", "--hfov", "--pitch", "--exposure", "--gain"},
                  {});
  const FrameJob j = parse_job(a);
  const CameraRigParams rig = cli_rig(a);
  const Room room = room_load(a.str("--room", "rooms/paper.json"));
  cv::setNumThreads(1);  // one frame is too small to share; keeps timings stable on a busy host
  FrameRenderer r(room, rig);
  const std::string problem = r.pose_problem(j.pose);
  if (!problem.empty())
    throw CliUsageError("--pose: " + problem + " (room \"" + room.name + "\")");
  if (j.bench > 0)
    bench(r, j);
  if (j.out.empty())
    return 0;
  Frame f;
  r.render(j.pose, j.motion, j.index, f);
  write_text(j.json_path, frame_truth_json(f));
  frame_write_image(j.out, f.image);
  std::printf("wrote %s (%dx%d) and %s: %zu objects visible\n", j.out.c_str(), f.image.cols,
              f.image.rows, j.json_path.c_str(), f.boxes.size());
  return 0;
}

}  // namespace sim
