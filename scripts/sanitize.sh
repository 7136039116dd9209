#!/usr/bin/env bash
# The sanitizer run (issue 18): everything that builds without LibTorch and the GUI (the readers, the
# geometry, the solver, augmentation, evaluation, `scr` without its network commands, and their tests) built
# with AddressSanitizer and UndefinedBehaviorSanitizer (GCC's, with float-cast-overflow, which catches a
# double too big for its int), then its ctest. Any report stops the run (halt_on_error, no recovery).
# Into $SCR_SANITIZE_DIR (default build-sanitize/); extra arguments go to CMake.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${SCR_SANITIZE_DIR:-$root/build-sanitize}"
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$root}"
"$root/scripts/install-deps.sh" --no-gui
flags="-fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all -fno-omit-frame-pointer -g -O1"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSCR_WITH_TORCH=OFF -DSCR_BUILD_GUI=OFF \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_C_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  "$@" > "$build.cmake.log" 2>&1 || { cat "$build.cmake.log"; exit 1; }
cmake --build "$build" -j"${SCR_JOBS:-2}"
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:abort_on_error=0"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
(cd "$build" && ctest --output-on-failure -j"${SCR_JOBS:-2}")
echo "sanitize.sh: ASan + UBSan build and ctest passed ($build)"
