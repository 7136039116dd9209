#!/usr/bin/env bash
# The GPU run's prepare step, on this (CPU) machine: downloads the Debian packages of scripts/gpu/packages.txt
# with `apt-get download` into .gpu-run/debs/ (git ignores .gpu-run/), unpacks them into a scratch prefix and
# checks with ldd that the OpenCV, stb and libpng libraries find every library they need inside it (or in glibc,
# libstdc++, libgcc, zlib). Then one device call carries .gpu-run:
#   scripts/gpu/prepare.sh
#   device run, carry [".gpu-run"]:  scripts/gpu/run-on-device.sh --out "$OUT"
# Idempotent: packages already in .gpu-run/debs/ are not downloaded again.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
debs="$root/.gpu-run/debs"
case "${1:-}" in
  -h|--help) sed -n '2,9p' "$0"; exit 0 ;;
  "") ;;
  *) echo "prepare.sh: unknown argument '$1'" >&2; exit 2 ;;
esac
mkdir -p "$debs"
mapfile -t pkgs < <(sed -e 's/#.*//' -e 's/[[:space:]]//g' "$root/scripts/gpu/packages.txt" | grep -v '^$')
missing=()
for p in "${pkgs[@]}"; do
  compgen -G "$debs/${p}_*.deb" >/dev/null || missing+=("$p")
done
if [ "${#missing[@]}" -gt 0 ]; then
  echo "prepare.sh: downloading ${missing[*]}" >&2
  (cd "$debs" && apt-get download -q "${missing[@]}") || {
    echo "prepare.sh: apt-get download failed (is Debian's archive reachable? try 'apt-get update' as root)" >&2
    exit 1
  }
fi

# The check: unpack into a scratch prefix, ldd the libraries the program links with the prefix first.
scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT
for d in "$debs"/*.deb; do dpkg -x "$d" "$scratch"; done
# As run-on-device.sh sets them (libz.so.1 is the system's there: every machine has one).
libdirs="$scratch/usr/lib/x86_64-linux-gnu:$scratch/usr/lib/x86_64-linux-gnu/blas:$scratch/usr/lib/x86_64-linux-gnu/lapack"
bad=0
for lib in "$scratch"/usr/lib/x86_64-linux-gnu/libopencv_{core,imgproc,calib3d}.so "$scratch"/usr/lib/x86_64-linux-gnu/lib{stb,png16}.so; do
  [ -e "$lib" ] || { echo "prepare.sh: $lib is not in the packages" >&2; bad=1; continue; }
  while read -r name _ path _; do
    case "$name" in linux-vdso*|libc.so*|libm.so*|libstdc++.so*|libgcc_s.so*|ld-linux*|libpthread*|libdl.so*|librt.so*|libz.so.1) continue ;; esac
    case "$path" in "$scratch"/*) ;; *) echo "prepare.sh: $(basename "$lib") needs $name, found outside the packages ($path): add its package to packages.txt" >&2; bad=1 ;; esac
  done < <(LD_LIBRARY_PATH="$libdirs" ldd "$lib" | grep '=>')
done
[ "$bad" = 0 ] || exit 1
du -sh "$debs" | awk -v n="$(ls "$debs" | wc -l)" '{print "prepare.sh: " n " packages, " $1 " in .gpu-run/debs (checked: the libraries find all they need)"}'
