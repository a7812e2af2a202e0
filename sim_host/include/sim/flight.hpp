/// @file flight.hpp
/// One simulated mission in lockstep: every firmware step the simulator publishes the ToF
/// readings (when new), the state estimate and the clock; the STM32 node answers with the
/// setpoint of that step, which the physics then follows for the step's duration.
/// The loop runs over the flight's nodes (flight_nodes.hpp; docs/sim.md, "Flight nodes").
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sim/camera.hpp"
#include "sim/camera_model.hpp"
#include "sim/detection.hpp"
#include "sim/estimator.hpp"
#include "sim/faults.hpp"
#include "sim/room.hpp"
#include "sim/tof.hpp"
#include "sim/world.hpp"

namespace sim {

/// The closed loop (detection.hpp, flight_detector.cpp): which detector looks at the AI-deck
/// camera's frames, and what is kept of them.
struct DetectorConfig {
  std::string kind = "none";  ///< none (geometric view only) | oracle | cnn
  std::string model_path;     ///< cnn: scout model file (.bin)
  int model_id = 0;           ///< cnn: link model id (0 SSD 1.0, 1 0.75, 2 0.5): timing row
  int threads = 2;      ///< cnn: host threads per inference, 1..8 (the same bytes; 2 = both cores)
  OracleParams oracle;  ///< oracle: detection model
  std::string oracle_path;  ///< oracle: the parameter file it came from ("" = the built-in prior)
  float score_threshold = 0.3f;  ///< an object is found by a detection scored at least this
  CameraRigParams rig;           ///< the AI-deck camera
  std::string frames_dir;        ///< "" or a folder for every processed frame with its boxes
  std::string video_path;        ///< "" or an .mp4: top view and camera view side by side
  std::string samples_path;      ///< "" or detector_samples.csv (per object per frame)
};

struct FlightConfig {
  std::string policy = "random";  ///< random | wall | spiral | rotate
  double speed_mps = 0.5;
  uint32_t seed = 1;
  double duration_s = 180.0;  ///< mission time given to the firmware
  std::string lcm_url = "memq://";
  bool in_process_node = true;     ///< false: a scout-stm32-node process answers over udpm
  std::string log_path;            ///< LCM event log of the run ("" = none)
  int physics_hz = 100;            ///< physics steps per second (a multiple of the firmware rate)
  int step_period_ms = 20;         ///< firmware step (50 Hz)
  int setpoint_timeout_ms = 2000;  ///< udpm: longest wait for the node's answer
  int connect_timeout_ms = 5000;   ///< udpm: longest wait for the node to acknowledge the mission
  double landing_grace_s = 20.0;   ///< the flight is cut this long after the mission time
  bool record = true;              ///< keep the trajectory rows
  double pace = 0;                 ///< > 0: hold simulated time to pace x wall time (1 = real time)
  DroneParams drone;
  TofParams tof;
  DriftParams drift;
  CameraParams camera;
  DetectorConfig detector;  ///< the closed loop: camera frames -> detector -> STM32
  FaultSchedule faults;     ///< faults to inject (--faults FILE; empty = none)
  /// Non-empty (--node qemu): the in-process node is this bare-metal image under QEMU
  /// (qemu_node.hpp), not the host-compiled library.
  std::string qemu_image;
  std::string qemu_bin = "qemu-system-arm";  ///< --node qemu: the emulator (PATH lookup)
};

/// A target of the STM32's map at the end of the flight, against the room's objects.
struct TargetReport {
  std::string cls;
  double x = 0, y = 0;
  int sightings = 0;
  double error_m = -1;  ///< to the nearest true object of its class; negative: none in the room
};

/// What the closed loop found.
struct DetectionResult {
  std::string detector = "none";
  int frames_processed = 0;  ///< frames whose detections came back over the link
  int objects_found = 0;
  int objects_total = 0;
  std::vector<double> first_detection_s;  ///< per room object, s; negative = never
  int false_positives = 0;
  uint32_t link_frames_ok = 0;       ///< link frames the STM32 decoded
  uint32_t link_frames_dropped = 0;  ///< corrupted or undecodable chunks and frames
  std::vector<TargetReport> targets;
  double render_ms = 0;  ///< wall time spent rendering frames
};

/// One row of trajectory.csv (one per firmware step).
struct TrajRow {
  double t;
  double x, y, z, yaw, vx, vy;  ///< ground truth
  double ex, ey, eyaw;          ///< estimate seen by the firmware
  float sp_vx, sp_vy, sp_yaw_rate, sp_z;
  int mode, policy_state, collisions;
  uint16_t tof[kTofCount];
};

struct FlightResult {
  double coverage = 0;
  int cells_visited = 0, cells_total = 0;
  int collisions = 0, contacts = 0;
  double sim_time_s = 0, wall_time_s = 0, airborne_s = 0;
  double min_clearance_m = 0, distance_m = 0, mean_speed_mps = 0;
  bool landed = false;  ///< the firmware landed by itself before the cut
  int64_t steps = 0;
  std::vector<double> occupancy;             ///< s per cell (iy * nx + ix)
  int objects_seen = 0;                      ///< room objects in the camera's view at least once
  std::vector<double> objects_first_seen_s;  ///< per object, s; negative = never
  std::vector<TrajRow> trajectory;
  DetectionResult detection;  ///< closed loop (detector != none)
  FaultResult faults;         ///< fault injection (cfg.faults not empty)
};

/// Policy name -> explore_policy_id_t, -1 when unknown.
int flight_policy_id(const std::string &name);
/// The four policy names in the paper's order.
const std::vector<std::string> &flight_policies();

/// Flies one mission. Throws LinkError when the node does not answer, std::invalid_argument for
/// a bad configuration.
FlightResult flight_run(const Room &room, const FlightConfig &cfg);

}  // namespace sim
