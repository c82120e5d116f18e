#!/usr/bin/env bash
# Quick start: installs what is missing, builds everything (Release, in build/release) and runs the
# whole test suite. Exits with ctest's status. Works from any directory.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
source scripts/install-deps.sh
fleet_install_deps

cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release
cmake --build build/release -j2
status=0
ctest --test-dir build/release --output-on-failure -j2 || status=$?
exit "$status"
