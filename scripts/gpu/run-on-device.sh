#!/usr/bin/env bash
# The GPU run: one command on a GPU machine that has CUDA, CMake, ninja and PyTorch but no OpenCV, Eigen,
# GoogleTest, nlohmann-json or stb (scripts/gpu/prepare.sh downloads those as Debian packages first).
#
#   scripts/gpu/run-on-device.sh [--out DIR] [--budget-s S] [--torch-prefix DIR] [--debs DIR] [--build DIR]
#                                [--device cuda|cpu] [--smoke] [--only STEP,STEP,...] [--limits-x N]
#
# Steps, each with its own time limit inside the budget (default 560 s), each recorded in DIR/steps.json
# (exit status, seconds, limit) whatever the others did, so a failed step still returns the rest:
#   env        GPU, driver, PyTorch, its C++ ABI flag and CMake prefix, compiler, CPU (steps.json "env")
#   unpack     dpkg -x the packages into <build>/prefix (never into /)
#   configure  CMake, GUI off, Ninja (where present), Torch from PyTorch's prefix, the rest from the prefix
#   build      all cores
#   test       ctest: the CUDA tests first, then all (JUnit XML in DIR/ctest.xml)
#   bench      scr bench net (DIR/bench-net.json): 640x480 forward and the presets' steps, fp32 and bf16
#   synth      the default room (scr synth --preset room --seed 1)
#   train      scripts/gpu/room-recipe.json, time-boxed: 100 steps measure the rate, then the run resumes
#              with the step count that fills what is left of the budget, validating 4 times
#              (DIR/train-metrics.jsonl)
#   eval       scr eval on the room's test split (DIR/eval.txt, eval-summary.json, eval-frames.csv)
# Everything the steps print goes to DIR/run.log too. --smoke (the CPU check, scripts/gpu/check-on-cpu.sh):
# a small room, a narrow network and a few steps, bench skipped. --device cpu with --torch-prefix pointing at
# Debian's LibTorch (/usr/lib/x86_64-linux-gnu/cmake/Torch) runs the same steps on a CPU machine.
set -uo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
out="${OUT:-$root/.gpu-run/out}"
budget=560
torch_prefix=""
debs="$root/.gpu-run/debs"
build="$root/build-gpu"
device=cuda
smoke=0
only=""
limits_x=1  # every step's own limit times this (the CPU check builds on 2 cores, not 16)
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out="$2"; shift 2 ;;
    --budget-s) budget="$2"; shift 2 ;;
    --torch-prefix) torch_prefix="$2"; shift 2 ;;
    --debs) debs="$2"; shift 2 ;;
    --build) build="$2"; shift 2 ;;
    --device) device="$2"; shift 2 ;;
    --smoke) smoke=1; shift ;;
    --only) only=",$2,"; shift 2 ;;
    --limits-x) limits_x="$2"; shift 2 ;;
    -h|--help) sed -n '2,24p' "$0"; exit 0 ;;
    *) echo "run-on-device.sh: unknown argument '$1' (--help)" >&2; exit 2 ;;
  esac
done
mkdir -p "$out" "$build"
out="$(cd "$out" && pwd)"
build="$(cd "$build" && pwd)"
prefix="$build/prefix"
log="$out/run.log"
steps_file="$out/steps.jsonl.tmp"
: > "$log"
: > "$steps_file"
start_s=$(date +%s)
deadline=$((start_s + budget))
jobs="$(nproc)"
scr="$build/bin/scr"
work="$build/work"  # scenes and models of this run (not under $out: only the chosen files come back)
mkdir -p "$work"
export XDG_CACHE_HOME="$work/cache"
# ccache (where present, as on the CPU machine): paths relative to the checkout, so clones share hits.
export CCACHE_BASEDIR="$root"

say() { echo "== $*" | tee -a "$log"; }
left() { echo $((deadline - $(date +%s))); }
# step NAME LIMIT_S CMD...: runs CMD under `timeout` (SIGINT first, so that scr train checkpoints), its output
# into the log, and records the outcome. Skipped when --only does not name it or no time is left.
step() {
  local name="$1" limit=$(( $2 * limits_x ))
  shift 2
  if [ -n "$only" ] && [[ "$only" != *",$name,"* ]]; then return 0; fi
  local l
  l=$(left)
  [ "$limit" -gt "$l" ] && limit="$l"
  if [ "$limit" -lt 5 ]; then
    say "$name: skipped, the budget is spent"
    printf '{"step":"%s","status":"skipped","reason":"budget spent"}\n' "$name" >> "$steps_file"
    return 1
  fi
  say "$name (limit ${limit} s)"
  local t0 rc
  t0=$(date +%s.%N)
  # bash -c: the steps are shell functions (exported below); timeout signals the whole process group.
  timeout -s INT -k 15 "$limit" bash -c '"$@"' step "$@" >> "$log" 2>&1
  rc=$?
  local secs
  secs=$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }')
  local status=ok
  [ "$rc" = 0 ] || status=failed
  { [ "$rc" = 124 ] || [ "$rc" = 137 ]; } && status=timed_out  # 137: killed 15 s after the signal
  say "$name: $status (exit $rc, ${secs} s)"
  printf '{"step":"%s","status":"%s","exit":%d,"seconds":%.1f,"limit_s":%d}\n' "$name" "$status" "$rc" "$secs" "$limit" >> "$steps_file"
  return "$rc"
}

# --- env ---------------------------------------------------------------------------------------------------
env_step() {
  command -v nvidia-smi >/dev/null && nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv,noheader
  python3 - <<'PY' || echo "python3 torch: not importable"
import json, platform, torch
info = {"torch": torch.__version__, "cuda": torch.version.cuda, "cuda_available": torch.cuda.is_available(),
        "cxx11_abi": bool(torch._C._GLIBCXX_USE_CXX11_ABI), "cmake_prefix_path": torch.utils.cmake_prefix_path,
        "gpu": torch.cuda.get_device_name(0) if torch.cuda.is_available() else None,
        "cudnn": torch.backends.cudnn.version() if torch.cuda.is_available() else None,
        "python": platform.python_version()}
print("PYTORCH " + json.dumps(info))
PY
  c++ --version | head -1
  cmake --version | head -1
  command -v ninja >/dev/null && echo "ninja $(ninja --version)"
  command -v nvcc >/dev/null && nvcc --version | tail -2
  grep -m1 'model name' /proc/cpuinfo
  echo "cores $jobs"
  ldd --version | head -1
}
export root out budget torch_prefix debs build device smoke prefix log deadline jobs scr work
export -f say left env_step
step env 30 env_step
if [ -z "$torch_prefix" ]; then
  torch_prefix="$(python3 -c 'import torch; print(torch.utils.cmake_prefix_path)' 2>/dev/null)"
fi
say "torch prefix: ${torch_prefix:-(none found: pass --torch-prefix)}"

# --- unpack ------------------------------------------------------------------------------------------------
unpack_step() {
  compgen -G "$debs/*.deb" >/dev/null || { echo "no packages in $debs: run scripts/gpu/prepare.sh on the CPU machine and carry .gpu-run"; return 1; }
  rm -rf "$prefix"
  mkdir -p "$prefix"
  for d in "$debs"/*.deb; do dpkg -x "$d" "$prefix" || return 1; done
  # Absolute links (zlib1g-dev's libz.so -> /lib/...) would point outside the prefix: into it instead.
  find "$prefix" -type l | while read -r l; do
    t="$(readlink "$l")"
    case "$t" in /*) [ -e "$prefix$t" ] && ln -sfn "$prefix$t" "$l" ;; esac
  done
  echo "unpacked $(ls "$debs"/*.deb | wc -l) packages into $prefix"
}
export -f unpack_step
step unpack 60 unpack_step
# The prefix's libraries for the project's programs, and for the build: its test discovery runs the test
# programs, and the linker finds the OpenCV libraries' own dependencies through it. Not the prefix's /lib
# (zlib1g's libz.so.1, there only for linking: every machine has one, so the compiler and CMake keep the
# system's). Python is never run with them.
libdirs="$prefix/usr/lib/x86_64-linux-gnu:$prefix/usr/lib/x86_64-linux-gnu/blas:$prefix/usr/lib/x86_64-linux-gnu/lapack"
run_scr() { LD_LIBRARY_PATH="$libdirs${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}" "$@"; }
export libdirs torch_prefix
export -f run_scr

# --- configure, build --------------------------------------------------------------------------------------
generator=()
command -v ninja >/dev/null && generator=(-G Ninja)
torch_arg=(-DCMAKE_PREFIX_PATH="$torch_prefix;$prefix/usr")
[ -f "$torch_prefix/TorchConfig.cmake" ] && torch_arg=(-DTorch_DIR="$torch_prefix" -DCMAKE_PREFIX_PATH="$prefix/usr")
cuda_arg=()
[ -d /usr/local/cuda ] && cuda_arg=(-DCUDAToolkit_ROOT=/usr/local/cuda)
step configure 90 cmake -S "$root" -B "$build" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release -DSCR_BUILD_GUI=OFF \
  "${torch_arg[@]}" "${cuda_arg[@]}" -DCMAKE_FIND_PACKAGE_PREFER_CONFIG=ON
step build 300 run_scr cmake --build "$build" -j"$jobs"
if [ -x "$scr" ]; then
  # Where the program's libraries came from: the prefix's OpenCV, PyTorch's LibTorch.
  LD_LIBRARY_PATH="$libdirs" ldd "$scr" | grep -E 'opencv|torch|c10|stb|png|tbb|not found' | tee -a "$log" | sed 's/^/  /'
fi

# --- test --------------------------------------------------------------------------------------------------
test_step() {
  cd "$build" || return 1
  local rc=0
  # The CUDA tests first: on a CPU machine they skip with a message.
  # The CUDA tests first (their output in the log), then the rest with the JUnit file. On cuda a missing
  # device fails them instead of skipping (SCR_REQUIRE_CUDA).
  local require=0
  [ "$device" = cuda ] && require=1
  SCR_REQUIRE_CUDA=$require run_scr ctest -R '^cuda\.' --output-on-failure --timeout 120 || rc=1
  run_scr ctest -E '^cuda\.' -j"$jobs" --output-on-failure --timeout 120 --output-junit "$out/ctest.xml" || rc=1
  return $rc
}
export -f test_step
step test 150 test_step

# --- bench -------------------------------------------------------------------------------------------------
if [ "$smoke" = 1 ]; then
  say "bench: skipped (--smoke: scr bench net's paper step takes minutes on a CPU)"
else
  step bench 90 run_scr "$scr" bench net --device "$device" --runs 20 --json "$out/bench-net.json"
fi

# --- synth, train, eval ------------------------------------------------------------------------------------
scene="$work/room-seed1"
model="$work/room-model"
if [ "$smoke" = 1 ]; then
  step synth 120 run_scr "$scr" synth --preset room --seed 1 --out "$scene" --force \
    --train-sequences 1 --train-frames 24 --test-sequences 1 --test-frames 8
else
  step synth 60 run_scr "$scr" synth --preset room --seed 1 --out "$scene" --force
fi
train_step() {
  local recipe=(--preset cpu-table1 --config "$root/scripts/gpu/room-recipe.json" --device "$device")
  [ "$smoke" = 1 ] && recipe+=(--width 0.25 --batch 4 --workers 2 --precision auto)
  rm -rf "$model"
  local probe=100 reserve=50 steps rate
  [ "$smoke" = 1 ] && probe=10
  # 1. The rate: the recipe's first steps (they stay: the run resumes from them), from the last two log
  #    lines (the first steps carry cuDNN's autotuning and CUDA's lazy loading), and what the probe spent
  #    besides its steps (loading the frames, the final validation, the checkpoint).
  local t0 t1
  t0=$(date +%s.%N)
  run_scr "$scr" train --scene "$scene" --out "$model" "${recipe[@]}" --steps "$probe" --validate-every 0 || return 1
  t1=$(date +%s.%N)
  read -r rate overhead < <(python3 - "$model/metrics.jsonl" "$t0" "$t1" <<'PY'
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1]) if '"steps_per_s"' in l]
b = rows[-1]
if len(rows) >= 2:
    a = rows[-2]
    rate = (b["step"] - a["step"]) / max(1e-9, b["elapsed_s"] - a["elapsed_s"])
else:  # a probe shorter than two log lines (--smoke): the run's mean
    rate = b["steps_per_s"]
wall = float(sys.argv[3]) - float(sys.argv[2])
print(f"{rate:.3f} {max(0.0, wall - b['elapsed_s']):.1f}")
PY
)
  # 2. Steps that fill what is left: less twice the probe's overhead (the run loads the frames again and
  #    validates 4 times more than the probe did), 20 s for the evaluation's margin, at 90 % of the rate.
  steps="$(awk -v r="${rate:-0}" -v t="$(left)" -v o="${overhead:-30}" 'BEGIN { n = r * (t - 2 * o - 20) * 0.9; printf "%d", (n > 0 ? n : 0) }')"
  [ "$smoke" = 1 ] && [ "${steps:-0}" -gt 30 ] && steps=30  # the arithmetic still runs in the CPU check
  [ -n "$steps" ] && [ "$steps" -gt "$probe" ] || { echo "train: no time left after the probe (rate $rate steps/s, overhead $overhead s)"; return 1; }
  echo "train: $rate steps/s over the probe's last steps, $overhead s besides its steps: $steps steps in all"
  run_scr "$scr" train --scene "$scene" --out "$model" "${recipe[@]}" --steps "$steps" --resume \
    --validate-every "$(( steps / 4 > 1 ? steps / 4 : 1 ))"
}
export scene model
export -f train_step
step train "$(( ($(left) - 45) / limits_x ))" train_step  # what is left, less the evaluation
[ -f "$model/metrics.jsonl" ] && cp "$model/metrics.jsonl" "$out/train-metrics.jsonl"
eval_step() {
  run_scr "$scr" eval --scene "$scene" --model "$model" --device "$device" --out "$work/eval" | tee "$out/eval.txt"
  local rc=${PIPESTATUS[0]}
  [ -f "$work/eval/frames.csv" ] && cp "$work/eval/frames.csv" "$out/eval-frames.csv"
  [ -f "$work/eval/summary.json" ] && cp "$work/eval/summary.json" "$out/eval-summary.json"
  return "$rc"
}
export -f eval_step
step eval 45 eval_step

# --- steps.json: every step's outcome and the environment --------------------------------------------------
python3 - "$steps_file" "$log" "$out/steps.json" "$(( $(date +%s) - start_s ))" <<'PY' || cp "$steps_file" "$out/steps.json"
import json, sys
steps = [json.loads(l) for l in open(sys.argv[1]) if l.strip()]
env = None
for line in open(sys.argv[2], errors="replace"):
    if line.startswith("PYTORCH "):
        env = json.loads(line[len("PYTORCH "):])
json.dump({"steps": steps, "env": env, "seconds": int(sys.argv[4])}, open(sys.argv[3], "w"), indent=1)
PY
rm -f "$steps_file"
say "done in $(( $(date +%s) - start_s )) s; results in $out: $(ls "$out" | tr '\n' ' ')"
grep -q '"status": *"\(failed\|timed_out\|skipped\)"' "$out/steps.json" && exit 1  # skipped: not measured
exit 0
