#!/usr/bin/env bash
# Fuzzing of the readers (issue 18; docs/reliability.md#fuzzing): builds the libFuzzer targets of tests/fuzz
# with clang (ASan + UBSan, without LibTorch and the GUI) into $SCR_FUZZ_DIR (default build-fuzz/), then runs
# each target, one after another on one core, for SECONDS (default 60) from its seeds (tests/fuzz/corpus/<reader>,
# the crash inputs in tests/fuzz/crashes/<reader>, and with $SCR_TEST_DATA set the shared frames' pose and split
# files; dictionaries tests/fuzz/dict/), and prints a table: executions, coverage, corpus, findings.
#   scripts/fuzz.sh [SECONDS] [--only READER[,READER...]] [--keep]
#     --only   run these readers only (pose split scene_config model_json train_state image intrinsics
#              coord_cache metrics)
#     --keep   merge the new corpus entries that add coverage into tests/fuzz/corpus/ (otherwise they stay in
#              the scratch folder $SCR_FUZZ_DIR/work/<reader>/corpus, reused by the next run)
# A finding (crash, sanitizer report, uncaught exception other than scr::Error, input slower than
# $SCR_FUZZ_TIMEOUT s (default 10), memory beyond $SCR_FUZZ_RSS_MB MB (default 2048) or one allocation beyond
# $SCR_FUZZ_MALLOC_MB MB (default 1024)) is saved under
# $SCR_FUZZ_DIR/work/<reader>/findings/ and the script exits 1 after the table. Extra libFuzzer flags:
# $SCR_FUZZ_FLAGS.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${SCR_FUZZ_DIR:-$root/build-fuzz}"
seconds=60
only=""
keep=0
while [ $# -gt 0 ]; do
  case "$1" in
    --only) only="${2:?--only needs a list of readers}"; shift ;;
    --keep) keep=1 ;;
    -h|--help) sed -n '2,16p' "$0"; exit 0 ;;
    *[!0-9]*|"") echo "fuzz.sh: unknown argument '$1' (SECONDS, --only LIST, --keep)" >&2; exit 2 ;;
    *) seconds="$1" ;;
  esac
  shift
done
readers=(pose split scene_config model_json train_state image intrinsics coord_cache metrics)
if [ -n "$only" ]; then
  IFS=, read -r -a readers <<< "$only"
fi
timeout_s="${SCR_FUZZ_TIMEOUT:-10}"
rss_mb="${SCR_FUZZ_RSS_MB:-2048}"
malloc_mb="${SCR_FUZZ_MALLOC_MB:-1024}"  # one allocation; the readers' largest (8192 x 8192 16-bit RGBA) is 537 MB

command -v clang++ >/dev/null || { echo "fuzz.sh: clang++ not found (apt-get install clang)" >&2; exit 1; }
"$root/scripts/install-deps.sh" --no-gui
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$root}"
cmake -S "$root" -B "$build" -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=Debug \
  -DSCR_BUILD_FUZZ=ON -DSCR_WITH_TORCH=OFF -DSCR_BUILD_GUI=OFF -DSCR_BUILD_TESTS=OFF \
  > "$build.cmake.log" 2>&1 || { cat "$build.cmake.log"; exit 1; }
targets=()
for r in "${readers[@]}"; do targets+=("fuzz_$r"); done
cmake --build "$build" -j"${SCR_JOBS:-2}" --target "${targets[@]}"

export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1}"
rows=()
found=0
for r in "${readers[@]}"; do
  bin="$build/fuzz/fuzz_$r"
  [ -x "$bin" ] || { echo "fuzz.sh: no target for reader '$r'" >&2; exit 2; }
  work="$build/work/$r"
  mkdir -p "$work/corpus" "$work/findings"
  seeds=("$root/tests/fuzz/corpus/$r")
  [ -d "$root/tests/fuzz/crashes/$r" ] && seeds+=("$root/tests/fuzz/crashes/$r")
  if [ -n "${SCR_TEST_DATA:-}" ] && [ -d "$SCR_TEST_DATA" ] && { [ "$r" = pose ] || [ "$r" = split ]; }; then
    # The shared frames' own files as seeds (read from there, never copied into the repository).
    shared="$work/shared-seeds"
    rm -rf "$shared" && mkdir -p "$shared"
    pattern='*.pose.txt'
    [ "$r" = split ] && pattern='*Split.txt'
    find "$SCR_TEST_DATA" -name "$pattern" | head -n 200 | while read -r f; do
      cp "$f" "$shared/$(echo "$f" | cksum | cut -d' ' -f1)"
    done
    seeds+=("$shared")
  fi
  dict=()
  case "$r" in scene_config|model_json|train_state|metrics) d=json ;; *) d="$r" ;; esac
  [ -f "$root/tests/fuzz/dict/$d.dict" ] && dict=("-dict=$root/tests/fuzz/dict/$d.dict")
  before=$(find "$work/findings" -type f | wc -l)
  log="$work/fuzz.log"
  echo "fuzz.sh: fuzz_$r for ${seconds} s (log $log)"
  set +e
  # shellcheck disable=SC2086
  "$bin" -max_total_time="$seconds" -timeout="$timeout_s" -rss_limit_mb="$rss_mb" -malloc_limit_mb="$malloc_mb" \
    -print_final_stats=1 \
    -artifact_prefix="$work/findings/" "${dict[@]}" ${SCR_FUZZ_FLAGS:-} "$work/corpus" "${seeds[@]}" > "$log" 2>&1
  rc=$?
  set -e
  after=$(find "$work/findings" -type f | wc -l)
  stat() { grep -o "^stat::$1: *[0-9]*" "$log" | tail -n 1 | grep -o '[0-9]*$' || echo "?"; }
  last=$(grep -E '^#[0-9]+' "$log" | tail -n 1)
  cov=$(echo "$last" | grep -o 'cov: [0-9]*' | grep -o '[0-9]*' || echo "?")
  ft=$(echo "$last" | grep -o 'ft: [0-9]*' | grep -o '[0-9]*' || echo "?")
  corp=$(echo "$last" | grep -o 'corp: [0-9]*/[0-9a-zA-Z]*' | cut -d' ' -f2 || echo "?")
  status=ok
  if [ "$rc" != 0 ] || [ "$after" -gt "$before" ]; then
    status="FINDING (rc $rc): $(grep -m1 -E 'ERROR: |runtime error|terminate called|Test unit written' "$log" || echo 'see log')"
    found=1
  fi
  rows+=("$(printf '%-13s %7s %11s %8s %6s %7s %11s %6s  %s' "$r" "$seconds" "$(stat number_of_executed_units)" \
    "$(stat average_exec_per_sec)" "$cov" "$ft" "$corp" "$(stat peak_rss_mb)" "$status")")
  if [ "$keep" = 1 ]; then
    "$bin" -merge=1 -rss_limit_mb="$rss_mb" "$root/tests/fuzz/corpus/$r" "$work/corpus" >> "$log" 2>&1 || true
  fi
done
printf '\n%-13s %7s %11s %8s %6s %7s %11s %6s  %s\n' reader seconds execs exec/s cov ft corpus rss_mb status
printf '%s\n' "${rows[@]}"
[ "$found" = 0 ] || { echo "fuzz.sh: findings under $build/work/*/findings/ (each log: $build/work/<reader>/fuzz.log)"; exit 1; }
