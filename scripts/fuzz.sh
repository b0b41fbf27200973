#!/usr/bin/env bash
# Fuzzes the eight input readers (docs/reliability.md#fuzzing): `scripts/fuzz.sh SECONDS`
# installs what is missing, builds the libFuzzer harnesses of fuzz/ with Clang in
# build-fuzz/, replays the regression inputs of fuzz/regressions/, then runs each harness for
# SECONDS seconds, one after the other. It fails if any harness finds a crash, a sanitizer
# report, a leak, a timeout or an out-of-memory, and says where the reproducer is.
#
# The corpora grow in build-fuzz/corpus/READER/ (seeded from fuzz/corpus/READER/ and the
# bundled data/), so a later run goes on where the last one stopped. STEERCAL_BUILD_JOBS
# sets the build's parallelism (default: every core).
set -euo pipefail
STEERCAL_ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
source "$STEERCAL_ROOT/scripts/common.sh"

if [ $# -ne 1 ] || ! [[ $1 =~ ^[1-9][0-9]*$ ]]; then
  echo "usage: scripts/fuzz.sh SECONDS   (the time each of the eight harnesses runs)" >&2
  exit 2
fi
seconds=$1

# clang does not pull in the sanitizer and libFuzzer runtimes; libclang-rt-14-dev has them
# (libclang_rt.fuzzer-x86_64.a).
STEERCAL_PACKAGES+=(clang libclang-rt-14-dev)
steercal_install_dependencies

build_dir="$STEERCAL_ROOT/build-fuzz"
# RelWithDebInfo: optimised, with the line numbers a sanitizer report's stack needs.
CC=clang CXX=clang++ steercal_configure "$build_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DSTEERCAL_FUZZ=ON -DSTEERCAL_BUILD_TESTS=OFF -DSTEERCAL_WERROR=ON
cmake --build "$build_dir" --parallel "${STEERCAL_BUILD_JOBS:-$(nproc)}" --target steercal_fuzzers

# READER → the bundled files that are also its seeds.
declare -A data_seeds=(
  [vehicle]="$STEERCAL_ROOT/data/vehicles"
  [maneuver]="$STEERCAL_ROOT/data/maneuvers"
  [coefficients]=
  [sweep]=
  [sweep_sidecar]=
  [pipeline_state]=
  [input_packet]=
  [joystick_mapping]="$STEERCAL_ROOT/data/joystick"
)
export UBSAN_OPTIONS=print_stacktrace=1

# seed_corpus CORPUS DIR...: copies the files of each DIR that CORPUS lacks (a seed edited
# since keeps its older copy beside libFuzzer's own inputs, which are named by content).
seed_corpus() {
  local corpus=$1
  shift
  for dir in "$@"; do
    [ -d "$dir" ] || continue
    for file in "$dir"/*; do
      if [ -f "$file" ] && [ ! -e "$corpus/$(basename "$file")" ]; then cp "$file" "$corpus/"; fi
    done
  done
}

failed=()
summary=()
for reader in vehicle maneuver coefficients sweep sweep_sidecar pipeline_state input_packet \
  joystick_mapping; do
  fuzzer="$build_dir/fuzz/fuzz_$reader"
  corpus="$build_dir/corpus/$reader"
  artifacts="$build_dir/artifacts/$reader"
  log="$build_dir/logs/$reader.log"
  mkdir -p "$corpus" "$artifacts" "$(dirname "$log")"

  # Every input that once failed must pass before the search starts.
  regressions="$STEERCAL_ROOT/fuzz/regressions/$reader"
  if compgen -G "$regressions/*" >/dev/null; then
    echo "fuzz_$reader: replaying $(ls "$regressions" | wc -l) regression inputs"
    if ! "$fuzzer" "$regressions"/* >"$log" 2>&1; then
      tail -n 40 "$log"
      echo "fuzz_$reader: a regression input of $regressions fails again (log: $log)" >&2
      failed+=("$reader")
      continue
    fi
  fi

  seed_corpus "$corpus" "$STEERCAL_ROOT/fuzz/corpus/$reader" ${data_seeds[$reader]} "$regressions"

  stamp=$(mktemp)
  echo "fuzz_$reader: $seconds s from $(ls "$corpus" | wc -l) inputs (log: $log)"
  status=0
  TIMEFORMAT="%U %S"
  # An input that takes 10 s is a hang (the seeds take milliseconds); 2 GB is far above what
  # any real file needs.
  { time "$fuzzer" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
      -dict="$STEERCAL_ROOT/fuzz/$reader.dict" -artifact_prefix="$artifacts/" \
      -print_final_stats=1 "$corpus" >"$log" 2>&1; } 2>"$log.time" || status=$?
  cpu=$(awk '{printf "%.0f", $1 + $2}' "$log.time")

  # libFuzzer's reproducers: crash-, leak-, timeout- and oom- files (a slow-unit- file is
  # only a note).
  mapfile -t found < <(find "$artifacts" -newer "$stamp" -type f ! -name 'slow-unit-*')
  rm -f "$stamp"
  done_line=$(grep -E '^#[0-9]+[[:space:]]+DONE' "$log" | tail -n 1 || true)
  summary+=("fuzz_$reader: ${cpu} CPU s; ${done_line:-no DONE line}")
  if [ "$status" -ne 0 ] || [ ${#found[@]} -ne 0 ]; then
    grep -E -A 30 'ERROR: |runtime error|==ABORTING|ALARM|out-of-memory|deadly signal' "$log" |
      head -n 60 || true
    echo "fuzz_$reader: FAILED (exit $status; log: $log)" >&2
    for artifact in "${found[@]}"; do
      echo "  reproducer: $artifact" >&2
      echo "  replay it:  $fuzzer $artifact" >&2
      echo "  minimise:   $fuzzer -minimize_crash=1 -runs=100000 $artifact" >&2
    done
    failed+=("$reader")
  fi
done

printf '%s\n' "${summary[@]}"
if [ ${#failed[@]} -ne 0 ]; then
  echo "fuzzing failed: ${failed[*]}" >&2
  exit 1
fi
echo "fuzzing: no crash, leak, timeout or out-of-memory in ${seconds} s per reader"
