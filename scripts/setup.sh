#!/usr/bin/env bash
# Installs the Debian 12 packages stipple needs to build, test and benchmark.
# Idempotent: runs apt-get only when a package is missing, and `apt-get update` only then.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libcgal-dev libgmp-dev libmpfr-dev libboost-dev
  libopenimageio-dev openimageio-tools libopencv-dev libcairo2-dev libpng-dev zlib1g-dev
  libjpeg62-turbo-dev libtiff-dev libwebp-dev
  libtomlplusplus-dev libcli11-dev libtbb-dev libspdlog-dev libfmt-dev
  libgtest-dev libgmock-dev libbenchmark-dev
)
if [[ "${1:-}" == "--test" ]]; then
  # Real consumers of the outputs used by the end-to-end tests; clang with libFuzzer and the
  # sanitizer runtimes for scripts/fuzz.sh.
  packages+=(chromium poppler-utils inkscape clang libclang-rt-dev)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}" >&2
  SUDO=""
  if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
