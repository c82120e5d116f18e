# Installs the Debian packages Fleet needs to build, test and benchmark, but only those that are
# missing: when everything is present it does nothing (no apt-get update, no sudo).
#
# Sourced by scripts/demo.sh and scripts/test.sh, which then call fleet_install_deps. It can also
# be run on its own: bash scripts/install-deps.sh

# One package per line; keep it in step with cmake/FleetDependencies.cmake.
FLEET_APT_PACKAGES=(
  cmake
  g++
  make
  pkg-config
  libvtk9-dev
  libtbb-dev
  libopenvdb-dev
  libboost-iostreams-dev
  zlib1g-dev
  googletest
  libgtest-dev
  libbenchmark-dev
  nlohmann-json3-dev
  libcli11-dev
  xvfb
  xauth
  libgl1-mesa-dri
  libglfw3-dev
  libglew-dev
  python3
  python3-dev
  python3-vtk9
  pybind11-dev
  python3-numpy
  python3-pytest
  python3-skimage
  python3-nibabel
  python3-pip
  python3-setuptools
  python3-venv
  gnuplot-nox
  insighttoolkit5-examples
  clang
  libclang-rt-14-dev
  libopenmpi-dev
  openmpi-bin
)

fleet_install_deps() {
  local pkg
  local -a missing=()
  for pkg in "${FLEET_APT_PACKAGES[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q 'install ok installed'; then
      missing+=("$pkg")
    fi
  done
  if [ "${#missing[@]}" -eq 0 ]; then
    return 0
  fi
  echo "fleet: installing missing packages: ${missing[*]}"
  local -a sudo=()
  if [ "$(id -u)" -ne 0 ]; then
    if ! command -v sudo >/dev/null 2>&1; then
      echo "fleet: not root and sudo is not available; install as root: apt-get install ${missing[*]}" >&2
      return 1
    fi
    sudo=(sudo)
  fi
  "${sudo[@]}" apt-get update
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y "${missing[@]}"
}

# Run directly rather than sourced: install now.
if [ "${BASH_SOURCE[0]}" = "$0" ]; then
  set -euo pipefail
  fleet_install_deps
fi
