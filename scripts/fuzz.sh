#!/usr/bin/env bash
# Fuzzes Fleet with libFuzzer: builds the fuzz targets with clang (build/fuzz, FLEET_SANITIZER=
# fuzzer: coverage, address and undefined-behaviour instrumentation of Fleet's own code; VTK and
# OpenVDB, which the readers call, are Debian's uninstrumented libraries) and runs each for a fixed
# time on a scratch copy of its seed corpus (fuzz/corpus/<target>): fuzz_contour (the core against
# brute force) and one target per volume reader, fuzz_read_<format> for vti, vtk, mha, nrrd,
# nifti, raw, dicom and vdb (mutated files; fuzz/read_harness.h). A crash is copied into
# fuzz/regressions/<target>/, which the test suite replays from then on, and the script fails.
#
#   bash scripts/fuzz.sh [SECONDS_PER_TARGET] [TARGET...]   (default 60, every target)
#
# With FLEET_FUZZ_SEED=N the runs are reproducible: a fixed seed and a fixed number of inputs per
# target (the runs table below, sized so that each target takes at most about 40 s on a loaded
# 2-core machine and all of them about 5 minutes; SECONDS stays a time limit), so that CI tries
# exactly the inputs a developer tried before pushing. Without it, each run explores anew (a fresh
# random seed, which libFuzzer prints).
#
# With FLEET_FUZZ_GROW=1 (the unseeded campaign, docs/testing.md): after each run, the inputs it
# found that add coverage are merged into fuzz/corpus/<target> with -merge=1 (only those that
# bring new features are kept), to be committed when the corpus grew. The script prints the
# figures to record: the seed, inputs run, coverage (cov: edges, ft: features) and corpus size.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
seconds="${1:-60}"
source scripts/install-deps.sh
fleet_install_deps

build=build/fuzz
mkdir -p build
# Two campaigns at once (one target each, on a 2-core machine) share the build: one configures
# and builds at a time.
exec 9> "$build.lock"
flock 9
launcher=()
command -v ccache > /dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
CC=clang CXX=clang++ cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo "${launcher[@]}" \
  -DFLEET_SANITIZER=fuzzer -DFLEET_BUILD_TESTS=OFF -DFLEET_BUILD_BENCHMARKS=OFF \
  -DFLEET_ENABLE_VTK=ON -DFLEET_ENABLE_OPENVDB=ON -DFLEET_ENABLE_RENDER=OFF -DFLEET_ENABLE_PYTHON=OFF \
  -DFLEET_ENABLE_OPENMP=OFF > "$build.log" 2>&1 ||
  { cat "$build.log"; exit 1; }
targets=(fuzz_contour fuzz_labels fuzz_read_vti fuzz_read_vtk fuzz_read_mha fuzz_read_nrrd
         fuzz_read_nifti fuzz_read_raw fuzz_read_dicom fuzz_read_vdb)
[ "$#" -gt 1 ] && targets=("${@:2}")
# Inputs per target under FLEET_FUZZ_SEED (measured: docs/testing.md, "Fuzzing").
declare -A runs=([fuzz_contour]=10000 [fuzz_labels]=1000 [fuzz_read_vti]=8000
                 [fuzz_read_vtk]=8000 [fuzz_read_mha]=8000 [fuzz_read_nrrd]=8000
                 [fuzz_read_nifti]=8000 [fuzz_read_raw]=40000 [fuzz_read_dicom]=2000
                 [fuzz_read_vdb]=60000)
cmake --build "$build" -j2 --target "${targets[@]}" >> "$build.log" 2>&1 || { tail -50 "$build.log"; exit 1; }
flock -u 9

status=0
for t in "${targets[@]}"; do
  work="$(mktemp -d)"
  mkdir -p "$work/corpus" "$work/artifacts" "fuzz/regressions/$t"
  # The seeds go in as a list in name order, the corpus folder starting empty: libFuzzer takes a
  # folder's files in directory order, which differs between file systems, and under a fixed
  # seed the order decides which inputs are tried.
  # The seeded runs (CI) start from the hand-made seeds only (seed*), so that what they try does
  # not move as campaigns grow the corpus; a campaign starts from the whole corpus. The list goes
  # in a file (-seed_inputs=@FILE): a grown corpus's names overflow one argument.
  pattern='*'
  [ -n "${FLEET_FUZZ_SEED:-}" ] && pattern='seed*'
  # No newline after the last name: libFuzzer would take it as part of that file's name.
  find "$root/fuzz/corpus/$t" -type f -name "$pattern" | LC_ALL=C sort | paste -sd, - |
    tr -d '\n' > "$work/seeds"
  echo "fleet fuzz: $t for ${seconds}s"
  # The readers' target runs without leak detection (memory errors are still caught): VTK's
  # bundled MetaIO leaks a buffer on some corrupt .mha headers, and OpenVDB keeps a one-time
  # registry allocation; neither is Fleet's memory.
  leaks=1
  [[ "$t" == fuzz_read_* ]] && leaks=0
  # A .vdb holds at least a 5-4-3 tree's node masks (about 10 KB); every other seed is < 2 KB.
  max_len=4096
  [ "$t" = fuzz_read_vdb ] && max_len=16384
  fixed=()
  if [ -n "${FLEET_FUZZ_SEED:-}" ]; then
    fixed=(-seed="$FLEET_FUZZ_SEED" -runs="${runs[$t]}")
    # The readers see the scratch folder's path (fuzz/read_harness.cpp): a fixed one.
    export FLEET_FUZZ_SCRATCH="/tmp/fleet-fuzz-seeded-$t"
  fi
  start=$SECONDS
  if ! ASAN_OPTIONS="detect_leaks=$leaks" "$build/fuzz/$t" "${fixed[@]}" -detect_leaks="$leaks" -max_total_time="$seconds" -max_len="$max_len" -timeout=10 -rss_limit_mb=4096 \
      -print_final_stats=1 -artifact_prefix="$work/artifacts/" -seed_inputs=@"$work/seeds" "$work/corpus" 2> "$work/log"; then
    tail -40 "$work/log"
    for f in "$work/artifacts"/*; do
      [ -e "$f" ] || continue
      cp "$f" "fuzz/regressions/$t/$(basename "$f")"
      echo "fleet fuzz: $t found $(basename "$f"): kept in fuzz/regressions/$t (replayed by ctest)"
    done
    status=1
  else
    grep -E "stat::number_of_executed_units|stat::peak_rss_mb" "$work/log" || true
    echo "fleet fuzz: $t took $((SECONDS - start)) s"
  fi
  grep -m1 -E "^INFO: Seed: " "$work/log" || true
  # The last status line: inputs run, coverage (edges), features, corpus size.
  grep -E "^#[0-9]+" "$work/log" | tail -1 || true
  if [ "${FLEET_FUZZ_GROW:-0}" = 1 ]; then
    before=$(find "fuzz/corpus/$t" -type f | wc -l)
    ASAN_OPTIONS="detect_leaks=0" "$build/fuzz/$t" -merge=1 -max_len="$max_len" -timeout=10 \
      -rss_limit_mb=4096 "fuzz/corpus/$t" "$work/corpus" > "$work/merge.log" 2>&1 ||
      { tail -20 "$work/merge.log"; status=1; }
    grep -E "MERGE-OUTER: [0-9]+ new files" "$work/merge.log" || true
    echo "fleet fuzz: $t corpus $before -> $(find "fuzz/corpus/$t" -type f | wc -l) files (fuzz/corpus/$t)"
  fi
  rm -rf "$work"
done
exit "$status"
