#!/usr/bin/env bash
# The whole test suite: installs what is missing, builds (Release, warnings as errors) and
# runs every test with ctest. STEERCAL_SANITIZE=1 builds a Debug configuration with address
# and undefined-behaviour sanitizers in build-sanitize/ instead.
set -euo pipefail
STEERCAL_ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
source "$STEERCAL_ROOT/scripts/common.sh"

steercal_install_dependencies
# The tree must be formatted as .clang-format says, with the clang-format Debian ships.
bash "$STEERCAL_ROOT/scripts/format.sh" --check
if [ "${STEERCAL_SANITIZE:-0}" = 1 ]; then
  build_dir="$STEERCAL_ROOT/build-sanitize"
  steercal_configure "$build_dir" -DCMAKE_BUILD_TYPE=Debug -DSTEERCAL_SANITIZE=ON -DSTEERCAL_WERROR=ON
else
  build_dir="$STEERCAL_ROOT/build"
  steercal_configure "$build_dir" -DSTEERCAL_WERROR=ON
fi
steercal_compile "$build_dir"
ctest --test-dir "$build_dir" --output-on-failure --parallel "$(nproc)"
