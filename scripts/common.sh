# Shared by demo.sh and test.sh: install missing Debian packages, configure and build.
# Source it; do not run it.

# Every Debian package the build, the tests, the demo and the report use.
STEERCAL_PACKAGES=(
  g++ cmake ninja-build make ccache pkg-config
  libeigen3-dev libceres-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libfmt-dev libssl-dev
  libgtest-dev libsimbody-dev libnlopt-cxx-dev gnuplot-nox clang-format-14 libsdl2-dev
)

steercal_install_dependencies() {
  local missing=()
  for package in "${STEERCAL_PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" ||
      missing+=("$package")
  done
  if [ ${#missing[@]} -eq 0 ]; then
    return 0
  fi
  echo "installing Debian packages: ${missing[*]}"
  local sudo=()
  [ "$(id -u)" -eq 0 ] || sudo=(sudo)
  "${sudo[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

# steercal_configure BUILD_DIR [extra cmake arguments...]
# A new build directory gets the Ninja generator: unlike Make, it starts a target's
# compiles before the libraries it links are linked, which keeps both cores busy (a cold
# build takes about 10 % less; docs/performance.md). A directory configured before keeps
# its generator, which CMake cannot change.
steercal_configure() {
  local build_dir=$1
  shift
  local generator=()
  [ -f "$build_dir/CMakeCache.txt" ] || generator=(-G Ninja)
  cmake -S "$STEERCAL_ROOT" -B "$build_dir" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release "$@"
}

# steercal_compile BUILD_DIR [targets...]: everything when no target is named.
steercal_compile() {
  local build_dir=$1
  shift
  local targets=()
  for target in "$@"; do targets+=(--target "$target"); done
  cmake --build "$build_dir" --parallel "$(nproc)" "${targets[@]}"
}
