#!/usr/bin/env bash
# Sets up, builds and runs the main job on the bundled data: the default study (the M151 over
# bank slopes, soils, water levels, gear ranges and upshift points), then its report; the last
# lines say where the results and the report are (results/m151_grid/, .../report.html).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh --runtime   # only what building and running the programs needs
# No tests or benchmarks (their packages are scripts/test.sh's): scripts/test.sh turns them on.
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DEGRESS_BUILD_TESTS=OFF -DEGRESS_BUILD_BENCH=OFF \
  >/dev/null
# Only the programs the main job runs (tests and benchmarks: scripts/test.sh).
cmake --build build -j"$(nproc)" --target egress-sim egress-study egress-optimize egress-report
./build/egress-study studies/grid.json
./build/egress-report results/m151_grid
