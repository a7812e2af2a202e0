/// @file cmd_replay.hpp
/// scout-sim replay --frames DIR --model FILE.bin [--model-id N] [--threshold S] [--out DIR]
/// [--pictures]: recorded AI-deck frames (ReplaySource: PGM/PNG sorted by name, optional COCO
/// annotations.json) through the GAP8 node and the link decoder, scored against the annotations
/// (recall of the annotated boxes at IoU >= 0.5, false positives); writes OUT/replay.json and,
/// with --pictures, every frame with its boxes.
#pragma once

#include "sim/cmd_camera.hpp"

namespace sim {

/// Returns the exit status; throws CliUsageError (status 2), FrameSourceError / Gap8Error /
/// std::runtime_error (1).
int cmd_replay(int argc, char **argv, int first);

}  // namespace sim
