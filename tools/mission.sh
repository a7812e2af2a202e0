#!/usr/bin/env bash
# The project's main job (README): installs what it needs, builds the optimized host tree and flies
# one simulated closed-loop mission with the paper's defaults (room of Sec. IV-B with its three
# bottles and three tin cans, pseudo-random policy, 0.5 m/s, 180 s, seed 1): the AI-deck camera's
# frames go to the GAP8 node, which runs the shipped trained int8 detector (models/ssd_100.bin,
# width 1.0: models/ssd_100.md, docs/training.md) at the GAP8's frame rate (1.6 frames/s); its detections cross the link to the
# STM32, whose target map places the objects. `--detector oracle` flies the oracle stand-in,
# `--model FILE.bin` another model. Extra arguments are passed to `scout-sim run` and override
# the defaults.
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS=${JOBS:-$(nproc)}
OUT=${OUT:-out/mission}

bash tools/ci/deps.sh
cmake --preset host-release >/dev/null
cmake --build --preset host-release -j"$JOBS"

SIM=build/host-release/bin/scout-sim
if [ ! -x "$SIM" ]; then
  echo "scout-sim was not built" >&2
  exit 1
fi
mkdir -p "$OUT"
"$SIM" run --room rooms/paper.json --policy random --speed 0.5 --duration 180 --seed 1 \
  --detector cnn --model models/ssd_100.bin --model-id 0 --video "$OUT/flight.mp4" --out "$OUT" "$@"
echo
echo "mission outputs in $OUT/:"
ls -1 "$OUT"
echo "pictures: $OUT/heatmap.png $OUT/trajectory.png; video: $OUT/flight.mp4 (top view | camera)"
