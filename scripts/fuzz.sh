#!/usr/bin/env bash
# Fuzzes Fleet with libFuzzer: builds the fuzz targets with clang (build/fuzz, FLEET_SANITIZER=
# fuzzer: coverage, address and undefined-behaviour instrumentation of Fleet's own code; VTK and
# OpenVDB, which the readers call, are Debian's uninstrumented libraries) and runs each for a fixed
# time on a scratch copy of its seed corpus (fuzz/corpus/<target>): fuzz_contour (the core against
# brute force) and fuzz_read_volume (every volume reader on mutated files). A crash is copied into
# fuzz/regressions/<target>/, which the test suite replays from then on, and the script fails.
#
#   bash scripts/fuzz.sh [SECONDS_PER_TARGET]   (default 60)
#
# With FLEET_FUZZ_SEED=N the runs are reproducible: a fixed seed and a fixed number of inputs per
# target (fuzz_contour 20000, fuzz_read_volume 3000; SECONDS stays a time limit), so that CI tries
# exactly the inputs a developer tried before pushing. Without it, each run explores anew.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
seconds="${1:-60}"
source scripts/install-deps.sh
fleet_install_deps

build=build/fuzz
CC=clang CXX=clang++ cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DFLEET_SANITIZER=fuzzer -DFLEET_BUILD_TESTS=OFF -DFLEET_BUILD_BENCHMARKS=OFF \
  -DFLEET_ENABLE_VTK=ON -DFLEET_ENABLE_OPENVDB=ON -DFLEET_ENABLE_RENDER=OFF -DFLEET_ENABLE_PYTHON=OFF \
  -DFLEET_ENABLE_OPENMP=OFF > "$build.log" 2>&1 ||
  { cat "$build.log"; exit 1; }
targets=(fuzz_contour fuzz_read_volume)
cmake --build "$build" -j2 --target "${targets[@]}" >> "$build.log" 2>&1 || { tail -50 "$build.log"; exit 1; }

status=0
for t in "${targets[@]}"; do
  work="$(mktemp -d)"
  mkdir -p "$work/corpus" "$work/artifacts" "fuzz/regressions/$t"
  cp fuzz/corpus/"$t"/* "$work/corpus/"
  echo "fleet fuzz: $t for ${seconds}s"
  # The readers' target runs without leak detection (memory errors are still caught): VTK's
  # bundled MetaIO leaks a buffer on some corrupt .mha headers, and OpenVDB keeps a one-time
  # registry allocation; neither is Fleet's memory.
  leaks=1
  [ "$t" = fuzz_read_volume ] && leaks=0
  fixed=()
  if [ -n "${FLEET_FUZZ_SEED:-}" ]; then
    runs=20000
    [ "$t" = fuzz_read_volume ] && runs=3000
    fixed=(-seed="$FLEET_FUZZ_SEED" -runs="$runs")
  fi
  if ! ASAN_OPTIONS="detect_leaks=$leaks" "$build/fuzz/$t" "${fixed[@]}" -detect_leaks="$leaks" -max_total_time="$seconds" -max_len=4096 -timeout=10 -rss_limit_mb=4096 \
      -print_final_stats=1 -artifact_prefix="$work/artifacts/" "$work/corpus" 2> "$work/log"; then
    tail -40 "$work/log"
    for f in "$work/artifacts"/*; do
      [ -e "$f" ] || continue
      cp "$f" "fuzz/regressions/$t/$(basename "$f")"
      echo "fleet fuzz: $t found $(basename "$f"): kept in fuzz/regressions/$t (replayed by ctest)"
    done
    status=1
  else
    grep -E "stat::number_of_executed_units|stat::peak_rss_mb" "$work/log" || true
  fi
  rm -rf "$work"
done
exit "$status"
