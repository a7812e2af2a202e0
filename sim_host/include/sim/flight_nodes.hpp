/// @file flight_nodes.hpp
/// The parts of one simulated flight as nodes over a shared FlightContext. flight_run registers
/// the nodes (flight_add_nodes), then runs the lockstep loop; every firmware step k each phase
/// runs over all nodes in registration order:
///
///   start        once, before step 0 (mission handshake, initial sensor readings)
///   step         at t_ms = k * step period, before the physics: exchange with the firmware
///                (ToF, state, clock -> setpoint), record the trajectory row
///   (landing)    the flight ends here when the firmware has landed after flying
///   advance      the world moves from t_ms to t_ms + step period (physics sub-steps)
///   after_physics  the world is at t_ms + step period (camera frames due by then)
///   finish       once, after the last step: results into ctx.result
///
/// Adding a node (e.g. a GAP8 detector fed with camera frames): a class derived from
/// FlightNode that overrides the phases it needs, and one line in flight_add_nodes.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <vector>

#include "scout_lcm/setpoint_t.hpp"
#include "sim/bus.hpp"
#include "sim/camera.hpp"
#include "sim/estimator.hpp"
#include "sim/flight.hpp"
#include "sim/metrics.hpp"
#include "sim/room.hpp"
#include "sim/tof.hpp"
#include "sim/world.hpp"

namespace sim {

class FlightNode;
class FirmwareView;
class FaultInjector;

/// Everything the nodes of one flight share. Built before the nodes, destroyed after them.
struct FlightContext {
  /// Opens the bus (throws LinkError) and builds the models; `policy` is flight_policy_id().
  FlightContext(const Room &room, const FlightConfig &cfg, int policy);
  ~FlightContext();
  FlightContext(const FlightContext &) = delete;
  FlightContext &operator=(const FlightContext &) = delete;

  const Room &room;
  const FlightConfig &cfg;
  const int policy;                                   ///< explore_policy_id_t
  const std::chrono::steady_clock::time_point wall0;  ///< wall clock at the start
  Bus bus;                                            ///< the LCM link (memq or udpm)
  const bool memq;                                    ///< in-process node over memq://
  const int period_ms;                                ///< firmware step, ms
  const int substeps;                                 ///< physics steps per firmware step
  const double dt_s;                                  ///< one physics step, s
  const int64_t max_steps;                            ///< mission time + landing grace
  World world;
  Tof tof;
  Estimator est;
  Metrics metrics;
  Camera camera;
  std::vector<std::unique_ptr<FlightNode>> nodes;  ///< in registration (= phase) order
  /// The in-process firmware (cfg.in_process_node: Stm32Node, or QemuNode with --node qemu).
  FirmwareView *stm32 = nullptr;
  /// The fault node (cfg.faults, faults_node.hpp), else null.
  FaultInjector *faults = nullptr;
  /// The channel the GAP8 side publishes its link chunks on (the fault node relays them).
  const char *link_tx = kChanLink;

  int64_t k = 0;               ///< firmware step index
  int32_t t_ms = 0;            ///< k * period_ms
  bool tof_fresh = false;      ///< a ToF reading came due since the last publish
  scout_lcm::setpoint_t sp{};  ///< the firmware's setpoint of step k
  Command cmd;                 ///< what the physics follows during step k
  bool flew = false;           ///< the motors were on at some step
  FlightResult result;

  /// Messages published so far by the bus and by in-process nodes (FlightNode::published).
  uint64_t published() const;
  /// Registers a node: its phases run after those of the nodes added before it.
  void add(std::unique_ptr<FlightNode> node);
};

/// One participant of the flight. Every phase defaults to nothing.
class FlightNode {
 public:
  virtual ~FlightNode() = default;
  virtual void start(FlightContext &) {}
  virtual void step(FlightContext &) {}
  virtual void advance(FlightContext &) {}
  virtual void after_physics(FlightContext &) {}
  virtual void finish(FlightContext &) {}
  /// Messages this node published on ctx.bus.lcm() itself (not through ctx.bus.publish), so
  /// that the memq dispatch knows when the queue is empty.
  virtual uint64_t published() const { return 0; }
};

/// Registers the nodes of a flight for ctx.cfg, in phase order.
void flight_add_nodes(FlightContext &ctx);

/// The STM32 firmware in this process (Stm32Node on ctx.bus, also ctx.stm32) when
/// cfg.in_process_node.
std::unique_ptr<FlightNode> make_stm32_inproc_node(FlightContext &ctx);
/// The simulator's end of the firmware link: mission handshake, ToF/state/clock out, the
/// setpoint of every step in (ctx.sp, ctx.cmd), QUIT at the end. Throws LinkError.
std::unique_ptr<FlightNode> make_firmware_link_node(FlightContext &ctx);
/// World, estimator, metrics and ToF over the physics sub-steps of a step.
std::unique_ptr<FlightNode> make_physics_node();
/// The geometric camera (Camera): frames due by the end of each step.
std::unique_ptr<FlightNode> make_camera_node();
/// Trajectory rows (one per step) into ctx.result.trajectory.
std::unique_ptr<FlightNode> make_recorder_node();

}  // namespace sim
