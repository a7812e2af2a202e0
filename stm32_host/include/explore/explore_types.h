/// @file explore_types.h
/// Vocabulary shared by the exploration modules: sensor ids, inputs, outputs, the configuration
/// and the per-step view of the world that the policies read (explore_sense_t) and the command
/// they return (explore_cmd_t). Included by explore.h; users include explore.h.
///
/// Frames and units: body frame x forward, y left; yaw in degrees, counter-clockwise positive;
/// distances in metres unless the name says _mm; times in milliseconds.
#ifndef EXPLORE_EXPLORE_TYPES_H
#define EXPLORE_EXPLORE_TYPES_H

#include <stdbool.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/// Multi-ranger sensors.
typedef enum explore_tof_id {
  EXPLORE_TOF_FRONT = 0,
  EXPLORE_TOF_BACK = 1,
  EXPLORE_TOF_LEFT = 2,
  EXPLORE_TOF_RIGHT = 3,
  EXPLORE_TOF_UP = 4,
  EXPLORE_TOF_COUNT = 5,
} explore_tof_id_t;

/// Bit of a sensor in a sensor mask (explore_config_t.required_tof_mask).
#define EXPLORE_TOF_BIT(id) (1u << (unsigned)(id))

/// VL53L1x range status codes as the driver reports them (0 = valid).
#define EXPLORE_RANGE_STATUS_VALID 0u
#define EXPLORE_RANGE_STATUS_SIGMA_FAIL 1u
#define EXPLORE_RANGE_STATUS_SIGNAL_FAIL 2u
#define EXPLORE_RANGE_STATUS_MIN_CLIPPED 3u
#define EXPLORE_RANGE_STATUS_OUT_OF_BOUNDS 4u
#define EXPLORE_RANGE_STATUS_HARDWARE_FAIL 5u
#define EXPLORE_RANGE_STATUS_WRAP_TARGET 7u
#define EXPLORE_RANGE_STATUS_NO_SIGNAL 12u
#define EXPLORE_RANGE_STATUS_INVALID 14u
#define EXPLORE_RANGE_STATUS_NONE 255u
/// The driver's "no reading" value (mm).
#define EXPLORE_RANGE_NO_READING 32767u

/// One ToF reading as produced by the deck driver.
typedef struct explore_tof_reading {
  uint16_t range_mm;  ///< 0..4000 valid, 32767 = no reading
  uint8_t status;     ///< VL53L1x range status (0 valid, 1 sigma fail, 2 signal fail, ...)
  uint32_t age_ms;    ///< time since the measurement was taken
} explore_tof_reading_t;

/// State estimate (world frame).
typedef struct explore_state {
  float x, y, z;  ///< m
  float yaw_deg;  ///< deg, (-180, 180]
  float vx, vy;   ///< m/s, world frame
} explore_state_t;

/// Inputs of one step.
typedef struct explore_input {
  explore_tof_reading_t tof[EXPLORE_TOF_COUNT];
  explore_state_t state;
  float battery_v;   ///< V
  uint32_t time_ms;  ///< monotonic time of this step
} explore_input_t;

typedef enum explore_mode {
  EXPLORE_MODE_IDLE = 0,
  EXPLORE_MODE_TAKEOFF = 1,
  EXPLORE_MODE_EXPLORE = 2,
  EXPLORE_MODE_HOVER = 3,
  EXPLORE_MODE_LAND = 4,
  EXPLORE_MODE_LANDED = 5,
  EXPLORE_MODE_EMERGENCY = 6,
  EXPLORE_MODE_COUNT = 7,
} explore_mode_t;

typedef enum explore_policy_id {
  EXPLORE_POLICY_RANDOM = 0,
  EXPLORE_POLICY_WALL = 1,
  EXPLORE_POLICY_SPIRAL = 2,
  EXPLORE_POLICY_ROTATE = 3,
  EXPLORE_POLICY_FRONTIER = 4,  ///< coverage walk over an onboard grid (not in the paper)
  EXPLORE_POLICY_COUNT = 5,
} explore_policy_id_t;

/// Which wall the wall-following and spiral policies keep beside them.
typedef enum explore_side {
  EXPLORE_SIDE_LEFT = 0,   ///< wall on the left: the drone circulates clockwise
  EXPLORE_SIDE_RIGHT = 1,  ///< wall on the right: counter-clockwise
} explore_side_t;

/// Output of one step: a setpoint for the Crazyflie commander.
typedef struct explore_output {
  float vx, vy;        ///< body-frame velocity, m/s
  float yaw_rate_dps;  ///< deg/s, counter-clockwise positive
  float z_m;           ///< absolute target height, m
  explore_mode_t mode;
  uint8_t policy_state;  ///< the active policy's state-machine state (for logs)
  bool motors_on;        ///< false when landed / idle: the port stops sending setpoints
} explore_output_t;

/// Every constant of the policies and of the supervisor. Fill with explore_config_default() and
/// change what you need. Sources of the defaults: [P] the paper (Sec. III-C), [R] the public
/// release of the paper's STM32 app, [S] a safety choice of this implementation.
typedef struct explore_config {
  /* --- mission --- */
  explore_policy_id_t policy;  ///< default pseudo-random
  float speed_mps;             ///< forward speed of every policy, (0, max_speed_mps]; 0.5 [P]
  uint32_t seed;               ///< seed of the random turns; 1
  float mission_time_s;        ///< mission timer from explore_start() to landing; 180 [P]
  uint32_t step_period_ms;     ///< period at which explore_step() is called, 1..1000; 20 (50 Hz)

  /* --- flight envelope (outputs are clamped to it) --- */
  float takeoff_height_m;   ///< cruise height; 0.5 [R]
  float climb_rate_mps;     ///< takeoff ramp of the height setpoint; 0.3 [S]
  float land_rate_mps;      ///< landing ramp of the height setpoint; 0.2 [S]
  float height_tol_m;       ///< takeoff done when z >= takeoff_height - tol; 0.05 [S]
  float landed_height_m;    ///< on the ground when z < this with the setpoint at 0; 0.08 [S]
  float takeoff_timeout_s;  ///< takeoff that does not reach height lands instead; 6 [S]
  float max_speed_mps;      ///< |vx|, |vy| limit of every output; 1.2 [S]
  float max_yaw_rate_dps;   ///< |yaw rate| limit of every output; 120 [S]
  float max_height_m;       ///< z setpoint limit; 1.5 [S]

  /* --- sensors --- */
  uint16_t max_range_mm;      ///< readings beyond it are "far"; 4000 (VL53L1x)
  uint8_t required_tof_mask;  ///< sensors whose loss stops the mission; front|left|right [P]
  uint32_t stale_ms;          ///< no usable reading for longer -> hover; 300 [S]
  uint32_t dead_ms;           ///< no usable reading for longer -> land; 2000 [S]
  uint32_t confirm_ms;        ///< a threshold must hold this long before it fires; 150 [R]

  /* --- collision guard --- */
  float guard_distance_m;  ///< any of front/back/left/right closer -> stop and back off; 0.25 [S]
  float guard_release_m;   ///< guard ends when all are farther; 0.35 [S]
  float guard_speed_mps;   ///< back-off speed; 0.3 [S]

  /* --- health --- */
  float low_battery_v;          ///< battery below it for battery_low_ms -> land; 3.2 [S]
  uint32_t battery_low_ms;      ///< 2000 [S]
  float max_abs_position_m;     ///< |x|, |y| above it: bad estimate; 100 [S]
  float max_abs_velocity_mps;   ///< |vx|, |vy| above it: bad estimate; 5 [S]
  uint32_t estimate_bad_ms;     ///< bad estimate for longer -> emergency; 1000 [S]
  uint32_t time_fault_steps;    ///< consecutive steps with time going backwards -> emergency; 25
  float emergency_descent_mps;  ///< height ramp in emergency; 0.3 [S]

  /* --- turns (all policies) --- */
  float turn_rate_dps;       ///< spin rate; 90 [R]
  float turn_min_rate_dps;   ///< slowest rate near the end of a turn; 15 [S]
  float turn_gain;           ///< rate = gain * remaining angle near the end, 1/s; 3 [S]
  float turn_tolerance_deg;  ///< a turn ends within this of its angle; 0.2 [S]

  /* --- pseudo-random --- */
  float front_threshold_m;  ///< obstacle ahead when front < this; 1.0 [P][R]
  float side_distance_m;    ///< push away from a side closer than this; 0.6 [R]
  float side_speed_mps;     ///< push-away / wall-distance speed limit; 0.2 [R]
  float random_min_deg;     ///< random turn magnitude, uniform in [min, max); 90 [P]
  float random_max_deg;     ///< 180 [P]

  /* --- wall-following --- */
  explore_side_t wall_side;  ///< left [R] (clockwise flag)
  float wall_distance_m;     ///< distance kept from the wall; 0.5 [P]
  float wall_tolerance_m;    ///< no lateral correction within +/- this; 0.05 [S]
  float wall_gain;           ///< lateral speed per metre of error, 1/s; 1.0 [S]
  /// Largest lateral / forward speed ratio while following: keeps the direction of travel
  /// inside the front sensor's field of view (27 deg: tan 13.5 deg = 0.24), so that an edge
  /// between the front and side cones (a door frame) is seen before it is flown into; 0.2 [S]
  float wall_slope_max;
  /// Lateral speed allowed whatever the forward speed: slow flights keep converging to the wall
  /// distance, and the collision guard stops such a drift within millimetres; 0.05 m/s [S]
  float wall_slope_min_mps;
  float wall_indentation_m;  ///< wall lost when side > distance + this; 0.5 [R]
  float wall_advance_m;      ///< flown past a lost wall before turning toward it; 0.3 [S]
  float wall_reacquire_m;    ///< flown after that turn before turning again; 1.0 [S]
  /// Heading alignment while following: over every window_m flown, the change of the side
  /// distance not explained by the lateral command gives the angle to the wall, corrected with
  /// a yaw rate gain * angle (at most rate_dps) when above the deadband. 0.3 m, 1 deg, 2 /s,
  /// 15 deg/s [S]
  float wall_align_window_m;
  float wall_align_deadband_deg;
  float wall_align_gain;
  float wall_align_rate_dps;

  /* --- spiral --- */
  float spiral_start_m;          ///< wall distance of the first lap; 0.5 [P]
  float spiral_step_m;           ///< added per lap (wall distance and front threshold); 0.5 [P]
  uint8_t spiral_laps;           ///< laps before going back down, 1..15; 4 [R]
  uint8_t spiral_turns_per_lap;  ///< net obstacle turns that make one lap; 4 [R]

  /* --- rotate-and-measure --- */
  uint32_t rotate_hold_ms;  ///< hold per heading while averaging the front; 500 [R]
  float rotate_leg_m;       ///< longest straight leg; 2.0 [P]
  bool rotate_ignore_back;  ///< after a leg, skip the heading it came from; true [R]

  /* --- frontier (explore_frontier.h) --- */
  float frontier_cell_m;       ///< grid cell side, 0.2..1.0 m (40 x 40 cells); 0.5 [S]
  float frontier_clearance_m;  ///< aim this far from a wall on a cell edge, 0..1 m; 0.4 [S]
  float frontier_stop_m;       ///< speed toward a sensor is 0 at this range, 0..2 m; 0.3 [S]
  float frontier_brake_gain;   ///< speed toward a sensor <= gain * (range - stop), 1/s; 2 [S]
} explore_config_t;

/// What the policies see in one step (built by explore_step from the inputs).
typedef struct explore_sense {
  float range_m[4];  ///< front, back, left, right (EXPLORE_TOF_*); far or unknown = max range
  uint8_t fresh;     ///< bit i set when range_m[i] comes from a fresh usable reading
  float x, y;        ///< m, world frame
  float yaw_deg;     ///< deg
  uint32_t dt_ms;    ///< time since the previous step (clamped)
} explore_sense_t;

/// What a policy (or the collision guard) asks for.
typedef struct explore_cmd {
  float vx, vy;        ///< body frame, m/s
  float yaw_rate_dps;  ///< deg/s
} explore_cmd_t;

#ifdef __cplusplus
}
#endif
#endif
