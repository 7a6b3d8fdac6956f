#!/usr/bin/env bash
# Sets up (Debian packages), builds, and runs the main job on a spec
# (default: models/seed-robot.yaml): validate the spec, linearise the plant,
# balance the nonlinear plant from 10 degrees under LQR, check that the
# generated controller is fresh, and build the firmware within its budgets.
# (`upright all` — tune, verify MIL/SIL/PIL, report — replaces this once the
# tuner meets the spec's requirements; see the issues.)
set -euo pipefail
cd "$(dirname "$0")/.."
spec=${1:-models/seed-robot.yaml}
scripts/setup.sh
cmake --preset default
cmake --build --preset default
upright=build/default/upright
"$upright" check "$spec"
"$upright" linearize "$spec"
"$upright" simulate "$spec" --controller lqr --initial-tilt-deg 10 --seconds 5 --csv build/default/lqr-10deg.csv
"$upright" generate "$spec" --check
"$upright" build "$spec"
