#!/usr/bin/env bash
# The ThreadSanitizer run (issue 18): everything that builds without LibTorch and the GUI, built with GCC's
# -fsanitize=thread into $SCR_TSAN_DIR (default build-tsan/), then the ctest of the tests whose code runs
# threads: core's job and queue, the solver's RANSAC pool, the synthetic renderer, augmentation, and the
# Studio's worker classes (ui/work/latest_worker.h, tested without the GUI in tests/ui). Any report fails the test
# that raised it (halt_on_error). The training threads and the Studio's tool workers need LibTorch, which is
# not built with TSan here: docs/reliability.md says what that leaves out. Extra arguments go to CMake.
# scripts/test.sh (so CI) runs it after the ASan + UBSan run; SCR_SKIP_TSAN=1 leaves it out there.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${SCR_TSAN_DIR:-$root/build-tsan}"
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$root}"
"$root/scripts/install-deps.sh" --no-gui
flags="-fsanitize=thread -fno-omit-frame-pointer -g -O1"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSCR_WITH_TORCH=OFF -DSCR_BUILD_GUI=OFF \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_C_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=thread" \
  "$@" > "$build.cmake.log" 2>&1 || { cat "$build.cmake.log"; exit 1; }
cmake --build "$build" -j"${SCR_JOBS:-2}"
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1"
(cd "$build" && ctest --output-on-failure -j"${SCR_JOBS:-2}" -R "${SCR_TSAN_TESTS:-^(core|solver|augment|data|ui)\.}")
echo "tsan.sh: ThreadSanitizer build and the ctest of its threaded tests passed ($build)"
