/// @file gap8_timing.hpp
/// When the simulated GAP8 takes its frames and when its detections reach the STM32. The GAP8
/// loop is sequential, as in the release: capture a frame (camera readout), run the detector on
/// the cluster, hand the link bytes to the ESP32 over SPI, take the next frame. So frame k's
/// capture ends at
///
///   c_k = start_s + capture_s + k * period_s,
///   period_s = capture_s + inference_s + overhead_s + spi_s(frame_bytes),
///   inference_s = macs / (mac_per_cycle * cluster_hz),
///
/// and its bytes are at the STM32 at c_k + latency_s(bytes) (inference, overhead, SPI to the
/// ESP32, then UART to the STM32). Defaults (gap8_timing_table2) are the paper's Table II
/// (REFERENCE section 1) with overhead_s calibrated so that period_s = 1 / FPS of Table II, so
/// a 180 s mission sees the drone's number of frames; docs/detector.md, "GAP8 application",
/// lists every term with its source.
#pragma once

#include <cstdint>

namespace sim {

struct Gap8TimingParams {
  double cluster_hz = 160e6;   ///< GAP8 cluster clock (Table II: 160 MHz at 1.2 V)
  double macs = 534e6;         ///< MACs per inference (Table II; `scout-nn info` for a model)
  double mac_per_cycle = 5.3;  ///< cluster throughput on the detector (Table II)
  /// The rest of the frame loop, s: FC-side work (frame conversion, post-processing, L3
  /// streaming stalls) that Table II's MAC/cycle leaves out. Signed: gap8_timing_table2 sets it
  /// to 1 / FPS minus the modelled terms: +40.2 ms for width 0.75, but -20.1 ms for 1.0 and
  /// -10.4 ms for 0.5, whose MACs at Table II's MAC/cycle plus a capture already exceed the
  /// table's period (docs/detector.md, "GAP8 application").
  double overhead_s = 0.0;
  double readout_rows = 244;    ///< HM01B0 rows read per frame (QVGA 324x244)
  double line_len_pck = 376;    ///< pixel clocks per row (LINE_LEN_PCK 0x178, GAP SDK himax.c)
  double pixel_clock_hz = 6e6;  ///< HM01B0 pixel clock, *unconfirmed*: 15.3 ms readout
  double spi_hz = 10e6;         ///< GAP8 -> ESP32 SPI (aideck-gap8-examples lib/cpx com.c)
  double uart_baud = 576000;    ///< ESP32 -> STM32 UART (REFERENCE section 4), 10 bits a byte
  int frame_bytes = 128;        ///< link bytes per frame assumed by period_s (detections 95 +
                                ///< a heartbeat 25, rounded up)
  double start_s = 0.0;         ///< the GAP8 starts its first capture here
};

/// Table II figures of SSD-MobileNetV2 width 1.0 / 0.75 / 0.5 (model id 0 / 1 / 2).
struct Gap8Table2Row {
  double macs;           ///< 534 / 358 / 193 M
  double mac_per_cycle;  ///< 5.3 / 5.9 / 5.3
  double fps;            ///< 1.6 / 2.3 / 4.3
};
/// Row of model id 0..2; throws std::out_of_range otherwise.
Gap8Table2Row gap8_table2_row(int model_id);

/// Defaults of model id 0..2: Table II's MACs and MAC/cycle, overhead_s calibrated so that
/// period_s() = 1 / FPS of Table II. Throws std::out_of_range for another id.
Gap8TimingParams gap8_timing_table2(int model_id);

class Gap8Timing {
 public:
  /// Throws std::invalid_argument for a non-positive clock, MAC rate, baud rate or a period
  /// that is not positive.
  explicit Gap8Timing(const Gap8TimingParams &p = gap8_timing_table2(0));
  const Gap8TimingParams &params() const { return p_; }

  double inference_s() const;      ///< macs / (mac_per_cycle * cluster_hz)
  double capture_s() const;        ///< readout_rows * line_len_pck / pixel_clock_hz
  double spi_s(int bytes) const;   ///< bytes * 8 / spi_hz
  double uart_s(int bytes) const;  ///< bytes * 10 / uart_baud
  double period_s() const;         ///< one frame of the loop (see the file comment)
  /// From the end of a capture to the last of `bytes` link bytes at the STM32, s.
  double latency_s(int bytes) const;
  /// Capture end of frame k >= 0, s.
  double frame_time_s(int64_t k) const;
  /// Capture end of the first frame the GAP8 takes at or after t_s: the GAP8 takes a frame
  /// only when the previous one's inference (and SPI transfer) has finished.
  double next_frame_time(double t_s) const;
  /// Frames whose capture ends within [start_s, duration_s].
  int64_t frames_in(double duration_s) const;

 private:
  Gap8TimingParams p_;
};

}  // namespace sim
