/// @file stm32_node.hpp
/// The STM32 firmware as an LCM node: it sees only LCM messages (mission, ToF, state, clock,
/// GAP8 link bytes), runs the exploration library unchanged (explore_step once per clock message)
/// and publishes the setpoint of the same step. The GAP8's UART bytes (link_bytes_t on
/// kChanLink) go through the firmware's own decoder and packet dispatch (target_link) into the
/// target map, which is fed the pose of every step. Used in-process over memq:// and by
/// scout-stm32-node.
#pragma once

#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "explore/target_link.h"
#include "explore/target_map.h"
#include "sim/explore_api.hpp"
#include "sim/firmware_view.hpp"
#include "scout_lcm/link_bytes_t.hpp"
#include "scout_lcm/mission_t.hpp"
#include "scout_lcm/setpoint_t.hpp"
#include "scout_lcm/sim_clock_t.hpp"
#include "scout_lcm/state_t.hpp"
#include "scout_lcm/tof_t.hpp"

namespace sim {

/// The GAP8 -> STM32 link as the firmware saw it (for summary.json).
struct Stm32LinkStats {
  uint64_t chunks = 0;          ///< link_bytes_t messages received
  uint64_t bytes = 0;           ///< UART bytes fed to the decoder
  uint64_t bad_chunks = 0;      ///< link_bytes_t messages that did not decode (LCM level)
  uint32_t frames_ok = 0;       ///< UART frames with a good checksum
  uint32_t bad_checksum = 0;    ///< frames dropped: checksum mismatch
  uint32_t bad_length = 0;      ///< frames dropped: length byte 1 or > 100
  uint32_t bad_header = 0;      ///< frames dropped: reserved header bit set
  uint32_t garbage_bytes = 0;   ///< bytes skipped while looking for a start byte
  uint32_t decode_errors = 0;   ///< APP messages that failed to decode (length, range, version)
  uint32_t ignored = 0;         ///< packets that are not detections or heartbeats
  uint32_t detections = 0;      ///< detection messages accepted
  uint32_t heartbeats = 0;      ///< detector status messages accepted
  uint32_t gap8_reboots = 0;    ///< heartbeats whose uptime went backwards
  uint32_t boxes = 0;           ///< boxes offered to the target map
  uint32_t boxes_mapped = 0;    ///< boxes that created or updated a target
  uint32_t boxes_rejected = 0;  ///< bad box, low score, no pose at capture time, no range
  uint32_t map_full = 0;        ///< new objects rejected for lack of a free slot
  uint32_t tof_used = 0;        ///< boxes whose range used the front ToF
  bool clock_valid = false;     ///< a GAP8 clock offset is known
  int32_t clock_offset_ms = 0;  ///< STM32 (mission) time - GAP8 time, ms
  /// target_link_gap8_stale at the latest clock step.
  bool gap8_stale = true;
  /// Times a GAP8 heard from went stale (no heartbeat for TARGET_LINK_STALE_MS).
  uint32_t gap8_stale_events = 0;
};

/// The decoder, link and target-map counters of a firmware's GAP8 link (the host node's or the
/// emulated image's last report); the caller adds its LCM-level counts and the stale state.
Stm32LinkStats link_stats_of(const target_link_t &link, const target_map_t &map);

class Stm32Node : public FirmwareView {
 public:
  /// Subscribes to the link channels on `lcm` (which must outlive the node).
  explicit Stm32Node(lcm::LCM &lcm);
  ~Stm32Node();
  Stm32Node(const Stm32Node &) = delete;
  Stm32Node &operator=(const Stm32Node &) = delete;

  /// A QUIT mission message was received.
  bool quit() const { return quit_; }
  /// A mission is configured and started.
  bool running() const { return running_; }
  /// The last mission reached the landed mode (or motors off after flying).
  bool finished() const { return finished_; }
  int64_t steps() const { return steps_; }
  uint64_t published() const { return published_; }
  int32_t mission_id() const { return mission_id_; }
  /// Last error (bad mission configuration); empty when none.
  const std::string &error() const { return error_; }

  /// Objects mapped from the GAP8's detections this mission, in order of creation (class 1
  /// bottle, 2 tin can; x, y in the world frame, m; sightings; last seen, mission ms).
  std::vector<target_map_target_t> targets() const;
  /// Link and target-map counters of this mission.
  Stm32LinkStats link_stats() const;
  /// The firmware's own state, for tests.
  const target_map_t &target_map() const { return map_; }
  /// The exploration library's state of this mission (mode, counters), for tests and reports.
  const explore_t &explore() const { return ex_; }

 private:
  void on_mission(const void *data, int size);
  void on_tof(const void *data, int size);
  void on_state(const void *data, int size);
  void on_clock(const void *data, int size);
  void on_link(const void *data, int size);
  void reset_targets();
  void send(const scout_lcm::setpoint_t &sp);
  /// The firmware's ToF inputs at now_ms from the latest ToF message, with the app's
  /// frozen-driver rule (a range unchanged for EXPLORE_TOF_FROZEN_MS is old).
  void tof_inputs(int32_t now_ms, explore_tof_reading_t *out);

  lcm::LCM &lcm_;
  std::vector<lcm_subscription_t *> subs_;
  explore_t ex_{};
  scout_lcm::tof_t tof_{};
  scout_lcm::state_t state_{};
  bool have_tof_ = false;
  /// The frozen-driver rule: the last range of each sensor and since when (-1 unset), ms.
  uint16_t frozen_mm_[EXPLORE_TOF_COUNT] = {};
  int32_t frozen_since_ms_[EXPLORE_TOF_COUNT] = {-1, -1, -1, -1, -1};
  bool running_ = false, quit_ = false, finished_ = false, flew_ = false;
  int32_t mission_id_ = 0;
  int64_t steps_ = 0;
  uint64_t published_ = 0;
  std::string error_;
  std::vector<uint8_t> buf_;
  target_map_t map_{};
  target_link_t link_{};
  uint64_t link_chunks_ = 0, link_bytes_ = 0, link_bad_chunks_ = 0;
  /// Chunks still on the wire: their last byte arrives after the latest clock step.
  std::deque<scout_lcm::link_bytes_t> in_flight_;
  int32_t clock_ms_ = -1;  ///< time of the latest clock step
  /// target_link_gap8_stale at the latest clock step, and the times it became stale.
  bool gap8_stale_ = true;
  uint32_t gap8_stale_events_ = 0;
  void feed_link(const scout_lcm::link_bytes_t &m);
  void deliver_link(int32_t now_ms);
};

}  // namespace sim
