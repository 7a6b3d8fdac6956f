#!/usr/bin/env bash
# Sets up (Debian packages), builds, and runs the main job on a spec
# (default: models/seed-robot.yaml): `upright all`, which tunes the gains,
# generates the fixed-point controller, verifies it (MIL, SIL), builds the
# firmware, runs it on the simulated ATmega328P (PIL: bit-exact controller,
# the closed loop, the fault matrix) and writes generated/<robot>/report.html.
# It stops at the first failing stage with its reason (exit 1: a failed
# requirement or check, 2: bad input); the report of what ran is written
# after a failed check.
set -euo pipefail
cd "$(dirname "$0")/.."
spec=${1:-models/seed-robot.yaml}
scripts/setup.sh
cmake --preset default
cmake --build --preset default
build/default/upright all "$spec"
