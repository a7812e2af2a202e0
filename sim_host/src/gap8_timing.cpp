#include "sim/gap8_timing.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace sim {

Gap8Table2Row gap8_table2_row(int model_id) {
  // Lamberti et al., DATE 2023, Table II (REFERENCE section 1): GAP8 cluster at 160 MHz.
  static const Gap8Table2Row rows[] = {{534e6, 5.3, 1.6}, {358e6, 5.9, 2.3}, {193e6, 5.3, 4.3}};
  if (model_id < 0 || model_id > 2)
    throw std::out_of_range("GAP8 timing: model id " + std::to_string(model_id) +
                            " is not 0 (SSD 1.0), 1 (0.75) or 2 (0.5)");
  return rows[model_id];
}

Gap8TimingParams gap8_timing_table2(int model_id) {
  const Gap8Table2Row row = gap8_table2_row(model_id);
  Gap8TimingParams p;
  p.macs = row.macs;
  p.mac_per_cycle = row.mac_per_cycle;
  p.overhead_s = 0.0;
  const Gap8Timing bare(p);
  p.overhead_s = 1.0 / row.fps - bare.period_s();
  return p;
}

Gap8Timing::Gap8Timing(const Gap8TimingParams &p) : p_(p) {
  if (!(p_.cluster_hz > 0) || !(p_.mac_per_cycle > 0) || !(p_.macs >= 0) ||
      !(p_.pixel_clock_hz > 0) || !(p_.spi_hz > 0) || !(p_.uart_baud > 0) ||
      !(p_.readout_rows >= 0) || !(p_.line_len_pck >= 0) || p_.frame_bytes < 0)
    throw std::invalid_argument("GAP8 timing: clocks, rates and sizes must be positive");
  if (!(period_s() > 0))
    throw std::invalid_argument("GAP8 timing: the frame period must be positive (overhead_s " +
                                std::to_string(p_.overhead_s) + " s)");
}

double Gap8Timing::inference_s() const {
  return p_.macs / (p_.mac_per_cycle * p_.cluster_hz);
}

double Gap8Timing::capture_s() const {
  return p_.readout_rows * p_.line_len_pck / p_.pixel_clock_hz;
}

double Gap8Timing::spi_s(int bytes) const {
  return bytes * 8.0 / p_.spi_hz;
}

double Gap8Timing::uart_s(int bytes) const {
  return bytes * 10.0 / p_.uart_baud;
}

double Gap8Timing::period_s() const {
  return capture_s() + inference_s() + p_.overhead_s + spi_s(p_.frame_bytes);
}

double Gap8Timing::latency_s(int bytes) const {
  return inference_s() + p_.overhead_s + spi_s(bytes) + uart_s(bytes);
}

double Gap8Timing::frame_time_s(int64_t k) const {
  return p_.start_s + capture_s() + static_cast<double>(k) * period_s();
}

// A tolerance of a nanosecond keeps a time computed as frame_time_s(k) on frame k.
double Gap8Timing::next_frame_time(double t_s) const {
  const double x = (t_s - frame_time_s(0)) / period_s();
  const double k = std::ceil(x - 1e-9 / period_s());
  return frame_time_s(k > 0 ? static_cast<int64_t>(k) : 0);
}

int64_t Gap8Timing::frames_in(double duration_s) const {
  const double x = (duration_s - frame_time_s(0)) / period_s();
  if (x < -1e-9)
    return 0;
  return static_cast<int64_t>(std::floor(x + 1e-9 / period_s())) + 1;
}

}  // namespace sim
