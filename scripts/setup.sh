#!/usr/bin/env bash
# Installs the Debian 12 packages egress needs to build, test and report. Idempotent.
set -euo pipefail
packages=(build-essential cmake git libeigen3-dev libnlopt-cxx-dev libnlopt-dev nlohmann-json3-dev
          libcli11-dev libgtest-dev libgmock-dev libbenchmark-dev
          pkg-config libplplot-dev plplot-driver-cairo fonts-dejavu-core
          libpng-dev chromium   # egress-report (PLplot) and its browser test (PNG decoding, Chromium)
          clang libomp-dev      # the libFuzzer targets (scripts/fuzz.sh, CI)
          clang-format          # the format check (scripts/check-format.sh, CI)
          pybind11-dev python3-dev python3-pytest python3-numpy python3-pandas   # import egress
          python3-matplotlib python3-setuptools python3-pip python3-venv         # and its example
          slurm-wlm munge parallel)   # studies on a cluster: a one-node Slurm in the tests
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update
  apt-get install -y --no-install-recommends "${missing[@]}"
fi
