// scout-sim dataset --domain (docs/sim.md, "Camera", train vs shifted): a shifted-domain set is
// valid COCO (info.domain, every image on disk at its size, boxes inside the frame, known
// classes) and, against the training domain of the same seed and rooms, darker, noisier and of
// lower signal-to-noise ratio, the way the table documents; a bad --domain is a usage error.
#include <stdlib.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "sim/cmd_camera.hpp"
#include "unit.h"

namespace {

constexpr int kFrames = 64;  // 8 room variants per domain (8 frames each)

std::string make_dir() {
  char tmpl[] = "/tmp/scout_dataset_XXXXXX";
  const char *d = mkdtemp(tmpl);
  return d ? d : "/tmp";
}

// scout-sim dataset on the paper and obstacles rooms, seed 4, test split; "" = no --domain.
void run_dataset(const std::string &out, const std::string &domain, int n) {
  const std::string rooms = SCOUT_ROOMS_DIR;
  std::vector<std::string> args = {"scout-sim",
                                   "dataset",
                                   "--rooms",
                                   rooms + "/paper.json",
                                   rooms + "/obstacles.json",
                                   "--n",
                                   std::to_string(n),
                                   "--seed",
                                   "4",
                                   "--split",
                                   "test",
                                   "--out",
                                   out};
  if (!domain.empty()) {
    args.push_back("--domain");
    args.push_back(domain);
  }
  std::vector<char *> argv;
  for (std::string &a : args)
    argv.push_back(&a[0]);
  UT_EQ(sim::cmd_dataset(static_cast<int>(argv.size()), argv.data(), 2), 0);
}

nlohmann::json read_coco(const std::string &dir) {
  std::ifstream f(dir + "/annotations.json");
  return nlohmann::json::parse(f, nullptr, false);
}

double median(std::vector<double> v) {
  if (v.empty())
    return 0.0;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// Sensor noise sigma, DN: median absolute response of the 3x3 second-difference kernel
// (Immerkaer) over neighbourhoods with no clipped pixel, scaled to a Gaussian sigma; 0 when the
// frame is almost all clipped.
double noise_dn(const cv::Mat &g) {
  const cv::Mat k = (cv::Mat_<float>(3, 3) << 1, -2, 1, -2, 4, -2, 1, -2, 1);
  cv::Mat lap, lo, hi;
  cv::filter2D(g, lap, CV_32F, k);
  cv::erode(g, lo, cv::Mat());
  cv::dilate(g, hi, cv::Mat());
  std::vector<double> r;
  for (int v = 1; v + 1 < g.rows; ++v)
    for (int u = 1; u + 1 < g.cols; ++u)
      if (lo.at<uint8_t>(v, u) > 2 && hi.at<uint8_t>(v, u) < 253)
        r.push_back(std::fabs(lap.at<float>(v, u)));
  return r.size() < 1000 ? 0.0 : median(r) / 0.6745 / 6.0;
}

struct SetStats {
  double brightness = 0;  // median over frames of the frame's mean, DN
  double noise = 0;       // median over frames of noise_dn
  double snr = 0;         // median over frames of mean / noise
};

SetStats set_stats(const std::string &dir, const nlohmann::json &coco) {
  std::vector<double> mean, noise, snr;
  for (const nlohmann::json &im : coco["images"]) {
    const cv::Mat g =
        cv::imread(dir + "/" + im["file_name"].get<std::string>(), cv::IMREAD_GRAYSCALE);
    const double m = cv::mean(g)[0], s = noise_dn(g);
    mean.push_back(m);
    if (s > 0.0) {
      noise.push_back(s);
      snr.push_back(m / s);
    }
  }
  return {median(mean), median(noise), median(snr)};
}

// Every annotation names a listed image and a known class, with a box inside that image.
void check_annotations(const nlohmann::json &coco) {
  std::set<long> ids;
  for (const nlohmann::json &im : coco["images"])
    ids.insert(im["id"].get<long>());
  UT_EQ(ids.size(), kFrames);
  int boxes = 0, in_frame = 0, known = 0;
  for (const nlohmann::json &a : coco["annotations"]) {
    const nlohmann::json &b = a["bbox"];
    const double x = b[0], y = b[1], w = b[2], h = b[3];
    in_frame += x >= 0 && y >= 0 && w > 0 && h > 0 && x + w <= 320 && y + h <= 240 &&
                a["area"].get<int>() >= 6 && a["visible"].get<double>() >= 0.2;
    const int cls = a["category_id"];
    known += (cls == 1 || cls == 2) && ids.count(a["image_id"].get<long>()) == 1;
    ++boxes;
  }
  UT_CHECK(boxes >= kFrames);  // the poses face objects: a few boxes per frame on average
  UT_EQ(in_frame, boxes);
  UT_EQ(known, boxes);
}

void check_images(const std::string &dir, const nlohmann::json &coco) {
  int ok = 0;
  for (const nlohmann::json &im : coco["images"]) {
    const cv::Mat g =
        cv::imread(dir + "/" + im["file_name"].get<std::string>(), cv::IMREAD_UNCHANGED);
    ok += !g.empty() && g.type() == CV_8UC1 && g.cols == im["width"].get<int>() &&
          g.rows == im["height"].get<int>() && g.cols == 320 && g.rows == 240;
  }
  UT_EQ(ok, kFrames);
}

void test_shifted_against_train() {
  const std::string dir = make_dir(), shifted = dir + "/shifted", train = dir + "/train";
  run_dataset(shifted, "shifted", kFrames);
  run_dataset(train, "", kFrames);
  const nlohmann::json cs = read_coco(shifted), ct = read_coco(train);
  UT_CHECK(!cs.is_discarded() && !ct.is_discarded());
  UT_CHECK(cs["info"]["domain"] == "shifted");
  UT_CHECK(cs["info"]["split"] == "test");
  UT_CHECK(ct["info"]["domain"] == "train");
  check_annotations(cs);
  check_images(shifted, cs);
  const SetStats s = set_stats(shifted, cs), t = set_stats(train, ct);
  ut_print("    median brightness, noise, SNR: train ");
  ut_print_f(static_cast<float>(t.brightness), 1);
  ut_print(" ");
  ut_print_f(static_cast<float>(t.noise), 2);
  ut_print(" ");
  ut_print_f(static_cast<float>(t.snr), 1);
  ut_print(", shifted ");
  ut_print_f(static_cast<float>(s.brightness), 1);
  ut_print(" ");
  ut_print_f(static_cast<float>(s.noise), 2);
  ut_print(" ");
  ut_print_f(static_cast<float>(s.snr), 1);
  ut_print("\n");
  UT_CHECK(s.brightness < 0.8 * t.brightness);  // mostly dim rooms
  UT_CHECK(s.noise > 1.4 * t.noise);            // gain 3..4, read noise 2.5..4 DN
  UT_CHECK(s.snr < 0.6 * t.snr);
}

void test_bad_domain() {
  std::string got = "(no error)";
  try {
    run_dataset(make_dir() + "/x", "night", 1);
  } catch (const sim::CliUsageError &e) {
    got = e.what();
  }
  UT_CHECK(got == "--domain: \"night\" is not train or shifted");
}

const ut_case_t kCases[] = {UT_CASE(test_shifted_against_train), UT_CASE(test_bad_domain)};

}  // namespace

int main() {
  return ut_run("sim_dataset", kCases, UT_COUNT(kCases));
}
