# Sourced by tools/gap8/gvsoc.sh: `bench MODEL.bin --out OUT` builds the GVSOC bench image with
# MODEL.bin and a pseudo-random input embedded, runs it on GVSOC's ai_deck target, runs the host
# engine (build/host-release/bin/scout-nn) on the same input and writes OUT/gvsoc.json.
# Expects sdk_env to have been applied (gapy on PATH, the SDK's variables set).

host_scout_nn() {
  local bin="$root/build/host-release/bin/scout-nn"
  if [ ! -x "$bin" ]; then
    echo "gvsoc.sh: building the host engine (build/host-release, target scout-nn)" >&2
    (cd "$root" && cmake --preset host-release >/dev/null &&
      cmake --build build/host-release --target scout-nn -j"$jobs" >/dev/null) ||
      die "cannot build build/host-release/bin/scout-nn"
  fi
  echo "$bin"
}

# The model's input shape [1, H, W, C] from `scout-nn info --json`.
model_input_shape() {
  "$1" info "$2" --json | python3 -c 'import json,sys; print(*json.load(sys.stdin)["input"])'
}

build_image() {
  local model="$1" input="$2" dir="$out_base/image"
  cmake -S "$root" -B "$dir" -G Ninja -DCMAKE_TOOLCHAIN_FILE="$root/cmake/toolchain-gap8.cmake" \
    -DCMAKE_BUILD_TYPE=Release -DSCOUT_GVSOC_MODEL="$model" -DSCOUT_GVSOC_INPUT="$input" \
    -DSCOUT_GVSOC_CORES="$cores" \
    >"$dir.configure.log" 2>&1 || die "configure of the GVSOC image failed: see $dir.configure.log"
  cmake --build "$dir" --target nn_gvsoc_bench -j"$jobs" >"$dir.build.log" 2>&1 ||
    die "build of the GVSOC image failed: see $dir.build.log"
  echo "$dir/gap8_accel/port/gvsoc/nn_gvsoc_bench.elf"
}

run_gvsoc() {
  local elf="$1" work="$2" log="$3"
  rm -rf "$work"
  mkdir -p "$work"
  local rc=0
  # A program that runs away never writes its exit code: GVSOC would run on for ever.
  (cd "$work" && timeout "${SCOUT_GVSOC_TIMEOUT:-300}" stdbuf -oL gapy --target=ai_deck --platform=gvsoc --work-dir="$work" run --image \
    --flash --exec-prepare --exec --binary="$elf") >"$log" 2>&1 || rc=$?
  [ "$rc" -eq 0 ] || {
    tail -n 20 "$log" >&2
    die "GVSOC run failed (status $rc): see $log"
  }
}

gvsoc_bench() {
  local sdk="$1" model="$2" out="$3"
  [ -n "$model" ] && [ -f "$model" ] || die "bench: model '$model' not found"
  [ -n "$out" ] || die "bench needs --out OUT"
  model="$(cd "$(dirname "$model")" && pwd)/$(basename "$model")"
  mkdir -p "$out"
  out="$(cd "$out" && pwd)"
  local nn shape
  nn="$(host_scout_nn)"
  shape="$(model_input_shape "$nn" "$model")" || die "scout-nn info $model failed"
  # shellcheck disable=SC2086
  python3 "$root/tools/gap8/gvsoc_bench.py" input --shape $shape --out "$out"
  "$nn" run "$model" --input "$out/input.npy" --out "$out/host" >"$out/host.log" 2>&1 ||
    die "host engine failed: see $out/host.log"
  local elf
  elf="$(build_image "$model" "$out/input.bin")"
  echo "gvsoc.sh: running $(basename "$model") on GVSOC (ai_deck)"
  run_gvsoc "$elf" "$out/gvsoc-work" "$out/gvsoc.log"
  python3 "$root/tools/gap8/gvsoc_bench.py" report --log "$out/gvsoc.log" --host "$out/host" \
    --model "$(basename "$model")" --out "$out/gvsoc.json"
}
