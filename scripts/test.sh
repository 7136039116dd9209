#!/usr/bin/env bash
# Sets up, builds everything (engine, scr, scr-studio, tests) and runs all tests with ctest, then checks the
# sanitizer run (scripts/sanitize.sh: ASan + UBSan, without LibTorch and the GUI, in build-sanitize/;
# SCR_SKIP_SANITIZE=1 leaves it out), then the ThreadSanitizer run of the threaded tests (scripts/tsan.sh, in
# build-tsan/; SCR_SKIP_TSAN=1 leaves it out), then the GPU run's script on this CPU machine
# (scripts/gpu/check-on-cpu.sh: it builds and tests again in build-gpu-check/ against the Debian packages the
# GPU machine gets; SCR_SKIP_GPU_CHECK=1 leaves it out).
# Real 7-Scenes test frames are used when SCR_TEST_DATA points at them (CI: ../shared/data); otherwise
# those tests skip with a message. GUI tests run scr-studio under Xvfb. The Slurm job-array test
# (bench_scenes.slurm_*: a one-node Slurm started and stopped by scripts/slurm-local.sh) runs on its own after
# the others, verbosely, so the log shows the cluster, the tasks' states and the table; it skips where Slurm
# cannot start unless SCR_REQUIRE_SLURM=1 (CI). Slurm and munge are installed here with the other packages
# (scripts/install-deps.sh --slurm; installing starts no daemon). On a CPU with bf16 (avx512_bf16 or amx_bf16)
# the precision-sensitive tests (net, train, eval, cli) run a second time with bf16 hidden
# (ONEDNN_MAX_CPU_ISA=AVX2), so that both precision paths are tested on one machine.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${SCR_BUILD_DIR:-$root/build}"
gui_arg=""
for a in "$@"; do [ "$a" = "-DSCR_BUILD_GUI=OFF" ] && gui_arg="--no-gui"; done
"$root/scripts/install-deps.sh" --slurm --tests $gui_arg
"$root/scripts/build.sh" "$@"
(cd "$build" && ctest --output-on-failure -j"${SCR_JOBS:-2}" -E '^bench_scenes\.slurm_')
if grep -qw 'avx512_bf16\|amx_bf16' /proc/cpuinfo 2>/dev/null; then
  # On a bf16 CPU the tests above ran the bf16 path (precision auto = bf16). The precision-sensitive ones run
  # again with bf16 hidden from oneDNN and from the project's own detection (core/cpu_features.h), so that an
  # AVX2-only machine's path is proved here too.
  echo "== the precision-sensitive tests with bf16 hidden (ONEDNN_MAX_CPU_ISA=AVX2: as on an AVX2-only CPU)"
  (cd "$build" && ONEDNN_MAX_CPU_ISA=AVX2 ctest --output-on-failure -j"${SCR_JOBS:-2}" \
    -R '^(net|train|train_parts|train_crash|eval|cli)\.')
fi
echo "== the Slurm job array on a one-node cluster (scripts/slurm-local.sh)"
(cd "$build" && ctest --output-on-failure -V -R '^bench_scenes\.slurm_')
if [ "${SCR_SKIP_SANITIZE:-0}" = 1 ]; then
  echo "test.sh: SCR_SKIP_SANITIZE=1: the ASan + UBSan run (scripts/sanitize.sh) left out" >&2
else
  echo "== the ASan + UBSan build without LibTorch and the GUI, and its ctest (scripts/sanitize.sh)"
  "$root/scripts/sanitize.sh"
fi
if [ "${SCR_SKIP_TSAN:-0}" = 1 ]; then
  echo "test.sh: SCR_SKIP_TSAN=1: the ThreadSanitizer run (scripts/tsan.sh) left out" >&2
else
  echo "== the ThreadSanitizer build without LibTorch and the GUI, and its threaded tests (scripts/tsan.sh)"
  "$root/scripts/tsan.sh"
fi
if [ "${SCR_SKIP_GPU_CHECK:-0}" = 1 ]; then
  echo "test.sh: SCR_SKIP_GPU_CHECK=1: the GPU run's CPU check (scripts/gpu/check-on-cpu.sh) left out" >&2
else
  echo "== the GPU run's script on this CPU (scripts/gpu/check-on-cpu.sh)"
  "$root/scripts/gpu/check-on-cpu.sh"
fi
