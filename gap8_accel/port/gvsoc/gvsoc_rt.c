// Console, exit and performance counters of the bare-metal GVSOC images (addresses and CSRs in
// gvsoc_regs.h).
#include "gvsoc_rt.h"

#include "gvsoc_regs.h"

#define CSR_READ(csr, v) __asm__ volatile("csrr %0, %1" : "=r"(v) : "i"(csr))
#define CSR_WRITE(csr, v) __asm__ volatile("csrw %0, %1" ::"i"(csr), "r"(v))

static volatile uint32_t *reg32(uint32_t addr) {
  return (volatile uint32_t *)(uintptr_t)addr;
}

uint32_t gvsoc_cluster_id(void) {
  uint32_t h;
  CSR_READ(0xF14, h);
  return (h >> 5) & 0x3Fu;
}

uint32_t gvsoc_core_id(void) {
  uint32_t h;
  CSR_READ(0xF14, h);
  return h & 0x1Fu;
}

void gvsoc_write(const char *s, size_t n) {
  uint32_t addr = GVSOC_STDOUT_BASE + (gvsoc_cluster_id() << 7) + (gvsoc_core_id() << 3);
  for (size_t i = 0; i < n; ++i) {
    *reg32(addr) = (uint8_t)s[i];
  }
}

void gvsoc_puts(const char *s) {
  size_t n = 0;
  while (s[n] != '\0') {
    ++n;
  }
  gvsoc_write(s, n);
}

void gvsoc_put_u64(uint64_t v) {
  char buf[21];
  size_t i = sizeof(buf);
  do {
    buf[--i] = (char)('0' + (int)(v % 10u));
    v /= 10u;
  } while (v != 0 && i > 0);
  gvsoc_write(&buf[i], sizeof(buf) - i);
}

void gvsoc_put_hex(const uint8_t *p, size_t n) {
  static const char digits[] = "0123456789abcdef";
  char buf[64];
  size_t k = 0;
  for (size_t i = 0; i < n; ++i) {
    buf[k++] = digits[p[i] >> 4];
    buf[k++] = digits[p[i] & 15u];
    if (k == sizeof(buf)) {
      gvsoc_write(buf, k);
      k = 0;
    }
  }
  gvsoc_write(buf, k);
}

void gvsoc_exit(int code) {
  *reg32(GVSOC_CORE_STATUS) = GVSOC_CORE_STATUS_EOC | ((uint32_t)code & 0x7FFFFFFFu);
  for (;;) {
  }
}

void gvsoc_trap(uint32_t mcause, uint32_t mepc) {
  gvsoc_puts("gvsoc: trap mcause=");
  gvsoc_put_u64(mcause);
  gvsoc_puts(" mepc=");
  gvsoc_put_u64(mepc);
  gvsoc_puts("\n");
  gvsoc_exit(3);
}

void gvsoc_perf_start(void) {
  uint32_t zero = 0,
           events = GVSOC_PCER_CYCLES | GVSOC_PCER_INSNS | GVSOC_PCER_LD_STALL | GVSOC_PCER_IMISS;
  uint32_t on = GVSOC_PCMR_ENABLE;
  CSR_WRITE(GVSOC_CSR_PCMR, zero);
  CSR_WRITE(GVSOC_CSR_PCCR_ALL, zero);
  CSR_WRITE(GVSOC_CSR_PCER, events);
  CSR_WRITE(GVSOC_CSR_PCMR, on);
}

void gvsoc_perf_read(gvsoc_perf_t *p) {
  CSR_READ(GVSOC_CSR_PCCR_CYCLES, p->cycles);
  CSR_READ(GVSOC_CSR_PCCR_INSNS, p->insns);
  CSR_READ(GVSOC_CSR_PCCR_LD_STALL, p->ld_stalls);
  CSR_READ(GVSOC_CSR_PCCR_IMISS, p->imisses);
}
