#!/usr/bin/env bash
# Training throughput beside the Studio (docs/benchmarks.md, "Training beside the GUI"): the same cpu-preset
# run of N steps, first with `scr train` alone, then inside `scr-studio` (full window, Tools on the training
# tab, as a user opens it) under Xvfb, one after the other on the same machine; prints both steps/s (from each
# run's metrics.jsonl) and their ratio. Asserts nothing.
#   scripts/bench-studio-training.sh SCENE [STEPS] [extra scr-studio flags, e.g. --max-fps 60 --idle-fps 0]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${SCR_BUILD_DIR:-$root/build}/bin"
scene="${1:?usage: bench-studio-training.sh SCENE [STEPS] [scr-studio flags]}"
steps="${2:-1500}"
shift $(( $# >= 2 ? 2 : 1 ))
work="$(mktemp -d /tmp/scr-bench-studio-XXXXXX)"
rate() {  # steps/s of a run: steps after the first logged one over the time between them
  python3 - "$1/metrics.jsonl" <<'PY'
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1]) if '"loss"' in l]
a, b = rows[0], rows[-1]
print("%.2f" % ((b["step"] - a["step"]) / (b["elapsed_s"] - a["elapsed_s"])))
PY
}
echo "== scr train alone: $steps steps"
"$bin/scr" train --scene "$scene" --out "$work/alone" --preset cpu --steps "$steps" --validate-every 0 > "$work/alone.log" 2>&1
alone="$(rate "$work/alone")"
echo "== scr-studio --train (Tools: training tab): $steps steps $*"
echo '{"validate_every": 0}' > "$work/config.json"  # as --validate-every 0 above (one validation, at the end)
xvfb-run -a -s '-screen 0 1920x1080x24' "$bin/scr-studio" --scene "$scene" --train --train-steps "$steps" \
  --train-config "$work/config.json" --train-out "$work/studio" --tool training \
  --screenshot "$work/studio.png" --max-fps 60 "$@" > "$work/studio.log" 2>&1 || true
studio="$(rate "$work/studio")"
python3 -c "import sys; a, s = float(sys.argv[1]), float(sys.argv[2]); print('scr train alone %.2f steps/s, beside the Studio %.2f steps/s: %.0f %%' % (a, s, 100 * s / a))" "$alone" "$studio"
echo "(runs and logs in $work)"
