#!/usr/bin/env bash
# The main job on the bundled reference car (docs/architecture.md): installs what is
# missing, builds, and runs `steercal pipeline`: the kinematic sweep, the eq. 19 and eq. 20
# fits, C_r(V), the NLopt tuning of Model 4 against Model 1, the validation runs, the Fig. 4
# timing table and out/report.html. A rerun skips the stages whose inputs have not changed.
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

# The design position of both front corners, for reading alongside the report.
"$steercal" corner --vehicle "$vehicle" --rack 0 --height 0 | tee "$out/design_corner.txt"
"$steercal" pipeline --vehicle "$vehicle" --out "$out"

echo
echo "demo done; open $out/report.html (and $out/report/characteristics.md for the kinematics)"
