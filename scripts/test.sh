#!/usr/bin/env bash
# Sets up (Debian packages), builds, and runs the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cmake --preset default
cmake --build --preset default
# The corpus (label corpus) runs on its own: `ctest --preset default -L corpus`;
# CI runs its subset (label corpus_ci, tests/corpus/CMakeLists.txt) after the rest.
ctest --preset default -LE corpus
ctest --preset default -L corpus_ci
