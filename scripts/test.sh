#!/usr/bin/env bash
# Sets up, builds everything (engine, scr, scr-studio, tests) and runs all tests with ctest.
# Real 7-Scenes test frames are used when SCR_TEST_DATA points at them (CI: ../shared/data); otherwise
# those tests skip with a message. GUI tests run scr-studio under Xvfb.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${SCR_BUILD_DIR:-$root/build}"
"$root/scripts/build.sh" "$@"
cd "$build"
ctest --output-on-failure -j"${SCR_JOBS:-2}"
