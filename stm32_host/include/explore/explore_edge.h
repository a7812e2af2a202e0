/// @file explore_edge.h
/// Corners that leave a sensor's cone. The four horizontal VL53L1x cones (27 deg each) leave
/// four blind wedges of 63 deg between them. A sideways component of the motion (the wall
/// follower's push, the frontier's centring) sweeps the drone's footprint into the wedge on
/// that side, and a corner there (a door jamb, the end of a partition, a pillar) is not seen
/// until contact: on a path of slope s, a point at the edge of the footprint (half-width w)
/// leaves the front cone at w / (tan 13.5 deg - s) ahead, 1.25 m for s = 0.2 and w = 0.05 m.
///
/// A path is only seen as far as the cones have swept it: from rest, or after a turn onto a new
/// axis, the footprint's edge on a path of slope s is unseen up to w / (tan 13.5 deg - s) ahead.
/// The slope is therefore ramped with the distance d flown along the axis: at most
/// tan 13.5 deg - w / (d + w / tan 13.5 deg), with w = EXPLORE_EDGE_CLEAR_M (0 at the start of a
/// run, 0.13 after 0.5 m, 0.17 after 1 m), so that every point the path can reach within w was
/// inside the cone while the drone flew toward it.
///
/// A path is only seen as far as the cones have swept it: from rest, or after a turn onto a new
/// axis, the footprint's edge on a path of slope s is unseen up to w / (tan 13.5 deg - s) ahead.
/// The slope is therefore ramped with the distance d flown along the axis: at most
/// tan 13.5 deg - w / (d + w / tan 13.5 deg), with w = EXPLORE_EDGE_CLEAR_M (0 at the start of a
/// run, 0.13 after 0.5 m, 0.17 after 1 m), so that every point the path can reach within w was
/// inside the cone while the drone flew toward it.
///
/// What leaves a cone shows as a range that jumps up between two readings. Each such jump
/// stores the two points where the cone's edges met the old range, in the world frame (a turn
/// carries them round with the estimate). While a stored point lies ahead, the sideways
/// component of the command is bounded so that the path passes it at EXPLORE_EDGE_CLEAR_M or
/// more, keeping the travel direction inside the front / back / side cone, and the speed along
/// the travel axis is braked where even a straight path would touch it.
#ifndef EXPLORE_EXPLORE_EDGE_H
#define EXPLORE_EXPLORE_EDGE_H

#include "explore/explore_types.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Points kept (the oldest is overwritten).
#define EXPLORE_EDGE_POINTS 8
/// Half the VL53L1x field of view, deg (27 deg full cone).
#define EXPLORE_EDGE_HALF_FOV_DEG 13.5f
/// A range that grows by more than this between two fresh readings lost a target (the noise of
/// a 2 m reading is about 3.5 cm; two readings differ by more than 0.15 m at 3 sigma).
#define EXPLORE_EDGE_JUMP_M 0.15f
/// Only targets closer than this are kept: a point at the edge of a 2 m cone lies 0.47 m
/// beside its axis, farther than any path of slope 0.2 goes over 2 m (0.4 m) plus the clearance.
#define EXPLORE_EDGE_NEAR_M 2.0f
/// Distance kept between the path of the drone's centre and a stored point: the Crazyflie
/// 2.1's propeller tips are about 0.07 m from its centre, plus 3 cm for the range noise and the
/// estimate's error over a few seconds.
#define EXPLORE_EDGE_CLEAR_M 0.1f
/// A stored point is forgotten after this long, or when it is behind the drone or farther away
/// than EXPLORE_EDGE_NEAR_M.
#define EXPLORE_EDGE_KEEP_MS 5000u
/// Speed toward a point on the path: gain * (distance along the axis - clearance).
#define EXPLORE_EDGE_BRAKE_GAIN 2.0f

typedef struct explore_edge_point {
  float x, y;       ///< world frame, m
  uint32_t age_ms;  ///< time since it was stored
  bool used;
} explore_edge_point_t;

typedef struct explore_edge {
  explore_edge_point_t pt[EXPLORE_EDGE_POINTS];
  float last_m[4];                     ///< previous fresh range of each horizontal sensor, m
  float last_x, last_y, last_yaw_deg;  ///< pose of the previous step
  uint8_t have;                        ///< bit i: last_m[i] is a fresh reading of the previous step
  uint8_t next;                        ///< slot to overwrite next
  float run_m;                         ///< distance flown along the current path axis, m
  float run_x, run_y;                  ///< pose of the previous bounded step
  int8_t run_axis;                     ///< path axis (0..3: body +x, -x, +y, -y), -1 none
  uint32_t stored;                     ///< points stored so far (for the logs and tests)
  uint32_t limited;                    ///< steps whose command was bounded
} explore_edge_t;

void explore_edge_reset(explore_edge_t *e);
/// Ages and forgets points, then stores the edges of every cone whose range jumped up.
void explore_edge_update(explore_edge_t *e, const explore_sense_t *s);
/// Bounds cmd (body frame): the slope of the run, then the stored points; true when it changed.
bool explore_edge_limit(explore_edge_t *e, const explore_sense_t *s, explore_cmd_t *cmd);

#ifdef __cplusplus
}
#endif
#endif
