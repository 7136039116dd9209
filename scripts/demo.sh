#!/usr/bin/env bash
# The main job: set up, build, and run scr on the embedded default: the synthetic `room` scene that the
# project renders itself (once, into $XDG_CACHE_HOME/scr/scenes/room-seed1), or a 7-Scenes scene you name.
#   scripts/demo.sh                 default synthetic room
#   scripts/demo.sh /data/7scenes/redkitchen
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${SCR_BUILD_DIR:-$root/build}"
"$root/scripts/build.sh"
scr="$build/bin/scr"
scene="${1:-}"
if [ -z "$scene" ]; then
  cache="${XDG_CACHE_HOME:-$HOME/.cache}/scr"
  scene="$cache/scenes/room-seed1"
  if [ ! -f "$scene/TestSplit.txt" ]; then
    echo "== rendering the default synthetic scene into $scene"
    mkdir -p "$cache/scenes"
    "$scr" synth --preset room --seed 1 --out "$scene" --force
  fi
fi
echo "== scr scene info $scene"
"$scr" scene info "$scene"
