#!/usr/bin/env bash
# Installs the Debian packages the project builds and tests with. Idempotent: apt-get runs only
# when something is missing. Run as root on Debian 12 (or with sudo available).
set -euo pipefail

PACKAGES=(
  cmake ninja-build gcc g++ make git pkg-config python3 python3-venv
  gcc-arm-none-eabi binutils-arm-none-eabi libnewlib-arm-none-eabi
  gcc-riscv64-unknown-elf binutils-riscv64-unknown-elf picolibc-riscv64-unknown-elf
  qemu-system-arm qemu-user
  clang clang-format libclang-rt-14-dev
  libbox2d-dev liblcm-dev liblcm-bin libglib2.0-dev libeigen3-dev nlohmann-json3-dev
  libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev libopencv-videoio-dev
  iproute2
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]})); then
  echo "deps: installing ${missing[*]}"
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "deps: all ${#PACKAGES[@]} Debian packages present"
fi
