/// @file explore_math.h
/// Float and counter helpers shared by the exploration modules. All static inline, so that the
/// single-translation-unit Crazyflie build (port/crazyflie/src/explore_lib.c), which includes
/// every source file, sees one definition. Comparisons are written so that a NaN input passes
/// through unchanged unless the function says otherwise.
#ifndef EXPLORE_EXPLORE_MATH_H
#define EXPLORE_EXPLORE_MATH_H

#include <stdbool.h>
#include <stdint.h>

#include "scout/angle.h"

#ifdef __cplusplus
extern "C" {
#endif

/// |v| (NaN stays NaN).
static inline float explore_absf(float v) {
  return v < 0.0f ? -v : v;
}

/// v, or hi when v > hi (NaN stays NaN).
static inline float explore_minf(float v, float hi) {
  return v > hi ? hi : v;
}

/// v, or lo when v < lo (NaN stays NaN).
static inline float explore_maxf(float v, float lo) {
  return v < lo ? lo : v;
}

/// v limited to [lo, hi], with lo <= hi (NaN stays NaN).
static inline float explore_clampf(float v, float lo, float hi) {
  return v > hi ? hi : (v < lo ? lo : v);
}

/// v limited to [-lim, lim], lim >= 0; a non-finite v (NaN, +-inf) gives 0.
static inline float explore_clamp_finitef(float v, float lim) {
  if (!angle_isfinite(v)) {
    return 0.0f;
  }
  return explore_clampf(v, -lim, lim);
}

/// True when lo <= v <= hi (false for a non-finite v).
static inline bool explore_in_rangef(float v, float lo, float hi) {
  return angle_isfinite(v) && v >= lo && v <= hi;
}

/// a + b, saturating at UINT32_MAX.
static inline uint32_t explore_add_sat_u32(uint32_t a, uint32_t b) {
  return a > UINT32_MAX - b ? UINT32_MAX : a + b;
}

/// Time a condition has held, ms: t + dt while cond is true, 0 as soon as it is false
/// (no saturation: callers reset it long before it could wrap).
static inline uint32_t explore_hold_ms(uint32_t t, bool cond, uint32_t dt) {
  return cond ? t + dt : 0u;
}

#ifdef __cplusplus
}
#endif
#endif
