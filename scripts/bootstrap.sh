# Sourced by scripts/run and scripts/test: installs what is missing (Debian 12 packages) and
# builds Surfcast in build/ (Release, Ninja). Safe to run again: it only does what is needed.
set -euo pipefail

SURFCAST_ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
SURFCAST_BUILD=${SURFCAST_BUILD:-$SURFCAST_ROOT/build}

# Build tools; the libraries of core and the CPU renderer; GL headers, EGL and OSMesa, and
# Mesa's drivers (llvmpipe) so the GPU renderer runs headless on a machine without a GPU;
# GLFW for windows, and Xvfb so the window tests run without a display; FLINT (exact integers)
# for the tests' certified root oracle; Highway's headers (the CPU renderer's SIMD root finder;
# headers only, nothing of it at run time). ccache: the GL-free build (scripts/test-without-gl)
# and rebuilds reuse the objects that do not change.
SURFCAST_PACKAGES=(
  build-essential cmake ninja-build pkg-config ccache
  libglm-dev libcli11-dev libtomlplusplus-dev libopenimageio-dev libpng-dev libgtest-dev
  libgl-dev libegl-dev libosmesa6-dev libegl-mesa0 libgl1-mesa-dri
  libglfw3-dev xvfb xauth libimgui-dev libstb-dev
  libflint-dev libhwy-dev
)

# The tests' peers (SURFCAST_TEST_PEERS=1, as scripts/test and scripts/test-without-gl set it): surf
# and Singular, which tests/surf_test.sh runs against `surfcast surf` and its compat surf.
SURFCAST_TEST_PACKAGES=(surf-alggeo-nox surf-alggeo-doc singular)

surfcast_install_packages() {
  local missing=() wanted=("${SURFCAST_PACKAGES[@]}")
  [ "${SURFCAST_TEST_PEERS:-0}" = 1 ] && wanted+=("${SURFCAST_TEST_PACKAGES[@]}")
  for p in "${wanted[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "surfcast: installing ${missing[*]}" >&2
  local sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
}

# surfcast_build [CMAKE OPTIONS...]: configures (once) and builds $SURFCAST_BUILD. In CI
# (SURFCAST_WERROR=ON, as .ci/run sets) warnings are errors.
surfcast_build() {
  if [ ! -f "$SURFCAST_BUILD/build.ninja" ]; then
    cmake -S "$SURFCAST_ROOT" -B "$SURFCAST_BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DSURFCAST_WERROR="${SURFCAST_WERROR:-OFF}" "$@" >/dev/null
  fi
  # Two cores on the reference machine: ninja's default job count fits.
  ninja -C "$SURFCAST_BUILD" >&2
}

surfcast_install_packages
[ "${SURFCAST_NO_BUILD:-0}" = 1 ] || surfcast_build
