// The QEMU bridge: LCM messages <-> PIL frames on the emulated STM32's USART (qemu_node.hpp).
// Every handler mirrors its twin in stm32_node.cpp, so that the only difference between the two
// nodes is where the firmware's C runs.
#include "sim/qemu_node.hpp"

#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <thread>

#include "scout_lcm/mission_t.hpp"
#include "scout_lcm/sim_clock_t.hpp"
#include "sim/flight_nodes.hpp"

extern char **environ;

namespace sim {

const char *qemu_default_image() {
#ifdef SCOUT_PIL_IMAGE
  return SCOUT_PIL_IMAGE;
#else
  return "";
#endif
}

namespace {

using Clock = std::chrono::steady_clock;

int ms_left(Clock::time_point deadline) {
  const auto left =
      std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
  return left > 0 ? static_cast<int>(left) : 0;
}

std::string exit_text(int status) {
  if (WIFSIGNALED(status))
    return "QEMU was killed by signal " + std::to_string(WTERMSIG(status));
  const int code = WEXITSTATUS(status);
  std::string what = "QEMU exited with status " + std::to_string(code);
  switch (code) {
    case PIL_EXIT_OK:
      return what + " (QEMU was stopped from outside, or the firmware quit unasked)";
    case PIL_EXIT_HARDFAULT:
      return what + " (the firmware hit a HardFault)";
    case PIL_EXIT_FAULT:
      return what + " (the firmware hit a MemManage, BusFault, UsageFault or NMI)";
    case PIL_EXIT_IRQ:
      return what + " (the firmware took an unexpected exception)";
    default:
      return what + " (QEMU's own error: see its message above)";
  }
}

}  // namespace

// The QEMU process with its first serial port on one end of a socket pair.
struct QemuNode::Proc {
  pid_t pid = -1;
  int fd = -1;
  int status = -1;  // waitpid status once it exited

  ~Proc() { stop(); }

  void spawn(const QemuConfig &cfg) {
    struct stat st {};
    if (cfg.image.empty())
      throw QemuError(
          "no processor-in-the-loop image: this build has none (arm-none-eabi-gcc was not found "
          "when it was configured); build stm32_host/port/baremetal and pass --qemu-image FILE");
    if (::stat(cfg.image.c_str(), &st) != 0 || !S_ISREG(st.st_mode))
      throw QemuError("no processor-in-the-loop image at " + cfg.image + " (" +
                      std::strerror(errno) +
                      "): build the scout_pil_image target or pass "
                      "--qemu-image FILE");
    int sv[2];
    if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0)
      throw QemuError(std::string("socketpair: ") + std::strerror(errno));
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, sv[1], 0);  // dup2 clears CLOEXEC on 0 and 1
    posix_spawn_file_actions_adddup2(&fa, sv[1], 1);
    std::vector<std::string> args = {
        cfg.binary, "-M",      "netduinoplus2", "-nographic",          "-monitor",
        "none",     "-serial", "stdio",         "-semihosting-config", "enable=on,target=native",
        "-kernel",  cfg.image};
    std::vector<char *> argv;
    for (std::string &a : args)
      argv.push_back(a.data());
    argv.push_back(nullptr);
    const int rc = posix_spawnp(&pid, cfg.binary.c_str(), &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    ::close(sv[1]);
    fd = sv[0];
    if (rc != 0) {
      pid = -1;
      throw QemuError("cannot run " + cfg.binary + ": " + std::strerror(rc) +
                      " (install qemu-system-arm, e.g. tools/ci/deps.sh, or pass --qemu-bin)");
    }
  }

  bool exited() {
    if (pid < 0)
      return true;
    int s = 0;
    if (::waitpid(pid, &s, WNOHANG) == pid) {
      status = s;
      pid = -1;
      return true;
    }
    return false;
  }

  // Waits up to timeout_ms for the exit; true when it exited.
  bool wait_exit(int timeout_ms) {
    const auto deadline = Clock::now() + std::chrono::milliseconds(timeout_ms);
    while (!exited()) {
      if (ms_left(deadline) == 0)
        return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return true;
  }

  void stop() {
    if (pid >= 0) {
      ::kill(pid, SIGKILL);
      int s = 0;
      ::waitpid(pid, &s, 0);
      pid = -1;
    }
    if (fd >= 0)
      ::close(fd);
    fd = -1;
  }

  // The reason QEMU is gone (it exited, or it closed the serial port).
  std::string gone(const char *what) {
    wait_exit(1000);
    return (status >= 0 ? exit_text(status) : std::string("QEMU closed its serial port")) +
           " while the bridge was waiting for the " + what;
  }

  void write_all(const uint8_t *p, size_t n, int timeout_ms, const char *what) {
    const auto deadline = Clock::now() + std::chrono::milliseconds(timeout_ms);
    while (n > 0) {
      const ssize_t w = ::send(fd, p, n, MSG_NOSIGNAL | MSG_DONTWAIT);
      if (w > 0) {
        p += w, n -= static_cast<size_t>(w);
        continue;
      }
      if (w < 0 && errno == EPIPE)
        throw QemuError(gone(what));
      if (w < 0 && errno != EAGAIN && errno != EINTR)
        throw QemuError(std::string("serial write to QEMU: ") + std::strerror(errno));
      pollfd pfd{fd, POLLOUT, 0};
      if (::poll(&pfd, 1, ms_left(deadline)) == 0)
        throw QemuError(std::string("the firmware under QEMU stopped reading (") + what + ")");
    }
  }

  // Some bytes, waiting up to timeout_ms for the first one.
  size_t read_some(uint8_t *buf, size_t cap, int timeout_ms, const char *what) {
    const auto deadline = Clock::now() + std::chrono::milliseconds(timeout_ms);
    for (;;) {
      pollfd pfd{fd, POLLIN, 0};
      const int pr = ::poll(&pfd, 1, ms_left(deadline));
      if (pr == 0) {
        if (exited())
          throw QemuError(gone(what));
        throw QemuError(std::string("the firmware under QEMU sent no ") + what + " within " +
                        std::to_string(timeout_ms) + " ms (stalled)");
      }
      if (pr < 0 && errno == EINTR)
        continue;
      const ssize_t r = ::recv(fd, buf, cap, MSG_DONTWAIT);
      if (r > 0)
        return static_cast<size_t>(r);
      if (r == 0 || (errno != EAGAIN && errno != EINTR))
        throw QemuError(gone(what));
    }
  }
};

QemuNode::QemuNode(lcm::LCM &lcm, const QemuConfig &cfg)
    : lcm_(lcm), cfg_(cfg), proc_(std::make_unique<Proc>()), buf_(128) {
  link_decoder_init(&dec_);
  target_map_config_t mc;
  target_map_config_default(&mc);
  target_map_init(&map_, &mc);
  target_link_init(&link_);
  proc_->spawn(cfg_);
  const int reply_ms = cfg_.reply_timeout_ms;
  cfg_.reply_timeout_ms = cfg_.start_timeout_ms;
  const pil_msg_t hello = receive("HELLO of the firmware's start");
  cfg_.reply_timeout_ms = reply_ms;
  if (hello.type != PIL_MSG_HELLO || hello.u.hello.version != PIL_MSG_VERSION)
    throw QemuError(std::string("the image is not a PIL firmware of version ") +
                    std::to_string(PIL_MSG_VERSION) +
                    " (first message: " + pil_msg_type_name(hello.type) + ")");
  subs_.push_back(bus_subscribe<QemuNode, &QemuNode::on_mission>(lcm_, kChanMission, this));
  subs_.push_back(bus_subscribe<QemuNode, &QemuNode::on_tof>(lcm_, kChanTof, this));
  subs_.push_back(bus_subscribe<QemuNode, &QemuNode::on_state>(lcm_, kChanState, this));
  subs_.push_back(bus_subscribe<QemuNode, &QemuNode::on_clock>(lcm_, kChanClock, this));
  subs_.push_back(bus_subscribe<QemuNode, &QemuNode::on_link>(lcm_, kChanLink, this));
}

QemuNode::~QemuNode() {
  for (auto *s : subs_)
    lcm_unsubscribe(lcm_.getUnderlyingLCM(), s);
}

void QemuNode::fail(const std::exception &e) {
  if (error_.empty()) {
    error_ = e.what();
    std::fprintf(stderr, "scout-sim: qemu node: %s\n", error_.c_str());
  }
  proc_->stop();
}

void QemuNode::send(const pil_msg_t &msg) {
  uint8_t frame[LINK_FRAME_MAX];
  size_t n = 0;
  const scout_status_t st = pil_msg_frame(&msg, frame, sizeof frame, &n);
  if (st != SCOUT_OK)
    throw QemuError(std::string("cannot encode the ") + pil_msg_type_name(msg.type) +
                    " message: " + scout_status_name(st));
  proc_->write_all(frame, n, cfg_.reply_timeout_ms, pil_msg_type_name(msg.type));
}

pil_msg_t QemuNode::receive(const char *what) {
  link_packet_t pkt;
  pil_msg_t m;
  for (;;) {
    while (rx_pos_ < rx_.size()) {
      const scout_status_t st = link_decoder_feed(&dec_, rx_[rx_pos_++], &pkt);
      if (dec_.stats.garbage_bytes != 0 || (st != SCOUT_OK && st != SCOUT_ERR_EMPTY))
        throw QemuError(std::string("bad bytes from QEMU while waiting for the ") + what +
                        " (not a link frame: " + scout_status_name(st) + ")");
      if (st != SCOUT_OK)
        continue;
      const scout_status_t ds = pil_msg_decode(&pkt, &m);
      if (ds != SCOUT_OK)
        throw QemuError(std::string("bad frame from the firmware while waiting for the ") + what +
                        ": " + scout_status_name(ds));
      if (m.type == PIL_MSG_ERROR)
        throw QemuError(
            std::string("the firmware rejected a ") + pil_msg_type_name(m.u.error.type) +
            " frame: " + scout_status_name(static_cast<scout_status_t>(m.u.error.status)));
      return m;
    }
    uint8_t tmp[512];
    const size_t n = proc_->read_some(tmp, sizeof tmp, cfg_.reply_timeout_ms, what);
    rx_.assign(tmp, tmp + n);
    rx_pos_ = 0;
  }
}

void QemuNode::publish(const scout_lcm::setpoint_t &sp) {
  const int n = sp.getEncodedSize();
  if (buf_.size() < static_cast<size_t>(n))
    buf_.resize(static_cast<size_t>(n));
  sp.encode(buf_.data(), 0, n);
  lcm_.publish(kChanSetpoint, buf_.data(), static_cast<unsigned>(n));
  ++published_;
}

void QemuNode::on_mission(const void *data, int size) {
  scout_lcm::mission_t m;
  if (!error_.empty() || m.decode(data, 0, size) < 0)
    return;
  try {
    if (m.command == scout_lcm::mission_t::QUIT) {
      running_ = false;
      quit();
    } else if (m.command == scout_lcm::mission_t::START) {
      start_mission(m);
    }
  } catch (const std::exception &e) {
    fail(e);
  }
}

void QemuNode::start_mission(const scout_lcm::mission_t &m) {
  const bool repeat = running_ && m.mission_id == mission_id_;
  const bool policy_ok = m.policy >= 0 && m.policy < EXPLORE_POLICY_COUNT;
  bool started = running_;
  if (repeat || policy_ok) {
    pil_msg_t pm{};
    pm.type = PIL_MSG_MISSION;
    pil_mission_t &pmm = pm.u.mission;
    pmm.command = PIL_MISSION_START;
    pmm.mission_id = m.mission_id;
    pmm.policy = static_cast<uint8_t>(policy_ok ? m.policy : 0);  // a repeat ignores it
    pmm.speed_mps = m.speed_mps;
    pmm.seed = static_cast<uint32_t>(m.seed);
    pmm.mission_time_s = m.mission_time_s;
    // Above the library's 1000 ms every period is refused alike.
    pmm.step_period_ms = static_cast<uint32_t>(std::clamp(m.step_period_ms, 0, 60000));
    send(pm);
    const pil_msg_t ack = receive("mission acknowledgement");
    if (ack.type != PIL_MSG_ACK || ack.u.ack.mission_id != m.mission_id)
      throw QemuError(std::string("the firmware answered the mission start with ") +
                      pil_msg_type_name(ack.type));
    started = ack.u.ack.mode != EXPLORE_MODE_EMERGENCY;
  } else {
    started = false;  // the host node refuses a policy out of range before configuring
  }
  if (!repeat) {
    if (started) {
      in_flight_.clear();
      clock_ms_ = -1;
      link_chunks_ = link_bytes_ = link_bad_chunks_ = 0;
      target_map_config_t mc;
      target_map_config_default(&mc);
      target_map_init(&map_, &mc);
      target_link_init(&link_);
      ex_ = explore_t{};
      gap8_stale_ = true;
      gap8_stale_events_ = 0;
      map_changes_ = 0;
    }
    mission_id_ = m.mission_id;
    steps_ = 0;
  }
  running_ = started;
  scout_lcm::setpoint_t ack{};
  ack.step = -1;
  ack.mission_id = mission_id_;
  ack.mode = static_cast<int8_t>(running_ ? EXPLORE_MODE_IDLE : EXPLORE_MODE_EMERGENCY);
  publish(ack);
}

void QemuNode::on_tof(const void *data, int size) {
  if (!error_.empty())
    return;
  // Like the host node: a damaged message still replaces the fields it decoded.
  const bool decoded = tof_.decode(data, 0, size) >= 0;
  pil_msg_t m{};
  m.type = PIL_MSG_TOF;
  for (int i = 0; i < EXPLORE_TOF_COUNT; ++i) {
    m.u.tof.range_mm[i] = static_cast<uint16_t>(tof_.range_mm[i]);
    m.u.tof.status[i] = static_cast<uint8_t>(tof_.status[i]);
    m.u.tof.measured_ms[i] = tof_.measured_ms[i];
  }
  m.u.tof.decoded = decoded;
  try {
    send(m);
  } catch (const std::exception &e) {
    fail(e);
  }
}

void QemuNode::on_state(const void *data, int size) {
  if (!error_.empty())
    return;
  state_.decode(data, 0, size);
  pil_msg_t m{};
  m.type = PIL_MSG_STATE;
  pil_state_t &s = m.u.state;
  s.time_ms = state_.time_ms;
  s.x = state_.x, s.y = state_.y, s.z = state_.z, s.yaw_deg = state_.yaw_deg;
  s.vx = state_.vx, s.vy = state_.vy, s.battery_v = state_.battery_v;
  try {
    send(m);
  } catch (const std::exception &e) {
    fail(e);
  }
}

void QemuNode::on_clock(const void *data, int size) {
  scout_lcm::sim_clock_t clk;
  if (!error_.empty() || clk.decode(data, 0, size) < 0 || !running_)
    return;
  try {
    step(clk.step, clk.time_ms);
  } catch (const std::exception &e) {
    fail(e);
  }
}

void QemuNode::step(int64_t step, int32_t time_ms) {
  if (step < 0 || step > INT32_MAX || time_ms < 0)
    throw QemuError("clock step " + std::to_string(step) + " at " + std::to_string(time_ms) +
                    " ms is outside the PIL clock's range");
  clock_ms_ = time_ms;
  while (!in_flight_.empty() && in_flight_.front().time_ms <= time_ms) {
    send_link(in_flight_.front());
    in_flight_.pop_front();
  }
  pil_msg_t c{};
  c.type = PIL_MSG_CLOCK;
  c.u.clock.step = static_cast<int32_t>(step);
  c.u.clock.time_ms = time_ms;
  send(c);
  const std::string what = "setpoint of step " + std::to_string(step);
  const pil_msg_t r = receive(what.c_str());
  if (r.type != PIL_MSG_SETPOINT || r.u.setpoint.step != step)
    throw QemuError("the firmware answered the clock of step " + std::to_string(step) + " with " +
                    pil_msg_type_name(r.type));
  const pil_setpoint_t &p = r.u.setpoint;
  ++steps_;
  if (p.map_changes != map_changes_) {
    report();  // a target was made or moved: the reports and the video see it at once
    map_changes_ = p.map_changes;
  }
  scout_lcm::setpoint_t sp{};
  sp.step = step;
  sp.time_ms = p.time_ms;
  sp.vx = p.vx, sp.vy = p.vy, sp.yaw_rate_dps = p.yaw_rate_dps, sp.z_m = p.z_m;
  sp.mode = static_cast<int8_t>(p.mode);
  sp.policy_state = static_cast<int8_t>(p.policy_state);
  sp.motors_on = p.motors_on;
  sp.mission_id = p.mission_id;
  publish(sp);
}

void QemuNode::on_link(const void *data, int size) {
  if (!error_.empty())
    return;
  scout_lcm::link_bytes_t m;
  if (m.decode(data, 0, size) < 0 || m.size < 0 || static_cast<size_t>(m.size) != m.data.size()) {
    ++link_bad_chunks_;
    return;
  }
  ++link_chunks_;
  link_bytes_ += m.data.size();
  // As in the host node: a chunk still on the wire waits for the first step at or after it.
  if (clock_ms_ >= 0 && m.time_ms > clock_ms_) {
    in_flight_.push_back(std::move(m));
    return;
  }
  try {
    send_link(m);
  } catch (const std::exception &e) {
    fail(e);
  }
}

// One chunk as PIL_MSG_LINK messages of up to PIL_LINK_MAX_BYTES, all with its arrival time:
// the firmware's streaming decoder sees the same bytes at the same time as the host node's.
void QemuNode::send_link(const scout_lcm::link_bytes_t &m) {
  pil_msg_t l{};
  l.type = PIL_MSG_LINK;
  l.u.link.time_ms = m.time_ms;
  for (size_t off = 0; off < m.data.size(); off += PIL_LINK_MAX_BYTES) {
    const size_t n = std::min<size_t>(PIL_LINK_MAX_BYTES, m.data.size() - off);
    l.u.link.length = static_cast<uint8_t>(n);
    std::memcpy(l.u.link.data, m.data.data() + off, n);
    send(l);
  }
}

void QemuNode::report() {
  pil_msg_t r{};
  r.type = PIL_MSG_REPORT;
  send(r);
  for (;;) {
    const pil_msg_t m = receive("report");
    take_report(m);
    if (m.type == PIL_MSG_REPORT_END)
      return;
  }
}

void QemuNode::take_report(const pil_msg_t &m) {
  switch (m.type) {
    case PIL_MSG_TARGET:
      map_.targets[m.u.target.index] = m.u.target.target;
      break;
    case PIL_MSG_LINK_STATS:
      link_.decoder.stats = m.u.link_stats.decoder;
      link_.counters = m.u.link_stats.counters;
      gap8_stale_ = m.u.link_stats.gap8_stale;
      gap8_stale_events_ = m.u.link_stats.gap8_stale_events;
      break;
    case PIL_MSG_MAP_STATS:
      map_.counters = m.u.map_stats.counters;
      map_.clock.valid = m.u.map_stats.clock_valid;
      map_.clock.offset_ms = m.u.map_stats.clock_offset_ms;
      map_.target_count = m.u.map_stats.target_count;
      break;
    case PIL_MSG_REPORT_END:
      ex_.counters = m.u.report_end.counters;
      ex_.mode = static_cast<explore_mode_t>(m.u.report_end.mode);
      break;
    default:
      throw QemuError(std::string("the firmware answered the report with ") +
                      pil_msg_type_name(m.type));
  }
}

int QemuNode::quit() {
  if (proc_->pid >= 0 && proc_->fd >= 0) {
    pil_msg_t q{};
    q.type = PIL_MSG_MISSION;
    q.u.mission.command = PIL_MISSION_QUIT;
    q.u.mission.mission_id = mission_id_;
    send(q);
    if (!proc_->wait_exit(cfg_.reply_timeout_ms))
      throw QemuError("QEMU did not exit within " + std::to_string(cfg_.reply_timeout_ms) +
                      " ms of the QUIT message");
    if (proc_->status != 0)
      throw QemuError(exit_text(proc_->status) + " at the QUIT message");
  }
  return proc_->status;
}

std::vector<target_map_target_t> QemuNode::targets() const {
  std::vector<target_map_target_t> out;
  for (uint32_t i = 0; i < map_.target_count && i < TARGET_MAP_MAX_TARGETS; ++i)
    out.push_back(map_.targets[i]);
  return out;
}

Stm32LinkStats QemuNode::link_stats() const {
  Stm32LinkStats s = link_stats_of(link_, map_);
  s.chunks = link_chunks_;
  s.bytes = link_bytes_;
  s.bad_chunks = link_bad_chunks_;
  s.gap8_stale = gap8_stale_;
  s.gap8_stale_events = gap8_stale_events_;
  return s;
}

namespace {

// The firmware node of a flight under QEMU: it reports its final targets and counters and
// quits before the other nodes' finish phases read them.
class QemuInprocNode : public FlightNode {
 public:
  explicit QemuInprocNode(FlightContext &ctx) : node_(ctx.bus.lcm(), config(ctx.cfg)) {
    ctx.stm32 = &node_;
  }
  uint64_t published() const override { return node_.published(); }
  void finish(FlightContext &) override {
    if (!node_.error().empty())
      throw QemuError(node_.error());
    node_.report();
    node_.quit();
  }

 private:
  static QemuConfig config(const FlightConfig &cfg) {
    QemuConfig q;
    q.image = cfg.qemu_image;
    q.binary = cfg.qemu_bin;
    q.start_timeout_ms = cfg.connect_timeout_ms;
    q.reply_timeout_ms = cfg.setpoint_timeout_ms;
    return q;
  }
  QemuNode node_;
};

}  // namespace

std::unique_ptr<FlightNode> make_qemu_node(FlightContext &ctx) {
  return std::make_unique<QemuInprocNode>(ctx);
}

}  // namespace sim
