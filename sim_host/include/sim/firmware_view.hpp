/// @file firmware_view.hpp
/// What the simulator's reports read from the STM32 firmware of a flight, whichever node runs
/// it: the host-compiled library in this process (Stm32Node) or the bare-metal image under QEMU
/// (QemuNode, which holds the firmware's own counters and targets as it last reported them).
#pragma once

#include <vector>

#include "explore/target_map.h"
#include "sim/explore_api.hpp"

namespace sim {

struct Stm32LinkStats;  // stm32_node.hpp

class FirmwareView {
 public:
  virtual ~FirmwareView() = default;
  /// Objects mapped from the GAP8's detections this mission, in order of creation.
  virtual std::vector<target_map_target_t> targets() const = 0;
  /// Link and target-map counters of this mission.
  virtual Stm32LinkStats link_stats() const = 0;
  /// The target map (counters, clock, targets; QemuNode: only those).
  virtual const target_map_t &target_map() const = 0;
  /// The exploration library's state (QemuNode: counters and mode only).
  virtual const explore_t &explore() const = 0;
};

}  // namespace sim
