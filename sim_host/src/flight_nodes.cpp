// The flight context, the simulator-side nodes (physics, camera, recorder) and the node list.
#include "sim/flight_nodes.hpp"

#include "sim/faults_node.hpp"
#include "sim/flight_detector.hpp"
#include "sim/qemu_node.hpp"

#include <algorithm>
#include <cmath>

namespace sim {
namespace {

int substeps_for(const FlightConfig &cfg) {
  return std::max(1, static_cast<int>(std::lround(cfg.step_period_ms * cfg.physics_hz / 1000.0)));
}

class PhysicsNode : public FlightNode {
 public:
  void start(FlightContext &ctx) override {
    ctx.est.update(ctx.world.truth(), 0.0);
    ctx.tof_fresh = ctx.tof.update(ctx.world, 0);
  }

  void advance(FlightContext &ctx) override {
    const int sub = ctx.substeps;
    for (int i = 0; i < sub; ++i) {
      ctx.world.step(ctx.cmd, ctx.dt_s);
      ctx.est.update(ctx.world.truth(), ctx.dt_s);
      ctx.metrics.update(ctx.world.truth(), ctx.dt_s);
      ctx.tof_fresh |=
          ctx.tof.update(ctx.world, ctx.t_ms + static_cast<int32_t>((i + 1) * ctx.period_ms / sub));
    }
  }

  void finish(FlightContext &ctx) override {
    FlightResult &res = ctx.result;
    const Metrics &m = ctx.metrics;
    res.coverage = m.coverage();
    res.cells_visited = m.cells_visited();
    res.cells_total = m.cells_total();
    res.collisions = ctx.world.collisions();
    res.contacts = ctx.world.contacts();
    res.airborne_s = m.airborne_time();
    res.min_clearance_m = m.min_clearance();
    res.distance_m = m.distance();
    res.mean_speed_mps = m.mean_speed();
    res.occupancy = m.occupancy();
  }
};

class CameraNode : public FlightNode {
 public:
  void after_physics(FlightContext &ctx) override {
    ctx.camera.update(ctx.world, (ctx.t_ms + ctx.period_ms) / 1000.0);
  }
  void finish(FlightContext &ctx) override {
    ctx.result.objects_seen = ctx.camera.seen();
    ctx.result.objects_first_seen_s = ctx.camera.first_seen();
  }
};

class RecorderNode : public FlightNode {
 public:
  void start(FlightContext &ctx) override {
    ctx.result.trajectory.reserve(static_cast<size_t>(ctx.max_steps) + 1);
  }

  void step(FlightContext &ctx) override {
    const Truth &t = ctx.world.truth();
    const Estimate &e = ctx.est.estimate();
    const scout_lcm::setpoint_t &sp = ctx.sp;
    TrajRow row;
    row.t = ctx.t_ms / 1000.0;
    row.x = t.x, row.y = t.y, row.z = t.z, row.yaw = t.yaw_deg, row.vx = t.vx, row.vy = t.vy;
    row.ex = e.x, row.ey = e.y, row.eyaw = e.yaw_deg;
    row.sp_vx = sp.vx, row.sp_vy = sp.vy, row.sp_yaw_rate = sp.yaw_rate_dps, row.sp_z = sp.z_m;
    row.mode = sp.mode, row.policy_state = sp.policy_state, row.collisions = ctx.world.collisions();
    for (int i = 0; i < kTofCount; ++i)
      row.tof[i] = ctx.tof.readings()[i].range_mm;
    ctx.result.trajectory.push_back(row);
  }
};

}  // namespace

FlightContext::FlightContext(const Room &room_, const FlightConfig &cfg_, int policy_)
    : room(room_),
      cfg(cfg_),
      policy(policy_),
      wall0(std::chrono::steady_clock::now()),
      bus(cfg_.lcm_url, cfg_.log_path),
      memq(cfg_.in_process_node && cfg_.lcm_url.rfind("memq://", 0) == 0),
      period_ms(cfg_.step_period_ms),
      substeps(substeps_for(cfg_)),
      dt_s(period_ms / 1000.0 / substeps),
      max_steps(static_cast<int64_t>(
          std::ceil((cfg_.duration_s + cfg_.landing_grace_s) * 1000.0 / period_ms))),
      world(room_, cfg_.drone, cfg_.seed),
      tof(cfg_.tof, cfg_.seed),
      est(cfg_.drift, cfg_.seed),
      metrics(room_, cfg_.drone.radius_m),
      camera(room_, cfg_.camera) {}

FlightContext::~FlightContext() = default;

uint64_t FlightContext::published() const {
  uint64_t n = bus.published();
  for (const auto &node : nodes)
    n += node->published();
  return n;
}

void FlightContext::add(std::unique_ptr<FlightNode> node) {
  nodes.push_back(std::move(node));
}

std::unique_ptr<FlightNode> make_physics_node() {
  return std::make_unique<PhysicsNode>();
}

std::unique_ptr<FlightNode> make_camera_node() {
  return std::make_unique<CameraNode>();
}

std::unique_ptr<FlightNode> make_recorder_node() {
  return std::make_unique<RecorderNode>();
}

void flight_add_nodes(FlightContext &ctx) {
  if (ctx.cfg.in_process_node)  // the host-compiled library, or the image under QEMU
    ctx.add(ctx.cfg.qemu_image.empty() ? make_stm32_inproc_node(ctx) : make_qemu_node(ctx));
  ctx.add(make_firmware_link_node(ctx));  // step: the setpoint of step k into ctx.sp / ctx.cmd
  // step: after the link (watchdog, mode changes), before the physics (gust).
  if (auto faults = make_fault_node(ctx))
    ctx.add(std::move(faults));
  if (ctx.cfg.record)
    ctx.add(make_recorder_node());  // step: reads ctx.sp, so after the link
  ctx.add(make_physics_node());
  ctx.add(make_camera_node());
  if (auto detector = make_detector_node(ctx))  // after_physics: frames due by the step's end
    ctx.add(std::move(detector));
}

}  // namespace sim
