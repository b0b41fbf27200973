#!/usr/bin/env bash
# The main job on the bundled reference car: installs what is missing, builds, validates the
# vehicle file, and writes the kinematic sweep of the front suspension, its JSON sidecar and
# the characteristics report (with plots) to out/.
set -euo pipefail
STEERCAL_ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
source "$STEERCAL_ROOT/scripts/common.sh"

steercal_install_dependencies
# The same build directory and options as scripts/test.sh, building only what the demo runs.
steercal_configure "$STEERCAL_ROOT/build" -DSTEERCAL_WERROR=ON
steercal_compile "$STEERCAL_ROOT/build" steercal

steercal="$STEERCAL_ROOT/build/apps/steercal"
vehicle="$STEERCAL_ROOT/data/vehicles/reference.yaml"
out="$STEERCAL_ROOT/out"
mkdir -p "$out"

"$steercal" check --vehicle "$vehicle"
"$steercal" corner --vehicle "$vehicle" --rack 0 --height 0 | tee "$out/design_corner.txt"
# Full rack travel, ±80 mm of LCA_U travel, ±6° of roll.
"$steercal" sweep --vehicle "$vehicle" \
  --rack=-74.5mm:74.5mm:41 --height=-80mm:80mm:21 --roll=-6deg:6deg:11 \
  --out "$out/sweep.csv" --report "$out/report"

echo
echo "demo done; see $out/report/characteristics.md"
