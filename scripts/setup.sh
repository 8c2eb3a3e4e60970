#!/usr/bin/env bash
# Installs the Debian 12 packages hydroservo builds and tests with (DESIGN.md section 5).
# Safe to run again: apt-get skips what is already installed.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config ccache clang-format python3 time
  libeigen3-dev libboost-dev libsundials-dev libtomlplusplus-dev nlohmann-json3-dev
  libcli11-dev libfmt-dev libgtest-dev libgmock-dev libbenchmark-dev libnlopt-cxx-dev
  gnuplot-nox chromium gcc-avr avr-libc simavr clang libclang-rt-14-dev
  libsimavr-dev libssl-dev
  pybind11-dev python3-pybind11 python3-numpy python3-scipy python3-pytest python3-matplotlib
  gputils gpsim bison flex texinfo dpkg-dev xz-utils
  slurmctld slurmd slurm-client munge parallel
  mkdocs mkdocs-material python3-pymdownx libjs-mathjax help2man
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
echo "setup: installing ${missing[*]}"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
