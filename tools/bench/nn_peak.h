/* Sustained int8 multiply-accumulate peak of this CPU's AVX2 integer units. */
#ifndef NN_PEAK_H
#define NN_PEAK_H

/* GMAC/s of one thread running independent vpmaddwd + vpaddd chains (16 MACs per vpmaddwd),
 * best of several runs; 0 when the CPU has no AVX2. */
double nn_peak_madd_gmacs(void);

/* The same with 512-bit vpmaddwd + vpaddd (32 MACs each), the exact int16 path of AVX-512 BW;
 * 0 without AVX-512 BW. */
double nn_peak_madd512_gmacs(void);

/* GMAC/s of one thread running independent 256-bit vpdpbusd chains (32 MACs each), the int8
 * peak of CPUs with AVX-512 VNNI; 0 when the CPU lacks it. */
double nn_peak_vnni_gmacs(void);

/* The same with 512-bit vpdpbusd (64 MACs each); 0 without AVX-512 BW/VNNI. */
double nn_peak_vnni512_gmacs(void);

#endif
