/* The 512-bit GEMM of nn_x86_conv_avx512.c for AVX-512 BW CPUs without VNNI: int16 pairs with
 * vpmaddwd + vpaddd (its own packed layout, "X86Y"; same bytes out). */
#define NN_Z_INT16 1
#include "nn_x86_conv_avx512.c"
