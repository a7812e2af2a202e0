/// @file faults_node.hpp
/// The fault node of a flight (FlightConfig::faults, faults.hpp): registered right after the
/// firmware link node, it perturbs what the link node sends (the ToF and state messages, through
/// the hooks below), relays the GAP8 link chunks (kChanLinkTx -> kChanLink) through the link
/// faults, adds random bytes to the link, pushes the drone (World::set_external_force), stops
/// the STM32 node's exchange during a restart (the Crazyflie commander's watchdog flies the
/// drone meanwhile) and records every mode change of the firmware. Results in
/// FlightResult::faults.
#pragma once

#include <memory>

#include "scout_lcm/state_t.hpp"
#include "scout_lcm/tof_t.hpp"
#include "sim/flight_nodes.hpp"

namespace sim {

/// GAP8 -> fault node link chunks (link_bytes_t) when a link fault is scheduled; the fault node
/// passes them on to kChanLink.
constexpr const char *kChanLinkTx = "SCOUT_LINK_TX";

/// The hooks the firmware link node calls (FlightContext::faults; null without faults).
class FaultInjector : public FlightNode {
 public:
  /// The ToF message of this step before it is published (tof_stuck, tof_dropout, tof_invalid).
  virtual void on_tof(const FlightContext &ctx, scout_lcm::tof_t &msg) = 0;
  /// The state message of this step before it is published (estimate_*, battery_sag).
  virtual void on_state(const FlightContext &ctx, scout_lcm::state_t &msg) = 0;
  /// True while an stm32_restart's window holds the STM32 node down: no exchange this step (the
  /// fault node sets ctx.sp and ctx.cmd as the commander's watchdog would).
  virtual bool firmware_down(const FlightContext &ctx) const = 0;
  /// Once, at the first step after an stm32_restart's window: the mission time of the new
  /// mission, s (> 0: the time the first one had left, at least 1 s); 0 otherwise.
  virtual double take_restart(const FlightContext &ctx) = 0;
};

/// The fault node for ctx.cfg.faults (sets ctx.faults and, with link faults, ctx.link_tx), or
/// null without faults. Throws std::invalid_argument for link faults without a detector.
std::unique_ptr<FlightNode> make_fault_node(FlightContext &ctx);

}  // namespace sim
