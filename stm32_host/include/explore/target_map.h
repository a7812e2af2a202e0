/// @file target_map.h
/// Where the detected objects are: the detections of the GAP8 (boxes in pixels of the camera
/// frame) turned into floor positions in the world frame and merged into a small map of
/// targets. Fixed memory (caller-owned target_map_t), no heap, no double, no libm.
///
/// Each box is placed with the drone pose at the frame's capture time, read from a ring of
/// timestamped poses fed every firmware step (target_map_push_pose). The GAP8 stamps its frames
/// with its own clock; target_map_clock_sample() estimates the offset to the STM32 clock from
/// arrivals (see the clock section below). Range along the bearing of the box centre comes from
/// up to three sources, combined by inverse-variance weighting (docs/explore.md, "Target map"):
///   floor  the box's bottom edge seen on the floor plane (needs the height above the floor),
///   size   the box's pixel height and the class's known height,
///   ToF    the front range sensor, when the object lies inside its cone and the ranges agree.
/// Repeated sightings of one object (same class, within gate_m) update one target with a scalar
/// Kalman filter per target. Bad input is rejected and counted, never a crash.
///
/// Frames and units: world frame of the state estimate (x, y in m, yaw in deg, counter-clockwise
/// positive); body frame x forward, y left; pixels x right, y down, the centre of the top-left
/// pixel at (0, 0) and the principal point at ((width - 1) / 2, (height - 1) / 2), as the
/// simulator's camera (sim_host/include/sim/camera_model.hpp); times in ms.
#ifndef EXPLORE_TARGET_MAP_H
#define EXPLORE_TARGET_MAP_H

#include <stdbool.h>
#include <stdint.h>

#include "scout/link.h"
#include "scout/status.h"
#include "explore/explore_types.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Most targets the map holds; a new object beyond this is rejected (counted in map_full).
#define TARGET_MAP_MAX_TARGETS 12u
/// Poses kept for the capture-time lookup (with pose_interval_ms 30 and a 20 ms step: one every
/// 40 ms, 2.5 s of history, more than the detector's latency of about 0.7 s at 1.6 frames/s).
#define TARGET_MAP_POSES 64u
/// Object classes, 1..TARGET_MAP_CLASSES (1 bottle, 2 tin can); arrays below are indexed class-1.
#define TARGET_MAP_CLASSES LINK_MAX_CLASS

/// Which range sources a position used (bits of target_map_fix_t.sources).
#define TARGET_MAP_SRC_FLOOR 1u
#define TARGET_MAP_SRC_SIZE 2u
#define TARGET_MAP_SRC_TOF 4u

/// Pinhole camera of the AI-deck (HM01B0) with radial distortion, mounted on the drone looking
/// forward. Defaults = the simulator's CameraRigParams (the lens figures are unconfirmed there).
typedef struct target_map_camera {
  uint16_t width_px;   ///< frame width, pixels, 2..4096; 320
  uint16_t height_px;  ///< frame height, pixels, 2..4096; 240
  float hfov_deg;   ///< horizontal field of view, edge to edge, [10, 170] deg; 87 (square pixels)
  float pitch_deg;  ///< optical axis above the horizon (positive = looking up), [-45, 45] deg; 0
  float forward_m;  ///< camera ahead of the drone's centre, m; 0.03
  float up_m;       ///< camera above the drone's centre (the estimate's z), m; 0
  float k1, k2;     ///< radial distortion x_d = x_u (1 + k1 r^2 + k2 r^4), [-0.5, 0.5]; -0.05, 0
} target_map_camera_t;

/// Every constant of the map. Fill with target_map_config_default() and change what you need.
typedef struct target_map_config {
  target_map_camera_t camera;
  float object_height_m[TARGET_MAP_CLASSES];  ///< known height per class, m; 0.25, 0.12
  float object_radius_m[TARGET_MAP_CLASSES];  ///< added to the range of the near side, m; 0.035,
                                              ///< 0.033
  uint8_t min_score;                          ///< boxes below this score are ignored, 0..255; 0
  float gate_m;             ///< a sighting this close to a target of its class is that target; 0.5
  float max_range_m;        ///< farther estimates are rejected, m; 4.0
  float min_height_m;       ///< floor method only with the camera this high above the floor; 0.05
  float pixel_sigma_px;     ///< standard deviation of a box edge, pixels; 1.5
  float size_sigma_rel;     ///< relative spread of the real objects' heights; 0.1
  float tof_cone_deg;       ///< full cone of the front VL53L1x, deg; 27
  float tof_forward_m;      ///< front sensor ahead of the drone's centre, m; 0.02
  float tof_sigma_m;        ///< standard deviation of a front range, m; 0.03
  float tof_agree_m;        ///< ToF used when within max(this, 3 sigma) of the camera range; 0.15
  uint32_t tof_max_age_ms;  ///< older front readings are not used, ms; 100
  uint32_t pose_interval_ms;   ///< a pose is stored this long after the previous one, ms; 30
  uint32_t pose_max_gap_ms;    ///< interpolation only between poses this close, ms; 250
  uint32_t pose_max_ahead_ms;  ///< a capture this far after the newest pose uses it, ms; 60
  uint32_t clock_window_ms;    ///< the clock offset is the minimum over 1..2 windows, ms; 10000
  float process_var_m2;        ///< added to a target's variance before each update, m^2; 1e-4
} target_map_config_t;

/// One pose of the history (world frame) with the front range at that time.
typedef struct target_map_pose {
  uint32_t time_ms;   ///< STM32 clock
  float x, y, z;      ///< m; z = height of the drone's centre above the floor
  float yaw_deg;      ///< deg
  uint16_t front_mm;  ///< front ToF range, mm; 0 = no usable reading
} target_map_pose_t;

/// Position estimate of one box (target_map_estimate).
typedef struct target_map_fix {
  float x, y;         ///< object centre, world frame, m
  float range_m;      ///< horizontal distance camera -> object's near side, fused, m
  float bearing_deg;  ///< bearing of the object from the camera, body frame, deg (left positive)
  float var_m2;       ///< variance of (x, y), isotropic, m^2
  float range_floor_m, range_size_m, range_tof_m;  ///< each source's range, m (0 = unused)
  uint8_t sources;                                 ///< TARGET_MAP_SRC_* bits of the sources fused
} target_map_fix_t;

/// One mapped object.
typedef struct target_map_target {
  uint8_t class_id;        ///< 1 bottle, 2 tin can
  uint8_t best_score;      ///< highest score of its sightings, 0..255
  float x, y;              ///< running estimate of the centre, world frame, m
  float var_m2;            ///< variance of the estimate, m^2
  uint32_t sightings;      ///< boxes merged into it
  uint32_t first_seen_ms;  ///< capture time (STM32 clock) of the first sighting
  uint32_t last_seen_ms;   ///< capture time (STM32 clock) of the latest sighting
} target_map_target_t;

/// GAP8 -> STM32 clock mapping: stm32_ms = gap8_ms + offset_ms (modulo 2^32).
typedef struct target_map_clock {
  bool valid;           ///< at least one sample
  uint32_t offset_ms;   ///< current estimate: minimum over this window and the previous one
  uint32_t window_min;  ///< minimum of the current window
  uint32_t prev_min;    ///< minimum of the previous window
  bool prev_valid;
  uint32_t window_start;  ///< arrival (STM32 clock) that opened the current window
  uint32_t samples;       ///< samples taken
  uint32_t resets;        ///< target_map_clock_reset() calls (GAP8 reboots)
} target_map_clock_t;

/// Why boxes, poses and detections were rejected, and what was accepted.
typedef struct target_map_counters {
  uint32_t boxes;      ///< boxes offered
  uint32_t created;    ///< boxes that made a new target
  uint32_t merged;     ///< boxes merged into an existing target
  uint32_t tof_used;   ///< boxes whose range used the front ToF
  uint32_t bad_box;    ///< class out of range, box outside the frame or degenerate, NULL
  uint32_t low_score;  ///< below min_score
  uint32_t no_pose;    ///< no pose at the capture time (too old, too new, gap, no clock)
  uint32_t no_range;   ///< no usable range source, or beyond max_range_m
  uint32_t map_full;   ///< a new object with no free slot
  uint32_t bad_pose;   ///< pushed poses with a non-finite or out-of-range field, NULL
} target_map_counters_t;

/// The whole state (caller-owned; read it only through the functions or for logs).
typedef struct target_map {
  target_map_config_t cfg;
  float focal_px;                             ///< derived from the camera at init
  target_map_pose_t poses[TARGET_MAP_POSES];  ///< ring, at least pose_interval_ms apart
  uint32_t pose_count;                        ///< poses stored, 0..TARGET_MAP_POSES
  uint32_t pose_next;                         ///< slot of the next pose
  target_map_pose_t latest;  ///< the last pose pushed (newer than the ring's newest, or equal)
  bool have_latest;
  target_map_clock_t clock;
  target_map_target_t targets[TARGET_MAP_MAX_TARGETS];
  uint32_t target_count;
  target_map_counters_t counters;
} target_map_t;

/// Fills cfg with the defaults (the simulator's camera: 320x240, 87 deg, pitch 0, 0.03 m ahead).
void target_map_config_default(target_map_config_t *cfg);

/// Checks a configuration; SCOUT_OK or SCOUT_ERR_ARG. *field, if not NULL, names the first bad
/// field ("camera.hfov_deg", ...).
scout_status_t target_map_config_check(const target_map_config_t *cfg, const char **field);

/// Empties the map with a copy of cfg. SCOUT_ERR_ARG for NULL or a bad config (then the map is
/// empty with the defaults, so that using it stays safe).
scout_status_t target_map_init(target_map_t *tm, const target_map_config_t *cfg);

/// Feeds the pose of one firmware step (call every step): state at time_ms (STM32 clock), and
/// the front ToF reading (NULL = none; used when status 0, range < 32767 and age <=
/// tof_max_age_ms). Stored when pose_interval_ms after the previous stored pose (or the clock went
/// backwards: the history restarts). SCOUT_ERR_ARG and counted in bad_pose for NULL tm/state or a
/// non-finite field (the pose is dropped); SCOUT_OK otherwise, stored or not.
scout_status_t target_map_push_pose(target_map_t *tm, uint32_t time_ms,
                                    const explore_state_t *state,
                                    const explore_tof_reading_t *front);

/// Pose at time_ms (STM32 clock), linearly interpolated between the stored poses around it (the
/// yaw along the shorter arc; the front range of the earlier one). SCOUT_ERR_EMPTY when outside
/// the history (older than the oldest pose, more than pose_max_ahead_ms after the newest) or
/// between two poses more than pose_max_gap_ms apart; SCOUT_ERR_ARG for NULL.
scout_status_t target_map_pose_at(const target_map_t *tm, uint32_t time_ms, target_map_pose_t *out);

/// One clock sample: a GAP8 time (a detection's capture time or a heartbeat's uptime) and the
/// STM32 time of its arrival. Every sample is offset + transport delay (+ the inference time for
/// detections), never less than the true offset, so the offset is the minimum of the samples of
/// the current and of the previous clock_window_ms window (drift and GAP8 reboots age out).
void target_map_clock_sample(target_map_t *tm, uint32_t gap8_ms, uint32_t arrival_ms);
/// Forgets the clock offset (the GAP8 rebooted: its clock restarted).
void target_map_clock_reset(target_map_t *tm);
/// GAP8 time -> STM32 time; SCOUT_ERR_EMPTY before the first sample, SCOUT_ERR_ARG for NULL.
scout_status_t target_map_clock_map(const target_map_t *tm, uint32_t gap8_ms, uint32_t *stm32_ms);

/// Position of one box seen from pose (pure: the map is not changed). SCOUT_ERR_ARG for NULL or a
/// bad box (class, outside the frame, xmin > xmax), SCOUT_ERR_RANGE without a usable range or
/// beyond max_range_m.
scout_status_t target_map_estimate(const target_map_t *tm, const link_box_t *box,
                                   const target_map_pose_t *pose, target_map_fix_t *out);

/// Adds one box captured at capture_ms (STM32 clock): pose lookup, estimate, merge or create.
/// SCOUT_OK when merged or created; otherwise the status of the failing stage (SCOUT_ERR_ARG bad
/// box, SCOUT_ERR_EMPTY no pose or below min_score, SCOUT_ERR_RANGE no range, SCOUT_ERR_FULL map
/// full), each counted.
scout_status_t target_map_add_box(target_map_t *tm, const link_box_t *box, uint32_t capture_ms);

/// Adds a decoded detections message that arrived at arrival_ms (STM32 clock): takes a clock
/// sample, maps the capture time, adds every box. Returns the number of boxes merged or created;
/// rejections are counted.
uint32_t target_map_add_detections(target_map_t *tm, const link_detections_t *det,
                                   uint32_t arrival_ms);

/// Number of targets, 0..TARGET_MAP_MAX_TARGETS (0 for NULL).
uint32_t target_map_count(const target_map_t *tm);
/// Target i (0..count-1, in order of creation); NULL when out of range.
const target_map_target_t *target_map_get(const target_map_t *tm, uint32_t i);

#ifdef __cplusplus
}
#endif
#endif
