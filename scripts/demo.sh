#!/usr/bin/env bash
# Quick start: installs what is missing, builds the fleet command (Release, in build/release) and
# runs "fleet demo" with this script's arguments. Works from any directory.
set -euo pipefail
caller_dir="$PWD"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
source scripts/install-deps.sh
fleet_install_deps

cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release
cmake --build build/release -j2 --target fleet_cli
# Run from the caller's directory, so that output files (and relative paths given as arguments)
# land where the user ran the script.
cd "$caller_dir"
exec "$root/build/release/src/cli/fleet" demo "$@"
