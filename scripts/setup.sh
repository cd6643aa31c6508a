#!/usr/bin/env bash
# Installs the Debian 12 packages egress needs. Idempotent.
# Usage: scripts/setup.sh [--runtime] [--list]
#   (default)  everything the tests need: the runtime set, then test, fuzz, format, Python and
#              cluster packages (scripts/test.sh, scripts/fuzz.sh, CI)
#   --runtime  only what building and running the four programs needs (scripts/run-default.sh)
#   --list     print the packages of the chosen set, one a line, and install nothing
set -euo pipefail
set_name=all
list=0
for arg in "$@"; do
  case "$arg" in
    --runtime) set_name=runtime ;;
    --list) list=1 ;;
    *) echo "scripts/setup.sh: unknown argument '$arg' (usage: scripts/setup.sh [--runtime] [--list])" >&2; exit 2 ;;
  esac
done
runtime=(build-essential cmake git libeigen3-dev libnlopt-cxx-dev libnlopt-dev nlohmann-json3-dev
         libcli11-dev
         pkg-config libplplot-dev plplot-driver-cairo fonts-dejavu-core)   # egress-report (PLplot)
tests=(libgtest-dev libgmock-dev libbenchmark-dev
       libpng-dev chromium   # the report's browser test (PNG decoding, Chromium)
       clang libomp-dev      # the libFuzzer targets (scripts/fuzz.sh, CI)
       clang-format          # the format check (scripts/check-format.sh, CI)
       pybind11-dev python3-dev python3-pytest python3-numpy python3-pandas   # import egress
       python3-matplotlib python3-setuptools python3-pip python3-venv         # and its example
       slurm-wlm munge parallel)   # studies on a cluster: a one-node Slurm in the tests
packages=("${runtime[@]}")
[ "$set_name" = all ] && packages+=("${tests[@]}")
if [ "$list" = 1 ]; then
  printf '%s\n' "${packages[@]}"
  exit 0
fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update
  apt-get install -y --no-install-recommends "${missing[@]}"
fi
