// scout-sim dataset: a COCO dataset of rendered frames with domain randomisation.
#include "sim/cmd_camera.hpp"

namespace sim {

int cmd_dataset(int, char **, int) {
  throw CliUsageError("dataset: not implemented yet");
}

}  // namespace sim
