#!/usr/bin/env bash
# Installs every Debian 12 package vbi needs to build, test, render and report.
# Idempotent: packages already present are skipped, and `apt-get update` runs only
# when something has to be installed. Run as root (or with sudo available).
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  clang libclang-rt-14-dev clang-format
  libeigen3-dev libsuitesparse-dev libspectra-dev libopenblas0-pthread
  libosmesa6-dev libpng-dev libjpeg-dev libfreetype-dev fonts-dejavu-core
  libfmt-dev libtomlplusplus-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libtbb-dev libopenmpi-dev openmpi-bin calculix-ccx
  ffmpeg chromium
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ "${#missing[@]}" -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-deps: done"
