#define _POSIX_C_SOURCE 199309L
#include "nn_peak.h"

#include <immintrin.h>
#include <time.h>

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

/* One iteration = 10 vpmaddwd (16 MACs each) feeding 10 vpaddd accumulator chains. Written in
 * assembly so that the compiler cannot merge the identical multiplies; the multiplies depend
 * only on loop invariants, so the loop runs at the issue rate of the multiply-add ports. */
#define PEAK_MADDS 10
__attribute__((target("avx2"), noinline)) static void madd_loop(long n) {
  __asm__ volatile(
      "vpxor %%ymm6, %%ymm6, %%ymm6\n\tvmovdqa %%ymm6, %%ymm7\n\tvmovdqa %%ymm6, %%ymm8\n\t"
      "vmovdqa %%ymm6, %%ymm9\n\tvmovdqa %%ymm6, %%ymm10\n\tvmovdqa %%ymm6, %%ymm11\n\t"
      "vmovdqa %%ymm6, %%ymm12\n\tvmovdqa %%ymm6, %%ymm13\n\tvmovdqa %%ymm6, %%ymm14\n\t"
      "vmovdqa %%ymm6, %%ymm15\n\t"
      "vpcmpeqw %%ymm0, %%ymm0, %%ymm0\n\tvpsrlw $9, %%ymm0, %%ymm1\n\tvpsrlw $10, %%ymm0, "
      "%%ymm2\n\t"
      "vpsrlw $11, %%ymm0, %%ymm3\n\tvpsrlw $12, %%ymm0, %%ymm4\n\t"
      "1:\n\t"
      "vpmaddwd %%ymm1, %%ymm4, %%ymm5\n\tvpaddd %%ymm5, %%ymm6, %%ymm6\n\t"
      "vpmaddwd %%ymm2, %%ymm4, %%ymm5\n\tvpaddd %%ymm5, %%ymm7, %%ymm7\n\t"
      "vpmaddwd %%ymm3, %%ymm4, %%ymm5\n\tvpaddd %%ymm5, %%ymm8, %%ymm8\n\t"
      "vpmaddwd %%ymm1, %%ymm3, %%ymm5\n\tvpaddd %%ymm5, %%ymm9, %%ymm9\n\t"
      "vpmaddwd %%ymm2, %%ymm3, %%ymm5\n\tvpaddd %%ymm5, %%ymm10, %%ymm10\n\t"
      "vpmaddwd %%ymm1, %%ymm2, %%ymm5\n\tvpaddd %%ymm5, %%ymm11, %%ymm11\n\t"
      "vpmaddwd %%ymm4, %%ymm1, %%ymm5\n\tvpaddd %%ymm5, %%ymm12, %%ymm12\n\t"
      "vpmaddwd %%ymm4, %%ymm2, %%ymm5\n\tvpaddd %%ymm5, %%ymm13, %%ymm13\n\t"
      "vpmaddwd %%ymm4, %%ymm3, %%ymm5\n\tvpaddd %%ymm5, %%ymm14, %%ymm14\n\t"
      "vpmaddwd %%ymm3, %%ymm1, %%ymm5\n\tvpaddd %%ymm5, %%ymm15, %%ymm15\n\t"
      "dec %0\n\tjnz 1b\n\t"
      "vzeroupper\n\t"
      : "+r"(n)
      :
      : "cc", "xmm0", "xmm1", "xmm2", "xmm3", "xmm4", "xmm5", "xmm6", "xmm7", "xmm8", "xmm9",
        "xmm10", "xmm11", "xmm12", "xmm13", "xmm14", "xmm15");
}

/* The same loop with 512-bit vpmaddwd + vpaddd (32 MACs each): AVX-512 BW without VNNI. */
__attribute__((target("avx2,avx512f,avx512bw"), noinline)) static void madd512_loop(long n) {
  __asm__ volatile(
      "vpxord %%zmm6, %%zmm6, %%zmm6\n\tvmovdqa64 %%zmm6, %%zmm7\n\tvmovdqa64 %%zmm6, %%zmm8\n\t"
      "vmovdqa64 %%zmm6, %%zmm9\n\tvmovdqa64 %%zmm6, %%zmm10\n\tvmovdqa64 %%zmm6, %%zmm11\n\t"
      "vmovdqa64 %%zmm6, %%zmm12\n\tvmovdqa64 %%zmm6, %%zmm13\n\tvmovdqa64 %%zmm6, %%zmm14\n\t"
      "vmovdqa64 %%zmm6, %%zmm15\n\t"
      "vpternlogd $0xff, %%zmm0, %%zmm0, %%zmm0\n\tvpsrlw $9, %%zmm0, %%zmm1\n\tvpsrlw $10, "
      "%%zmm0, "
      "%%zmm2\n\t"
      "vpsrlw $11, %%zmm0, %%zmm3\n\tvpsrlw $12, %%zmm0, %%zmm4\n\t"
      "1:\n\t"
      "vpmaddwd %%zmm1, %%zmm4, %%zmm5\n\tvpaddd %%zmm5, %%zmm6, %%zmm6\n\t"
      "vpmaddwd %%zmm2, %%zmm4, %%zmm5\n\tvpaddd %%zmm5, %%zmm7, %%zmm7\n\t"
      "vpmaddwd %%zmm3, %%zmm4, %%zmm5\n\tvpaddd %%zmm5, %%zmm8, %%zmm8\n\t"
      "vpmaddwd %%zmm1, %%zmm3, %%zmm5\n\tvpaddd %%zmm5, %%zmm9, %%zmm9\n\t"
      "vpmaddwd %%zmm2, %%zmm3, %%zmm5\n\tvpaddd %%zmm5, %%zmm10, %%zmm10\n\t"
      "vpmaddwd %%zmm1, %%zmm2, %%zmm5\n\tvpaddd %%zmm5, %%zmm11, %%zmm11\n\t"
      "vpmaddwd %%zmm4, %%zmm1, %%zmm5\n\tvpaddd %%zmm5, %%zmm12, %%zmm12\n\t"
      "vpmaddwd %%zmm4, %%zmm2, %%zmm5\n\tvpaddd %%zmm5, %%zmm13, %%zmm13\n\t"
      "vpmaddwd %%zmm4, %%zmm3, %%zmm5\n\tvpaddd %%zmm5, %%zmm14, %%zmm14\n\t"
      "vpmaddwd %%zmm3, %%zmm1, %%zmm5\n\tvpaddd %%zmm5, %%zmm15, %%zmm15\n\t"
      "dec %0\n\tjnz 1b\n\t"
      "vzeroupper\n\t"
      : "+r"(n)
      :
      : "cc", "xmm0", "xmm1", "xmm2", "xmm3", "xmm4", "xmm5", "xmm6", "xmm7", "xmm8", "xmm9",
        "xmm10", "xmm11", "xmm12", "xmm13", "xmm14", "xmm15");
}

/* The same loop with 256-bit VPDPBUSD (32 MACs each, accumulating in place). */
__attribute__((target("avx2,avx512f,avx512vl,avx512vnni"), noinline)) static void dpbusd_loop(
    long n) {
  __asm__ volatile(
      "vpxor %%ymm6, %%ymm6, %%ymm6\n\tvmovdqa %%ymm6, %%ymm7\n\tvmovdqa %%ymm6, %%ymm8\n\t"
      "vmovdqa %%ymm6, %%ymm9\n\tvmovdqa %%ymm6, %%ymm10\n\tvmovdqa %%ymm6, %%ymm11\n\t"
      "vmovdqa %%ymm6, %%ymm12\n\tvmovdqa %%ymm6, %%ymm13\n\tvmovdqa %%ymm6, %%ymm14\n\t"
      "vmovdqa %%ymm6, %%ymm15\n\t"
      "vpcmpeqw %%ymm0, %%ymm0, %%ymm0\n\tvpsrlw $9, %%ymm0, %%ymm1\n\tvpsrlw $10, %%ymm0, "
      "%%ymm2\n\t"
      "vpsrlw $11, %%ymm0, %%ymm3\n\tvpsrlw $12, %%ymm0, %%ymm4\n\t"
      "1:\n\t"
      "vpdpbusd %%ymm1, %%ymm4, %%ymm6\n\tvpdpbusd %%ymm2, %%ymm4, %%ymm7\n\t"
      "vpdpbusd %%ymm3, %%ymm4, %%ymm8\n\tvpdpbusd %%ymm1, %%ymm3, %%ymm9\n\t"
      "vpdpbusd %%ymm2, %%ymm3, %%ymm10\n\tvpdpbusd %%ymm1, %%ymm2, %%ymm11\n\t"
      "vpdpbusd %%ymm4, %%ymm1, %%ymm12\n\tvpdpbusd %%ymm4, %%ymm2, %%ymm13\n\t"
      "vpdpbusd %%ymm4, %%ymm3, %%ymm14\n\tvpdpbusd %%ymm3, %%ymm1, %%ymm15\n\t"
      "dec %0\n\tjnz 1b\n\t"
      "vzeroupper\n\t"
      : "+r"(n)
      :
      : "cc", "xmm0", "xmm1", "xmm2", "xmm3", "xmm4", "xmm6", "xmm7", "xmm8", "xmm9", "xmm10",
        "xmm11", "xmm12", "xmm13", "xmm14", "xmm15");
}

/* The same with 512-bit VPDPBUSD (64 MACs each). */
__attribute__((target("avx2,avx512f,avx512bw,avx512vl,avx512vnni"), noinline)) static void
dpbusd512_loop(long n) {
  __asm__ volatile(
      "vpxord %%zmm6, %%zmm6, %%zmm6\n\tvmovdqa64 %%zmm6, %%zmm7\n\tvmovdqa64 %%zmm6, %%zmm8\n\t"
      "vmovdqa64 %%zmm6, %%zmm9\n\tvmovdqa64 %%zmm6, %%zmm10\n\tvmovdqa64 %%zmm6, %%zmm11\n\t"
      "vmovdqa64 %%zmm6, %%zmm12\n\tvmovdqa64 %%zmm6, %%zmm13\n\tvmovdqa64 %%zmm6, %%zmm14\n\t"
      "vmovdqa64 %%zmm6, %%zmm15\n\t"
      "vpternlogd $0xff, %%zmm0, %%zmm0, %%zmm0\n\tvpsrlw $9, %%zmm0, %%zmm1\n\tvpsrlw $10, "
      "%%zmm0, "
      "%%zmm2\n\t"
      "vpsrlw $11, %%zmm0, %%zmm3\n\tvpsrlw $12, %%zmm0, %%zmm4\n\t"
      "1:\n\t"
      "vpdpbusd %%zmm1, %%zmm4, %%zmm6\n\tvpdpbusd %%zmm2, %%zmm4, %%zmm7\n\t"
      "vpdpbusd %%zmm3, %%zmm4, %%zmm8\n\tvpdpbusd %%zmm1, %%zmm3, %%zmm9\n\t"
      "vpdpbusd %%zmm2, %%zmm3, %%zmm10\n\tvpdpbusd %%zmm1, %%zmm2, %%zmm11\n\t"
      "vpdpbusd %%zmm4, %%zmm1, %%zmm12\n\tvpdpbusd %%zmm4, %%zmm2, %%zmm13\n\t"
      "vpdpbusd %%zmm4, %%zmm3, %%zmm14\n\tvpdpbusd %%zmm3, %%zmm1, %%zmm15\n\t"
      "dec %0\n\tjnz 1b\n\t"
      "vzeroupper\n\t"
      : "+r"(n)
      :
      : "cc", "xmm0", "xmm1", "xmm2", "xmm3", "xmm4", "xmm6", "xmm7", "xmm8", "xmm9", "xmm10",
        "xmm11", "xmm12", "xmm13", "xmm14", "xmm15");
}

static double best_of(void (*loop)(long), double macs_per_iter) {
  const long n = 20000000;
  double best = 0.0;
  for (int r = 0; r < 7; ++r) {
    const double t0 = now_s();
    loop(n);
    const double t = now_s() - t0;
    const double g = (double)n * macs_per_iter / t * 1e-9;
    if (g > best) {
      best = g;
    }
  }
  return best;
}

double nn_peak_madd_gmacs(void) {
  __builtin_cpu_init();
  if (!__builtin_cpu_supports("avx2")) {
    return 0.0;
  }
  return best_of(madd_loop, PEAK_MADDS * 16.0);
}

double nn_peak_vnni_gmacs(void) {
  __builtin_cpu_init();
  if (!__builtin_cpu_supports("avx512vnni") || !__builtin_cpu_supports("avx512vl")) {
    return 0.0;
  }
  return best_of(dpbusd_loop, PEAK_MADDS * 32.0);
}

double nn_peak_vnni512_gmacs(void) {
  __builtin_cpu_init();
  if (!__builtin_cpu_supports("avx512vnni") || !__builtin_cpu_supports("avx512bw")) {
    return 0.0;
  }
  return best_of(dpbusd512_loop, PEAK_MADDS * 64.0);
}

double nn_peak_madd512_gmacs(void) {
  __builtin_cpu_init();
  if (!__builtin_cpu_supports("avx512f") || !__builtin_cpu_supports("avx512bw")) {
    return 0.0;
  }
  return best_of(madd512_loop, PEAK_MADDS * 32.0);
}
