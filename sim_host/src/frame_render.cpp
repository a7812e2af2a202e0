#include "sim/frame_render.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "sim/rng.hpp"

namespace sim {
namespace {

constexpr float kPi = 3.14159265358979323846f;
constexpr float kDeg = kPi / 180.0f;
// Digital numbers for a white surface (radiance 1) at 10 ms exposure and gain 1.
constexpr float kDnScale = 200.0f;
constexpr int kMaxHitsPerColumn = 48;
constexpr float kFloorTexel = 0.02f;  // m (a small map stays in cache)
constexpr float kWallTexel = 0.02f;   // m

// ---- hashing and procedural textures ------------------------------------------------------

uint32_t hash3(uint32_t x, uint32_t y, uint32_t s) {
  uint32_t h = x * 0x8da6b343u ^ y * 0xd8163841u ^ s * 0xcb1ab31fu;
  h ^= h >> 15;
  h *= 0x2c1b3c6du;
  h ^= h >> 12;
  h *= 0x297a2d39u;
  h ^= h >> 15;
  return h;
}

float hash_unit(uint32_t x, uint32_t y, uint32_t s) {  // [-1, 1)
  return static_cast<float>(hash3(x, y, s) >> 8) * (2.0f / 16777216.0f) - 1.0f;
}

float smooth(float t) {
  return t * t * (3.0f - 2.0f * t);
}

// Value noise on a unit lattice, [-1, 1).
float value_noise(float x, float y, uint32_t seed) {
  const float fx = std::floor(x), fy = std::floor(y);
  const auto ix = static_cast<uint32_t>(static_cast<int32_t>(fx));
  const auto iy = static_cast<uint32_t>(static_cast<int32_t>(fy));
  const float tx = smooth(x - fx), ty = smooth(y - fy);
  const float a = hash_unit(ix, iy, seed), b = hash_unit(ix + 1, iy, seed);
  const float c = hash_unit(ix, iy + 1, seed), d = hash_unit(ix + 1, iy + 1, seed);
  return (a + (b - a) * tx) * (1 - ty) + (c + (d - c) * tx) * ty;
}

float fbm(float x, float y, uint32_t seed) {
  float sum = 0, amp = 0.55f, f = 1.0f;
  for (int o = 0; o < 4; ++o) {
    sum += amp * value_noise(x * f, y * f, seed + static_cast<uint32_t>(o) * 101u);
    amp *= 0.5f;
    f *= 2.03f;
  }
  return sum;
}

// Texture value around 0 (roughly [-1, 1]) at surface coordinates (x, y), m.
float texture_at(const Surface &s, float x, float y, uint32_t seed) {
  const float sc = static_cast<float>(s.scale_m);
  switch (s.texture) {
    case Surface::Texture::kPlain:
      return 0.0f;
    case Surface::Texture::kNoise:
      return fbm(x / sc, y / sc, seed);
    case Surface::Texture::kTiles: {
      const float u = x / sc, v = y / sc;
      const float fu = u - std::floor(u), fv = v - std::floor(v);
      const float grout = 0.04f;
      if (fu < grout || fv < grout)
        return -1.0f;
      const auto tu = static_cast<uint32_t>(static_cast<int32_t>(std::floor(u)));
      const auto tv = static_cast<uint32_t>(static_cast<int32_t>(std::floor(v)));
      return 0.35f * hash_unit(tu, tv, seed) + 0.25f * fbm(x / (0.3f * sc), y / (0.3f * sc), seed);
    }
    case Surface::Texture::kPlanks: {
      const float v = y / sc;
      const float row = std::floor(v);
      const auto r = static_cast<uint32_t>(static_cast<int32_t>(row));
      const float len = 6.0f * sc;
      const float u = x / len + 0.37f * static_cast<float>(r % 7u);
      const auto plank = static_cast<uint32_t>(static_cast<int32_t>(std::floor(u)));
      if (v - row < 0.03f || u - std::floor(u) < 0.005f)
        return -1.0f;
      const float grain = fbm(x / (2.0f * sc), y / (0.08f * sc), seed + 7u);
      return 0.45f * hash_unit(plank, r, seed) + 0.45f * grain;
    }
  }
  return 0.0f;
}

float albedo_at(const Surface &s, float x, float y, uint32_t seed) {
  const float a = static_cast<float>(s.brightness) *
                  (1.0f + static_cast<float>(s.contrast) * texture_at(s, x, y, seed));
  return std::clamp(a, 0.0f, 1.0f);
}

// ---- the scene -------------------------------------------------------------------------------

struct Light {
  float x = 0, y = 0, z = 2.5f;
  float level = 1, falloff = 0.3f;
  // Illumination of a point (no orientation term), relative to the floor under the light.
  float at(float px, float py, float pz) const {
    const float dx = px - x, dy = py - y, dz = pz - z;
    const float d2 = dx * dx + dy * dy + dz * dz + 1e-4f;
    return level * ((1.0f - falloff) + falloff * std::min(2.0f, z * z / d2));
  }
};

struct WallSeg {
  float ax, ay, bx, by, len, s0;  // s0: offset of the segment in the wall texture, m
  float z1;                       // top, m
};

struct BoxPrism {
  float cx, cy, c, s, hx, hy;  // centre, rotation (cos, sin), half sizes
  float z1;
  float albedo;
};

enum class Material : uint8_t {
  kPillar,
  kBottleGlass,
  kBottleLabel,
  kBottleCap,
  kCanBody,
  kCanRim
};

struct Cyl {
  float cx, cy, r, z0, z1;
  Material mat;
  int16_t object;  // -1 = obstacle
  float albedo;
  float albedo2;  // secondary (label ink, lid)
  float phase;    // per-object pattern phase
};

struct ObjectDesc {  // one room object: its sections are cyls[first, first + count)
  int first = 0, count = 0;
  float cx = 0, cy = 0, r = 0, h = 0;
};

enum class Kind : uint8_t { kWall, kBox, kCyl };

struct Hit {
  float t_in, t_out, z0, z1;
  uint16_t prim;
  Kind kind;
  uint8_t face;  // box: entering edge; wall: unused
  float lambda;  // wall: position along the segment, 0..1
};

enum class Surf : uint8_t { kSide, kTop, kBottom };

void add_bottle(std::vector<Cyl> &cyls, float cx, float cy, float h, float d, int16_t obj,
                uint32_t seed) {
  const float zs = h / 0.25f, rs = d / 0.07f;
  // Profile of a 0.5 l PET bottle: body, label band, shoulder steps, neck, cap.
  struct Sec {
    float z0, z1, r;
    Material m;
  };
  const Sec secs[] = {{0.000f, 0.075f, 0.0350f, Material::kBottleGlass},
                      {0.075f, 0.145f, 0.0352f, Material::kBottleLabel},
                      {0.145f, 0.170f, 0.0350f, Material::kBottleGlass},
                      {0.170f, 0.185f, 0.0315f, Material::kBottleGlass},
                      {0.185f, 0.198f, 0.0255f, Material::kBottleGlass},
                      {0.198f, 0.208f, 0.0185f, Material::kBottleGlass},
                      {0.208f, 0.232f, 0.0135f, Material::kBottleGlass},
                      {0.232f, 0.250f, 0.0150f, Material::kBottleCap}};
  const float glass = 0.35f + 0.25f * (0.5f + 0.5f * hash_unit(seed, 1, 11));
  const float label = 0.65f + 0.3f * (0.5f + 0.5f * hash_unit(seed, 2, 11));
  const float cap = 0.15f + 0.5f * (0.5f + 0.5f * hash_unit(seed, 3, 11));
  for (const Sec &s : secs) {
    Cyl c{cx, cy, s.r * rs, s.z0 * zs, s.z1 * zs, s.m, obj, glass, label, 0};
    if (s.m == Material::kBottleCap)
      c.albedo = cap;
    c.phase = 6.283f * (0.5f + 0.5f * hash_unit(seed, 4, 11));
    cyls.push_back(c);
  }
}

void add_can(std::vector<Cyl> &cyls, float cx, float cy, float h, float d, int16_t obj,
             uint32_t seed) {
  const float r = 0.5f * d, rim = 0.05f * h;
  const float body = 0.35f + 0.35f * (0.5f + 0.5f * hash_unit(seed, 5, 13));
  const float ink = 0.1f + 0.5f * (0.5f + 0.5f * hash_unit(seed, 6, 13));
  const float phase = 6.283f * (0.5f + 0.5f * hash_unit(seed, 7, 13));
  cyls.push_back({cx, cy, r, 0.0f, rim, Material::kCanRim, obj, 0.7f, 0.6f, phase});
  cyls.push_back({cx, cy, 0.985f * r, rim, h - rim, Material::kCanBody, obj, body, ink, phase});
  cyls.push_back({cx, cy, r, h - rim, h, Material::kCanRim, obj, 0.7f, 0.6f, phase});
}

// A float image of a surface over a rectangle, one texel per `texel` m, light baked in.
struct SurfaceMap {
  float x0 = 0, y0 = 0, inv = 1;
  int nx = 0, ny = 0;
  std::vector<float> v;
  float at(float x, float y) const {
    int ix = static_cast<int>((x - x0) * inv), iy = static_cast<int>((y - y0) * inv);
    ix = std::clamp(ix, 0, nx - 1);
    iy = std::clamp(iy, 0, ny - 1);
    return v[static_cast<size_t>(iy) * static_cast<size_t>(nx) + static_cast<size_t>(ix)];
  }
  // Column-major variant (walls: one pixel column walks along z at a fixed s).
  float at_cm(float x, float y) const {
    int ix = static_cast<int>((x - x0) * inv), iy = static_cast<int>((y - y0) * inv);
    ix = std::clamp(ix, 0, nx - 1);
    iy = std::clamp(iy, 0, ny - 1);
    return v[static_cast<size_t>(ix) * static_cast<size_t>(ny) + static_cast<size_t>(iy)];
  }
};

int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace

float object_height_m(const RoomObject &o) {
  if (o.height_m > 0)
    return static_cast<float>(o.height_m);
  return o.cls == "bottle" ? 0.25f : 0.12f;
}

float object_diameter_m(const RoomObject &o) {
  if (o.diameter_m > 0)
    return static_cast<float>(o.diameter_m);
  return o.cls == "bottle" ? 0.07f : 0.066f;
}

struct FrameRenderer::Impl {
  const Room room;  // a copy: the renderer outlives temporaries
  CameraModel cam;
  int W, H;            // output frame
  int IW = 0, IH = 0;  // ideal (level, undistorted) image; stored column-major: IW rows of IH
  float ifx = 0, icx = 0, icy = 0;
  float ceil_z = 2.5f;
  Light light;
  std::vector<WallSeg> walls;
  std::vector<BoxPrism> boxes;
  std::vector<Cyl> cyls;
  std::vector<ObjectDesc> objects;
  SurfaceMap floor_map, ceil_map, wall_tex;
  // Per ideal column a = (u - cx) / f and k = 1 / sqrt(1 + a^2); per row b and 1 / b.
  std::vector<float> col_a, col_k, row_b, inv_b;
  struct LensTap {
    int32_t index;  // ideal sample (u0, v0) in the column-major ideal image
    float a, b;     // fractions along u and v
  };
  std::vector<LensTap> lens;     // output pixel -> ideal image (pitch + distortion)
  std::vector<int32_t> nearest;  // output pixel -> ideal index (ids)
  // Its inverse: the output pixels of ideal index k are inv_pix[inv_start[k] .. inv_start[k+1]).
  std::vector<int32_t> inv_start, inv_pix;
  std::vector<int> col_omin, col_omax;  // per ideal column: rows holding object pixels (shade)
  std::vector<uint8_t> in_frame;        // ideal pixel seen by the output frame
  cv::Mat vignette;                     // CV_32F output gain
  std::vector<float> gauss;             // 65536 N(0, 1) samples
  std::vector<float> noise;             // per frame: one N(0, 1) sample per output pixel

  // Per-frame buffers.
  std::vector<Hit> hits;
  std::vector<int> nhits;
  std::vector<float> dirx, diry;
  cv::Mat ideal, depth, blurred, remapped, optics, signal;  // ideal/depth: CV_32F IW x IH
  std::vector<uint8_t> ids;                                 // ideal, 0 = none, 1 + object index
  std::vector<int> vis_count;
  bool shading = true;  // false: shade() fills depth and ids only (ground truth without pixels)
  Eigen::Isometry3f level;
  float ex = 0, ey = 0, ez = 0, cyaw = 1, syaw = 0;

  Impl(const Room &r, const CameraRigParams &rig) : room(r), cam(rig), W(rig.width), H(rig.height) {
    build_scene();
    build_lens();
    build_sensor();
  }

  // The surface textures are built on the first shaded frame: the ground truth alone (the
  // oracle's path) never needs them, and they are the most expensive part of construction.
  bool textures_built = false;
  void ensure_textures() {
    if (!textures_built)
      build_textures();
    textures_built = true;
  }

  // ---- construction ----

  // The inverse of `nearest` (a counting sort of the output pixels by ideal index), so that the
  // ground truth visits the object pixels only.
  void build_inverse() {
    const size_t ni = static_cast<size_t>(IW) * static_cast<size_t>(IH);
    inv_start.assign(ni + 1, 0);
    for (const int32_t k : nearest)
      ++inv_start[static_cast<size_t>(k) + 1];
    for (size_t i = 0; i < ni; ++i)
      inv_start[i + 1] += inv_start[i];
    std::vector<int32_t> next(inv_start.begin(), inv_start.end() - 1);
    inv_pix.resize(nearest.size());
    for (size_t p = 0; p < nearest.size(); ++p)
      inv_pix[static_cast<size_t>(next[static_cast<size_t>(nearest[p])]++)] =
          static_cast<int32_t>(p);
    col_omin.assign(static_cast<size_t>(IW), IH);
    col_omax.assign(static_cast<size_t>(IW), -1);
  }

  void build_scene() {
    const float wh = static_cast<float>(room.wall_height());
    ceil_z = room.ceiling_m > 0 ? static_cast<float>(room.ceiling_m) : wh;
    const Appearance &ap = room.appearance;
    light.level = static_cast<float>(ap.light_level);
    light.falloff = static_cast<float>(ap.light_falloff);
    light.x =
        static_cast<float>(ap.light_at_center ? 0.5 * (room.lo.x + room.hi.x) : ap.light_pos.x);
    light.y =
        static_cast<float>(ap.light_at_center ? 0.5 * (room.lo.y + room.hi.y) : ap.light_pos.y);
    light.z = std::max(0.5f, ceil_z - 0.05f);
    float s0 = 0;
    for (const auto &line : room.walls)
      for (size_t i = 1; i < line.size(); ++i) {
        WallSeg w{static_cast<float>(line[i - 1].x),
                  static_cast<float>(line[i - 1].y),
                  static_cast<float>(line[i].x),
                  static_cast<float>(line[i].y),
                  0,
                  s0,
                  wh};
        w.len = std::hypot(w.bx - w.ax, w.by - w.ay);
        s0 += w.len;
        walls.push_back(w);
      }
    for (size_t i = 0; i < room.obstacles.size(); ++i)
      add_obstacle(room.obstacles[i], static_cast<uint32_t>(i), wh);
    for (size_t i = 0; i < room.objects.size(); ++i)
      add_object(room.objects[i], static_cast<int16_t>(i));
  }

  void add_obstacle(const Obstacle &o, uint32_t i, float wh) {
    const float z1 = o.height_m > 0 ? static_cast<float>(o.height_m) : wh;
    const float albedo = 0.25f + 0.2f * (1.0f + hash_unit(i, 9, room.appearance.seed));
    if (o.kind == Obstacle::Kind::kCircle) {
      cyls.push_back({static_cast<float>(o.center.x), static_cast<float>(o.center.y),
                      static_cast<float>(o.radius), 0.0f, z1, Material::kPillar, -1, albedo, 0, 0});
      return;
    }
    const float a = static_cast<float>(o.angle_deg) * kDeg;
    boxes.push_back({static_cast<float>(o.center.x), static_cast<float>(o.center.y), std::cos(a),
                     std::sin(a), 0.5f * static_cast<float>(o.size.x),
                     0.5f * static_cast<float>(o.size.y), z1, albedo});
  }

  void add_object(const RoomObject &o, int16_t i) {
    ObjectDesc d;
    d.first = static_cast<int>(cyls.size());
    d.cx = static_cast<float>(o.pos.x);
    d.cy = static_cast<float>(o.pos.y);
    d.h = object_height_m(o);
    const float dia = object_diameter_m(o);
    d.r = 0.5f * dia * 1.01f;
    const uint32_t seed = hash3(static_cast<uint32_t>(i), 77, room.appearance.seed);
    if (o.cls == "bottle")
      add_bottle(cyls, d.cx, d.cy, d.h, dia, i, seed);
    else
      add_can(cyls, d.cx, d.cy, d.h, dia, i, seed);
    d.count = static_cast<int>(cyls.size()) - d.first;
    objects.push_back(d);
  }

  // Ideal image extent: every output pixel's ray, turned into the level camera, must land in it.
  void build_lens() {
    const float pitch = cam.params().pitch_deg * kDeg;
    const float pc = std::cos(pitch), ps = std::sin(pitch);
    std::vector<Eigen::Vector2f> pin(static_cast<size_t>(W) * static_cast<size_t>(H));
    float umin = 1e9f, umax = -1e9f, vmin = 1e9f, vmax = -1e9f;
    for (int v = 0; v < H; ++v)
      for (int u = 0; u < W; ++u) {
        // Scalar math: these loops run once per renderer, and Eigen is slow without optimisation.
        float xu, yu;
        undistort((static_cast<float>(u) - cam.cx()) / cam.fx(),
                  (static_cast<float>(v) - cam.cy()) / cam.fx(), xu, yu);
        const float dy = pc * yu - ps, dz = ps * yu + pc;  // pitch: rx * (xu, yu, 1)
        if (!(dz > 0.15f * std::sqrt(xu * xu + yu * yu + 1.0f)))
          throw std::invalid_argument(
              "camera: pitch_deg turns part of the view too close to vertical to render");
        const Eigen::Vector2f q(xu / dz, dy / dz);
        pin[static_cast<size_t>(v) * static_cast<size_t>(W) + static_cast<size_t>(u)] = q;
        umin = std::min(umin, q.x());
        umax = std::max(umax, q.x());
        vmin = std::min(vmin, q.y());
        vmax = std::max(vmax, q.y());
      }
    ifx = cam.fx();
    const float margin = 3.0f;
    icx = -umin * ifx + margin;
    icy = -vmin * ifx + margin;
    IW = static_cast<int>(std::ceil((umax - umin) * ifx + 2 * margin)) + 1;
    IH = static_cast<int>(std::ceil((vmax - vmin) * ifx + 2 * margin)) + 1;
    cv::Mat mx(H, W, CV_32F), my(H, W, CV_32F);
    nearest.resize(static_cast<size_t>(W) * static_cast<size_t>(H));
    for (int v = 0; v < H; ++v)
      for (int u = 0; u < W; ++u) {
        const size_t i = static_cast<size_t>(v) * static_cast<size_t>(W) + static_cast<size_t>(u);
        const float iu = pin[i].x() * ifx + icx, iv = pin[i].y() * ifx + icy;
        // Transposed storage: image x = ideal row (v), image y = ideal column (u).
        mx.at<float>(v, u) = iv;
        my.at<float>(v, u) = iu;
        nearest[i] =
            static_cast<int32_t>(std::lround(iu)) * IH + static_cast<int32_t>(std::lround(iv));
      }
    build_lens_map(mx, my);
    build_inverse();
    col_a.resize(static_cast<size_t>(IW));
    col_k.resize(static_cast<size_t>(IW));
    row_b.resize(static_cast<size_t>(IH));
    for (int u = 0; u < IW; ++u) {
      col_a[static_cast<size_t>(u)] = (static_cast<float>(u) - icx) / ifx;
      col_k[static_cast<size_t>(u)] =
          1.0f / std::sqrt(1.0f + col_a[static_cast<size_t>(u)] * col_a[static_cast<size_t>(u)]);
    }
    inv_b.resize(static_cast<size_t>(IH));
    for (int v = 0; v < IH; ++v) {
      const float b = (static_cast<float>(v) - icy) / ifx;
      row_b[static_cast<size_t>(v)] = b;
      inv_b[static_cast<size_t>(v)] = b != 0 ? 1.0f / b : 0.0f;
    }
    build_in_frame(pc, ps);
  }

  // Bilinear lens map: per output pixel the ideal sample's index and its two fractions.
  void build_lens_map(const cv::Mat &mx, const cv::Mat &my) {
    lens.resize(static_cast<size_t>(W) * static_cast<size_t>(H));
    for (int v = 0; v < H; ++v)
      for (int u = 0; u < W; ++u) {
        const float iv = mx.at<float>(v, u), iu = my.at<float>(v, u);
        const int u0 = std::clamp(static_cast<int>(std::floor(iu)), 0, IW - 2);
        const int v0 = std::clamp(static_cast<int>(std::floor(iv)), 0, IH - 2);
        LensTap &t = lens[static_cast<size_t>(v) * static_cast<size_t>(W) + static_cast<size_t>(u)];
        t.index = u0 * IH + v0;
        t.a = std::clamp(iu - static_cast<float>(u0), 0.0f, 1.0f);
        t.b = std::clamp(iv - static_cast<float>(v0), 0.0f, 1.0f);
      }
  }

  // Inverse of distort() on the normalised radius (Newton), as CameraModel::undistort.
  void undistort(float xd, float yd, float &xu, float &yu) const {
    const float k1 = cam.params().k1, k2 = cam.params().k2;
    const float rd = std::sqrt(xd * xd + yd * yd);
    float r = rd;
    for (int i = 0; i < 20 && rd > 1e-9f; ++i) {
      const float r2 = r * r;
      const float step = (r * (1.0f + k1 * r2 + k2 * r2 * r2) - rd) /
                         (1.0f + 3.0f * k1 * r2 + 5.0f * k2 * r2 * r2);
      r -= step;
      if (std::fabs(step) < 1e-7f * (1.0f + r))
        break;
    }
    const float f = rd > 1e-9f ? r / rd : 1.0f;
    xu = xd * f;
    yu = yd * f;
  }

  void build_in_frame(float pc, float ps) {
    in_frame.assign(static_cast<size_t>(IW) * static_cast<size_t>(IH), 0);
    const float k1 = cam.params().k1, k2 = cam.params().k2, f = cam.fx();
    for (int u = 0; u < IW; ++u)
      for (int v = 0; v < IH; ++v) {
        // The level ray (a, b, 1) in the pitched camera: rx^T * (a, b, 1).
        const float a = col_a[static_cast<size_t>(u)], b = row_b[static_cast<size_t>(v)];
        const float y = pc * b + ps, z = -ps * b + pc;
        if (!(z > 1e-3f))
          continue;
        const float xu = a / z, yu = y / z, r2 = xu * xu + yu * yu;
        const float d = 1.0f + k1 * r2 + k2 * r2 * r2;
        const float px = f * xu * d + cam.cx(), py = f * yu * d + cam.cy();
        if (px >= -0.5f && px < static_cast<float>(W) - 0.5f && py >= -0.5f &&
            py < static_cast<float>(H) - 0.5f)
          in_frame[static_cast<size_t>(u) * static_cast<size_t>(IH) + static_cast<size_t>(v)] = 1;
      }
  }

  void fill_map(SurfaceMap &m, const Surface &s, float texel, float z, float orient,
                uint32_t seed) {
    const float x0 = static_cast<float>(room.lo.x) - 0.1f,
                y0 = static_cast<float>(room.lo.y) - 0.1f;
    const float w = static_cast<float>(room.hi.x - room.lo.x) + 0.2f;
    const float h = static_cast<float>(room.hi.y - room.lo.y) + 0.2f;
    // Keep a map under 4 M texels (very large rooms get coarser texels).
    while ((w / texel) * (h / texel) > 4.0e6f)
      texel *= 2;
    m.x0 = x0;
    m.y0 = y0;
    m.inv = 1.0f / texel;
    m.nx = static_cast<int>(std::ceil(w / texel)) + 1;
    m.ny = static_cast<int>(std::ceil(h / texel)) + 1;
    m.v.resize(static_cast<size_t>(m.nx) * static_cast<size_t>(m.ny));
    for (int iy = 0; iy < m.ny; ++iy)
      for (int ix = 0; ix < m.nx; ++ix) {
        const float x = x0 + (static_cast<float>(ix) + 0.5f) * texel;
        const float y = y0 + (static_cast<float>(iy) + 0.5f) * texel;
        m.v[static_cast<size_t>(iy) * static_cast<size_t>(m.nx) + static_cast<size_t>(ix)] =
            albedo_at(s, x, y, seed) * light.at(x, y, z) * orient * kDnScale;
      }
  }

  void build_textures() {
    const Appearance &ap = room.appearance;
    fill_map(floor_map, ap.floor, kFloorTexel, 0.0f, 1.0f, ap.seed * 3u + 1u);
    fill_map(ceil_map, ap.ceiling, kWallTexel, ceil_z, 0.45f, ap.seed * 3u + 2u);
    // Wall texture: albedo only (the light depends on the point), s along the walls, z up.
    float total = 0;
    for (const auto &w : walls)
      total = std::max(total, w.s0 + w.len);
    float texel = kWallTexel;
    const float wh = static_cast<float>(room.wall_height());
    while ((total / texel) * (wh / texel) > 4.0e6f)
      texel *= 2;
    SurfaceMap &t = wall_tex;
    t.x0 = 0;
    t.y0 = 0;
    t.inv = 1.0f / texel;
    t.nx = static_cast<int>(std::ceil(total / texel)) + 1;
    t.ny = static_cast<int>(std::ceil(wh / texel)) + 1;
    t.v.resize(static_cast<size_t>(t.nx) * static_cast<size_t>(t.ny));
    for (int iz = 0; iz < t.ny; ++iz)
      for (int is = 0; is < t.nx; ++is)
        t.v[static_cast<size_t>(is) * static_cast<size_t>(t.ny) + static_cast<size_t>(iz)] =
            albedo_at(ap.walls, (static_cast<float>(is) + 0.5f) * texel,
                      (static_cast<float>(iz) + 0.5f) * texel, ap.seed * 3u + 3u) *
            0.8f * kDnScale;
    // The light at each texel's point of the wall it belongs to.
    for (const WallSeg &w : walls) {
      const int i0 = static_cast<int>(w.s0 / texel),
                i1 = std::min(t.nx - 1, static_cast<int>((w.s0 + w.len) / texel));
      for (int is = i0; is <= i1; ++is) {
        const float lam =
            std::clamp(((static_cast<float>(is) + 0.5f) * texel - w.s0) / w.len, 0.0f, 1.0f);
        const float px = w.ax + lam * (w.bx - w.ax), py = w.ay + lam * (w.by - w.ay);
        for (int iz = 0; iz < t.ny; ++iz)
          t.v[static_cast<size_t>(is) * static_cast<size_t>(t.ny) + static_cast<size_t>(iz)] *=
              light.at(px, py, (static_cast<float>(iz) + 0.5f) * texel);
      }
    }
  }

  void build_sensor() {
    const CameraRigParams &p = cam.params();
    vignette.create(H, W, CV_32F);
    const float rc2 = cam.cx() * cam.cx() + cam.cy() * cam.cy();
    for (int v = 0; v < H; ++v)
      for (int u = 0; u < W; ++u) {
        const float du = static_cast<float>(u) - cam.cx(), dv = static_cast<float>(v) - cam.cy();
        const float r2 = (du * du + dv * dv) / rc2;  // 1 at the corner
        vignette.at<float>(v, u) = 1.0f - p.vignetting * r2 * (0.6f + 0.4f * r2);
      }
    Rng g(0x5CA1AB1Eull, 17);
    gauss.resize(65536);
    for (float &x : gauss)
      x = static_cast<float>(g.gauss());
    hits.resize(static_cast<size_t>(IW) * kMaxHitsPerColumn);
    nhits.resize(static_cast<size_t>(IW));
    dirx.resize(static_cast<size_t>(IW));
    diry.resize(static_cast<size_t>(IW));
    ideal.create(IW, IH, CV_32F);
    depth.create(IW, IH, CV_32F);
    ids.resize(static_cast<size_t>(IW) * static_cast<size_t>(IH));
  }

  // ---- per frame: trace ----

  void setup(const DronePose &pose) {
    level = cam.level_pose(pose);
    ex = level.translation().x();
    ey = level.translation().y();
    ez = level.translation().z();
    cyaw = std::cos(pose.yaw_deg * kDeg);
    syaw = std::sin(pose.yaw_deg * kDeg);
  }

  static void push(Hit *h, int &n, const Hit &x) {
    if (n < kMaxHitsPerColumn)
      h[n++] = x;
  }

  void trace_walls(float dx, float dy, Hit *h, int &n) const {
    for (size_t i = 0; i < walls.size(); ++i) {
      const WallSeg &w = walls[i];
      const float sx = w.bx - w.ax, sy = w.by - w.ay;
      const float den = dx * sy - dy * sx;
      if (std::fabs(den) < 1e-9f)
        continue;
      const float qx = w.ax - ex, qy = w.ay - ey;
      const float t = (qx * sy - qy * sx) / den;
      const float lam = (qx * dy - qy * dx) / den;
      if (t > 1e-4f && lam >= 0.0f && lam <= 1.0f)
        push(h, n, {t, t, 0.0f, w.z1, static_cast<uint16_t>(i), Kind::kWall, 0, lam});
    }
  }

  void trace_boxes(float dx, float dy, Hit *h, int &n) const {
    for (size_t i = 0; i < boxes.size(); ++i) {
      const BoxPrism &b = boxes[i];
      // Ray in the box's frame.
      const float px = (ex - b.cx) * b.c + (ey - b.cy) * b.s;
      const float py = -(ex - b.cx) * b.s + (ey - b.cy) * b.c;
      const float qx = dx * b.c + dy * b.s, qy = -dx * b.s + dy * b.c;
      float t0 = -1e30f, t1 = 1e30f;
      uint8_t face = 0;
      if (!slab(px, qx, b.hx, t0, t1, face, 0) || !slab(py, qy, b.hy, t0, t1, face, 2))
        continue;
      if (t1 > 1e-4f)
        push(h, n,
             {std::max(t0, 0.0f), t1, 0.0f, b.z1, static_cast<uint16_t>(i), Kind::kBox, face, 0});
    }
  }

  // Clips [t0, t1] to |p + t q| <= half; `face` gets the entering side (base: -, base + 1: +).
  static bool slab(float p, float q, float half, float &t0, float &t1, uint8_t &face,
                   uint8_t base) {
    if (std::fabs(q) < 1e-9f)
      return std::fabs(p) <= half;
    float a = (-half - p) / q, b = (half - p) / q;
    uint8_t f = base;
    if (a > b) {
      std::swap(a, b);
      f = static_cast<uint8_t>(base + 1);
    }
    if (a > t0) {
      t0 = a;
      face = f;
    }
    t1 = std::min(t1, b);
    return t0 <= t1;
  }

  static bool circle(float mx, float my, float dx, float dy, float r, float &t0, float &t1) {
    const float tc = mx * dx + my * dy;
    const float p2 = mx * mx + my * my - tc * tc;
    if (p2 > r * r)
      return false;
    const float hh = std::sqrt(r * r - p2);
    t0 = tc - hh;
    t1 = tc + hh;
    return t1 > 1e-4f;
  }

  void trace_cyls(float dx, float dy, Hit *h, int &n) const {
    for (size_t i = 0; i < cyls.size(); ++i) {
      const Cyl &c = cyls[i];
      if (c.object >= 0)
        continue;  // objects: below, behind their bounding circle
      float t0, t1;
      if (circle(c.cx - ex, c.cy - ey, dx, dy, c.r, t0, t1))
        push(h, n,
             {std::max(t0, 0.0f), t1, c.z0, c.z1, static_cast<uint16_t>(i), Kind::kCyl, 0, 0});
    }
    for (const ObjectDesc &o : objects) {
      float t0, t1;
      if (!circle(o.cx - ex, o.cy - ey, dx, dy, o.r, t0, t1))
        continue;
      for (int k = o.first; k < o.first + o.count; ++k) {
        const Cyl &c = cyls[static_cast<size_t>(k)];
        if (circle(c.cx - ex, c.cy - ey, dx, dy, c.r, t0, t1))
          push(h, n,
               {std::max(t0, 0.0f), t1, c.z0, c.z1, static_cast<uint16_t>(k), Kind::kCyl, 0, 0});
      }
    }
  }

  void trace() {
    for (int u = 0; u < IW; ++u) {
      const size_t cu = static_cast<size_t>(u);
      // Column direction: level camera (a, 0, 1) -> world; forward (c, s), right (s, -c).
      const float a = col_a[cu], k = col_k[cu];
      const float dx = (cyaw + a * syaw) * k, dy = (syaw - a * cyaw) * k;
      dirx[cu] = dx;
      diry[cu] = dy;
      Hit *h = &hits[cu * kMaxHitsPerColumn];
      int n = 0;
      trace_walls(dx, dy, h, n);
      trace_boxes(dx, dy, h, n);
      trace_cyls(dx, dy, h, n);
      std::sort(h, h + n, [](const Hit &p, const Hit &q) {
        return p.t_in < q.t_in || (p.t_in == q.t_in && p.prim < q.prim);
      });
      nhits[cu] = n;
    }
  }

  // ---- per frame: shade ----

  float side_light(float nx, float ny, float px, float py) const {
    const float lx = light.x - px, ly = light.y - py;
    const float inv = 1.0f / std::sqrt(lx * lx + ly * ly + 1e-6f);
    return 0.55f + 0.45f * std::max(0.0f, (nx * lx + ny * ly) * inv);
  }

  float shade_box(const Hit &x, Surf surf, float t, float z, float dx, float dy) const {
    const BoxPrism &b = boxes[x.prim];
    const float px = ex + t * dx, py = ey + t * dy;
    const float grain =
        1.0f + 0.06f * hash_unit(static_cast<uint32_t>(px * 50.0f + 1e4f),
                                 static_cast<uint32_t>((py + z) * 50.0f + 1e4f), x.prim);
    if (surf != Surf::kSide)
      return b.albedo * grain * light.at(px, py, z) * (surf == Surf::kTop ? 1.0f : 0.3f) * kDnScale;
    // Face normal in the world: local -x, +x, -y, +y.
    const float lnx = x.face == 0 ? -1.0f : x.face == 1 ? 1.0f : 0.0f;
    const float lny = x.face == 2 ? -1.0f : x.face == 3 ? 1.0f : 0.0f;
    const float nx = lnx * b.c - lny * b.s, ny = lnx * b.s + lny * b.c;
    return b.albedo * grain * light.at(px, py, z) * side_light(nx, ny, px, py) * kDnScale;
  }

  float shade_cyl(const Hit &x, Surf surf, float t, float z, float dx, float dy) const {
    const Cyl &c = cyls[x.prim];
    const float px = ex + t * dx, py = ey + t * dy;
    const float E = light.at(px, py, z) * kDnScale;
    float rx = (px - c.cx) / c.r, ry = (py - c.cy) / c.r;
    if (surf != Surf::kSide)
      return cap_albedo(c, std::sqrt(rx * rx + ry * ry)) * E * (surf == Surf::kTop ? 1.0f : 0.3f);
    const float inv = 1.0f / std::sqrt(rx * rx + ry * ry + 1e-12f);
    rx *= inv;
    ry *= inv;
    if (c.mat == Material::kPillar)  // matt: no pattern, no highlight
      return c.albedo * side_light(rx, ry, px, py) * E;
    const float phi = std::atan2(ry, rx);
    const float diffuse = side_light(rx, ry, px, py);
    // Specular term (plastic and metal): half vector of the view and the light, horizontal.
    float lx = light.x - px, ly = light.y - py;
    const float li = 1.0f / std::sqrt(lx * lx + ly * ly + 1e-6f);
    lx = lx * li - dx;
    ly = ly * li - dy;
    const float hi = 1.0f / std::sqrt(lx * lx + ly * ly + 1e-6f);
    const float nh = std::max(0.0f, (rx * lx + ry * ly) * hi);
    const float nh4 = nh * nh * nh * nh, nh16 = nh4 * nh4 * nh4 * nh4;
    return (side_albedo(c, phi, z) * diffuse + spec_of(c.mat) * nh16 * nh16) * E;
  }

  static float spec_of(Material m) {
    switch (m) {
      case Material::kBottleGlass:
        return 0.9f;
      case Material::kCanBody:
        return 0.5f;
      case Material::kCanRim:
        return 1.2f;
      default:
        return 0.1f;
    }
  }

  static float cap_albedo(const Cyl &c, float rr) {
    if (c.mat == Material::kCanRim)  // lid: a bright rim, a dark groove, the pressed centre
      return rr > 0.9f ? 0.75f : rr > 0.8f ? 0.3f : 0.55f;
    return c.albedo;
  }

  static float side_albedo(const Cyl &c, float phi, float z) {
    switch (c.mat) {
      case Material::kBottleLabel: {  // printed band: bars of text at a few angles
        const float q = std::sin(7.0f * phi + c.phase) * std::sin(31.0f * z + c.phase);
        return q > 0.55f ? c.albedo2 * 0.35f : c.albedo2;
      }
      case Material::kCanBody: {
        const float q = 0.5f + 0.5f * std::sin(3.0f * phi + c.phase);
        return c.albedo * (1.0f - q) + c.albedo2 * q;
      }
      default:
        return c.albedo;
    }
  }

  // Per column: the floor and the ceiling first, then every prism's rows with a depth test
  // (horizontal distance t per row), so each loop shades one kind of surface.
  void shade(std::vector<int> &vis) {
    vis.assign(objects.size(), 0);
    for (int u = 0; u < IW; ++u) {
      const size_t cu = static_cast<size_t>(u);
      Column c{u,
               col_k[cu],
               dirx[cu],
               diry[cu],
               ideal.ptr<float>(u),
               depth.ptr<float>(u),
               &ids[cu * static_cast<size_t>(IH)],
               IH,
               -1};
      const Hit *h = &hits[cu * kMaxHitsPerColumn];
      const int n = nhits[cu];
      col_omin[cu] = IH;
      col_omax[cu] = -1;
      if (!shading && !hits_object(h, n)) {  // ground truth only: no object pixel in this column
        std::fill(c.id, c.id + IH, uint8_t{0});
        continue;
      }
      // The nearest wall hides everything behind it that is not taller than it: shade its
      // rows once, the floor and the ceiling only where it does not cover them.
      int w = 0;
      while (w < n && h[w].kind != Kind::kWall)
        ++w;
      int wv0 = 0, wv1 = -1;
      if (w < n)
        rows(row_at(c, h[w].t_in, h[w].z1), row_at(c, h[w].t_in, h[w].z0), wv0, wv1);
      background(c, 0, wv0 - 1);
      background(c, wv1 + 1, IH - 1);
      if (w < n)
        paint_wall(c, h[w], wv0, wv1);
      for (int i = 0; i < n; ++i)
        if (i != w && (w >= n || h[i].t_in < h[w].t_in || h[i].z1 > h[w].z1))
          paint(c, h[i]);
      const uint8_t *inf = &in_frame[cu * static_cast<size_t>(IH)];
      for (int v = c.omin; v <= c.omax; ++v)
        if (c.id[v] != 0)
          vis[c.id[v] - 1u] += inf[v];
      col_omin[cu] = c.omin;
      col_omax[cu] = c.omax;
    }
  }

  // Whether a column's hits include an object (a cylinder of one of the room's objects).
  bool hits_object(const Hit *h, int n) const {
    for (int i = 0; i < n; ++i)
      if (h[i].kind == Kind::kCyl && cyls[h[i].prim].object >= 0)
        return true;
    return false;
  }

  struct Column {
    int u;
    float k, dx, dy;
    float *out, *dep;  // dep: horizontal distance t per row
    uint8_t *id;
    int omin, omax;  // rows an object was painted on
  };

  // Row (fractional) where the ray of this column meets height z at horizontal distance t.
  float row_at(const Column &c, float t, float z) const { return icy + ifx * (ez - z) / (t * c.k); }

  // Integer rows in [a, b] (either order) clipped to the image.
  void rows(float a, float b, int &v0, int &v1) const {
    if (a > b)
      std::swap(a, b);
    v0 = std::max(0, static_cast<int>(std::ceil(std::max(a, -1.0f))));
    v1 = std::min(IH - 1, static_cast<int>(std::floor(std::min(b, static_cast<float>(IH)))));
  }

  void background(const Column &c, int v0, int v1) const {
    const float fz = ez / c.k, cz = (ez - ceil_z) / c.k;
    for (int v = v0; v <= v1; ++v) {
      const float b = row_b[static_cast<size_t>(v)], ib = inv_b[static_cast<size_t>(v)];
      c.id[v] = 0;
      if (b > 0) {
        const float t = fz * ib;
        c.dep[v] = t;
        c.out[v] = shading ? floor_map.at(ex + t * c.dx, ey + t * c.dy) : 0.0f;
      } else if (b < 0) {
        const float t = cz * ib;
        c.dep[v] = t;
        c.out[v] = shading ? ceil_map.at(ex + t * c.dx, ey + t * c.dy) : 0.0f;
      } else {
        c.dep[v] = 1e30f;
        c.out[v] = 0;
      }
    }
  }

  void paint_wall(const Column &c, const Hit &x, int v0, int v1) const {
    const WallSeg &w = walls[x.prim];
    const float sw = w.s0 + x.lambda * w.len, tk = x.t_in * c.k;
    for (int v = v0; v <= v1; ++v) {
      c.dep[v] = x.t_in;
      c.id[v] = 0;
      c.out[v] = shading ? wall_tex.at_cm(sw, ez - tk * row_b[static_cast<size_t>(v)]) : 0.0f;
    }
  }

  static void mark(Column &c, uint8_t obj, int v0, int v1) {
    if (obj != 0 && v1 >= v0) {
      c.omin = std::min(c.omin, v0);
      c.omax = std::max(c.omax, v1);
    }
  }

  float shade_hit(const Hit &x, Surf surf, float t, float z, const Column &c) const {
    if (!shading)
      return 0.0f;
    if (x.kind == Kind::kWall)
      return wall_tex.at_cm(walls[x.prim].s0 + x.lambda * walls[x.prim].len, z);
    (void)t;
    if (x.kind == Kind::kBox)
      return shade_box(x, surf, t, z, c.dx, c.dy);
    return shade_cyl(x, surf, t, z, c.dx, c.dy);
  }

  void paint(Column &c, const Hit &x) const {
    const uint8_t obj = x.kind == Kind::kCyl && cyls[x.prim].object >= 0
                            ? static_cast<uint8_t>(cyls[x.prim].object + 1)
                            : 0;
    if (x.t_in > 1e-4f)
      paint_side(c, x, obj);
    if (x.kind != Kind::kWall && x.t_out > x.t_in)
      paint_cap(c, x, obj);
  }

  // Side: the rows whose ray is between z0 and z1 at t_in.
  void paint_side(Column &c, const Hit &x, uint8_t obj) const {
    int v0, v1;
    rows(row_at(c, x.t_in, x.z1), row_at(c, x.t_in, x.z0), v0, v1);
    mark(c, obj, v0, v1);
    for (int v = v0; v <= v1; ++v)
      if (x.t_in < c.dep[v]) {
        const float z = ez - x.t_in * row_b[static_cast<size_t>(v)] * c.k;
        c.dep[v] = x.t_in;
        c.out[v] = shade_hit(x, Surf::kSide, x.t_in, z, c);
        c.id[v] = obj;
      }
  }

  // Top (seen from above) or bottom (from below): the rows crossing that height in [t_in, t_out].
  void paint_cap(Column &c, const Hit &x, uint8_t obj) const {
    const bool top = ez > x.z1;
    if (!top && !(ez < x.z0))
      return;
    const float zc = top ? x.z1 : x.z0;
    int v0, v1;
    rows(row_at(c, std::max(x.t_in, 1e-3f), zc), row_at(c, x.t_out, zc), v0, v1);
    mark(c, obj, v0, v1);
    for (int v = v0; v <= v1; ++v) {
      const float s = row_b[static_cast<size_t>(v)] * c.k;
      if (s == 0)
        continue;
      const float t = (ez - zc) / s;
      if (t < c.dep[v] && t >= x.t_in - 1e-4f && t <= x.t_out + 1e-4f) {
        c.dep[v] = t;
        c.out[v] = shade_hit(x, top ? Surf::kTop : Surf::kBottom, t, zc, c);
        c.id[v] = obj;
      }
    }
  }

  // ---- per frame: motion blur ----

  // Image motion over the exposure in the ideal image: the yaw turns every pixel, the
  // translation moves it by f v / Z. Averages taps along the motion of each pixel.
  bool motion_blur(const FrameMotion &m) {
    const float T = cam.params().exposure_ms * 1e-3f;
    const float w = m.yaw_rate_dps * kDeg * T;
    // Velocity in the level camera: x right, z forward.
    const float vr = m.vx * syaw - m.vy * cyaw, vf = m.vx * cyaw + m.vy * syaw;
    const float max_flow = ifx * (std::fabs(w) * 2.0f + (std::fabs(vr) + std::fabs(vf)) * T / 0.3f);
    if (max_flow < 0.25f)
      return false;
    blurred.create(IW, IH, CV_32F);
    for (int u = 0; u < IW; ++u) {
      const float a = col_a[static_cast<size_t>(u)], k = col_k[static_cast<size_t>(u)];
      const float fu_yaw = ifx * w * (1.0f + a * a);
      yaw_box(u, fu_yaw);
      const float *dep = depth.ptr<float>(u);
      float *out = blurred.ptr<float>(u);
      for (int v = 0; v < IH; ++v) {
        const float b = row_b[static_cast<size_t>(v)];
        const float iz = 1.0f / std::max(dep[v] * k, 0.05f);  // camera depth Z = t k
        // Scene motion from the translation, pixels; where it matters, sample the whole motion
        // (turn + translation) per pixel, else keep the turn's column average.
        const float fu_t = ifx * T * (-vr + a * vf) * iz, fv_t = ifx * T * b * vf * iz;
        if (std::fabs(fu_t) + std::fabs(fv_t) >= 0.5f)
          out[v] = taps(u, v, fu_yaw + fu_t, ifx * w * a * b + fv_t);
      }
    }
    return true;
  }

  // The turn moves the scene by fu pixels along u (the drone turning left moves it right): the
  // mean of the columns along that motion, a vectorised sum of whole columns.
  void yaw_box(int u, float fu) {
    float *out = blurred.ptr<float>(u);
    const float len = std::fabs(fu);
    const int n = len < 0.5f ? 1 : std::min(static_cast<int>(len) + 2, 15);
    std::fill(out, out + IH, 0.0f);
    for (int i = 0; i < n; ++i) {
      const float f = n == 1 ? 0.0f : static_cast<float>(i) / static_cast<float>(n - 1) - 0.5f;
      const float su =
          std::min(std::max(static_cast<float>(u) - f * fu, 0.0f), static_cast<float>(IW - 1));
      const float *src = ideal.ptr<float>(static_cast<int>(su + 0.5f));
      for (int v = 0; v < IH; ++v)
        out[v] += src[v];
    }
    const float inv = 1.0f / static_cast<float>(n);
    for (int v = 0; v < IH; ++v)
      out[v] *= inv;
  }

  // Mean of n nearest samples along the motion (-f/2 .. +f/2) around (u, v).
  float taps(int u, int v, float fu, float fv) const {
    const float *img = ideal.ptr<float>(0);
    const float len = std::max(std::fabs(fu), std::fabs(fv));
    const int n = std::min(static_cast<int>(len) + 2, 15);
    if (len < 0.5f)
      return img[static_cast<size_t>(u) * static_cast<size_t>(IH) + static_cast<size_t>(v)];
    const float step = 1.0f / static_cast<float>(n - 1);
    const float umax = static_cast<float>(IW - 1), vmax = static_cast<float>(IH - 1);
    float sum = 0;
    for (int i = 0; i < n; ++i) {
      const float f = static_cast<float>(i) * step - 0.5f;
      const float su = std::min(std::max(static_cast<float>(u) - f * fu, 0.0f), umax);
      const float sv = std::min(std::max(static_cast<float>(v) - f * fv, 0.0f), vmax);
      sum += img[static_cast<size_t>(su + 0.5f) * static_cast<size_t>(IH) +
                 static_cast<size_t>(sv + 0.5f)];
    }
    return sum / static_cast<float>(n);
  }

  // ---- per frame: lens, optics and sensor ----

  // Kernel size for the optical blur: +-1.5 sigma (the next tap would weigh < 1 %), at least 3.
  static cv::Size blur_size(float sigma) {
    const int k = 2 * static_cast<int>(std::ceil(1.5f * sigma)) + 1;
    return cv::Size(std::max(3, k), std::max(3, k));
  }

  void optics_stage(bool blurred_used) {
    const float *src = (blurred_used ? blurred : ideal).ptr<float>(0);
    remapped.create(H, W, CV_32F);
    float *dst = remapped.ptr<float>(0);
    const size_t stride = static_cast<size_t>(IH);
    for (size_t i = 0; i < lens.size(); ++i) {
      const LensTap &t = lens[i];
      const float *p = src + t.index;
      const float near = p[0] + (p[1] - p[0]) * t.b;
      const float far = p[stride] + (p[stride + 1] - p[stride]) * t.b;
      dst[i] = near + (far - near) * t.a;
    }
    const float sigma = cam.params().blur_sigma_px;
    if (sigma > 0.05f)
      cv::GaussianBlur(remapped, optics, blur_size(sigma), sigma, sigma, cv::BORDER_REPLICATE);
    else
      remapped.copyTo(optics);
  }

  void sensor(uint64_t frame_index, cv::Mat &img) {
    const CameraRigParams &p = cam.params();
    img.create(H, W, CV_8UC1);
    const float scale = p.exposure_ms / 10.0f * p.gain;
    const float inv_e = p.gain / p.electrons_per_dn;
    const float read2 = p.read_noise_dn * p.gain * p.read_noise_dn * p.gain;
    Rng rng(p.seed, 0x1000 + frame_index);
    const size_t npx = static_cast<size_t>(W) * static_cast<size_t>(H);
    noise.resize(npx);
    for (size_t i = 0; i < npx; i += 4) {
      uint64_t bits = rng.next_u64();
      for (size_t k = i; k < std::min(npx, i + 4); ++k, bits >>= 16)
        noise[k] = gauss[bits & 0xFFFF];
    }
    signal.create(H, W, CV_32F);
    for (int v = 0; v < H; ++v) {
      const float *in = optics.ptr<float>(v);
      const float *vg = vignette.ptr<float>(v);
      const float *g = &noise[static_cast<size_t>(v) * static_cast<size_t>(W)];
      float *o = signal.ptr<float>(v);
      for (int u = 0; u < W; ++u) {
        const float sig = std::max(0.0f, in[u] * vg[u] * scale);
        o[u] = sig + std::sqrt(sig * inv_e + read2) * g[u];
      }
    }
    signal.convertTo(img, CV_8U);  // rounds to nearest, saturates at 0 and 255
  }

  // ---- per frame: ground truth ----

  // Pixels of the unoccluded object in the ideal image plane, unbounded (clipping by the frame
  // counts as not visible): per column the rows whose ray meets one of its sections.
  int full_area(const ObjectDesc &o) const {
    const float mx = o.cx - ex, my = o.cy - ey;
    const float fwd = mx * cyaw + my * syaw, right = mx * syaw - my * cyaw;
    const float d = std::sqrt(mx * mx + my * my);
    if (fwd <= o.r)
      return 0;
    const float bearing = std::atan2(right, fwd), half = std::asin(std::min(1.0f, o.r / d));
    const float lim = 85.0f * kDeg;
    const float a0 = std::tan(std::max(-lim, bearing - half)),
                a1 = std::tan(std::min(lim, bearing + half));
    const int u0 = static_cast<int>(std::floor(a0 * ifx + icx)) - 1;
    const int u1 = static_cast<int>(std::ceil(a1 * ifx + icx)) + 1;
    int total = 0;
    std::vector<std::pair<float, float>> iv;
    for (int u = u0; u <= u1; ++u) {
      const float a = (static_cast<float>(u) - icx) / ifx, k = 1.0f / std::sqrt(1.0f + a * a);
      const float dx = (cyaw + a * syaw) * k, dy = (syaw - a * cyaw) * k;
      iv.clear();
      for (int i = o.first; i < o.first + o.count; ++i) {
        const Cyl &c = cyls[static_cast<size_t>(i)];
        float t0, t1;
        if (!circle(c.cx - ex, c.cy - ey, dx, dy, c.r, t0, t1))
          continue;
        t0 = std::max(t0, 1e-3f);
        float lo = 1e30f, hi = -1e30f;
        for (float tt : {t0, t1})
          for (float zz : {c.z0, c.z1}) {
            const float row = icy + ifx * (ez - zz) / (tt * k);
            lo = std::min(lo, row);
            hi = std::max(hi, row);
          }
        iv.emplace_back(lo, hi);
      }
      total += count_rows(iv);
    }
    return total;
  }

  // Integer rows inside the union of the intervals.
  static int count_rows(std::vector<std::pair<float, float>> &iv) {
    std::sort(iv.begin(), iv.end());
    int total = 0, last = -(1 << 30);
    for (const auto &p : iv) {
      int lo = static_cast<int>(std::ceil(p.first));
      const int hi = static_cast<int>(std::floor(p.second));
      lo = std::max(lo, last + 1);
      if (hi >= lo) {
        total += hi - lo + 1;
        last = hi;
      }
    }
    return total;
  }

  // Box of the projected outline (rings at every section's bottom and top), clipped.
  std::array<float, 4> full_box(const ObjectDesc &o, const Eigen::Isometry3f &pose) const {
    const Eigen::Isometry3f inv = pose.inverse();
    float x0 = 1e9f, y0 = 1e9f, x1 = -1e9f, y1 = -1e9f;
    for (int i = o.first; i < o.first + o.count; ++i) {
      const Cyl &c = cyls[static_cast<size_t>(i)];
      for (int k = 0; k < 48; ++k) {
        const float ang = static_cast<float>(k) * (2.0f * kPi / 48.0f);
        for (float zz : {c.z0, c.z1}) {
          Eigen::Vector2f px;
          const Eigen::Vector3f pw(c.cx + c.r * std::cos(ang), c.cy + c.r * std::sin(ang), zz);
          if (!cam.project_camera(inv * pw, px))
            continue;
          x0 = std::min(x0, px.x());
          x1 = std::max(x1, px.x());
          y0 = std::min(y0, px.y());
          y1 = std::max(y1, px.y());
        }
      }
    }
    x0 = std::clamp(x0 + 0.5f, 0.0f, static_cast<float>(W));
    x1 = std::clamp(x1 + 0.5f, 0.0f, static_cast<float>(W));
    y0 = std::clamp(y0 + 0.5f, 0.0f, static_cast<float>(H));
    y1 = std::clamp(y1 + 0.5f, 0.0f, static_cast<float>(H));
    return {x0, y0, std::max(0.0f, x1 - x0), std::max(0.0f, y1 - y0)};
  }

  void truth(const DronePose &pose, const std::vector<int> &vis,
             std::vector<GtBox> &boxes_out) const {
    boxes_out.clear();
    const size_t no = objects.size();
    if (std::all_of(vis.begin(), vis.end(), [](int c) { return c == 0; }))
      return;  // nothing visible
    std::vector<int> bx0(no, W), by0(no, H), bx1(no, -1), by1(no, -1), area(no, 0);
    // Object pixels lie in rows col_omin..col_omax of their ideal column (shade's mark()); each
    // goes to the output pixels whose nearest ideal pixel it is.
    for (int iu = 0; iu < IW; ++iu)
      for (int iv = col_omin[static_cast<size_t>(iu)]; iv <= col_omax[static_cast<size_t>(iu)];
           ++iv) {
        const size_t k =
            static_cast<size_t>(iu) * static_cast<size_t>(IH) + static_cast<size_t>(iv);
        const uint8_t id = ids[k];
        if (id == 0)
          continue;
        const size_t i = id - 1u;
        for (int32_t q = inv_start[k]; q < inv_start[k + 1]; ++q) {
          const int p = inv_pix[static_cast<size_t>(q)], u = p % W, v = p / W;
          bx0[i] = std::min(bx0[i], u);
          bx1[i] = std::max(bx1[i], u);
          by0[i] = std::min(by0[i], v);
          by1[i] = std::max(by1[i], v);
          ++area[i];
        }
      }
    const Eigen::Isometry3f p = cam.pose(pose);
    for (size_t i = 0; i < no; ++i) {
      if (area[i] == 0)
        continue;
      GtBox g;
      g.object = static_cast<int>(i);
      g.cls = room.objects[i].cls;
      g.bbox = {static_cast<float>(bx0[i]), static_cast<float>(by0[i]),
                static_cast<float>(bx1[i] - bx0[i] + 1), static_cast<float>(by1[i] - by0[i] + 1)};
      g.bbox_full = full_box(objects[i], p);
      const int full = full_area(objects[i]);
      g.visible =
          full > 0 ? std::min(1.0f, static_cast<float>(vis[i]) / static_cast<float>(full)) : 0.0f;
      g.area_px = area[i];
      g.distance_m = std::hypot(objects[i].cx - ex, objects[i].cy - ey);
      boxes_out.push_back(g);
    }
  }

  std::string pose_problem(const DronePose &pose) const {
    const Eigen::Vector3f e = cam.level_pose(pose).translation();
    if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.z) ||
        !std::isfinite(pose.yaw_deg))
      return "the pose is not finite";
    if (!(e.z() > 0.01f) || !(e.z() < ceil_z - 0.01f))
      return "the camera height " + std::to_string(e.z()) + " m lies outside (0, " +
             std::to_string(ceil_z) + ") m";
    if (!room.free_at({pose.x, pose.y}) || !room.free_at({e.x(), e.y()}))
      return "the drone lies outside the walls or inside an obstacle";
    return "";
  }
};

FrameRenderer::FrameRenderer(const Room &room, const CameraRigParams &rig)
    : impl_(std::make_unique<Impl>(room, rig)) {}
FrameRenderer::~FrameRenderer() = default;

const CameraModel &FrameRenderer::camera() const {
  return impl_->cam;
}
const Room &FrameRenderer::room() const {
  return impl_->room;
}

std::string FrameRenderer::pose_problem(const DronePose &pose) const {
  return impl_->pose_problem(pose);
}

void FrameRenderer::render_truth(const DronePose &pose, std::vector<GtBox> &boxes) {
  const std::string problem = impl_->pose_problem(pose);
  if (!problem.empty())
    throw PoseError(problem);
  Impl &m = *impl_;
  m.setup(pose);
  m.trace();
  m.shading = false;
  m.shade(m.vis_count);
  m.shading = true;
  m.truth(pose, m.vis_count, boxes);
}

void FrameRenderer::render(const DronePose &pose, const FrameMotion &motion, uint64_t frame_index,
                           Frame &out, RenderStats *stats) {
  const std::string problem = impl_->pose_problem(pose);
  if (!problem.empty())
    throw PoseError(problem);
  Impl &m = *impl_;
  m.ensure_textures();
  int64_t t0 = now_ns();
  auto lap = [&](double *acc) {
    const int64_t t1 = now_ns();
    if (stats)
      *acc += static_cast<double>(t1 - t0) * 1e-6;
    t0 = t1;
  };
  RenderStats dummy;
  RenderStats &st = stats ? *stats : dummy;
  m.setup(pose);
  m.trace();
  lap(&st.trace_ms);
  m.shade(m.vis_count);
  lap(&st.shade_ms);
  const bool blurred = m.motion_blur(motion);
  lap(&st.blur_ms);
  m.optics_stage(blurred);
  lap(&st.remap_ms);
  m.sensor(frame_index, out.image);
  lap(&st.sensor_ms);
  m.truth(pose, m.vis_count, out.boxes);
  lap(&st.truth_ms);
  ++st.frames;
}

}  // namespace sim
