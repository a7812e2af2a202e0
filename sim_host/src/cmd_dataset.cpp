// scout-sim dataset: a COCO dataset of rendered frames with domain randomisation (rooms,
// surfaces, light, object placement and size, camera exposure/gain/pitch, pose and motion), from
// the training ranges or from the shifted ones (--domain shifted).
// docs/sim.md, "Camera", describes the randomisation, both domains and the train/test rule.
#include <sys/stat.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>

#include <nlohmann/json.hpp>
#include <opencv2/core/utility.hpp>

#include "sim/cmd_camera.hpp"
#include "sim/frame_render.hpp"
#include "sim/rng.hpp"
#include "sim/room.hpp"

namespace sim {
namespace {

constexpr int kFramesPerVariant = 8;  // frames rendered per randomised room (one renderer each)
constexpr float kPi = 3.14159265358979323846f;

// A value range: [lo, hi), or with probability alt_p [alt_lo, alt_hi) instead. The shifted domain
// uses the second interval for "below or above the training range"; a one-interval band draws
// exactly one number, so the training draws (and bytes) stay what they were.
struct Band {
  double lo, hi;
  double alt_lo = 0, alt_hi = 0, alt_p = 0;
};

struct SurfaceRanges {
  Band brightness, contrast, scale_m;
};

// Everything a domain randomises; the table in docs/sim.md ("Camera") lists both.
struct DomainRanges {
  const char *name;
  SurfaceRanges floor, walls, ceiling;
  Band light_level, light_falloff;
  Band height_scale, diameter_scale;  // x the class's 0.25 / 0.12 m height, 0.07 / 0.066 m across
  Band exposure_ms, gain, pitch_deg, read_noise_dn, vignetting, blur_sigma_px;
  uint64_t stream_bit;    // or-ed into the variant's random stream
  uint32_t texture_flip;  // xor-ed into the texture seed (even: keeps the split's parity)
};

const DomainRanges kTrainDomain = {
    "train",                                  // name
    {{0.12, 0.65}, {0.0, 0.5}, {0.08, 0.6}},  // floor: brightness, contrast, scale_m
    {{0.3, 0.9}, {0.0, 0.2}, {0.08, 1.0}},    // walls
    {{0.5, 0.95}, {0.0, 0.2}, {0.08, 1.0}},   // ceiling
    {0.35, 1.6},                              // light_level
    {0.0, 0.8},                               // light_falloff
    {0.8, 1.25},                              // height_scale
    {0.85, 1.15},                             // diameter_scale
    {4.0, 20.0},                              // exposure_ms
    {1.0, 3.0},                               // gain
    {-5.0, 5.0},                              // pitch_deg
    {0.8, 3.0},                               // read_noise_dn
    {0.15, 0.5},                              // vignetting
    {0.4, 1.1},                               // blur_sigma_px
    0,                                        // stream_bit
    0u                                        // texture_flip
};

// Like the paper's OpenImages -> onboard Himax step: mostly dim rooms seen through a noisier,
// softer, more vignetted camera, some over-lit ones, other textures, object sizes and pitches.
const DomainRanges kShiftedDomain = {
    "shifted",                                                // name
    {{0.12, 0.65}, {0.5, 0.8}, {0.03, 0.08, 0.6, 1.5, 0.5}},  // floor
    {{0.3, 0.9}, {0.2, 0.4}, {0.03, 0.08, 1.0, 2.0, 0.5}},    // walls
    {{0.5, 0.95}, {0.2, 0.4}, {0.03, 0.08, 1.0, 2.0, 0.5}},   // ceiling
    {0.25, 0.35, 1.6, 1.8, 0.3},                              // light_level
    {0.7, 1.0},                                               // light_falloff
    {0.6, 0.8, 1.25, 1.5, 0.5},                               // height_scale
    {0.7, 0.85, 1.15, 1.3, 0.5},                              // diameter_scale
    {5.0, 12.0},                                              // exposure_ms
    {3.0, 4.0},                                               // gain
    {-12.0, -5.0, 5.0, 12.0, 0.5},                            // pitch_deg
    {2.5, 4.0},                                               // read_noise_dn
    {0.5, 0.65},                                              // vignetting
    {1.1, 1.6},                                               // blur_sigma_px
    1ull << 62,                                               // stream_bit
    0x40000000u                                               // texture_flip
};

struct DatasetJob {
  std::vector<Room> rooms;
  long n = 0;
  uint32_t seed = 1;
  bool test = false;
  const DomainRanges *domain = &kTrainDomain;
  std::string out;
  float min_visible = 0.2f;
  int min_area = 6;
  CameraRigParams rig;
};

struct Coco {
  nlohmann::json images = nlohmann::json::array();
  nlohmann::json annotations = nlohmann::json::array();
  long boxes = 0;
};

double uni(Rng &r, double lo, double hi) {
  return lo + (hi - lo) * r.uniform();
}

double draw(Rng &r, const Band &b) {
  if (b.alt_p > 0.0 && r.uniform() < b.alt_p)
    return uni(r, b.alt_lo, b.alt_hi);
  return uni(r, b.lo, b.hi);
}

void make_dirs(const std::string &dir) {
  std::string path;
  for (size_t i = 0; i <= dir.size(); ++i) {
    if ((i == dir.size() || dir[i] == '/') && !path.empty() && ::mkdir(path.c_str(), 0755) != 0 &&
        errno != EEXIST)
      throw std::runtime_error("cannot create directory " + path + ": " + std::strerror(errno));
    if (i < dir.size())
      path += dir[i];
  }
}

DatasetJob parse_job(const CliArgs &a) {
  if (!a.positional().empty())
    throw CliUsageError("unexpected argument " + a.positional()[0]);
  DatasetJob j;
  const std::vector<std::string> rooms = a.list("--rooms");
  if (rooms.empty())
    throw CliUsageError("dataset needs --rooms FILE...");
  if (!a.has("--n"))
    throw CliUsageError("dataset needs --n N");
  if (!a.has("--out"))
    throw CliUsageError("dataset needs --out DIR");
  j.n = a.integer("--n", 0, 1, 1000000);
  j.seed = static_cast<uint32_t>(a.integer("--seed", 1, 0, 0x7fffffffL));
  const std::string split = a.str("--split", "train");
  if (split != "train" && split != "test")
    throw CliUsageError("--split: \"" + split + "\" is not train or test");
  j.test = split == "test";
  const std::string domain = a.str("--domain", "train");
  if (domain != "train" && domain != "shifted")
    throw CliUsageError("--domain: \"" + domain + "\" is not train or shifted");
  j.domain = domain == "shifted" ? &kShiftedDomain : &kTrainDomain;
  j.out = a.str("--out", "");
  j.min_visible = static_cast<float>(a.num("--min-visible", 0.2, 0.0, 1.0));
  j.min_area = static_cast<int>(a.integer("--min-area", 6, 1, 100000));
  j.rig = cli_rig(a);
  for (const auto &f : rooms)
    j.rooms.push_back(room_load(f));
  return j;
}

// A free spot for an object or the drone: inside the walls, `clear` m from walls and obstacles.
bool free_spot(const Room &room, Vec2 p, double clear) {
  return room.free_at(p) && room.clearance(p) >= clear;
}

Surface random_surface(Rng &r, const SurfaceRanges &d, bool floor) {
  static const Surface::Texture kFloor[] = {Surface::Texture::kPlanks, Surface::Texture::kTiles,
                                            Surface::Texture::kNoise, Surface::Texture::kPlain};
  static const Surface::Texture kWall[] = {Surface::Texture::kNoise, Surface::Texture::kPlain,
                                           Surface::Texture::kNoise, Surface::Texture::kTiles};
  Surface s;
  const size_t k = static_cast<size_t>(r.next_u64() % 4);
  s.texture = floor ? kFloor[k] : kWall[k];
  s.brightness = draw(r, d.brightness);
  s.contrast = draw(r, d.contrast);
  s.scale_m = draw(r, d.scale_m);
  return s;
}

// The room of one variant: randomised surfaces, light and objects.
Room random_room(const Room &base, const DomainRanges &d, Rng &r, uint32_t texture_seed) {
  Room room = base;
  Appearance &ap = room.appearance;
  ap.floor = random_surface(r, d.floor, true);
  ap.walls = random_surface(r, d.walls, false);
  ap.ceiling = random_surface(r, d.ceiling, false);
  ap.light_level = draw(r, d.light_level);
  ap.light_falloff = draw(r, d.light_falloff);
  ap.light_at_center = false;
  ap.light_pos = {uni(r, room.lo.x, room.hi.x), uni(r, room.lo.y, room.hi.y)};
  ap.seed = texture_seed;
  if (r.uniform() < 0.3)
    room.wall_height_m = uni(r, 2.2, 3.2);
  if (r.uniform() < 0.5)
    room.objects.clear();  // otherwise keep the room's own objects and add more
  const int extra = 2 + static_cast<int>(r.next_u64() % 7);
  for (int i = 0, tries = 0; i < extra && tries < 200; ++tries) {
    RoomObject o;
    o.cls = r.uniform() < 0.5 ? "bottle" : "tin_can";
    o.pos = {uni(r, room.lo.x, room.hi.x), uni(r, room.lo.y, room.hi.y)};
    if (!free_spot(room, o.pos, 0.06))
      continue;
    o.height_m = (o.cls == "bottle" ? 0.25 : 0.12) * draw(r, d.height_scale);
    o.diameter_m = (o.cls == "bottle" ? 0.07 : 0.066) * draw(r, d.diameter_scale);
    room.objects.push_back(o);
    ++i;
  }
  return room;
}

CameraRigParams random_rig(const CameraRigParams &base, const DomainRanges &d, Rng &r,
                           uint64_t noise_seed) {
  CameraRigParams p = base;
  p.exposure_ms = static_cast<float>(draw(r, d.exposure_ms));
  p.gain = static_cast<float>(draw(r, d.gain));
  p.pitch_deg = static_cast<float>(draw(r, d.pitch_deg)) + base.pitch_deg;
  p.read_noise_dn = static_cast<float>(draw(r, d.read_noise_dn));
  p.vignetting = static_cast<float>(draw(r, d.vignetting));
  p.blur_sigma_px = static_cast<float>(draw(r, d.blur_sigma_px));
  p.seed = noise_seed;
  return p;
}

// A pose facing one of the room's objects most of the time (frames with targets), else random.
bool random_pose(const FrameRenderer &fr, Rng &r, DronePose &p, FrameMotion &m) {
  const Room &room = fr.room();
  for (int tries = 0; tries < 200; ++tries) {
    p.x = static_cast<float>(uni(r, room.lo.x, room.hi.x));
    p.y = static_cast<float>(uni(r, room.lo.y, room.hi.y));
    p.z = static_cast<float>(uni(r, 0.25, 1.2));
    if (!free_spot(room, {p.x, p.y}, 0.12))
      continue;
    p.yaw_deg = static_cast<float>(uni(r, -180.0, 180.0));
    if (!room.objects.empty() && r.uniform() < 0.8) {
      const RoomObject &o = room.objects[r.next_u64() % room.objects.size()];
      p.yaw_deg = static_cast<float>(std::atan2(o.pos.y - p.y, o.pos.x - p.x) * 180.0 / kPi +
                                     uni(r, -35.0, 35.0));
    }
    if (!fr.pose_problem(p).empty())
      continue;
    const double speed = uni(r, 0.0, 1.0), dir = uni(r, -kPi, kPi);
    m.vx = static_cast<float>(speed * std::cos(dir));
    m.vy = static_cast<float>(speed * std::sin(dir));
    m.yaw_rate_dps = static_cast<float>(r.uniform() < 0.5 ? 0.0 : uni(r, -90.0, 90.0));
    return true;
  }
  return false;
}

void add_frame(const DatasetJob &j, const Frame &f, long id, const std::string &room_name,
               Coco &coco) {
  char name[32];
  std::snprintf(name, sizeof name, "%06ld.png", id);
  frame_write_image(j.out + "/" + name, f.image);
  coco.images.push_back({{"id", id},
                         {"file_name", name},
                         {"width", f.image.cols},
                         {"height", f.image.rows},
                         {"room", room_name},
                         {"split", j.test ? "test" : "train"}});
  for (const GtBox &b : f.boxes) {
    if (b.visible < j.min_visible || b.area_px < j.min_area)
      continue;
    coco.annotations.push_back(
        {{"id", ++coco.boxes},
         {"image_id", id},
         {"category_id", b.cls == "bottle" ? 1 : 2},
         {"bbox", {b.bbox[0], b.bbox[1], b.bbox[2], b.bbox[3]}},
         {"area", b.area_px},
         {"iscrowd", 0},
         {"visible", std::round(static_cast<double>(b.visible) * 1000.0) / 1000.0}});
  }
}

void write_coco(const DatasetJob &j, const Coco &coco) {
  const nlohmann::json doc = {
      {"info",
       {{"description", "scout-sim rendered AI-deck frames (docs/sim.md, Camera)"},
        {"split", j.test ? "test" : "train"},
        {"domain", j.domain->name},
        {"seed", j.seed}}},
      {"images", coco.images},
      {"annotations", coco.annotations},
      {"categories", {{{"id", 1}, {"name", "bottle"}}, {{"id", 2}, {"name", "tin_can"}}}}};
  const std::string path = j.out + "/annotations.json";
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f)
    throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  f << doc.dump() << "\n";
  if (!f)
    throw std::runtime_error("cannot write " + path + ": write failed");
}

}  // namespace

int cmd_dataset(int argc, char **argv, int first) {
  const CliArgs a(argc, argv, first,
                  {"--n", "--seed", "--out", "--split", "--min-visible", "--min-area", "--hfov",
                   "--pitch", "--exposure", "--gain", "--domain"},
                  {}, {"--rooms"});
  const DatasetJob j = parse_job(a);
  make_dirs(j.out);
  cv::setNumThreads(1);
  // Train and test draw from disjoint streams of the same seed, and their texture seeds are
  // even (train) or odd (test): no test frame repeats a train room variant or texture. The
  // shifted domain has its own streams and texture seeds (bit 62 of the stream, bit 30 of the
  // texture seed), so it repeats neither of the training domain's.
  const DomainRanges &dom = *j.domain;
  const uint64_t split = j.test ? 1 : 0;
  Coco coco;
  for (long id = 0, variant = 0; id < j.n; ++variant) {
    Rng r(j.seed, ((static_cast<uint64_t>(variant) << 1) | split) | dom.stream_bit);
    const Room &base = j.rooms[static_cast<size_t>(variant) % j.rooms.size()];
    const uint32_t tex =
        static_cast<uint32_t>(2 * (j.seed * 7919u + static_cast<uint32_t>(variant)) + split) ^
        dom.texture_flip;
    const Room room = random_room(base, dom, r, tex);
    FrameRenderer fr(room, random_rig(j.rig, dom, r, r.next_u64()));
    for (int k = 0; k < kFramesPerVariant && id < j.n; ++k) {
      DronePose p;
      FrameMotion m;
      if (!random_pose(fr, r, p, m))
        throw std::runtime_error("room \"" + room.name + "\": no free pose found for the camera");
      Frame f;
      fr.render(p, m, static_cast<uint64_t>(k), f);
      add_frame(j, f, id++, room.name, coco);
    }
  }
  write_coco(j, coco);
  std::printf(
      "wrote %ld frames (%s split, %s domain, %zu rooms) with %ld boxes to %s/ "
      "(annotations.json)\n",
      j.n, j.test ? "test" : "train", dom.name, j.rooms.size(), coco.boxes, j.out.c_str());
  return 0;
}

}  // namespace sim
