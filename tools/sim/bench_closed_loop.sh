#!/usr/bin/env bash
# Closed-loop benchmark (not a test), optimized build: camera frame render time, a 180 s flight
# without a detector, with the oracle and with the CNN (1 and 2 host threads), and the CNN
# flight against its bound: frames x the single-thread latency of `scout-nn bench` on the same
# model (peer in the same run, printed as a ratio).
# Usage: [BUILD=dir] tools/sim/bench_closed_loop.sh MODEL.bin [MODEL_ID]
#   MODEL_ID: 0 SSD 1.0 (1.6 FPS), 1 0.75 (2.3 FPS), 2 0.5 (4.3 FPS); default 2
set -euo pipefail
cd "$(dirname "$0")/../.."
MODEL=${1:?usage: tools/sim/bench_closed_loop.sh MODEL.bin [MODEL_ID]}
ID=${2:-2}
BUILD=${BUILD:-build/host-release}
if [ ! -x "$BUILD/bin/scout-sim" ] || [ ! -x "$BUILD/bin/scout-nn" ]; then
  cmake --preset host-release -B "$BUILD" >/dev/null
  cmake --build "$BUILD" -j2 --target scout-sim scout-nn
fi
SIM=$BUILD/bin/scout-sim
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
field() { sed -n "s/.*\"$2\": \([0-9.e-]*\).*/\1/p" "$1/summary.json" | head -1; }

echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
"$SIM" frame --room rooms/paper.json --pose 1.0,2.9,0 --bench 500 | sed 's/^/render: /'
run() {  # name, extra args
  local name=$1
  shift
  "$SIM" run --room rooms/paper.json --policy random --speed 0.5 --duration 180 --seed 1 \
    --no-pictures --quiet --out "$OUT/$name" "$@" >/dev/null
  printf '%-10s %6.3f s wall, %s frames\n' "$name" "$(field "$OUT/$name" wall_time_s)" \
    "$(field "$OUT/$name" frames_processed)"
}
run none
run oracle --detector oracle
run cnn-1t --detector cnn --model "$MODEL" --model-id "$ID" --detector-threads 1
run cnn-2t --detector cnn --model "$MODEL" --model-id "$ID" --detector-threads 2
lat=$("$BUILD/bin/scout-nn" bench "$MODEL" --threads 1 --iters 30 --gray |
  sed -n 's/.*median \([0-9.]*\) ms.*/\1/p' | head -1)
frames=$(field "$OUT/cnn-2t" frames_processed)
wall=$(field "$OUT/cnn-2t" wall_time_s)
awk -v l="$lat" -v f="$frames" -v w="$wall" 'BEGIN {
  printf "scout-nn bench single-thread median %.2f ms x %d frames = %.2f s; CNN flight (2 threads) %.2f s = %.2f x that bound\n",
         l, f, l * f / 1000, w, w / (l * f / 1000) }'
