// The GAP8 timing model: with Table II's defaults a 180 s mission sees 180 x FPS frames (within
// one) at every width; the terms add up to the period; frames are taken back to back, each
// only when the previous inference has finished; bad parameters are refused.
#include <cmath>
#include <stdexcept>

#include "sim/gap8_timing.hpp"
#include "unit.h"

namespace {

// UT_NEAR compares in float; these are doubles.
#define NEAR_D(a, b, tol) UT_CHECK(std::fabs((a) - (b)) <= (tol))

void test_frames_in_a_mission_match_table2() {
  for (int id = 0; id < 3; ++id) {
    const sim::Gap8Table2Row row = sim::gap8_table2_row(id);
    const sim::Gap8Timing t(sim::gap8_timing_table2(id));
    NEAR_D(t.period_s(), 1.0 / row.fps, 1e-9);
    const double want = 180.0 * row.fps;  // 288, 414, 774
    UT_CHECK(std::fabs(static_cast<double>(t.frames_in(180.0)) - want) <= 1.0);
    // Walking the schedule with next_frame_time gives the same count.
    int64_t n = 0;
    for (double c = t.next_frame_time(0.0); c <= 180.0; c = t.next_frame_time(c + 1e-6))
      ++n;
    UT_EQ(n, t.frames_in(180.0));
  }
  UT_EQ(sim::Gap8Timing(sim::gap8_timing_table2(0)).frames_in(180.0), 288);
  UT_EQ(sim::Gap8Timing(sim::gap8_timing_table2(1)).frames_in(180.0), 414);
  UT_EQ(sim::Gap8Timing(sim::gap8_timing_table2(2)).frames_in(180.0), 774);
}

void test_terms() {
  const sim::Gap8Timing t(sim::gap8_timing_table2(0));
  NEAR_D(t.inference_s(), 534e6 / (5.3 * 160e6), 1e-12);  // 629.7 ms
  NEAR_D(t.capture_s(), 244 * 376 / 6e6, 1e-12);          // 15.3 ms
  NEAR_D(t.spi_s(128), 128 * 8 / 10e6, 1e-12);
  NEAR_D(t.uart_s(103), 103 * 10 / 576000.0, 1e-12);  // a full link frame: 1.79 ms
  // The remainder that makes the period 1 / FPS: for widths 1.0 and 0.5 Table II's own MACs
  // and MAC/cycle plus a capture already exceed its period (-20.1 and -10.4 ms), for 0.75 it
  // leaves 40.2 ms of FC-side work the MAC/cycle does not count.
  NEAR_D(t.params().overhead_s, 1 / 1.6 - (t.capture_s() + t.inference_s() + t.spi_s(128)), 1e-12);
  NEAR_D(t.params().overhead_s, -0.02011, 1e-5);
  NEAR_D(sim::gap8_timing_table2(1).overhead_s, 0.04015, 1e-5);
  NEAR_D(sim::gap8_timing_table2(2).overhead_s, -0.01043, 1e-5);
  NEAR_D(t.period_s(), t.capture_s() + t.inference_s() + t.params().overhead_s + t.spi_s(128),
         1e-12);
  NEAR_D(t.latency_s(95), t.inference_s() + t.params().overhead_s + t.spi_s(95) + t.uart_s(95),
         1e-12);
  UT_CHECK(t.latency_s(95) < t.period_s());
  UT_CHECK(t.latency_s(120) > t.latency_s(25));
  // Without calibration the period is the sum of the physical terms, here for the MACs
  // `scout-nn info` counts for models/ssd_050 (189.1 M).
  sim::Gap8TimingParams p;
  p.macs = 189.1e6;
  p.overhead_s = 0;
  const sim::Gap8Timing u(p);
  NEAR_D(u.period_s(), 189.1e6 / (5.3 * 160e6) + 244 * 376 / 6e6 + 128 * 8 / 10e6, 1e-12);
}

void test_next_frame_waits_for_the_inference() {
  sim::Gap8TimingParams p = sim::gap8_timing_table2(2);
  p.start_s = 2.0;  // the GAP8 starts capturing at 2 s
  const sim::Gap8Timing t(p);
  NEAR_D(t.next_frame_time(0.0), 2.0 + t.capture_s(), 1e-12);
  NEAR_D(t.frame_time_s(3) - t.frame_time_s(2), t.period_s(), 1e-12);
  NEAR_D(t.next_frame_time(t.frame_time_s(3)), t.frame_time_s(3), 1e-12);
  NEAR_D(t.next_frame_time(t.frame_time_s(3) + 1e-6), t.frame_time_s(4), 1e-12);
  // Between two frames: the next one, never earlier than the previous inference's end.
  const double mid = t.frame_time_s(5) + 0.5 * t.period_s();
  NEAR_D(t.next_frame_time(mid), t.frame_time_s(6), 1e-12);
  UT_CHECK(t.next_frame_time(mid) - t.frame_time_s(5) >= t.period_s() - 1e-12);
  UT_EQ(t.frames_in(1.0), 0);
  UT_EQ(t.frames_in(t.frame_time_s(0)), 1);
}

void test_bad_parameters() {
  int thrown = 0;
  sim::Gap8TimingParams p;
  p.mac_per_cycle = 0;
  try {
    sim::Gap8Timing t(p);
  } catch (const std::invalid_argument &) {
    ++thrown;
  }
  p = sim::Gap8TimingParams();
  p.overhead_s = -10;
  try {
    sim::Gap8Timing t(p);
  } catch (const std::invalid_argument &) {
    ++thrown;
  }
  try {
    sim::gap8_timing_table2(3);
  } catch (const std::out_of_range &) {
    ++thrown;
  }
  UT_EQ(thrown, 3);
}

const ut_case_t kCases[] = {
    UT_CASE(test_frames_in_a_mission_match_table2),
    UT_CASE(test_terms),
    UT_CASE(test_next_frame_waits_for_the_inference),
    UT_CASE(test_bad_parameters),
};

}  // namespace

int main() {
  return ut_run("sim_gap8_timing", kCases, UT_COUNT(kCases));
}
