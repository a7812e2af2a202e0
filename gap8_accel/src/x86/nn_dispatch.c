#include "nn/nn_dispatch.h"

#include "nn/nn_add.h"
#include "nn/nn_conv1x1.h"
#include "nn/nn_conv2d.h"
#include "nn/nn_conv_gray.h"
#include "nn/nn_depthwise_conv2d.h"

#if defined(SCOUT_NN_X86)
#include <stdlib.h>
#include <string.h>

#include "nn_x86.h"
#endif

static const nn_dispatch_t ref_table = {
    .name = "ref",
    .conv1x1 = nn_conv1x1_s8_range,
    .conv1x1_packed_size = NULL,
    .conv1x1_pack = NULL,
    .depthwise = nn_depthwise_conv2d_s8_range,
    .depthwise_packed_size = NULL,
    .depthwise_pack = NULL,
    .conv2d = nn_conv2d_s8_range,
    .conv2d_packed_size = NULL,
    .conv2d_pack = NULL,
    .add = nn_add_s8,
    .conv_gray = nn_conv_gray_s8_range,
};

const nn_dispatch_t *nn_dispatch_ref(void) {
  return &ref_table;
}

#if defined(SCOUT_NN_X86)
static const nn_dispatch_t avx2_table = {
    .name = "avx2",
    .conv1x1 = nn_x86_conv1x1_s8_range,
    .conv1x1_packed_size = nn_x86_conv_packed_size,
    .conv1x1_pack = nn_x86_conv_pack,
    .depthwise = nn_x86_depthwise_s8_range,
    .depthwise_packed_size = nn_x86_depthwise_packed_size,
    .depthwise_pack = nn_x86_depthwise_pack,
    .conv2d = nn_x86_conv2d_s8_range,
    .conv2d_packed_size = nn_x86_conv_packed_size,
    .conv2d_pack = nn_x86_conv_pack,
    .add = nn_x86_add_s8,
    .conv_gray = nn_x86_conv_gray_s8_range,
};
/* 1x1 and CONV_2D with VNNI; depthwise and ADD stay on AVX2 (their int16 products gain
 * nothing from 4-way int8 dot products at 9 taps). */
static const nn_dispatch_t vnni_table = {
    .name = "avx512vnni",
    .conv1x1 = nn_x86v_conv1x1_s8_range,
    .conv1x1_packed_size = nn_x86v_conv_packed_size,
    .conv1x1_pack = nn_x86v_conv_pack,
    .depthwise = nn_x86_depthwise_s8_range,
    .depthwise_packed_size = nn_x86_depthwise_packed_size,
    .depthwise_pack = nn_x86_depthwise_pack,
    .conv2d = nn_x86v_conv2d_s8_range,
    .conv2d_packed_size = nn_x86v_conv_packed_size,
    .conv2d_pack = nn_x86v_conv_pack,
    .add = nn_x86_add_s8,
    .conv_gray = nn_x86_conv_gray_s8_range,
};
/* 1x1 and CONV_2D with 512-bit VNNI, depthwise and ADD with 512-bit registers. */
static const nn_dispatch_t avx512_table = {
    .name = "avx512",
    .conv1x1 = nn_x86z_conv1x1_s8_range,
    .conv1x1_packed_size = nn_x86z_conv_packed_size,
    .conv1x1_pack = nn_x86z_conv_pack,
    .depthwise = nn_x86z_depthwise_s8_range,
    .depthwise_packed_size = nn_x86_depthwise_packed_size,
    .depthwise_pack = nn_x86_depthwise_pack,
    .conv2d = nn_x86z_conv2d_s8_range,
    .conv2d_packed_size = nn_x86z_conv_packed_size,
    .conv2d_pack = nn_x86z_conv_pack,
    .add = nn_x86z_add_s8,
    .conv_gray = nn_x86z_conv_gray_s8_range,
};
/* AVX-512 F/BW/VL without VNNI (Skylake-SP and its cloud instances): 1x1 and CONV_2D with the
 * 512-bit GEMM on int16 pairs, depthwise with vpmaddwd + vpaddd, ADD and the grayscale first
 * layer as in the avx512 table. */
static const nn_dispatch_t avx512bw_table = {
    .name = "avx512bw",
    .conv1x1 = nn_x86y_conv1x1_s8_range,
    .conv1x1_packed_size = nn_x86y_conv_packed_size,
    .conv1x1_pack = nn_x86y_conv_pack,
    .depthwise = nn_x86y_depthwise_s8_range,
    .depthwise_packed_size = nn_x86_depthwise_packed_size,
    .depthwise_pack = nn_x86_depthwise_pack,
    .conv2d = nn_x86y_conv2d_s8_range,
    .conv2d_packed_size = nn_x86y_conv_packed_size,
    .conv2d_pack = nn_x86y_conv_pack,
    .add = nn_x86z_add_s8,
    .conv_gray = nn_x86z_conv_gray_s8_range,
};
#endif

const nn_dispatch_t *nn_dispatch_avx512bw(void) {
#if defined(SCOUT_NN_X86)
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("avx512f") &&
      __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512vl")) {
    return &avx512bw_table;
  }
#endif
  return NULL;
}

const nn_dispatch_t *nn_dispatch_avx512(void) {
#if defined(SCOUT_NN_X86)
  if (nn_dispatch_vnni() != NULL && __builtin_cpu_supports("avx512bw")) {
    return &avx512_table;
  }
#endif
  return NULL;
}

const nn_dispatch_t *nn_dispatch_vnni(void) {
#if defined(SCOUT_NN_X86)
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("avx512f") &&
      __builtin_cpu_supports("avx512vnni") && __builtin_cpu_supports("avx512vl")) {
    return &vnni_table;
  }
#endif
  return NULL;
}

const nn_dispatch_t *nn_dispatch_avx2(void) {
#if defined(SCOUT_NN_X86)
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx2")) {
    return &avx2_table;
  }
#endif
  return NULL;
}

const nn_dispatch_t *nn_dispatch_select(int kernels) {
  if (kernels == NN_DISPATCH_REF) {
    return &ref_table;
  }
  if (kernels == NN_DISPATCH_AUTO) {
#if defined(SCOUT_NN_X86)
    /* SCOUT_NN_ISA=avx2|avx512vnni|avx512|avx512bw|ref caps the choice (benchmarks of older CPUs).
     */
    const char *cap = getenv("SCOUT_NN_ISA");
    if (cap != NULL && cap[0] != '\0') {
      const nn_dispatch_t *t = strcmp(cap, "avx2") == 0         ? nn_dispatch_avx2()
                               : strcmp(cap, "avx512vnni") == 0 ? nn_dispatch_vnni()
                               : strcmp(cap, "avx512") == 0     ? nn_dispatch_avx512()
                               : strcmp(cap, "avx512bw") == 0   ? nn_dispatch_avx512bw()
                                                                : NULL;
      return t != NULL ? t : &ref_table;
    }
#endif
    const nn_dispatch_t *fast = nn_dispatch_avx512();
    if (fast == NULL) {
      fast = nn_dispatch_vnni();
    }
    if (fast == NULL) {
      fast = nn_dispatch_avx512bw();
    }
    if (fast == NULL) {
      fast = nn_dispatch_avx2();
    }
    return fast != NULL ? fast : &ref_table;
  }
  return NULL;
}
