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
# Installed without their recommended packages: paraview-dev's (through paraview) recommend
# python3-paraview, which removes python3-vtk9 and libvtk9-dev. The plugin's tests unpack
# python3-paraview into the build tree instead (paraview/cmake/FleetParaViewPython.cmake).
# Qt's help and XML tools build the plugin's pages for ParaView's Help browser.
FLEET_APT_PACKAGES_NO_RECOMMENDS=(
  paraview-dev
  qttools5-dev
  qttools5-dev-tools
  qtxmlpatterns5-dev-tools
)

# The packages of the arguments that are not installed, one per line.
fleet_missing_packages() {
  local pkg
  for pkg in "$@"; do
    if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q 'install ok installed'; then
      echo "$pkg"
    fi
  done
}

# apt-get install "$@", after checking with a simulated run that it removes no package; when it
# would, nothing is installed and the packages are named.
fleet_apt_install_removing_nothing() {
  local removed
  removed="$("${sudo[@]}" apt-get install -s "$@" | sed -n 's/^Remv \([^ ]*\).*/\1/p')"
  if [ -n "$removed" ]; then
    echo "fleet: apt-get install $* would remove: $(echo $removed); installing nothing." >&2
    echo "fleet: install the packages yourself, or turn off what needs them (docs/building.md)." >&2
    return 1
  fi
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y "$@"
}

fleet_install_deps() {
  local -a missing=() missing_no_recommends=()
  mapfile -t missing < <(fleet_missing_packages "${FLEET_APT_PACKAGES[@]}")
  mapfile -t missing_no_recommends < <(fleet_missing_packages "${FLEET_APT_PACKAGES_NO_RECOMMENDS[@]}")
  # The plugin's build downloads python3-paraview (apt-get download), which needs the package
  # lists to know it.
  local need_lists=0 policy
  # Captured first: under pipefail, grep -q closing the pipe early would fail the pipeline.
  policy="$(apt-cache policy python3-paraview 2>/dev/null || true)"
  if ! grep -q 'Candidate: [0-9]' <<< "$policy"; then
    need_lists=1
  fi
  if [ "${#missing[@]}" -eq 0 ] && [ "${#missing_no_recommends[@]}" -eq 0 ] && [ "$need_lists" -eq 0 ]; then
    return 0
  fi
  if [ "${#missing[@]}" -gt 0 ] || [ "${#missing_no_recommends[@]}" -gt 0 ]; then
    echo "fleet: installing missing packages: ${missing[*]} ${missing_no_recommends[*]}"
  else
    echo "fleet: updating the package lists (the ParaView plugin's build downloads python3-paraview)"
  fi
  local -a sudo=()
  if [ "$(id -u)" -ne 0 ]; then
    if ! command -v sudo >/dev/null 2>&1; then
      echo "fleet: not root and sudo is not available; install as root: apt-get install ${missing[*]}" \
           "and apt-get install --no-install-recommends ${missing_no_recommends[*]}" >&2
      return 1
    fi
    sudo=(sudo)
  fi
  "${sudo[@]}" apt-get update
  if [ "${#missing[@]}" -gt 0 ]; then
    fleet_apt_install_removing_nothing "${missing[@]}"
  fi
  if [ "${#missing_no_recommends[@]}" -gt 0 ]; then
    fleet_apt_install_removing_nothing --no-install-recommends "${missing_no_recommends[@]}"
  fi
}

# Run directly rather than sourced: install now.
if [ "${BASH_SOURCE[0]}" = "$0" ]; then
  set -euo pipefail
  fleet_install_deps
fi
