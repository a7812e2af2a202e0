// Model loader: the committed tiny SSD loads (with its labels, and without them); every class of
// malformed field, label blobs included, is rejected with its status and a message that names
// it; nothing outside the buffer is read (ASan on host).
#include <string.h>

#include "nn/nn_model.h"
#include "ssd_tiny_data.h"
#include "unit.h"

static _Alignas(16) uint8_t buf[sizeof(ssd_tiny_model) + 64];
static size_t size;
static char msg[256];

static nn_model_header_t *hdr(void) {
  return (nn_model_header_t *)(void *)buf;
}
static nn_model_tensor_t *tensor(uint32_t i) {
  return (nn_model_tensor_t *)(void *)(buf + hdr()->tensor_off) + i;
}
static nn_model_layer_t *layer(uint32_t i) {
  return (nn_model_layer_t *)(void *)(buf + hdr()->layer_off) + i;
}
static nn_model_ssd_t *ssd(void) {
  return (nn_model_ssd_t *)(void *)(buf + hdr()->ssd_off);
}

static void reset(void) {
  memcpy(buf, ssd_tiny_model, sizeof(ssd_tiny_model));
  size = sizeof(ssd_tiny_model);
}

static void fix_crc(void) {
  hdr()->crc32 = nn_model_crc32(0, buf + 16, size - 16u);
}

static int contains(const char *s, const char *sub) {
  size_t n = strlen(sub);
  for (; *s != '\0'; ++s) {
    if (memcmp(s, sub, n) == 0) {
      return 1;
    }
  }
  return n == 0;
}

// Loads the (mutated) buffer and checks the status and that the message names the problem.
static void expect(scout_status_t want, const char *text) {
  nn_model_t m;
  scout_status_t st = nn_model_load(&m, buf, size, msg, sizeof(msg));
  UT_EQ(st, want);
  if (!UT_CHECK(contains(msg, text))) {
    ut_print("    message: ");
    ut_print(msg);
    ut_print("\n    expected: ");
    ut_print(text);
    ut_print("\n");
  }
}

static uint32_t find_op(uint32_t op) {
  for (uint32_t i = 0; i < hdr()->num_layers; ++i) {
    if (layer(i)->op == op) {
      return i;
    }
  }
  return 0xFFFFFFFFu;
}

static void test_loads_the_tiny_model(void) {
  reset();
  nn_model_t m;
  UT_EQ(nn_model_load(&m, buf, size, msg, sizeof(msg)), SCOUT_OK);
  UT_EQ(msg[0], '\0');
  UT_EQ(m.header->num_layers, 104);
  UT_EQ(m.ssd->num_anchors, 84);
  UT_EQ(m.ssd->num_classes, 2);
  const nn_model_tensor_t *in = &m.tensors[m.header->input_tensor];
  UT_EQ(in->dims[1], 48);
  UT_EQ(in->dims[2], 64);
  UT_EQ(in->dims[3], 3);
  // The first convolution: 3x3 stride 2 from 3 to 16 channels (min depth), 24x32 outputs.
  const nn_model_layer_t *cv = &m.layers[find_op(NN_OP_CONV_2D)];
  UT_EQ(nn_model_layer_macs(&m, cv), 24u * 32u * 16u * 27u);
  UT_EQ(nn_model_layer_params(&m, cv), 16u * 27u + 16u);
  UT_CHECK(find_op(NN_OP_PAD) != 0xFFFFFFFFu);
  UT_CHECK(find_op(NN_OP_LOGISTIC) != 0xFFFFFFFFu);
}

static void test_crc32_known_value(void) {
  // CRC-32/IEEE check value of "123456789".
  UT_EQ(nn_model_crc32(0, "123456789", 9), 0xCBF43926u);
  UT_EQ(nn_model_crc32(nn_model_crc32(0, "1234", 4), "56789", 5), 0xCBF43926u);
}

static void test_rejects_bad_buffers(void) {
  reset();
  nn_model_t m;
  UT_EQ(nn_model_load(&m, NULL, size, msg, sizeof(msg)), SCOUT_ERR_ARG);
  UT_EQ(nn_model_load(&m, buf + 2, size - 2, msg, sizeof(msg)), SCOUT_ERR_ARG);
  UT_CHECK(contains(msg, "aligned"));
  size = 100;
  expect(SCOUT_ERR_FORMAT, "too short");
  reset();
  size -= 4;  // truncated file: the size field no longer matches
  expect(SCOUT_ERR_FORMAT, "does not match the buffer size");
  // A tiny message buffer is truncated, never overrun.
  reset();
  hdr()->magic ^= 1u;
  char small[8];
  UT_EQ(nn_model_load(&m, buf, size, small, sizeof(small)), SCOUT_ERR_FORMAT);
  UT_EQ(strlen(small), 7u);
  UT_EQ(nn_model_load(&m, buf, size, NULL, 0), SCOUT_ERR_FORMAT);
}

static void test_rejects_bad_header(void) {
  reset();
  hdr()->magic = 0x12345678u;
  expect(SCOUT_ERR_FORMAT, "bad magic");
  reset();
  hdr()->version = 2;
  expect(SCOUT_ERR_VERSION, "version 2");
  reset();
  hdr()->header_bytes = 60;
  expect(SCOUT_ERR_FORMAT, "header size 60");
  reset();
  buf[size - 1] ^= 0x5Au;  // payload corruption
  expect(SCOUT_ERR_CHECKSUM, "CRC32");
  reset();
  hdr()->reserved[1] = 7;
  fix_crc();
  expect(SCOUT_ERR_FORMAT, "reserved");
  reset();
  hdr()->num_tensors = 0;
  fix_crc();
  expect(SCOUT_ERR_FORMAT, "tensor count 0");
  reset();
  hdr()->num_layers = 600;
  fix_crc();
  expect(SCOUT_ERR_UNSUPPORTED, "layer count 600");
  reset();
  hdr()->tensor_off = (uint32_t)size - 8u;
  fix_crc();
  expect(SCOUT_ERR_FORMAT, "tensor table outside");
  reset();
  hdr()->layer_off += 2u;
  fix_crc();
  expect(SCOUT_ERR_FORMAT, "layer table outside the file or misaligned");
  reset();
  hdr()->data_size = 0xFFFFFFF0u;
  fix_crc();
  expect(SCOUT_ERR_FORMAT, "data area");
  reset();
  hdr()->score_tensor = 5000;
  fix_crc();
  expect(SCOUT_ERR_FORMAT, "tensor id out of range");
}

static uint32_t first_const(void) {
  for (uint32_t i = 0; i < hdr()->num_tensors; ++i) {
    if (tensor(i)->kind == NN_TENSOR_CONSTANT && tensor(i)->dtype == NN_DTYPE_INT8) {
      return i;
    }
  }
  return 0;
}

static void test_rejects_bad_tensors(void) {
  uint32_t a = hdr()->input_tensor;
  reset();
  a = hdr()->input_tensor;
  tensor(a)->dtype = 9;
  fix_crc();
  expect(SCOUT_ERR_FORMAT, "unknown dtype 9");
  reset();
  tensor(a)->rank = 5;
  fix_crc();
  expect(SCOUT_ERR_FORMAT, "rank 5");
  reset();
  tensor(a)->dims[2] = 0;
  fix_crc();
  expect(SCOUT_ERR_FORMAT, "dimension 2 is 0");
  reset();
  tensor(a)->zero_point = 300;
  fix_crc();
  expect(SCOUT_ERR_FORMAT, "zero point 300");
  reset();
  tensor(a)->scale_bits = 0xBF800000u;  // -1.0
  fix_crc();
  expect(SCOUT_ERR_FORMAT, "scale field differs");
  uint32_t w = first_const();
  reset();
  tensor(w)->data_size -= 1u;
  fix_crc();
  expect(SCOUT_ERR_FORMAT, "data size");
  reset();
  tensor(w)->data_off = (uint32_t)size;
  fix_crc();
  expect(SCOUT_ERR_FORMAT, "outside the data area");
  reset();
  tensor(w)->zero_point = 3;
  fix_crc();
  expect(SCOUT_ERR_FORMAT, "symmetric");
  reset();
  tensor(w)->scale_count = 5;
  fix_crc();
  expect(SCOUT_ERR_FORMAT, "scale count 5");
  reset();
  // A NaN scale stored in the data area.
  uint32_t nan = 0x7FC00000u;
  memcpy(buf + tensor(w)->scale_off + 4u, &nan, 4);
  fix_crc();
  expect(SCOUT_ERR_FORMAT, "scale 1 is not a positive finite number");
  reset();
  tensor(a)->data_size = 16;
  fix_crc();
  expect(SCOUT_ERR_FORMAT, "an activation has data bytes");
}

static void test_rejects_bad_layers(void) {
  reset();
  uint32_t cv = find_op(NN_OP_CONV_2D);
  layer(3)->op = 42;
  fix_crc();
  expect(SCOUT_ERR_UNSUPPORTED, "layer 3: unknown op 42");
  reset();
  layer(cv)->output = 9999;
  fix_crc();
  expect(SCOUT_ERR_FORMAT, "output tensor id 9999 out of range");
  reset();
  // Layer 1 reading layer 2's output: used before it is produced.
  uint16_t *index = (uint16_t *)(void *)(buf + hdr()->index_off);
  index[layer(1)->input_index] = layer(2)->output;
  fix_crc();
  expect(SCOUT_ERR_FORMAT, "layer 1 (");
  reset();
  layer(2)->output = layer(1)->output;
  fix_crc();
  expect(SCOUT_ERR_FORMAT, "written twice");
  reset();
  layer(cv)->stride_h = 0;
  fix_crc();
  expect(SCOUT_ERR_FORMAT, "(CONV_2D): stride 0x");
  reset();
  layer(cv)->dilation_w = 2;
  fix_crc();
  expect(SCOUT_ERR_UNSUPPORTED, "dilation");
  reset();
  layer(cv)->kernel_w = 5;
  fix_crc();
  expect(SCOUT_ERR_FORMAT, "weights shape");
  reset();
  layer(cv)->weights = layer(cv)->bias;
  fix_crc();
  expect(SCOUT_ERR_FORMAT, "weights tensor");
  reset();
  uint32_t dw = find_op(NN_OP_DEPTHWISE_CONV_2D);
  layer(dw)->depth_multiplier = 2;
  fix_crc();
  expect(SCOUT_ERR_UNSUPPORTED, "depth multiplier 2");
  reset();
  layer(dw)->pad_top = (int16_t)(layer(dw)->pad_top + 1);
  fix_crc();
  expect(SCOUT_ERR_FORMAT, "explicit pads do not match");
  reset();
  layer(cv)->act_min = 100;
  layer(cv)->act_max = 10;
  fix_crc();
  expect(SCOUT_ERR_FORMAT, "min > max");
  reset();
  layer(cv)->requant_count -= 1u;
  fix_crc();
  expect(SCOUT_ERR_FORMAT, "requant count");
  reset();
  int32_t bad = 12345;
  memcpy(buf + layer(cv)->requant_off + 4u, &bad, 4);
  fix_crc();
  expect(SCOUT_ERR_FORMAT, "requant entry 1 (multiplier 12345");
  reset();
  layer(cv)->reserved[2] = 1;
  fix_crc();
  expect(SCOUT_ERR_FORMAT, "reserved fields");
}

static void test_rejects_bad_op_params(void) {
  reset();
  uint32_t add = find_op(NN_OP_ADD);
  layer(add)->param0 = 31;
  fix_crc();
  expect(SCOUT_ERR_FORMAT, "left shift 31");
  reset();
  layer(add)->num_inputs = 1;
  fix_crc();
  expect(SCOUT_ERR_FORMAT, "needs 2 inputs");
  reset();
  uint32_t cat = find_op(NN_OP_CONCATENATION);
  layer(cat)->param0 = 2;
  fix_crc();
  expect(SCOUT_ERR_FORMAT, "differs from the output in dimension 1");
  reset();
  layer(cat)->param0 = 7;
  fix_crc();
  expect(SCOUT_ERR_FORMAT, "axis 7");
  reset();
  uint32_t lg = find_op(NN_OP_LOGISTIC);
  layer(lg)->param0 = (int32_t)size;
  fix_crc();
  expect(SCOUT_ERR_FORMAT, "table offset");
  reset();
  uint32_t pad = find_op(NN_OP_PAD);
  layer(pad)->pad_bottom = (int16_t)(layer(pad)->pad_bottom + 1);
  fix_crc();
  expect(SCOUT_ERR_FORMAT, "input shape plus the pads");
  reset();
  uint32_t rs = find_op(NN_OP_RESHAPE);
  tensor(layer(rs)->output)->zero_point += 1;
  fix_crc();
  expect(SCOUT_ERR_FORMAT, "quantization changes");
  reset();
  layer(rs)->kernel_h = 3;
  fix_crc();
  expect(SCOUT_ERR_FORMAT, "convolution fields set");
}

static void test_rejects_bad_ssd_config(void) {
  reset();
  ssd()->num_classes = 40;
  fix_crc();
  expect(SCOUT_ERR_UNSUPPORTED, "40 classes");
  reset();
  ssd()->num_classes = 3;
  fix_crc();
  expect(SCOUT_ERR_FORMAT, "score tensor is not");
  reset();
  ssd()->iou_threshold_q16 = 0;
  fix_crc();
  expect(SCOUT_ERR_FORMAT, "IoU threshold");
  reset();
  ssd()->max_detections = 0;
  fix_crc();
  expect(SCOUT_ERR_FORMAT, "max detections 0");
  reset();
  ssd()->grid_w[0] = (uint8_t)(ssd()->grid_w[0] + 1);
  fix_crc();
  expect(SCOUT_ERR_FORMAT, "the anchor generator gives");
  reset();
  ssd()->scale_q16[2] = -5;
  fix_crc();
  expect(SCOUT_ERR_FORMAT, "box coder scales");
  reset();
  ssd()->image_w = 65;
  fix_crc();
  expect(SCOUT_ERR_FORMAT, "image size differs");
  reset();
  ssd()->anchors_off = 3;
  fix_crc();
  expect(SCOUT_ERR_FORMAT, "anchors outside");
}

// (strlen + memcmp: the RV32 bare-metal libc has no strcmp.)
static int streq(const char *a, const char *b) {
  if (strlen(a) == strlen(b) && memcmp(a, b, strlen(a)) == 0) {
    return 1;
  }
  ut_print("    got \"");
  ut_print(a);
  ut_print("\", expected \"");
  ut_print(b);
  ut_print("\"\n");
  return 0;
}

static void test_labels(void) {
  reset();
  nn_model_t m;
  UT_EQ(nn_model_load(&m, buf, size, msg, sizeof(msg)), SCOUT_OK);
  UT_CHECK(m.labels != NULL);
  UT_CHECK(streq(nn_model_label(&m, 0), "bottle"));
  UT_CHECK(streq(nn_model_label(&m, 1), "tin_can"));
  UT_CHECK(streq(nn_model_label(&m, 2), "?"));
  UT_CHECK(streq(nn_model_label(&m, -1), "?"));
  // Without a label blob (every file written before labels existed): class_1, class_2.
  ssd()->labels_off = 0;
  ssd()->labels_size = 0;
  fix_crc();
  UT_EQ(nn_model_load(&m, buf, size, msg, sizeof(msg)), SCOUT_OK);
  UT_CHECK(m.labels == NULL);
  UT_CHECK(streq(nn_model_label(&m, 0), "class_1"));
  UT_CHECK(streq(nn_model_label(&m, 1), "class_2"));
  UT_CHECK(streq(nn_model_label(&m, 2), "?"));
  // A failed load leaves a model without an SSD config: still a name, never NULL.
  hdr()->magic = 0;
  UT_EQ(nn_model_load(&m, buf, size, msg, sizeof(msg)), SCOUT_ERR_FORMAT);
  UT_CHECK(streq(nn_model_label(&m, 0), "?"));
  UT_CHECK(streq(nn_model_label(NULL, 0), "?"));
}

// The tiny model with its label blob replaced by the `n` bytes at `blob` (the file grows or
// shrinks: the blob ends the data area).
static void set_label_blob(const char *blob, uint32_t n) {
  reset();
  uint32_t off = ssd()->labels_off;
  uint32_t end = (off + n + 3u) & ~3u;
  memcpy(buf + off, blob, n);
  memset(buf + off + n, 0, end - (off + n));
  size = end;
  hdr()->total_size = end;
  hdr()->data_size = end - hdr()->data_off;
  ssd()->labels_size = n;
  fix_crc();
}

#define LABELS(lit) set_label_blob(lit, (uint32_t)sizeof(lit) - 1u)

static void test_accepts_label_limits(void) {
  // 31 bytes with spaces and punctuation; then a one-byte name.
  LABELS("a tin can, 31 bytes: ~!\"#$%&'()\0x\0");
  nn_model_t m;
  UT_EQ(nn_model_load(&m, buf, size, msg, sizeof(msg)), SCOUT_OK);
  UT_EQ(strlen(nn_model_label(&m, 0)), 31u);
  UT_CHECK(streq(nn_model_label(&m, 1), "x"));
}

static void test_rejects_bad_labels(void) {
  reset();
  ssd()->labels_off = (uint32_t)size;
  fix_crc();
  expect(SCOUT_ERR_FORMAT, "ssd: labels (15 bytes at 450096) outside the data area");
  reset();
  ssd()->labels_off = hdr()->data_off - 4u;  // in the SSD record, before the data area
  fix_crc();
  expect(SCOUT_ERR_FORMAT, "outside the data area");
  reset();
  ssd()->labels_size = 0;
  fix_crc();
  expect(SCOUT_ERR_FORMAT, "ssd: label offset and size must both be 0 or both be set");
  reset();
  ssd()->labels_off = hdr()->data_off;
  ssd()->labels_size = 600;
  fix_crc();
  expect(SCOUT_ERR_FORMAT, "ssd: label blob of 600 bytes (at most 512)");
  reset();
  ssd()->reserved = 1;
  fix_crc();
  expect(SCOUT_ERR_FORMAT, "ssd: reserved fields not zero");
  LABELS("bottle\0tin_can");  // missing NUL
  expect(SCOUT_ERR_FORMAT, "ssd: label 1 is not NUL-terminated");
  LABELS("bottle\0");  // one name for two classes
  expect(SCOUT_ERR_FORMAT, "ssd: 1 labels for 2 classes");
  LABELS("bottle\0tin\0can\0");
  expect(SCOUT_ERR_FORMAT, "ssd: 3 labels for 2 classes");
  LABELS("bottle\0tin_can\0\0");  // a NUL after the last name
  expect(SCOUT_ERR_FORMAT, "ssd: label 2 is empty");
  LABELS("\0tin_can\0");
  expect(SCOUT_ERR_FORMAT, "ssd: label 0 is empty");
  LABELS("bottle\0tin\tcan\0");
  expect(SCOUT_ERR_FORMAT, "ssd: label 1 has the non-printable byte 9 (printable ASCII only)");
  LABELS("bott\xc3\xa9\0tin_can\0");  // UTF-8 is not accepted
  expect(SCOUT_ERR_FORMAT, "ssd: label 0 has the non-printable byte 195");
  LABELS("bottle\0abcdefghijklmnopqrstuvwxyz012345\0");  // 32 bytes
  expect(SCOUT_ERR_FORMAT, "ssd: label 1 is longer than 31 bytes");
}

int main(void) {
  static const ut_case_t cases[] = {
      UT_CASE(test_loads_the_tiny_model),
      UT_CASE(test_crc32_known_value),
      UT_CASE(test_rejects_bad_buffers),
      UT_CASE(test_rejects_bad_header),
      UT_CASE(test_rejects_bad_tensors),
      UT_CASE(test_rejects_bad_layers),
      UT_CASE(test_rejects_bad_op_params),
      UT_CASE(test_rejects_bad_ssd_config),
      UT_CASE(test_labels),
      UT_CASE(test_accepts_label_limits),
      UT_CASE(test_rejects_bad_labels),
  };
  return ut_run("nn_model", cases, UT_COUNT(cases));
}
