#!/usr/bin/env bash
# Installs the Debian packages (scripts/install-deps.sh), then configures and builds into $SCR_BUILD_DIR
# (default: build/). Extra arguments go to CMake, e.g. scripts/build.sh -DSCR_BUILD_GUI=OFF.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${SCR_BUILD_DIR:-$root/build}"
# ccache: paths relative to the checkout, so that every clone of the repository shares the cache.
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$root}"
gui_flag=""
for a in "$@"; do [ "$a" = "-DSCR_BUILD_GUI=OFF" ] && gui_flag="--no-gui"; done
"$root/scripts/install-deps.sh" $gui_flag
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release "$@" > "$build.cmake.log" 2>&1 || { cat "$build.cmake.log"; exit 1; }
cmake --build "$build" -j"${SCR_JOBS:-2}"
