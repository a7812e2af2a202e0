/// @file soak.hpp
/// The soak (docs/sim.md, "Soak"): N generated rooms (room_gen.hpp), each flown by every
/// policy x speed x run on the sweep's worker threads, every step of every flight checked (no
/// collision, no non-finite value, the drone inside the room; stuck time and supervisor mode
/// changes counted), and DIR/summary.json with the command that replays each failing flight.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "sim/explore_api.hpp"
#include "sim/flight.hpp"
#include "sim/room.hpp"

namespace sim {

/// A step counts toward stuck time when the setpoint asks for at least this horizontal speed
/// and the drone moves slower than kSoakStuckSpeedMps, m/s.
constexpr double kSoakStuckCommandMps = 0.05;
constexpr double kSoakStuckSpeedMps = 0.02;
/// Only stretches of such steps at least this long count (a start from rest is shorter), s.
constexpr double kSoakStuckMinS = 1.0;
/// Stalled: a window of this length in explore mode in which the drone stays within
/// kSoakStallRadiusM of where the window began (turning on the spot, a livelock), s and m.
constexpr double kSoakStallWindowS = 10.0;
constexpr double kSoakStallRadiusM = 0.3;

/// What the per-step checks found in one flight.
struct SoakChecks {
  int non_finite = 0;    ///< NaN or infinite values: pose, estimate, setpoint, summary metrics
  int escapes = 0;       ///< steps with the drone's centre outside the walls or in an obstacle
  double stuck_s = 0;    ///< pushed against something (kSoakStuck*), s
  double stalled_s = 0;  ///< kSoakStallWindowS windows without progress, s
  std::map<std::string, int> transitions;           ///< supervisor mode changes, "from->to"
  std::array<double, EXPLORE_MODE_COUNT> mode_s{};  ///< time per explore_mode_t, s
  bool emergency = false;                           ///< the supervisor entered EMERGENCY
};

/// Checks every recorded step of `res` (flown with trajectory recording) in `room`.
SoakChecks soak_check(const Room &room, const FlightResult &res);

/// One flight of the soak.
struct SoakFlight {
  uint32_t room_seed = 0;  ///< gen-room seed; the room is DIR/rooms/room_<seed>.json
  std::string policy;
  double speed = 0;
  uint32_t seed = 0;  ///< flight seed
  int collisions = 0, contacts = 0, cells_visited = 0;
  double coverage = 0, min_clearance_m = 0, sim_time_s = 0;
  bool landed = false;  ///< the firmware landed by itself before the cut
  SoakChecks checks;
  std::string error;  ///< the room's flights threw (the sweep stops at the first error)
  /// Why the flight fails the soak (collision, non-finite, escape, emergency, not landed,
  /// error); empty when it passes.
  std::vector<std::string> failures() const;
};

struct SoakConfig {
  int rooms = 10;
  uint32_t seed = 1;  ///< room k (0-based) is gen-room seed + k; run r flies seed + r
  std::vector<std::string> policies = flight_policies();
  std::vector<double> speeds = {0.5, 1.0};
  int runs = 1;
  int jobs = 2;
  bool progress = true;  ///< one line per room on stderr
  FlightConfig flight;   ///< template: duration and drone model (the rest as scout-sim run's)
  std::string out = "soak-out";
};

struct SoakResult {
  std::vector<SoakFlight> flights;
  double wall_time_s = 0;
};

/// Writes the rooms into cfg.out/rooms and flies them. Throws RoomError / std::logic_error for
/// a generator bug, std::runtime_error when a room file cannot be written.
SoakResult soak_run(const SoakConfig &cfg);

/// The scout-sim run command that replays flight f exactly (its summary.json in
/// cfg.out/replay/...).
std::string soak_replay_command(const SoakConfig &cfg, const SoakFlight &f);

/// Writes cfg.out/summary.json and cfg.out/flights.csv. Throws std::runtime_error.
void soak_write(const SoakConfig &cfg, const SoakResult &res);

/// scout-sim soak ... (argv[first] is the first option). Returns 0, or 4 when a flight failed;
/// throws CliUsageError (status 2) or std::exception (1).
int cmd_soak(int argc, char **argv, int first);

}  // namespace sim
