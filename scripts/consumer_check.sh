#!/usr/bin/env bash
# The installed package's check (docs/realtime.md, "The library API"): installs BUILD_DIR into
# a staging prefix, builds examples/consumer against it with find_package(steercal), and
# drives one second with it. Run by ctest (test consumer_project).
#   scripts/consumer_check.sh BUILD_DIR WORK_DIR
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir=$1
work=$2
rm -rf "$work"
mkdir -p "$work"
cmake --install "$build_dir" --prefix "$work/prefix" > "$work/install.log"
test -f "$work/prefix/include/steercal/realtime/live_vehicle.hpp"
test -f "$work/prefix/lib/cmake/steercal/steercalConfig.cmake"
cmake -S "$root/examples/consumer" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" \
  -DCMAKE_BUILD_TYPE=Release > "$work/configure.log"
cmake --build "$work/build" > "$work/build.log"
# The library exports its API and hides what it is built on.
if nm -D --defined-only "$work/prefix/lib/libsteercal.so" | grep -q "Eigen\|ceres"; then
  echo "libsteercal.so exports Eigen's or Ceres's symbols" >&2
  exit 1
fi
"$work/build/drive_one_second" "$root/data/vehicles/reference.yaml" \
  "$root/data/maneuvers/drive-80kph.yaml"
# An error crosses the library's boundary as its documented exception, with the file named.
if "$work/build/drive_one_second" "$work/no-such-car.yaml" \
  "$root/data/maneuvers/drive-80kph.yaml" 2> "$work/error.txt"; then
  echo "a missing vehicle file was accepted" >&2
  exit 1
fi
grep -q "^steercal: .*no-such-car.yaml" "$work/error.txt" || {
  echo "the error did not arrive as steercal's, naming the file:" >&2
  cat "$work/error.txt" >&2
  exit 1
}
