#!/usr/bin/env bash
# Slurm's overhead on a scenes bench (docs/benchmarks.md, "Many scenes"): the wall time of
#   scr bench scenes ROOT --out OUT/local OPTIONS...
# against the same plan as a job array on the one-node cluster of scripts/slurm-local.sh,
#   scr bench scenes ROOT --out OUT/slurm-cpusN OPTIONS... --slurm --wait --poll 1 --cpus N    (N = 2, then 1)
# (the cluster's own start and stop, timed apart, are not counted), ROUNDS times (default 3).
#   scripts/bench-slurm-overhead.sh ROOT OUT [OPTIONS...]      e.g. OPTIONS: --steps 3 --input 64x48 ...
# Needs a built scr (SCR_BUILD_DIR, default build/) and Slurm (scripts/install-deps.sh --slurm). Asserts nothing.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
scr="${SCR_BUILD_DIR:-$root/build}/bin/scr"
[ $# -ge 2 ] || { sed -n '2,8p' "$0"; exit 2; }
scenes="$1"
out="$2"
shift 2
rounds="${ROUNDS:-3}"
mkdir -p "$out"
out="$(cd "$out" && pwd)"
seconds() { local s e; s=$(date +%s.%N); "$@" >"$out/last.log" 2>&1 || true; e=$(date +%s.%N); echo "$e - $s" | bc; }
export -f seconds
export out
for r in $(seq 1 "$rounds"); do
  rm -rf "$out/local" "$out/slurm-cpus2" "$out/slurm-cpus1"
  echo "round $r ($(uptime | sed 's/.*load/load/'))"
  echo "  local:                 $(seconds "$scr" bench scenes "$scenes" --out "$out/local" "$@") s"
  echo "  cluster start + stop:  $(seconds "$root/scripts/slurm-local.sh" -- true) s"
  "$root/scripts/slurm-local.sh" -- bash -c '
    scr="$1"; scenes="$2"; shift 2
    for n in 2 1; do
      echo "  slurm --cpus $n:        $(seconds "$scr" bench scenes "$scenes" --out "$out/slurm-cpus$n" "$@" --slurm --wait --poll 1 --cpus $n) s"
    done' slurm "$scr" "$scenes" "$@" 2>/dev/null
done
