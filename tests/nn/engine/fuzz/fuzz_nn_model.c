// libFuzzer target of the model loader (preset `fuzz`). Each input is loaded twice: as it is
// (exercises the header and CRC checks) and with its CRC field recomputed (reaches the tensor,
// layer and SSD checks). A model that loads is also planned, so the planner sees valid
// odd models too. Seeds: corpus/synthetic_ops.bin (models/synthetic_ops.bin, no labels) and
// corpus/synthetic_labels.bin, the same with the label blob bottle, tin_can, written by
// scoutmodel.with_labels(open("models/synthetic_ops.bin", "rb").read(), ["bottle", "tin_can"]).
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "nn/nn_model.h"
#include "nn/nn_plan.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static nn_plan_t plan;

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  // Exact-size heap copy so that ASan sees any read past the end.
  uint8_t *buf = (uint8_t *)malloc(size ? size : 1);
  if (buf == NULL) {
    return 0;
  }
  memcpy(buf, data, size);
  char msg[128];
  nn_model_t m;
  (void)nn_model_load(&m, buf, size, msg, sizeof(msg));
  if (size >= 16) {
    uint32_t crc = nn_model_crc32(0, buf + 16, size - 16);
    memcpy(buf + 12, &crc, 4);
    if (nn_model_load(&m, buf, size, msg, sizeof(msg)) == SCOUT_OK) {
      (void)nn_plan_make(&plan, &m, 0, 0, msg, sizeof(msg));
    }
  }
  free(buf);
  return 0;
}
