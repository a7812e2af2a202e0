#include "sim/frame_source.hpp"

#include <dirent.h>
#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace sim {
namespace {

using nlohmann::json;

bool is_image_name(const std::string &name) {
  const size_t dot = name.find_last_of('.');
  if (dot == std::string::npos)
    return false;
  std::string ext = name.substr(dot);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".pgm" || ext == ".png";
}

// Reads the COCO file's parts with a message naming the field for every problem.
class CocoReader {
 public:
  explicit CocoReader(std::string path) : path_(std::move(path)) {}
  [[noreturn]] void fail(const std::string &field, const std::string &problem) const {
    throw FrameSourceError(path_ + ":" + field + ": " + problem);
  }
  const json &array(const json &doc, const char *key) const {
    auto it = doc.find(key);
    if (it == doc.end() || !it->is_array())
      fail(key, "must be an array");
    return *it;
  }
  int64_t integer(const json &obj, const std::string &path, const char *key) const {
    auto it = obj.find(key);
    if (it == obj.end() || !it->is_number_integer())
      fail(path + "." + key, "must be an integer");
    return it->get<int64_t>();
  }
  std::string text(const json &obj, const std::string &path, const char *key) const {
    auto it = obj.find(key);
    if (it == obj.end() || !it->is_string())
      fail(path + "." + key, "must be a string");
    return it->get<std::string>();
  }
  std::array<float, 4> bbox(const json &obj, const std::string &path) const {
    auto it = obj.find("bbox");
    if (it == obj.end() || !it->is_array() || it->size() != 4)
      fail(path + ".bbox", "must be [x, y, w, h]");
    std::array<float, 4> b{};
    for (size_t i = 0; i < 4; ++i) {
      if (!(*it)[i].is_number())
        fail(path + ".bbox", "must be [x, y, w, h] numbers");
      b[i] = (*it)[i].get<float>();
    }
    if (!(b[2] >= 0) || !(b[3] >= 0))
      fail(path + ".bbox", "width and height must be >= 0");
    return b;
  }

 private:
  std::string path_;
};

}  // namespace

RenderSource::RenderSource(const Room &room, const CameraRigParams &rig) : renderer_(room, rig) {}

bool RenderSource::next(const CaptureRequest &req, SourceFrame &out) {
  renderer_.render(req.pose, req.motion, req.frame_index, frame_);
  out.image = frame_.image;
  out.boxes = frame_.boxes;
  out.has_truth = true;
  out.name = "render";
  return true;
}

ReplaySource::ReplaySource(const std::string &dir) : dir_(dir) {
  DIR *d = ::opendir(dir.c_str());
  if (!d)
    throw FrameSourceError(dir + ": cannot open the frame folder: " + std::strerror(errno));
  while (const dirent *e = ::readdir(d)) {
    const std::string name = e->d_name;
    if (is_image_name(name))
      files_.push_back(name);
  }
  ::closedir(d);
  std::sort(files_.begin(), files_.end());
  if (files_.empty())
    throw FrameSourceError(dir + ": no .pgm or .png images in the frame folder");
  truth_.assign(files_.size(), {});
  const std::string ann = dir + "/annotations.json";
  struct stat st;
  if (::stat(ann.c_str(), &st) == 0)
    load_annotations(ann);
}

void ReplaySource::load_annotations(const std::string &path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw FrameSourceError(path + ": cannot open: " + std::strerror(errno));
  json doc;
  try {
    doc = json::parse(in);
  } catch (const json::exception &e) {
    throw FrameSourceError(path + ": invalid JSON: " + e.what());
  }
  CocoReader r(path);
  if (!doc.is_object())
    r.fail("(top level)", "must be an object");
  std::map<int64_t, std::string> cats;
  const json &jc = r.array(doc, "categories");
  for (size_t i = 0; i < jc.size(); ++i) {
    const std::string p = "categories[" + std::to_string(i) + "]";
    const std::string name = r.text(jc[i], p, "name");
    if (name != "bottle" && name != "tin_can")
      r.fail(p + ".name", "must be \"bottle\" or \"tin_can\" (got \"" + name + "\")");
    cats[r.integer(jc[i], p, "id")] = name;
  }
  std::map<int64_t, size_t> image_file;  // image id -> index in files_
  const json &ji = r.array(doc, "images");
  for (size_t i = 0; i < ji.size(); ++i) {
    const std::string p = "images[" + std::to_string(i) + "]";
    const std::string name = r.text(ji[i], p, "file_name");
    const auto it = std::lower_bound(files_.begin(), files_.end(), name);
    if (it == files_.end() || *it != name)
      r.fail(p + ".file_name", "\"" + name + "\" is not an image of the folder");
    image_file[r.integer(ji[i], p, "id")] = static_cast<size_t>(it - files_.begin());
  }
  const json &ja = r.array(doc, "annotations");
  for (size_t i = 0; i < ja.size(); ++i) {
    const std::string p = "annotations[" + std::to_string(i) + "]";
    const auto img = image_file.find(r.integer(ja[i], p, "image_id"));
    if (img == image_file.end())
      r.fail(p + ".image_id", "names no image");
    const auto cat = cats.find(r.integer(ja[i], p, "category_id"));
    if (cat == cats.end())
      r.fail(p + ".category_id", "names no category");
    GtBox b;
    b.cls = cat->second;
    b.bbox = r.bbox(ja[i], p);
    b.bbox_full = b.bbox;
    b.visible = 1.0f;
    b.area_px = static_cast<int>(b.bbox[2] * b.bbox[3]);
    truth_[img->second].push_back(b);
  }
  annotated_ = true;
}

bool ReplaySource::next(const CaptureRequest &, SourceFrame &out) {
  if (pos_ >= files_.size())
    return false;
  const std::string name = files_[pos_];
  const std::string path = dir_ + "/" + name;
  cv::Mat img;
  try {
    img = cv::imread(path, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception &e) {
    throw FrameSourceError(path + ": cannot read the image: " + e.what());
  }
  if (img.empty())
    throw FrameSourceError(path + ": cannot read the image (missing, unreadable or not PGM/PNG)");
  if (img.depth() != CV_8U)
    throw FrameSourceError(path + ": must be an 8-bit image");
  if (img.channels() == 3)
    cv::cvtColor(img, img, cv::COLOR_BGR2GRAY);
  else if (img.channels() == 4)
    cv::cvtColor(img, img, cv::COLOR_BGRA2GRAY);
  out.image = img;
  out.boxes = truth_[pos_];
  out.has_truth = annotated_;
  out.name = name;
  ++pos_;
  return true;
}

}  // namespace sim
