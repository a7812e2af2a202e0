/* The 512-bit depthwise kernel of nn_x86_depthwise.c for AVX-512 BW CPUs without VNNI: the
 * pair products with vpmaddwd + vpaddd instead of vpdpwssd (same packed weights, same bytes). */
#define NN_DW_AVX512 1
#define NN_DW_NO_VNNI 1
#include "nn_x86_depthwise.c"
