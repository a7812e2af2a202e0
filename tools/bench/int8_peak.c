// int8 multiply-accumulate peak of one x86-64 core, per instruction set the CPU has:
// AVX2 (VPMADDUBSW + VPMADDWD + VPADDD, 32 MACs per 256-bit step, 8 accumulators), AVX-512
// VNNI (VPDPBUSD zmm, 64 MACs per instruction, 16 accumulators: all 32 zmm registers in use),
// and the AVX2 sequence on 512-bit registers where the CPU has AVX-512 BW. AMX is not measured.
// Prints "<best GMAC/s> <name of the best> avx2=<GMAC/s> [avx512bw=<GMAC/s>]
// [avx512vnni=<GMAC/s>]";
// built and run by tools/bench/compare.py.
#define _POSIX_C_SOURCE 200809L
#include <immintrin.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

__attribute__((target("avx2"))) static int run(long iters, double *gmacs) {
  __m256i a = _mm256_set1_epi8(3), ones = _mm256_set1_epi16(1);
  __m256i w[8], acc[8];
  for (int k = 0; k < 8; ++k) {
    w[k] = _mm256_set1_epi8((char)(k - 4));
    acc[k] = _mm256_setzero_si256();
  }
  double t0 = now_s();
  for (long i = 0; i < iters; ++i) {
#pragma GCC unroll 8
    for (int k = 0; k < 8; ++k) {
      __m256i p = _mm256_maddubs_epi16(a, w[k]);
      acc[k] = _mm256_add_epi32(acc[k], _mm256_madd_epi16(p, ones));
    }
    // Keep the compiler from hoisting the loop-invariant products.
    __asm__ volatile("" : "+x"(a));
  }
  double t = now_s() - t0;
  __m256i s = acc[0];
  for (int k = 1; k < 8; ++k) {
    s = _mm256_add_epi32(s, acc[k]);
  }
  *gmacs = (double)iters * 8.0 * 32.0 / t / 1e9;
  return _mm256_extract_epi32(s, 0);
}

/* The AVX2 loop on 512-bit registers (AVX-512 BW: 64 MACs per step). */
__attribute__((target("avx512f,avx512bw"))) static int run_bw512(long iters, double *gmacs) {
  __m512i a = _mm512_set1_epi8(3), ones = _mm512_set1_epi16(1);
  __m512i w[8], acc[8];
  for (int k = 0; k < 8; ++k) {
    w[k] = _mm512_set1_epi8((char)(k - 4));
    acc[k] = _mm512_setzero_si512();
  }
  double t0 = now_s();
  for (long i = 0; i < iters; ++i) {
#pragma GCC unroll 8
    for (int k = 0; k < 8; ++k) {
      __m512i p = _mm512_maddubs_epi16(a, w[k]);
      acc[k] = _mm512_add_epi32(acc[k], _mm512_madd_epi16(p, ones));
    }
    __asm__ volatile("" : "+v"(a));
  }
  double t = now_s() - t0;
  __m512i s = acc[0];
  for (int k = 1; k < 8; ++k) {
    s = _mm512_add_epi32(s, acc[k]);
  }
  *gmacs = (double)iters * 8.0 * 64.0 / t / 1e9;
  return _mm512_reduce_add_epi32(s);
}

__attribute__((target("avx512f,avx512vnni"))) static int run_vnni512(long iters, double *gmacs) {
  __m512i a = _mm512_set1_epi8(3);
  __m512i w[16], acc[16];
  for (int k = 0; k < 16; ++k) {
    w[k] = _mm512_set1_epi8((char)(k - 4));
    acc[k] = _mm512_setzero_si512();
  }
  double t0 = now_s();
  for (long i = 0; i < iters; ++i) {
    /* Unrolled, so that the accumulators live in registers (16 + 4 weights + 1 of 32). */
#pragma GCC unroll 16
    for (int k = 0; k < 16; ++k) {
      acc[k] = _mm512_dpbusd_epi32(acc[k], a, w[k & 3]);
    }
    __asm__ volatile("" : "+v"(a));
  }
  double t = now_s() - t0;
  __m512i s = acc[0];
  for (int k = 1; k < 16; ++k) {
    s = _mm512_add_epi32(s, acc[k]);
  }
  *gmacs = (double)iters * 16.0 * 64.0 / t / 1e9;
  return _mm512_reduce_add_epi32(s);
}

static double best_of(int (*fn)(long, double *), long iters, int *sink) {
  double best = 0.0, g = 0.0;
  for (int rep = 0; rep < 3; ++rep) {
    *sink += fn(iters, &g);
    best = g > best ? g : best;
  }
  return best;
}

int main(int argc, char **argv) {
  long iters = argc > 1 ? atol(argv[1]) : 200000000L;
  if (!__builtin_cpu_supports("avx2")) {
    fprintf(stderr, "int8_peak: this CPU has no AVX2\n");
    return 1;
  }
  int sink = 0;
  const double avx2 = best_of(run, iters, &sink);
  const int has_bw = __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512f");
  const int has_vnni = has_bw && __builtin_cpu_supports("avx512vnni");
  const double bw = has_bw ? best_of(run_bw512, iters, &sink) : 0.0;
  const double vnni = has_vnni ? best_of(run_vnni512, iters, &sink) : 0.0;
  const char *name = vnni > bw && vnni > avx2 ? "avx512vnni" : bw > avx2 ? "avx512bw" : "avx2";
  const double best = vnni > bw && vnni > avx2 ? vnni : bw > avx2 ? bw : avx2;
  printf("%.3f %s avx2=%.3f", best, name, avx2);
  if (has_bw) {
    printf(" avx512bw=%.3f", bw);
  }
  if (has_vnni) {
    printf(" avx512vnni=%.3f", vnni);
  } else {
    printf(" (no avx512vnni)");
  }
  printf(" %d\n", sink & 1);
  return 0;
}
