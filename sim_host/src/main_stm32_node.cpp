// scout-stm32-node: the STM32 exploration firmware as a separate LCM process (docs/sim.md).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include <lcm/lcm-cpp.hpp>

#include "sim/stm32_node.hpp"

namespace {
constexpr const char *kUsage =
    "usage: scout-stm32-node [--lcm URL] [--idle-timeout S] [--once]\n"
    "  --lcm URL          LCM provider (default udpm://239.255.76.67:7667?ttl=0)\n"
    "  --idle-timeout S   exit with an error after S seconds without any message (default 0 = "
    "never)\n"
    "  --once             exit after the first mission ends\n"
    "The node runs missions sent by `scout-sim run --lcm udpm` and exits on its QUIT message.\n";

struct Options {
  std::string url = "udpm://239.255.76.67:7667?ttl=0";
  double idle_s = 0;  ///< 0 = never give up
  bool once = false;
};

// One command-line option: apply() returns false when the value is bad (it printed why).
struct OptionSpec {
  const char *name;
  bool takes_value;
  bool (*apply)(Options &, const char *value);
};

bool set_lcm(Options &o, const char *v) {
  o.url = v;
  return true;
}

bool set_idle_timeout(Options &o, const char *v) {
  char *end = nullptr;
  o.idle_s = std::strtod(v, &end);
  if (*end == '\0' && o.idle_s >= 0)
    return true;
  std::fprintf(stderr, "scout-stm32-node: --idle-timeout: \"%s\" is not a number >= 0\n%s", v,
               kUsage);
  return false;
}

bool set_once(Options &o, const char *) {
  o.once = true;
  return true;
}

constexpr OptionSpec kOptions[] = {
    {"--lcm", true, set_lcm},
    {"--idle-timeout", true, set_idle_timeout},
    {"--once", false, set_once},
};

const OptionSpec *find_option(const std::string &a) {
  for (const OptionSpec &o : kOptions)
    if (a == o.name)
      return &o;
  return nullptr;
}

// Returns -1 to go on, else the exit status (0 after --help, 2 for a bad argument).
int parse_args(int argc, char **argv, Options &opt) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    const OptionSpec *o = find_option(a);
    if (o == nullptr || (o->takes_value && i + 1 >= argc)) {
      std::fprintf(stderr, "scout-stm32-node: unknown or incomplete argument %s\n%s", a.c_str(),
                   kUsage);
      return 2;
    }
    if (!o->apply(opt, o->takes_value ? argv[++i] : nullptr))
      return 2;
  }
  return -1;
}

// What the serving loop has reported so far.
struct Watch {
  std::chrono::steady_clock::time_point last;  ///< last message received
  bool was_running = false;
  std::string last_error;
};

// Prints a new error and the start of a mission.
void report(const sim::Stm32Node &node, Watch &w) {
  if (node.error() != w.last_error) {
    w.last_error = node.error();
    if (!w.last_error.empty())
      std::fprintf(stderr, "scout-stm32-node: %s\n", w.last_error.c_str());
  }
  if (node.running() && !w.was_running)
    std::fprintf(stderr, "scout-stm32-node: mission %d started\n", node.mission_id());
  w.was_running = node.running();
}

// Handles messages until QUIT (or the end of the first mission with --once); the exit status.
int serve(lcm::LCM &lcm, sim::Stm32Node &node, const Options &opt) {
  Watch w;
  w.last = std::chrono::steady_clock::now();
  while (!node.quit()) {
    const int r = lcm.handleTimeout(200);
    if (r < 0) {
      std::fprintf(stderr, "scout-stm32-node: LCM receive failed\n");
      return 1;
    }
    const auto now = std::chrono::steady_clock::now();
    if (r > 0)
      w.last = now;
    report(node, w);
    if (opt.idle_s > 0 && std::chrono::duration<double>(now - w.last).count() > opt.idle_s) {
      std::fprintf(stderr, "scout-stm32-node: no message for %.1f s, giving up\n", opt.idle_s);
      return 1;
    }
    if (opt.once && node.finished())
      break;
  }
  return 0;
}

}  // namespace

int main(int argc, char **argv) {
  Options opt;
  const int rc = parse_args(argc, argv, opt);
  if (rc >= 0)
    return rc;
  lcm::LCM lcm(opt.url);
  if (!lcm.good()) {
    std::fprintf(stderr,
                 "scout-stm32-node: cannot open the LCM provider \"%s\" (on loopback multicast "
                 "needs `ip link set lo multicast on` and `ip route add 224.0.0.0/4 dev lo`)\n",
                 opt.url.c_str());
    return 1;
  }
  sim::Stm32Node node(lcm);
  std::fprintf(stderr, "scout-stm32-node: listening on %s\n", opt.url.c_str());
  if (serve(lcm, node, opt) != 0)
    return 1;
  std::fprintf(stderr, "scout-stm32-node: done after %lld steps\n",
               static_cast<long long>(node.steps()));
  return 0;
}
