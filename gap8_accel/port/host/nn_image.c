#define _POSIX_C_SOURCE 200809L
#include "nn_image.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "nn/nn_frame.h"

static int ends_with(const char *s, const char *suffix) {
  size_t a = strlen(s), b = strlen(suffix);
  if (a < b) {
    return 0;
  }
  for (size_t i = 0; i < b; ++i) {
    char c = s[a - b + i];
    if (c >= 'A' && c <= 'Z') {
      c = (char)(c - 'A' + 'a');
    }
    if (c != suffix[i]) {
      return 0;
    }
  }
  return 1;
}

static uint8_t *slurp(const char *path, size_t *n, char *msg, size_t ms) {
  FILE *f = fopen(path, "rb");
  if (f == NULL) {
    snprintf(msg, ms, "cannot open: %s", strerror(errno));
    return NULL;
  }
  fseek(f, 0, SEEK_END);
  long len = ftell(f);
  fseek(f, 0, SEEK_SET);
  uint8_t *b = len >= 0 ? malloc((size_t)len + 1u) : NULL;
  if (b == NULL || fread(b, 1, (size_t)len, f) != (size_t)len) {
    free(b);
    fclose(f);
    snprintf(msg, ms, "read error");
    return NULL;
  }
  fclose(f);
  b[len] = 0;
  *n = (size_t)len;
  return b;
}

// A parsed .npy file: header at b + ho (hl bytes), data after it.
typedef struct npy {
  const uint8_t *b;
  size_t n, ho, hl;
  char head[65537];
  long dims[8];
  int nd;
  const char *lp;  // the shape's '(' in head
} npy_t;

// Magic, version and header length (v1: 2 bytes at 8, v2/v3: 4 bytes at 8).
static int npy_locate_header(npy_t *x, char *msg, size_t ms) {
  const uint8_t *b = x->b;
  if (x->n < 10 || memcmp(b, "\x93NUMPY", 6) != 0) {
    snprintf(msg, ms, "not a .npy file");
    return -1;
  }
  if (b[6] == 1) {
    x->hl = (size_t)b[8] | ((size_t)b[9] << 8);
    x->ho = 10;
  } else if (x->n >= 12) {
    x->hl = (size_t)b[8] | ((size_t)b[9] << 8) | ((size_t)b[10] << 16) | ((size_t)b[11] << 24);
    x->ho = 12;
  } else {
    snprintf(msg, ms, "truncated .npy header");
    return -1;
  }
  if (x->ho + x->hl > x->n || x->hl > 65536) {
    snprintf(msg, ms, "truncated .npy header");
    return -1;
  }
  memcpy(x->head, b + x->ho, x->hl);
  x->head[x->hl] = 0;
  return 0;
}

// int8, C order.
static int npy_check_descr(const npy_t *x, char *msg, size_t ms) {
  const char *head = x->head;
  if (strstr(head, "'|i1'") == NULL && strstr(head, "'<i1'") == NULL &&
      strstr(head, "'i1'") == NULL) {
    snprintf(msg, ms, ".npy dtype must be int8 (the model's quantized input), header: %s", head);
    return -1;
  }
  if (strstr(head, "'fortran_order': True") != NULL) {
    snprintf(msg, ms, ".npy must be C-ordered");
    return -1;
  }
  return 0;
}

// 'shape': (d0, d1, ...): up to 8 dims.
static int npy_parse_shape(npy_t *x, char *msg, size_t ms) {
  const char *sp = strstr(x->head, "'shape':");
  x->lp = sp ? strchr(sp, '(') : NULL;
  if (x->lp == NULL) {
    snprintf(msg, ms, ".npy header without a shape");
    return -1;
  }
  const char *q = x->lp + 1;
  while (*q && *q != ')' && x->nd < 8) {
    while (*q == ' ' || *q == ',') {
      ++q;
    }
    if (*q == ')') {
      break;
    }
    char *end = NULL;
    long v = strtol(q, &end, 10);
    if (end == q) {
      snprintf(msg, ms, "bad .npy shape");
      return -1;
    }
    x->dims[x->nd++] = v;
    q = end;
  }
  return 0;
}

// The input shape or the shape without the leading batch of 1, and exactly its bytes.
static int npy_check_shape(const npy_t *x, const nn_model_tensor_t *in, char *msg, size_t ms) {
  int off = (x->nd == (int)in->rank - 1 && in->dims[0] == 1) ? 1 : 0;
  int ok = x->nd + off == (int)in->rank;
  for (int d = 0; ok && d < x->nd; ++d) {
    ok = x->dims[d] == in->dims[d + off];
  }
  if (!ok) {
    char want[64];
    snprintf(want, sizeof want, "%d, %d, %d, %d", in->dims[0], in->dims[1], in->dims[2],
             in->dims[3]);
    const char *rp = strchr(x->lp, ')');
    int len = rp ? (int)(rp - x->lp) + 1 : (int)strlen(x->lp);
    snprintf(msg, ms, ".npy shape %.*s is not the model's input shape (%s)", len, x->lp, want);
    return -1;
  }
  size_t need = nn_model_tensor_bytes(in);
  if (x->n - x->ho - x->hl != need) {
    snprintf(msg, ms, ".npy holds %zu data bytes, the input needs %zu", x->n - x->ho - x->hl, need);
    return -1;
  }
  return 0;
}

// .npy v1/v2/v3 header: {'descr': '|i1', 'fortran_order': False, 'shape': (1, 240, 320, 3), }
static int load_npy(const char *path, const nn_model_tensor_t *in, int8_t *dst, char *msg,
                    size_t ms) {
  npy_t x;
  memset(&x, 0, sizeof x);
  uint8_t *b = slurp(path, &x.n, msg, ms);
  if (b == NULL) {
    return -1;
  }
  x.b = b;
  int rc = npy_locate_header(&x, msg, ms) != 0 || npy_check_descr(&x, msg, ms) != 0 ||
                   npy_parse_shape(&x, msg, ms) != 0 || npy_check_shape(&x, in, msg, ms) != 0
               ? -1
               : 0;
  if (rc == 0) {
    memcpy(dst, b + x.ho + x.hl, nn_model_tensor_bytes(in));
  }
  free(b);
  return rc;
}

// Blanks and '#' comments up to the next header field.
static size_t pgm_skip_blanks(const uint8_t *b, size_t n, size_t i) {
  for (;;) {
    while (i < n && (b[i] == ' ' || b[i] == '\t' || b[i] == '\n' || b[i] == '\r')) {
      ++i;
    }
    if (i < n && b[i] == '#') {
      while (i < n && b[i] != '\n') {
        ++i;
      }
      continue;
    }
    return i;
  }
}

// Width, height, maxval after "P5"; *pos: the byte after maxval. -1: malformed.
static int pgm_parse_header(const uint8_t *b, size_t n, long v[3], size_t *pos) {
  size_t i = 2;
  for (int k = 0; k < 3; ++k) {
    i = pgm_skip_blanks(b, n, i);
    if (i >= n || b[i] < '0' || b[i] > '9') {
      return -1;
    }
    v[k] = 0;
    while (i < n && b[i] >= '0' && b[i] <= '9' && v[k] < 100000) {
      v[k] = v[k] * 10 + (b[i++] - '0');
    }
  }
  *pos = i;
  return 0;
}

// "P5", the three numbers, 8 bits and a sane size; *pos: the byte after maxval.
static int pgm_parse(const uint8_t *b, size_t n, long v[3], size_t *pos, char *msg, size_t ms) {
  if (n < 2 || b[0] != 'P' || b[1] != '5') {
    snprintf(msg, ms, "not a binary PGM (P5) file");
    return -1;
  }
  if (pgm_parse_header(b, n, v, pos) != 0) {
    snprintf(msg, ms, "malformed PGM header");
    return -1;
  }
  if (v[0] < 1 || v[1] < 1 || v[0] > 65535 || v[1] > 65535 || v[2] != 255) {
    snprintf(msg, ms, "PGM must be 8-bit (maxval 255) with a sane size");
    return -1;
  }
  return 0;
}

// A malloc'd copy of the w x h pixels after the single whitespace that ends the header.
static uint8_t *pgm_pixels(const uint8_t *b, size_t n, const long v[3], size_t i, char *msg,
                           size_t ms) {
  ++i;
  size_t need = (size_t)v[0] * (size_t)v[1];
  if (i > n || n - i < need) {
    snprintf(msg, ms, "PGM pixel data truncated");
    return NULL;
  }
  uint8_t *px = malloc(need);
  if (px != NULL) {
    memcpy(px, b + i, need);
  }
  return px;
}

static uint8_t *read_pgm(const char *path, int32_t *w, int32_t *h, char *msg, size_t ms) {
  size_t n = 0;
  uint8_t *b = slurp(path, &n, msg, ms);
  if (b == NULL) {
    return NULL;
  }
  long v[3];
  size_t i = 0;
  uint8_t *px = NULL;
  if (pgm_parse(b, n, v, &i, msg, ms) == 0) {
    px = pgm_pixels(b, n, v, i, msg, ms);
    *w = (int32_t)v[0];
    *h = (int32_t)v[1];
  }
  free(b);
  return px;
}

int nn_image_load_input(const char *path, const nn_model_tensor_t *in, int8_t *dst, char *msg,
                        size_t ms) {
  if (ends_with(path, ".npy")) {
    return load_npy(path, in, dst, msg, ms);
  }
  int32_t w = 0, h = 0;
  uint8_t *px = NULL;
  if (ends_with(path, ".pgm")) {
    px = read_pgm(path, &w, &h, msg, ms);
  } else if (ends_with(path, ".png")) {
    px = nn_image_read_png(path, &w, &h, msg, ms);
  } else {
    snprintf(msg, ms, "unknown input format (expected .pgm, .png or .npy)");
    return -1;
  }
  if (px == NULL) {
    return -1;
  }
  if (in->rank != 4 || w != in->dims[2] || h != in->dims[1]) {
    snprintf(msg, ms, "frame is %dx%d (w x h), the model needs %dx%d", w, h, in->dims[2],
             in->dims[1]);
    free(px);
    return -1;
  }
  // The conversion the GAP8 application does (nn_frame.h), so both see the same input bytes.
  int8_t lut[256];
  if (nn_frame_lut(in, lut) != SCOUT_OK) {
    snprintf(msg, ms, "the model's input is not int8 with a positive float32 scale");
    free(px);
    return -1;
  }
  nn_frame_to_input(px, (size_t)w * (size_t)h, lut, in->dims[3], dst);
  free(px);
  return 0;
}

int nn_image_write_npy(const char *path, const int8_t *data, const int32_t *dims, uint32_t rank) {
  char shape[128] = "";
  size_t n = 1;
  for (uint32_t d = 0; d < rank; ++d) {
    char t[24];
    snprintf(t, sizeof t, rank == 1 ? "%d," : (d ? ", %d" : "%d"), dims[d]);
    strncat(shape, t, sizeof shape - strlen(shape) - 1);
    n *= (size_t)dims[d];
  }
  char head[256];
  int len = snprintf(head, sizeof head, "{'descr': '|i1', 'fortran_order': False, 'shape': (%s), }",
                     shape);
  // Pad with spaces so that magic + header ends on a 64-byte boundary, newline last.
  int total = 10 + len + 1;
  int pad = (64 - total % 64) % 64;
  FILE *f = fopen(path, "wb");
  if (f == NULL) {
    fprintf(stderr, "scout-nn: %s: %s\n", path, strerror(errno));
    return -1;
  }
  unsigned hl = (unsigned)(len + pad + 1);
  unsigned char pre[10] = {
      0x93, 'N', 'U', 'M', 'P', 'Y', 1, 0, (unsigned char)(hl & 0xFF), (unsigned char)(hl >> 8)};
  fwrite(pre, 1, 10, f);
  fwrite(head, 1, (size_t)len, f);
  for (int i = 0; i < pad; ++i) {
    fputc(' ', f);
  }
  fputc('\n', f);
  size_t wr = fwrite(data, 1, n, f);
  if (fclose(f) != 0 || wr != n) {
    fprintf(stderr, "scout-nn: %s: write error\n", path);
    return -1;
  }
  return 0;
}
