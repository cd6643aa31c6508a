#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, AddressSanitizer + UndefinedBehaviorSanitizer) and runs
# each for a fixed time from a seed corpus of the bundled inputs. Any crash, sanitizer report,
# leak or exception other than an input error fails the script (the reproducer is left in
# build-fuzz/). Usage: scripts/fuzz.sh [SECONDS_PER_TARGET (default 30)]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-30}"
bash scripts/setup.sh
dir=build-fuzz
cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DEGRESS_BUILD_FUZZ=ON -DEGRESS_BUILD_TESTS=OFF -DEGRESS_BUILD_BENCH=OFF >/dev/null
cmake --build "$dir" -j"$(nproc)" --target fuzz_run_loader fuzz_design_loader
# Seeds: the bundled runs and designs, and the bad-input fixtures of the tests.
rm -rf "$dir/corpus"
mkdir -p "$dir/corpus/run" "$dir/corpus/design"
cp studies/run.json studies/amphibian_run.json tests/cli/data/*.json tests/cli/data/bad/*.json "$dir/corpus/run/"
cp studies/grid.json studies/lhs.json "$dir/corpus/design/"
export ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
export LSAN_OPTIONS="suppressions=$PWD/.ci/lsan.supp:print_suppressions=0"
for target in run design; do
  log="$dir/fuzz_${target}.log"
  if ! (cd "$dir" && "./fuzz/fuzz_${target}_loader" -max_total_time="$seconds" -max_len=8192 -timeout=10 \
          -rss_limit_mb=2048 -dict=../fuzz/json.dict -print_final_stats=1 "corpus/$target") >"$log" 2>&1; then
    cat "$log"
    echo "fuzz: fuzz_${target}_loader found a problem (reproducer: $dir/crash-*, $dir/leak-*, $dir/timeout-*)" >&2
    exit 1
  fi
  grep -E "^Done|number_of_executed_units|new_units_added" "$log"
done
echo "fuzz: both targets ran ${seconds} s without a finding"
