/// @file faults.hpp
/// Fault injection (`scout-sim run --faults FILE.json`, docs/sim.md "Faults"): a schedule of
/// faults, each a kind, a window [start_s, start_s + duration_s) of simulated time and the
/// kind's parameters, read by a strict parser (faults_parse / faults_load), and what one flight
/// made of them (FaultResult, the "faults" object of summary.json).
///
/// The fault node (faults_node.cpp) applies the schedule where the fault happens on the drone:
/// on the ToF and state messages the simulator sends the STM32 node, on the GAP8 -> STM32 link
/// bytes (every chunk passes the node when a link fault is scheduled), on the physics (a gust
/// is an external force on the body) and on the STM32 node itself (a restart: no setpoints for
/// the window, the Crazyflie commander's watchdog flies, then the mission starts again). It
/// draws its randomness from the flight seed, so a seed replays bit for bit.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace sim {

/// A fault file could not be read or is not valid; what() is `FILE: faults[i] (kind): field:
/// problem` (scout-sim exits with status 2).
class FaultFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The fault kinds (docs/sim.md, "Faults", gives each one's expected behaviour).
enum class FaultKind {
  kTofStuck,       ///< a ToF value freezes (fresh time stamps, status valid)
  kTofDropout,     ///< a ToF sensor delivers nothing new (its last sample ages)
  kTofInvalid,     ///< a ToF sensor reports a range status that says nothing about the range
  kEstimateDrift,  ///< a velocity bias and a heading drift integrated into the estimate
  kEstimateJump,   ///< the estimate jumps by an offset for the window and back
  kLinkSilent,     ///< no GAP8 link bytes reach the STM32
  kLinkCorrupt,    ///< random bit flips in the link bytes
  kLinkDuplicate,  ///< every link chunk arrives more than once
  kLinkFlood,      ///< random bytes on the link at a given rate
  kFrameLate,      ///< link chunks (detections, heartbeats) arrive late
  kBatterySag,     ///< the battery voltage drops
  kGust,           ///< a horizontal external force on the drone
  kStm32Restart,   ///< the STM32 node restarts: no setpoints for the window, then a new mission
  kCount,
};

/// Stable name of a kind ("tof_stuck", ...), as in fault files.
const char *fault_kind_name(FaultKind k);
/// True for the kinds that act on the GAP8 -> STM32 link (they need a detector).
bool fault_kind_is_link(FaultKind k);

/// ToF sensor index of every sensor at once (Fault::sensor).
constexpr int kFaultAllSensors = -1;

/// One scheduled fault. Only the fields of its kind are used (the others keep their defaults).
struct Fault {
  FaultKind kind = FaultKind::kTofStuck;
  double start_s = 0;     ///< window start, s of simulated time (0 = mission start), >= 0
  double duration_s = 0;  ///< window length, s, > 0
  int64_t start_ms = 0;   ///< round(start_s * 1000)
  int64_t end_ms = 0;     ///< start_ms + round(duration_s * 1000): active while t < end_ms
  std::string note;       ///< free text from the file
  int sensor = 0;         ///< tof_*: 0 front, 1 back, 2 left, 3 right, 4 up, or kFaultAllSensors
  int status = 5;         ///< tof_invalid: range status reported (1, 2, 5, 7, 14 or 255)
  double vx_mps = 0, vy_mps = 0;  ///< estimate_drift: velocity bias, world frame, m/s
  double yaw_dps = 0;             ///< estimate_drift: heading drift, deg/s
  double dx_m = 0, dy_m = 0;      ///< estimate_jump: position offset, world frame, m
  double dyaw_deg = 0;            ///< estimate_jump: heading offset, deg
  double drop_v = 0;              ///< battery_sag: voltage drop, V, (0, 4]
  double ramp_s = 0;              ///< battery_sag: time to reach the full drop, s, >= 0
  double force_n = 0;             ///< gust: force, N, (0, 1]
  double direction_deg = 0;       ///< gust: direction the force pushes to, world frame, deg
  double byte_error_rate = 0;     ///< link_corrupt: chance that a byte gets one bit flipped
  int copies = 1;                 ///< link_duplicate: extra copies of every chunk, 1..10
  double bytes_per_s = 0;         ///< link_flood: random bytes per second, (0, 1e6]
  double delay_ms = 0;            ///< frame_late: added delay, ms, [0, 60000]
  double jitter_ms = 0;           ///< frame_late: plus uniform [0, jitter_ms), ms
  bool active(int64_t t_ms) const { return t_ms >= start_ms && t_ms < end_ms; }
};

/// A parsed fault file.
struct FaultSchedule {
  std::string source;       ///< the file (or the name given to faults_parse)
  std::string description;  ///< free text from the file
  std::vector<Fault> faults;
  bool empty() const { return faults.empty(); }
  /// True when a fault of the schedule acts on the GAP8 link (needs a detector).
  bool has_link() const;
  bool has(FaultKind k) const;
};

/// Parses and validates a fault file's text; `source` names it in messages. Throws
/// FaultFileError.
FaultSchedule faults_parse(const std::string &json_text, const std::string &source);
/// Reads and parses a fault file. Throws FaultFileError (an unreadable file included).
FaultSchedule faults_load(const std::string &path);

/// What one fault did in a flight.
struct FaultApplied {
  int64_t count = 0;    ///< messages, chunks, bytes or steps it changed (FaultResult::what)
  double first_s = -1;  ///< when it first acted, s; negative = never
  double last_s = -1;   ///< when it last acted, s
  /// Kind-specific: largest estimate offset (m), lowest battery (V), the stuck range (mm, of
  /// the front sensor for "all").
  double extreme = 0;
};

/// One change of the firmware's mode, from its setpoints.
struct ModeChange {
  double t_s = 0;
  int from = 0, to = 0;  ///< explore_mode_t
};

/// The fault figures of one flight (FlightResult::faults).
struct FaultResult {
  std::string schedule;  ///< the fault file; empty = no faults
  std::vector<Fault> faults;
  std::vector<FaultApplied> applied;  ///< per fault, in schedule order
  std::vector<ModeChange> modes;      ///< every mode change of the flight, in order
  int restarts = 0;                   ///< STM32 node restarts done
  bool firmware = false;              ///< the in-process firmware's counters below are known
  uint32_t hovers = 0, input_faults = 0, time_faults = 0, guard = 0;  ///< explore_counters_t
  bool link = false;  ///< the link counters below are known (in-process node, detector)
  uint64_t chunks = 0;
  uint32_t frames_ok = 0, bad_checksum = 0, bad_length = 0, bad_header = 0, garbage_bytes = 0;
  uint32_t decode_errors = 0, heartbeats = 0, gap8_reboots = 0, gap8_stale_events = 0;
  uint32_t boxes = 0, boxes_mapped = 0, no_pose = 0;
  bool gap8_stale = false;  ///< at the end of the flight
};

/// What FaultApplied::count counts for a kind ("ToF messages", "link chunks dropped", ...).
const char *fault_applied_unit(FaultKind k);

/// The first reaction of the supervisor to fault i: the first change into hover, land,
/// emergency or takeoff from `from_s` = its start up to its end + settle_s. Sets *mode
/// (explore_mode_t) and *t_s; false when there was none.
bool fault_reaction(const FaultResult &r, size_t i, double settle_s, int *mode, double *t_s);

/// The "faults" object of summary.json: schedule, injected (per fault: kind, window,
/// parameters, what it changed, the supervisor's reaction), supervisor_events, firmware and
/// link counters (docs/sim.md, "Faults").
nlohmann::ordered_json faults_summary(const FaultResult &r);

}  // namespace sim
