#!/usr/bin/env bash
# The project's test command (README): installs what it needs, then configures and builds the
# host, stm32 and gap8 presets, checks formatting and function complexity (lizard), runs every
# host test, runs the shared unit tests on the emulated Cortex-M4F and RV32 and compares their
# logs with the host's, runs the fuzzers for a bounded time, and prints the size reports. Exits non-zero if anything failed.
set -uo pipefail
cd "$(dirname "$0")/../.."
ROOT=$(pwd)
JOBS=${JOBS:-$(nproc)}
FUZZ_SECONDS=${FUZZ_SECONDS:-30}

failures=()
total_passed=0
total_failed=0
step() { echo; echo "==== $*"; }
fail() { failures+=("$1"); echo "FAILED: $1"; }

# ctest wrapper: runs, prints, and adds its counts to the totals.
run_ctest() {
  local dir=$1 label=$2 out
  out=$(ctest --test-dir "$dir" --output-on-failure -j"$JOBS" 2>&1)
  local rc=$?
  echo "$out"
  local line
  line=$(echo "$out" | grep -E "tests passed, [0-9]+ tests failed out of [0-9]+" | tail -1)
  if [ -n "$line" ]; then
    local failed total
    failed=$(echo "$line" | sed -E 's/.* ([0-9]+) tests failed out of ([0-9]+).*/\1/')
    total=$(echo "$line" | sed -E 's/.* ([0-9]+) tests failed out of ([0-9]+).*/\2/')
    total_passed=$((total_passed + total - failed))
    total_failed=$((total_failed + failed))
  fi
  if [ $rc -ne 0 ] || [ -z "$line" ]; then fail "ctest $label"; fi
}

step "dependencies"
bash tools/ci/deps.sh || { echo "cannot install dependencies"; exit 1; }
# The Python tools with TensorFlow (training, evaluation, TFLite comparison): their tests are
# registered only where the venv has them, so CI requires it.
bash tools/nn/venv.sh --train || { echo "cannot install the Python tools (tools/nn/venv.sh --train)"; exit 1; }

step "format check"
bash tools/ci/format_check.sh || fail "format check"

step "complexity (lizard): no orchestrating function over CCN 15 or 80 lines"
bash tools/ci/lizard.sh || fail "complexity"

# Loopback multicast for the udpm (multi-process LCM) tests.
if command -v ip >/dev/null 2>&1; then
  ip link set lo multicast on 2>/dev/null || true
  ip route replace 224.0.0.0/4 dev lo 2>/dev/null || true
fi

for preset in host stm32 gap8; do
  step "configure + build: $preset"
  if cmake --preset "$preset" >"build-$preset.log" 2>&1 && cmake --build --preset "$preset" -j"$JOBS" >>"build-$preset.log" 2>&1; then
    tail -2 "build-$preset.log"
  else
    cat "build-$preset.log" | tail -60
    fail "build $preset"
    continue
  fi
  if [ "$preset" != host ]; then
    step "size report: $preset"
    cmake --build --preset "$preset" --target size-report 2>&1 | grep -v '^\[' || fail "size report $preset"
  fi
  step "tests: $preset"
  run_ctest "build/$preset" "$preset"
done
rm -f build-host.log build-stm32.log build-gap8.log

step "cross-target comparison of unit-test logs"
bash tools/ci/compare_target_logs.sh build/host build/stm32 build/gap8 || fail "cross-target log comparison"

if [ -x tools/size/explore_report.sh ]; then
  step "exploration library: size and stack report (stm32)"
  bash tools/size/explore_report.sh build/stm32 || fail "explore size/stack budget"
fi

step "fuzzing (${FUZZ_SECONDS} s per target)"
if cmake --preset fuzz >build-fuzz.log 2>&1 && cmake --build --preset fuzz --target fuzzers -j"$JOBS" >>build-fuzz.log 2>&1; then
  nf=0
  while IFS=$'\t' read -r bin corpus; do
    [ -n "$bin" ] || continue
    nf=$((nf + 1))
    work="build/fuzz/corpus-$(basename "$bin")"
    rm -rf "$work" && mkdir -p "$work"
    echo "-- $(basename "$bin") (seeds: $corpus)"
    if "$bin" -max_total_time="$FUZZ_SECONDS" -print_final_stats=1 "$work" "$corpus" >"$work.log" 2>&1; then
      grep -E "stat::number_of_executed_units|Done [0-9]+ runs" "$work.log" | tail -2
    else
      tail -40 "$work.log"
      fail "fuzz $(basename "$bin")"
    fi
  done <build/fuzz/fuzzers.txt
  [ "$nf" -gt 0 ] || fail "no fuzz targets"
else
  tail -40 build-fuzz.log
  fail "fuzz build"
fi
rm -f build-fuzz.log

step "summary"
echo "ctest totals over host, stm32 and gap8 (plus one per failed non-ctest step):"
rc=0
if ((${#failures[@]})); then
  printf 'FAILED STEP: %s\n' "${failures[@]}"
  rc=1
else
  echo "all steps passed"
fi
echo "tests: $total_passed passed, $((total_failed + ${#failures[@]})) failed"
exit $rc
