#!/usr/bin/env bash
# Sets up (Debian packages), builds, and runs the main job on a spec
# (default: models/seed-robot.yaml).
set -euo pipefail
cd "$(dirname "$0")/.."
spec=${1:-models/seed-robot.yaml}
scripts/setup.sh
cmake --preset default
cmake --build --preset default
build/default/upright check "$spec"
