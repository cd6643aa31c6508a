#!/usr/bin/env bash
# Sets up, builds and runs the main job on the bundled data; says where the results are.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)"
./build/egress-sim studies/run.json
echo "Results: $(pwd)/results/m151_default/ (summary.json, history.csv, bank.csv, inputs.json)"
