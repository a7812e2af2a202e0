/// @file bus.hpp
/// The simulator's LCM endpoint: one lcm::LCM (memq:// in-process or udpm:// multicast), messages
/// encoded into a reused buffer, and an optional LCM event log of every message of the run
/// (timestamps in simulated microseconds, so lcm-logplayer replays at the simulated pace).
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

namespace sim {

/// Channel names of the link.
constexpr const char *kChanMission = "SCOUT_MISSION";
constexpr const char *kChanClock = "SCOUT_CLOCK";
constexpr const char *kChanTof = "SCOUT_TOF";
constexpr const char *kChanState = "SCOUT_STATE";
constexpr const char *kChanSetpoint = "SCOUT_SETPOINT";
/// Camera frames to the GAP8 node (camera_frame_t).
constexpr const char *kChanFrame = "SCOUT_FRAME";
/// GAP8 -> STM32 link bytes (link_bytes_t).
constexpr const char *kChanLink = "SCOUT_LINK";

/// Subscribes obj->M(data, size) to `channel` through the C API (the C++ wrapper's untyped
/// subscriptions misdispatch when the program is built with UBSan's vptr checks).
template <class T, void (T::*M)(const void *, int)>
lcm_subscription_t *bus_subscribe(lcm::LCM &l, const char *channel, T *obj) {
  struct Tramp {
    static void cb(const lcm_recv_buf_t *rb, const char *, void *user) {
      (static_cast<T *>(user)->*M)(rb->data, static_cast<int>(rb->data_size));
    }
  };
  return lcm_subscribe(l.getUnderlyingLCM(), channel, &Tramp::cb, obj);
}

/// LCM could not be set up, or a peer did not answer.
class LinkError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Bus {
 public:
  /// Opens the LCM provider `url`; `log_path` ("" = none) receives every message. Throws LinkError.
  explicit Bus(const std::string &url, const std::string &log_path = "");
  ~Bus();
  lcm::LCM &lcm() { return lcm_; }

  /// Encodes `msg` and publishes it on `channel`; logs it with simulated time t_us.
  template <class M>
  void publish(const char *channel, const M &msg, int64_t t_us) {
    const int n = msg.getEncodedSize();
    if (buf_.size() < static_cast<size_t>(n))
      buf_.resize(static_cast<size_t>(n));
    msg.encode(buf_.data(), 0, n);
    if (lcm_.publish(channel, buf_.data(), static_cast<unsigned>(n)) != 0)
      throw LinkError(std::string("LCM publish on ") + channel + " failed");
    ++published_;
    log(channel, buf_.data(), n, t_us);
  }
  /// Logs a received message.
  void log(const char *channel, const void *data, int size, int64_t t_us);
  uint64_t published() const { return published_; }

 private:
  lcm::LCM lcm_;
  std::unique_ptr<lcm::LogFile> log_;
  std::vector<uint8_t> buf_;
  uint64_t published_ = 0;
  int64_t event_ = 0;
};

}  // namespace sim
