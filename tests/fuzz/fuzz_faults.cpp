// Arbitrary bytes as a fault file (scout-sim run --faults FILE.json; sim/faults.hpp, docs/sim.md
// "Faults"): faults_parse returns a schedule that keeps the documented invariants or throws
// FaultFileError naming the file. For a schedule: every window in [0, 1 day], its ms bounds
// rounded as documented, every parameter of its kind in range, every field of the other kinds
// at its default, no two STM32 restarts overlapping, and the "faults" object of summary.json
// (faults_summary) written back as a fault file parses to the same schedule. Any other
// exception, a sanitizer report or a broken invariant aborts, so libFuzzer reports it.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <tuple>

#include <nlohmann/json.hpp>

#include "sim/faults.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

namespace {

using sim::Fault;
using sim::FaultKind;

void check(bool ok) {
  if (!ok)
    std::abort();
}

bool in(double v, double lo, double hi) {
  return v >= lo && v <= hi;
}

// Every field of a fault, for comparing two.
auto fields(const Fault &f) {
  return std::tie(f.kind, f.start_s, f.duration_s, f.start_ms, f.end_ms, f.note, f.sensor, f.status,
                  f.vx_mps, f.vy_mps, f.yaw_dps, f.dx_m, f.dy_m, f.dyaw_deg, f.drop_v, f.ramp_s,
                  f.force_n, f.direction_deg, f.byte_error_rate, f.copies, f.bytes_per_s,
                  f.delay_ms, f.jitter_ms);
}

bool same(const Fault &a, const Fault &b) {
  return fields(a) == fields(b);
}

void check_window(const Fault &f) {
  check(in(f.start_s, 0, 86400) && f.duration_s > 0 && f.duration_s <= 86400);
  check(f.start_ms == std::llround(f.start_s * 1000.0));
  check(f.end_ms == f.start_ms + std::max<int64_t>(1, std::llround(f.duration_s * 1000.0)));
  check(f.end_ms > f.start_ms && f.active(f.start_ms) && !f.active(f.end_ms));
}

// The parameters of f's kind in range; d gets them (the rest of d stays at its default).
void check_sensor_kinds(const Fault &f, Fault &d) {
  check(f.sensor >= sim::kFaultAllSensors && f.sensor <= 4);
  d.sensor = f.sensor;
  if (f.kind == FaultKind::kTofInvalid) {
    static const int kStatuses[] = {1, 2, 5, 7, 14, 255};
    check(std::find(std::begin(kStatuses), std::end(kStatuses), f.status) != std::end(kStatuses));
    d.status = f.status;
  }
}

void check_estimate_kinds(const Fault &f, Fault &d) {
  if (f.kind == FaultKind::kEstimateDrift) {
    check(in(f.vx_mps, -1, 1) && in(f.vy_mps, -1, 1) && in(f.yaw_dps, -90, 90));
    check(f.vx_mps != 0 || f.vy_mps != 0 || f.yaw_dps != 0);
    d.vx_mps = f.vx_mps, d.vy_mps = f.vy_mps, d.yaw_dps = f.yaw_dps;
  } else {
    check(in(f.dx_m, -1000, 1000) && in(f.dy_m, -1000, 1000) && in(f.dyaw_deg, -180, 180));
    check(f.dx_m != 0 || f.dy_m != 0 || f.dyaw_deg != 0);
    d.dx_m = f.dx_m, d.dy_m = f.dy_m, d.dyaw_deg = f.dyaw_deg;
  }
}

void check_link_kinds(const Fault &f, Fault &d) {
  switch (f.kind) {
    case FaultKind::kLinkCorrupt:
      check(f.byte_error_rate > 0 && f.byte_error_rate <= 1);
      d.byte_error_rate = f.byte_error_rate;
      break;
    case FaultKind::kLinkDuplicate:
      check(f.copies >= 1 && f.copies <= 10);
      d.copies = f.copies;
      break;
    case FaultKind::kLinkFlood:
      check(f.bytes_per_s > 0 && f.bytes_per_s <= 1e6);
      d.bytes_per_s = f.bytes_per_s;
      break;
    case FaultKind::kFrameLate:
      check(in(f.delay_ms, 0, 60000) && in(f.jitter_ms, 0, 60000));
      check(f.delay_ms != 0 || f.jitter_ms != 0);
      d.delay_ms = f.delay_ms, d.jitter_ms = f.jitter_ms;
      break;
    default:  // link_silent: no parameters
      break;
  }
}

void check_params(const Fault &f, Fault &d) {
  switch (f.kind) {
    case FaultKind::kTofStuck:
    case FaultKind::kTofDropout:
    case FaultKind::kTofInvalid:
      check_sensor_kinds(f, d);
      break;
    case FaultKind::kEstimateDrift:
    case FaultKind::kEstimateJump:
      check_estimate_kinds(f, d);
      break;
    case FaultKind::kBatterySag:
      check(f.drop_v > 0 && f.drop_v <= 4 && in(f.ramp_s, 0, 3600));
      d.drop_v = f.drop_v, d.ramp_s = f.ramp_s;
      break;
    case FaultKind::kGust:
      check(f.force_n > 0 && f.force_n <= 1 && in(f.direction_deg, -360, 360));
      d.force_n = f.force_n, d.direction_deg = f.direction_deg;
      break;
    default:  // the link kinds; stm32_restart: no parameters
      check_link_kinds(f, d);
  }
}

void check_fault(const Fault &f) {
  check(f.kind >= FaultKind::kTofStuck && f.kind < FaultKind::kCount);
  check_window(f);
  Fault d;  // the defaults, with f's kind, window, note and parameters of its kind
  d.kind = f.kind;
  d.start_s = f.start_s, d.duration_s = f.duration_s;
  d.start_ms = f.start_ms, d.end_ms = f.end_ms;
  d.note = f.note;
  check_params(f, d);
  check(same(f, d));
}

void check_schedule(const sim::FaultSchedule &s) {
  check(s.source == "fuzz.json" && !s.empty());
  bool link = false;
  for (size_t i = 0; i < s.faults.size(); ++i) {
    const Fault &a = s.faults[i];
    check_fault(a);
    check(s.has(a.kind));
    link = link || sim::fault_kind_is_link(a.kind);
    for (size_t j = 0; j < i && a.kind == FaultKind::kStm32Restart; ++j) {
      const Fault &b = s.faults[j];
      check(b.kind != FaultKind::kStm32Restart || a.start_ms >= b.end_ms || b.start_ms >= a.end_ms);
    }
  }
  check(s.has_link() == link);
}

// summary.json's "injected" entries (kind, window, note, parameters) as a fault file again.
std::string written_back(const sim::FaultSchedule &s) {
  sim::FaultResult r;
  r.schedule = s.source;
  r.faults = s.faults;
  r.applied.resize(s.faults.size());
  const nlohmann::ordered_json sum = sim::faults_summary(r);
  check(sum.at("injected").size() == s.faults.size());
  nlohmann::ordered_json file;
  file["description"] = s.description;
  file["faults"] = nlohmann::ordered_json::array();
  for (const auto &inj : sum.at("injected")) {
    nlohmann::ordered_json e = inj.at("params");
    e["kind"] = inj.at("kind");
    e["start_s"] = inj.at("start_s");
    e["duration_s"] = inj.at("duration_s");
    if (inj.contains("note"))
      e["note"] = inj.at("note");
    check(inj.at("reaction") == "none");  // no mode changes were given
    file["faults"].push_back(e);
  }
  return file.dump();
}

void check_round_trip(const sim::FaultSchedule &s) {
  const sim::FaultSchedule again = sim::faults_parse(written_back(s), "fuzz.json");
  check(again.description == s.description && again.faults.size() == s.faults.size());
  for (size_t i = 0; i < s.faults.size(); ++i)
    check(same(again.faults[i], s.faults[i]));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  const std::string text(reinterpret_cast<const char *>(data), size);
  sim::FaultSchedule s;
  try {
    s = sim::faults_parse(text, "fuzz.json");
  } catch (const sim::FaultFileError &e) {
    check(std::string(e.what()).rfind("fuzz.json: ", 0) == 0);
    return 0;
  }
  check_schedule(s);
  check_round_trip(s);  // a FaultFileError here escapes: the fuzzer reports it
  return 0;
}
