// Fault files: the strict parser (one table row per kind and its parameters) and the "faults"
// object of summary.json.
#include "sim/faults.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "explore/explore_supervisor.h"

namespace sim {
namespace {

using nlohmann::json;
using ojson = nlohmann::ordered_json;

constexpr double kMaxTime_s = 86400.0;  // a day of simulated time

// One numeric parameter of a kind: its field (a double or an int member), range, default.
struct ParamSpec {
  const char *name;
  double Fault::*num;
  int Fault::*integer;
  double lo, hi;
  bool open_lo;   // lo itself is not allowed
  bool required;  // else the Fault default stands
};

struct KindSpec {
  const char *name;
  FaultKind kind;
  bool link;
  bool sensor;  // takes "sensor"
  std::vector<ParamSpec> params;
  const char *unit;  // what FaultApplied::count counts
};

ParamSpec num(const char *name, double Fault::*f, double lo, double hi, bool open_lo,
              bool required) {
  return ParamSpec{name, f, nullptr, lo, hi, open_lo, required};
}

ParamSpec integer(const char *name, int Fault::*f, double lo, double hi, bool required) {
  return ParamSpec{name, nullptr, f, lo, hi, false, required};
}

const std::vector<KindSpec> &kinds() {
  static const std::vector<KindSpec> k = {
      {"tof_stuck", FaultKind::kTofStuck, false, true, {}, "ToF messages"},
      {"tof_dropout", FaultKind::kTofDropout, false, true, {}, "ToF messages"},
      {"tof_invalid",
       FaultKind::kTofInvalid,
       false,
       true,
       {integer("status", &Fault::status, 1, 255, false)},
       "ToF messages"},
      {"estimate_drift",
       FaultKind::kEstimateDrift,
       false,
       false,
       {num("vx_mps", &Fault::vx_mps, -1, 1, false, false),
        num("vy_mps", &Fault::vy_mps, -1, 1, false, false),
        num("yaw_dps", &Fault::yaw_dps, -90, 90, false, false)},
       "state messages"},
      {"estimate_jump",
       FaultKind::kEstimateJump,
       false,
       false,
       {num("dx_m", &Fault::dx_m, -1000, 1000, false, false),
        num("dy_m", &Fault::dy_m, -1000, 1000, false, false),
        num("dyaw_deg", &Fault::dyaw_deg, -180, 180, false, false)},
       "state messages"},
      {"link_silent", FaultKind::kLinkSilent, true, false, {}, "link chunks dropped"},
      {"link_corrupt",
       FaultKind::kLinkCorrupt,
       true,
       false,
       {num("byte_error_rate", &Fault::byte_error_rate, 0, 1, true, true)},
       "link bytes corrupted"},
      {"link_duplicate",
       FaultKind::kLinkDuplicate,
       true,
       false,
       {integer("copies", &Fault::copies, 1, 10, false)},
       "link chunks duplicated"},
      {"link_flood",
       FaultKind::kLinkFlood,
       true,
       false,
       {num("bytes_per_s", &Fault::bytes_per_s, 0, 1e6, true, true)},
       "random link bytes sent"},
      {"frame_late",
       FaultKind::kFrameLate,
       true,
       false,
       {num("delay_ms", &Fault::delay_ms, 0, 60000, false, true),
        num("jitter_ms", &Fault::jitter_ms, 0, 60000, false, false)},
       "link chunks delayed"},
      {"battery_sag",
       FaultKind::kBatterySag,
       false,
       false,
       {num("drop_v", &Fault::drop_v, 0, 4, true, true),
        num("ramp_s", &Fault::ramp_s, 0, 3600, false, false)},
       "state messages"},
      {"gust",
       FaultKind::kGust,
       false,
       false,
       {num("force_n", &Fault::force_n, 0, 1, true, true),
        num("direction_deg", &Fault::direction_deg, -360, 360, false, false)},
       "physics steps"},
      {"stm32_restart", FaultKind::kStm32Restart, false, false, {}, "restarts"},
  };
  return k;
}

const KindSpec &spec_of(FaultKind k) {
  for (const KindSpec &s : kinds())
    if (s.kind == k)
      return s;
  return kinds().front();
}

const char *const kSensorNames[] = {"front", "back", "left", "right", "up"};
// Range statuses the firmware classifies as saying nothing about the range (explore_tof.h):
// 3 (min range clipped) is a valid reading, 4 and 12 mean "nothing there" (far).
const int kInvalidStatuses[] = {1, 2, 5, 7, 14, 255};

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string type_of(const json &v) {
  if (v.is_null())
    return "null";
  if (v.is_boolean())
    return "a boolean";
  if (v.is_string())
    return "a string";
  if (v.is_array())
    return "an array";
  if (v.is_object())
    return "an object";
  return "a number";
}

class Parser {
 public:
  explicit Parser(std::string source) : src_(std::move(source)) {}

  [[noreturn]] void fail(const std::string &where, const std::string &problem) const {
    throw FaultFileError(src_ + ": " + where + ": " + problem);
  }

  FaultSchedule schedule(const json &root) const {
    if (!root.is_object())
      fail("top level", "must be an object {\"faults\": [...]}, got " + type_of(root));
    FaultSchedule s;
    s.source = src_;
    for (auto it = root.begin(); it != root.end(); ++it)
      if (it.key() != "faults" && it.key() != "description")
        fail(it.key(), "unknown field (faults, description)");
    if (root.contains("description"))
      s.description = text(root.at("description"), "description");
    if (!root.contains("faults"))
      fail("faults", "missing (required)");
    const json &list = root.at("faults");
    if (!list.is_array() || list.empty())
      fail("faults", "must be a non-empty array of faults, got " +
                         (list.is_array() ? std::string("an empty array") : type_of(list)));
    for (size_t i = 0; i < list.size(); ++i)
      s.faults.push_back(entry(list[i], i));
    check_restarts(s);
    return s;
  }

 private:
  std::string text(const json &v, const std::string &where) const {
    if (!v.is_string())
      fail(where, "must be a string, got " + type_of(v));
    return v.get<std::string>();
  }

  double number(const json &v, const std::string &where) const {
    if (!v.is_number())
      fail(where, "must be a number, got " + type_of(v));
    const double d = v.get<double>();
    if (!std::isfinite(d))
      fail(where, "must be finite");
    return d;
  }

  double ranged(const json &v, const std::string &where, double lo, double hi, bool open_lo) const {
    const double d = number(v, where);
    if (d < lo || d > hi || (open_lo && d == lo))
      fail(where,
           fmt(d) + " is out of range " + (open_lo ? "(" : "[") + fmt(lo) + ", " + fmt(hi) + "]");
    return d;
  }

  Fault entry(const json &e, size_t i) const {
    const std::string at = "faults[" + std::to_string(i) + "]";
    if (!e.is_object())
      fail(at, "must be an object, got " + type_of(e));
    if (!e.contains("kind"))
      fail(at, "kind: missing (required)");
    const std::string name = text(e.at("kind"), at + ": kind");
    const KindSpec *ks = find_kind(name);
    if (ks == nullptr)
      fail(at + ": kind", "\"" + name + "\" is not a fault kind (" + kind_list() + ")");
    const std::string where = at + " (" + name + ")";
    Fault f;
    f.kind = ks->kind;
    window(e, where, f);
    for (auto it = e.begin(); it != e.end(); ++it)
      key(*ks, it.key(), it.value(), where, f);
    for (const ParamSpec &p : ks->params)
      if (p.required && !e.contains(p.name))
        fail(where, std::string(p.name) + ": missing (required)");
    if (ks->sensor && !e.contains("sensor"))
      fail(where, "sensor: missing (required: front, back, left, right, up or all)");
    check_effect(f, where);
    return f;
  }

  void window(const json &e, const std::string &where, Fault &f) const {
    if (!e.contains("start_s"))
      fail(where, "start_s: missing (required)");
    if (!e.contains("duration_s"))
      fail(where, "duration_s: missing (required)");
    f.start_s = ranged(e.at("start_s"), where + ": start_s", 0, kMaxTime_s, false);
    f.duration_s = ranged(e.at("duration_s"), where + ": duration_s", 0, kMaxTime_s, true);
    f.start_ms = std::llround(f.start_s * 1000.0);
    f.end_ms = f.start_ms + std::max<int64_t>(1, std::llround(f.duration_s * 1000.0));
  }

  // One field of an entry: the common ones, "sensor", or a parameter of the kind.
  void key(const KindSpec &ks, const std::string &k, const json &v, const std::string &where,
           Fault &f) const {
    if (k == "kind" || k == "start_s" || k == "duration_s")
      return;
    if (k == "note") {
      f.note = text(v, where + ": note");
      return;
    }
    if (k == "sensor" && ks.sensor) {
      f.sensor = sensor(v, where + ": sensor");
      return;
    }
    for (const ParamSpec &p : ks.params)
      if (k == p.name) {
        param(p, v, where + ": " + k, f);
        return;
      }
    fail(where + ": " + k, "not a field of " + std::string(ks.name) + " (" + fields(ks) + ")");
  }

  void param(const ParamSpec &p, const json &v, const std::string &where, Fault &f) const {
    const double d = ranged(v, where, p.lo, p.hi, p.open_lo);
    if (p.num != nullptr) {
      f.*p.num = d;
      return;
    }
    if (d != std::floor(d))
      fail(where, "must be an integer, got " + fmt(d));
    f.*p.integer = static_cast<int>(d);
    if (p.integer == &Fault::status && !invalid_status(f.status))
      fail(where, fmt(d) +
                      " is not a status the firmware rejects (1, 2, 5, 7, 14 or 255; 0 and 3 are "
                      "valid readings, 4 and 12 mean nothing in range)");
  }

  int sensor(const json &v, const std::string &where) const {
    const std::string s = text(v, where);
    if (s == "all")
      return kFaultAllSensors;
    for (int i = 0; i < 5; ++i)
      if (s == kSensorNames[i])
        return i;
    fail(where, "\"" + s + "\" is not front, back, left, right, up or all");
  }

  // A fault whose parameters are all zero would change nothing: a mistake in the file.
  void check_effect(const Fault &f, const std::string &where) const {
    bool none = false;
    if (f.kind == FaultKind::kEstimateDrift)
      none = f.vx_mps == 0 && f.vy_mps == 0 && f.yaw_dps == 0;
    else if (f.kind == FaultKind::kEstimateJump)
      none = f.dx_m == 0 && f.dy_m == 0 && f.dyaw_deg == 0;
    else if (f.kind == FaultKind::kFrameLate)
      none = f.delay_ms == 0 && f.jitter_ms == 0;
    if (none)
      fail(where, "every parameter (" + fields(spec_of(f.kind)) + ") is 0: the fault does nothing");
  }

  // Two restarts of the one STM32 node cannot overlap.
  void check_restarts(const FaultSchedule &s) const {
    for (size_t i = 0; i < s.faults.size(); ++i)
      for (size_t j = 0; j < i; ++j) {
        const Fault &a = s.faults[i], &b = s.faults[j];
        if (a.kind == FaultKind::kStm32Restart && b.kind == FaultKind::kStm32Restart &&
            a.start_ms < b.end_ms && b.start_ms < a.end_ms)
          fail("faults[" + std::to_string(i) + "] (stm32_restart)",
               "overlaps faults[" + std::to_string(j) + "]: the node is already restarting");
      }
  }

  static bool invalid_status(int s) {
    for (int v : kInvalidStatuses)
      if (v == s)
        return true;
    return false;
  }

  static const KindSpec *find_kind(const std::string &name) {
    for (const KindSpec &k : kinds())
      if (name == k.name)
        return &k;
    return nullptr;
  }

  static std::string kind_list() {
    std::string s;
    for (const KindSpec &k : kinds())
      s += (s.empty() ? "" : ", ") + std::string(k.name);
    return s;
  }

  static std::string fields(const KindSpec &ks) {
    std::string s = "kind, start_s, duration_s, note";
    if (ks.sensor)
      s += ", sensor";
    for (const ParamSpec &p : ks.params)
      s += ", " + std::string(p.name);
    return s;
  }

  std::string src_;
};

// The parameters of f's kind with their values (defaults included).
ojson params_json(const Fault &f) {
  ojson p = ojson::object();
  const KindSpec &ks = spec_of(f.kind);
  if (ks.sensor)
    p["sensor"] = f.sensor == kFaultAllSensors ? "all" : kSensorNames[f.sensor];
  for (const ParamSpec &q : ks.params) {
    if (q.num != nullptr)
      p[q.name] = f.*q.num;
    else
      p[q.name] = f.*q.integer;
  }
  return p;
}

const char *extreme_name(FaultKind k) {
  switch (k) {
    case FaultKind::kEstimateDrift:
    case FaultKind::kEstimateJump:
      return "max_offset_m";
    case FaultKind::kBatterySag:
      return "min_battery_v";
    case FaultKind::kTofStuck:
      return "stuck_mm";
    default:
      return nullptr;
  }
}

// Times come from 1 ms steps: rounded to the ms, a difference prints as 0.82, not 0.8200000003.
ojson time_or_null(bool known, double t_s) {
  return known ? ojson(std::round(t_s * 1000.0) / 1000.0) : ojson();
}

// The mode the firmware was in at t_s (the last change at or before it; idle before any).
int mode_at(const FaultResult &r, double t_s) {
  int mode = EXPLORE_MODE_IDLE;
  for (const ModeChange &m : r.modes)
    if (m.t_s <= t_s)
      mode = m.to;
  return mode;
}

// First change into explore after t_s; negative when none.
double resumed_after(const FaultResult &r, double t_s) {
  for (const ModeChange &m : r.modes)
    if (m.t_s > t_s && m.to == EXPLORE_MODE_EXPLORE)
      return m.t_s;
  return -1;
}

constexpr double kSettle_s = 5.0;  // a reaction may come this long after the window

ojson injected_json(const FaultResult &r, size_t i) {
  const Fault &f = r.faults[i];
  const FaultApplied &a = r.applied[i];
  ojson o;
  o["kind"] = fault_kind_name(f.kind);
  o["start_s"] = f.start_s;
  o["duration_s"] = f.duration_s;
  o["params"] = params_json(f);
  if (!f.note.empty())
    o["note"] = f.note;
  o["applied"] = a.count;
  o["unit"] = fault_applied_unit(f.kind);
  o["first_s"] = time_or_null(a.count > 0, a.first_s);
  o["last_s"] = time_or_null(a.count > 0, a.last_s);
  if (const char *x = extreme_name(f.kind))
    o[x] = a.extreme;
  int mode = 0;
  double t = 0;
  const bool reacted = fault_reaction(r, i, kSettle_s, &mode, &t);
  o["reaction"] = reacted ? explore_mode_name(static_cast<explore_mode_t>(mode)) : "none";
  o["reaction_s"] = time_or_null(reacted, t - f.start_s);
  const double back = reacted ? resumed_after(r, t) : -1;
  o["resumed_s"] = time_or_null(back >= 0, back - f.start_s);
  const double end_s = f.end_ms / 1000.0;
  o["mode_after"] = explore_mode_name(static_cast<explore_mode_t>(mode_at(r, end_s + kSettle_s)));
  return o;
}

ojson events_json(const FaultResult &r) {
  int n[EXPLORE_MODE_COUNT] = {};
  int resumes = 0;
  ojson changes = ojson::array();
  for (const ModeChange &m : r.modes) {
    if (m.to >= 0 && m.to < EXPLORE_MODE_COUNT)
      ++n[m.to];
    resumes += m.from == EXPLORE_MODE_HOVER && m.to == EXPLORE_MODE_EXPLORE;
    changes.push_back({{"t_s", m.t_s},
                       {"from", explore_mode_name(static_cast<explore_mode_t>(m.from))},
                       {"to", explore_mode_name(static_cast<explore_mode_t>(m.to))}});
  }
  ojson e;
  e["hover"] = n[EXPLORE_MODE_HOVER];
  e["resume"] = resumes;
  e["land"] = n[EXPLORE_MODE_LAND];
  e["emergency"] = n[EXPLORE_MODE_EMERGENCY];
  e["takeoff"] = n[EXPLORE_MODE_TAKEOFF];
  e["restarts"] = r.restarts;
  e["mode_changes"] = changes;
  return e;
}

ojson link_json(const FaultResult &r) {
  ojson l;
  l["chunks"] = r.chunks;
  l["frames_ok"] = r.frames_ok;
  l["bad_checksum"] = r.bad_checksum;
  l["bad_length"] = r.bad_length;
  l["bad_header"] = r.bad_header;
  l["garbage_bytes"] = r.garbage_bytes;
  l["decode_errors"] = r.decode_errors;
  l["heartbeats"] = r.heartbeats;
  l["gap8_reboots"] = r.gap8_reboots;
  l["gap8_stale_events"] = r.gap8_stale_events;
  l["gap8_stale_at_end"] = r.gap8_stale;
  l["boxes"] = r.boxes;
  l["boxes_mapped"] = r.boxes_mapped;
  l["boxes_no_pose"] = r.no_pose;
  return l;
}

}  // namespace

bool fault_reaction(const FaultResult &r, size_t i, double settle_s, int *mode, double *t_s) {
  const Fault &f = r.faults.at(i);
  const double from = f.start_ms / 1000.0, to = f.end_ms / 1000.0 + settle_s;
  for (const ModeChange &m : r.modes) {
    const bool reaction = m.to == EXPLORE_MODE_HOVER || m.to == EXPLORE_MODE_LAND ||
                          m.to == EXPLORE_MODE_EMERGENCY || m.to == EXPLORE_MODE_TAKEOFF;
    if (reaction && m.t_s >= from && m.t_s < to) {
      *mode = m.to;
      *t_s = m.t_s;
      return true;
    }
  }
  return false;
}

nlohmann::ordered_json faults_summary(const FaultResult &r) {
  nlohmann::ordered_json j;
  j["schedule"] = r.schedule;
  ojson injected = ojson::array();
  for (size_t i = 0; i < r.faults.size(); ++i)
    injected.push_back(injected_json(r, i));
  j["injected"] = injected;
  j["supervisor_events"] = events_json(r);
  if (r.firmware)
    j["firmware"] = {{"hovers", r.hovers},
                     {"input_faults", r.input_faults},
                     {"time_faults", r.time_faults},
                     {"guard", r.guard}};
  if (r.link)
    j["link"] = link_json(r);
  return j;
}

const char *fault_kind_name(FaultKind k) {
  return spec_of(k).name;
}

bool fault_kind_is_link(FaultKind k) {
  return spec_of(k).link;
}

const char *fault_applied_unit(FaultKind k) {
  return spec_of(k).unit;
}

bool FaultSchedule::has_link() const {
  for (const Fault &f : faults)
    if (fault_kind_is_link(f.kind))
      return true;
  return false;
}

bool FaultSchedule::has(FaultKind k) const {
  for (const Fault &f : faults)
    if (f.kind == k)
      return true;
  return false;
}

FaultSchedule faults_parse(const std::string &json_text, const std::string &source) {
  json root;
  try {
    root = json::parse(json_text);
  } catch (const json::exception &e) {  // parse_error, and out_of_range for 1e999
    throw FaultFileError(source + ": invalid JSON: " + e.what());
  }
  return Parser(source).schedule(root);
}

FaultSchedule faults_load(const std::string &path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw FaultFileError(path + ": cannot open fault file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return faults_parse(ss.str(), path);
}

}  // namespace sim
