/// @file cmd_camera.hpp
/// The camera commands of scout-sim: `frame` (one rendered frame and its ground truth) and
/// `dataset` (a COCO dataset of rendered frames). main_sim.cpp dispatches to them.
#pragma once

#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/camera_model.hpp"
#include "sim/frame_render.hpp"

namespace sim {

/// Bad command-line input (scout-sim exits with status 2 and its usage text).
class CliUsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// `--name value` / `--name=value` / `--flag` options of one command, checked against the
/// command's known options (CliUsageError otherwise).
class CliArgs {
 public:
  CliArgs(int argc, char **argv, int first, const std::set<std::string> &with_value,
          const std::set<std::string> &flags, const std::set<std::string> &multi = {});
  bool has(const std::string &k) const { return values_.count(k) != 0; }
  bool flag(const std::string &f) const { return flags_.count(f) != 0; }
  std::string str(const std::string &k, const std::string &def) const;
  /// All values of an option that takes several (`--rooms A B C` up to the next option).
  std::vector<std::string> list(const std::string &k) const;
  double num(const std::string &k, double def, double lo, double hi) const;
  long integer(const std::string &k, long def, long lo, long hi) const;
  const std::vector<std::string> &positional() const { return positional_; }

 private:
  std::map<std::string, std::vector<std::string>> values_;
  std::set<std::string> flags_;
  std::vector<std::string> positional_;
};

/// Parses "a,b,c" into exactly n numbers; CliUsageError naming `what` otherwise.
std::vector<double> cli_numbers(const std::string &text, size_t n, const std::string &what);
/// Camera options shared by the commands (--hfov, --pitch, --exposure, --gain, --seed).
CameraRigParams cli_rig(const CliArgs &a);

/// scout-sim frame ... (argv[first] is the first option). Returns the exit status; throws
/// CliUsageError (status 2), RoomError (3) or std::runtime_error (1).
int cmd_frame(int argc, char **argv, int first);
/// scout-sim dataset ... (same conventions).
int cmd_dataset(int argc, char **argv, int first);

/// The ground truth of a frame as JSON: {"boxes": [{"class", "object", "bbox", "bbox_full",
/// "visible", "area", "distance_m"}, ...]}.
std::string frame_truth_json(const Frame &f);
/// Writes an 8-bit image (PNG or PGM by the extension); std::runtime_error when it cannot.
void frame_write_image(const std::string &path, const cv::Mat &img);

/// Usage lines of both commands (appended to scout-sim's usage text).
extern const char *const kCameraUsage;

}  // namespace sim
