#!/usr/bin/env bash
# The main job on the bundled reference car: installs what is missing, builds, validates the
# vehicle file, writes the kinematic sweep of the front suspension with its JSON sidecar and
# the characteristics report, then fits the steering and camber functions and writes the
# coefficient files and their fit reports, all to out/.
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

# Steering and camber functions (paper §4), road frame, both wheels: eq. 19, eq. 20, and
# eq. 20 with degree 3 in r for comparison. The summary lists every fit's residuals.
for target in delta gamma; do
  "$steercal" fit --sweep "$out/sweep.csv" --form eq19 --target "$target" --side both --frame road \
    --out "$out/coefficients/eq19_$target.json" --report "$out/report/fit"
  "$steercal" fit --sweep "$out/sweep.csv" --form eq20 --target "$target" --side both --frame road \
    --out "$out/coefficients/eq20_$target.json" --report "$out/report/fit"
  "$steercal" fit --sweep "$out/sweep.csv" --form eq20 --degree-r 3 --target "$target" --side both --frame road \
    --out "$out/coefficients/eq20_r3_$target.json" --report "$out/report/fit"
done | tee "$out/fit_summary.txt"

# The reference step steer (DESIGN §7) with every model against Model 1: the paper's
# Fig. 2 and Fig. 3 as measured numbers; Model 4 untuned, with the eq. 20 functions.
"$steercal" compare --vehicle "$vehicle" --maneuver "$STEERCAL_ROOT/data/maneuvers/step-steer-100kph.yaml" \
  --models 1,2,3,4,linear --reference 1 --coeffs "$out/coefficients/eq20" --dt 0.001 --out "$out/compare"

# Calibration (paper §5, DESIGN §6): C_r(V) for eq. 19 from Model 1/Model 4 runs at six
# speeds, and NLopt tuning of eq. 20's roll terms on the step and ramp steers, with the sine
# steer held out.
"$steercal" crv --vehicle "$vehicle" --coeffs "$out/coefficients/eq19" \
  --maneuver "$STEERCAL_ROOT/data/maneuvers/step-steer-100kph.yaml" \
  --out "$out/coefficients/eq19_crv" --report "$out/calibration"
"$steercal" tune --vehicle "$vehicle" --coeffs "$out/coefficients/eq20" \
  --train "$STEERCAL_ROOT/data/maneuvers/step-steer-100kph.yaml,$STEERCAL_ROOT/data/maneuvers/ramp-steer-100kph.yaml" \
  --holdout "$STEERCAL_ROOT/data/maneuvers/sine-steer-80kph.yaml" \
  --out "$out/coefficients/eq20_tuned" --report "$out/calibration"

echo
echo "demo done; see $out/report/characteristics.md, $out/fit_summary.txt, $out/report/fit/, $out/compare/comparison.md, $out/calibration/crv.md and $out/calibration/tuning.md"

