// scout-sim-steps: step responses of the drone models (docs/sim.md, "Crazyflie flight model").
// Usage: scout-sim-steps [PNG]   prints a Markdown table; writes the picture when PNG is given.
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "sim/quad_steps.hpp"

namespace {

struct Case {
  const char *name;
  bool yaw;
  double target, duration_s;
};
constexpr Case kCases[] = {{"forward velocity 0.1 m/s", false, 0.1, 3.0},
                           {"forward velocity 0.5 m/s", false, 0.5, 3.0},
                           {"forward velocity 1.0 m/s", false, 1.0, 3.0},
                           {"yaw rate 90 deg/s", true, 90.0, 1.5}};

sim::StepResult run(const Case &c, sim::DroneModel m) {
  sim::StepSpec s;
  s.model = m;
  s.yaw = c.yaw;
  s.target = c.target;
  s.duration_s = c.duration_s;
  return sim::step_response(s);
}

void row(const char *name, const char *model, const sim::StepResult &r) {
  std::printf("| %s | %s | %.2f | %.1f | %.2f | %.3g |\n", name, model, r.rise_s, 100 * r.overshoot,
              r.settling_s, r.final_value);
}

}  // namespace

int main(int argc, char **argv) {
  try {
    std::vector<sim::StepPanel> panels;
    std::printf(
        "| step | model | rise 10-90 %% (s) | overshoot (%%) | settling 5 %% (s) | "
        "final |\n|---|---|---|---|---|---|\n");
    for (const Case &c : kCases) {
      sim::StepPanel p{c.name, c.target, run(c, sim::DroneModel::kCrazyflie),
                       run(c, sim::DroneModel::kFirstOrder)};
      row(c.name, "crazyflie", p.crazyflie);
      row(c.name, "first-order", p.first_order);
      panels.push_back(p);
    }
    if (argc > 1)
      sim::step_plot(panels, argv[1]);
    return 0;
  } catch (const std::exception &e) {
    std::fprintf(stderr, "scout-sim-steps: %s\n", e.what());
    return 1;
  }
}
