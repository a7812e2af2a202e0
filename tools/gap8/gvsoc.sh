#!/usr/bin/env bash
# GreenWaves' GAP8 simulator GVSOC, as a developer tool (not a CI dependency).
#
#   tools/gap8/gvsoc.sh --sdk DIR                            build GVSOC once into build/gvsoc
#   tools/gap8/gvsoc.sh --sdk DIR bench MODEL.bin --out OUT [--cores N]
#                                                            run the engine on GVSOC (ai_deck):
#       N = 0 (default) the reference path on the fabric controller, 1..8 the tiled path with
#       its tiles on N cluster cores; writes OUT/gvsoc.json
#
# DIR is a checkout of GreenWaves-Technologies/gap_sdk (outside this repository; nothing of it is
# copied here). The build runs the SDK's own make files with the build and install folders moved
# to build/gvsoc, in a Python venv of its own (build/gvsoc/venv, pins below). Idempotent: a built
# GVSOC (build/gvsoc/.built) is not rebuilt. See docs/gvsoc.md.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
out_base="$root/build/gvsoc"
jobs="${SCOUT_GVSOC_JOBS:-2}"

die() {
  echo "gvsoc.sh: $*" >&2
  exit 2
}

usage() {
  sed -n '3,8p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//' >&2
  exit 2
}

# --- checks ---------------------------------------------------------------------------------
check_sdk() {
  local sdk="$1"
  [ -d "$sdk" ] || die "--sdk $sdk: no such directory"
  local need
  for need in configs/ai_deck.sh gvsoc/gvsoc-build gvsoc/gvsoc/Makefile gvsoc/gvsoc_gap/Makefile \
    gap8/rtos/pulp/archi_pulp/include utils/gapy/gapy; do
    [ -e "$sdk/$need" ] || die "--sdk $sdk is not a gap_sdk checkout (missing $need)"
  done
}

check_host_tools() {
  local missing=() t
  for t in make g++ scons python3; do
    command -v "$t" >/dev/null 2>&1 || missing+=("$t")
  done
  local h
  for h in /usr/include/SDL2/SDL.h /usr/include/SDL2/SDL_ttf.h /usr/include/sndfile.h /usr/include/zlib.h; do
    [ -e "$h" ] || missing+=("$h")
  done
  if [ "${#missing[@]}" -gt 0 ]; then
    die "missing: ${missing[*]} (Debian: apt-get install build-essential cmake scons python3-venv" \
      "libsdl2-dev libsdl2-ttf-dev libsndfile1-dev zlib1g-dev)"
  fi
  python3 -c 'import sys; sys.exit(0 if sys.version_info < (3, 12) else 1)' ||
    die "python3 must be <= 3.11 (the SDK's scripts import 'imp')"
}

# --- environment ----------------------------------------------------------------------------
make_venv() {
  local venv="$out_base/venv"
  if [ ! -x "$venv/bin/python" ] || [ ! -e "$venv/.pins-ok" ]; then
    python3 -m venv "$venv"
    "$venv/bin/python" -m pip install --disable-pip-version-check -q pyelftools prettytable==0.7.2 \
      'pexpect<5' configparser argcomplete requests six kconfiglib
    touch "$venv/.pins-ok"
  fi
}

# Sources the SDK's ai_deck configuration, then moves its install folder to build/gvsoc/install.
sdk_env() {
  local sdk="$1"
  export GAP_RISCV_GCC_TOOLCHAIN="$out_base/no-gap-toolchain"
  set +u
  # shellcheck disable=SC1091
  source "$sdk/configs/ai_deck.sh" >/dev/null
  set -u
  export INSTALL_DIR="$out_base/install/workstation"
  export TARGET_INSTALL_DIR="$out_base/install/target"
  export BUILD_DIR="$out_base/sdk-build"
  export PULP_SDK_INSTALL="$INSTALL_DIR" GVSOC_PATH="$INSTALL_DIR/python"
  export PULP_CONFIGS_PATH="$INSTALL_DIR/configs"
  export PATH="$out_base/venv/bin:$INSTALL_DIR/bin:$sdk/utils/gapy:$PATH"
  export LD_LIBRARY_PATH="$INSTALL_DIR/lib:${LD_LIBRARY_PATH:-}"
  export PYTHONPATH="$INSTALL_DIR/python:${PYTHONPATH:-}"
}

# The GAP models the ai_deck (GAP8, chip gap_rev1) uses: the SDK builds those of every chip
# (GAP9's instruction-set simulator included), which triples the build time on two cores.
gap8_models=(pulp pulp/fll pulp/stdout pulp/itc pulp/timer pulp/soc_eu pulp/udma pulp/hwpe/xne
  pulp/icache_ctrl pulp/cluster pulp/event_unit pulp/mchan pulp/padframe pulp/adv_dbg_unit pulp/pmu
  pulp/chips/gap pulp/efuse pulp/rtc pulp/gpio pulp/chips/gap_rev1 pulp/hwce pulp/hwacc pulp/xip
  vendor/dolphin)

# The steps of the SDK's gvsoc/gvsoc-build plus the two model builds, with our folders.
build_gvsoc() {
  local sdk="$1"
  local inst=(INSTALL_DIR="$INSTALL_DIR" TARGET_INSTALL_DIR="$TARGET_INSTALL_DIR")
  local archi=ARCHI_DIR="$sdk/gap8/rtos/pulp/archi_pulp/include"
  make -C "$sdk/utils/json-tools" all install BUILD_DIR="$BUILD_DIR/json-tools" \
    INSTALL_DIR="$INSTALL_DIR" || return 1
  make -C "$sdk/utils/gap_configs" all_scons BUILD_DIR="$BUILD_DIR/pulp-configs" "${inst[@]}" || return 1
  make -C "$sdk/gap8/gvsoc/dpi-models" build install BUILD_DIR="$BUILD_DIR/archi" "${inst[@]}" || return 1
  make -C "$sdk/gvsoc/runner" sdk.build BUILD_DIR="$BUILD_DIR/gvsoc" "${inst[@]}" || return 1
  make -j"$jobs" -C "$sdk/gvsoc/gvsoc" build "$archi" BUILD_DIR="$BUILD_DIR/gvsoc" "${inst[@]}" || return 1
  make -j"$jobs" -C "$sdk/gvsoc/gvsoc_gap" build "$archi" BUILD_DIR="$BUILD_DIR/gvsoc_gap" "${inst[@]}" \
    VP_DIRS="${gap8_models[*]}"
}

ensure_built() {
  local sdk="$1"
  if [ -e "$out_base/.built" ] && [ "$(cat "$out_base/.built")" = "$sdk" ]; then
    return 0
  fi
  check_host_tools
  mkdir -p "$out_base"
  make_venv
  sdk_env "$sdk"
  echo "gvsoc.sh: building GVSOC (-j$jobs, about 10 minutes on 2 cores): log in $out_base/build.log"
  if ! build_gvsoc "$sdk" >"$out_base/build.log" 2>&1; then
    tail -n 20 "$out_base/build.log" >&2
    die "GVSOC build failed: see $out_base/build.log"
  fi
  echo "$sdk" >"$out_base/.built"
  echo "gvsoc.sh: GVSOC built in $out_base"
}

# --- main -----------------------------------------------------------------------------------
sdk=""
cmd=""
model=""
out=""
cores=0
while [ $# -gt 0 ]; do
  case "$1" in
    --sdk) sdk="${2:-}"; shift 2 || usage ;;
    --out) out="${2:-}"; shift 2 || usage ;;
    --cores) cores="${2:-}"; shift 2 || usage ;;
    bench) cmd=bench; model="${2:-}"; shift 2 || usage ;;
    -h | --help) usage ;;
    *) die "unknown argument '$1'" ;;
  esac
done
[ -n "$sdk" ] || usage
case "$cores" in
  [0-8]) ;;
  *) die "--cores must be 0..8" ;;
esac
sdk="$(cd "$sdk" && pwd)" || die "--sdk: cannot enter directory"
check_sdk "$sdk"
ensure_built "$sdk"
if [ "$cmd" = bench ]; then
  # shellcheck source=tools/gap8/gvsoc_bench.sh
  source "$root/tools/gap8/gvsoc_bench.sh"
  sdk_env "$sdk"
  gvsoc_bench "$sdk" "$model" "$out"
fi
