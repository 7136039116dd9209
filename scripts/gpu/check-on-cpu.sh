#!/usr/bin/env bash
# The GPU run, checked on this CPU machine so that no GPU minute is spent finding a missing header: runs
# scripts/gpu/prepare.sh, then scripts/gpu/run-on-device.sh --smoke against Debian's CPU LibTorch, with the
# system's copies of everything the packages provide (OpenCV, Eigen, nlohmann-json, stb, GoogleTest, zlib
# headers) hidden in a private mount namespace, so that the build can only find them in the unpacked prefix,
# as on the GPU machine. Needs root for the namespace (without it the check runs unhidden and says so).
#   scripts/gpu/check-on-cpu.sh [--build DIR]     (default build-gpu-check/; results in DIR/out)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="$root/build-gpu-check"
case "${1:-}" in
  --build) build="$2" ;;
  -h|--help) sed -n '2,8p' "$0"; exit 0 ;;
  "") ;;
  *) echo "check-on-cpu.sh: unknown argument '$1'" >&2; exit 2 ;;
esac
if ! "$root/scripts/gpu/prepare.sh"; then
  # Without Debian's archive the packages cannot be fetched: say so loudly, as a test without its data does.
  if ! compgen -G "$root/.gpu-run/debs/*.deb" >/dev/null; then
    echo "check-on-cpu.sh: SKIPPED: the GPU run's packages could not be downloaded (no access to Debian's archive?)" >&2
    exit 0
  fi
  exit 1
fi
torch_dir=/usr/lib/x86_64-linux-gnu/cmake/Torch
[ -f "$torch_dir/TorchConfig.cmake" ] || { echo "check-on-cpu.sh: Debian's LibTorch not found at $torch_dir (scripts/install-deps.sh)" >&2; exit 1; }
mkdir -p "$build"
out="$build/out"
run=("$root/scripts/gpu/run-on-device.sh" --smoke --device cpu --torch-prefix "$torch_dir" --build "$build" --out "$out" --budget-s 5400 --limits-x 10)

# What to hide: the -dev packages' folders and files, and the packages' shared libraries (only OpenCV's five:
# Debian's LibTorch itself links OpenCV's highgui, imgcodecs, ... which stay, and so does libpng16.so.16, which
# imgcodecs loads; libpng's headers go, and /usr/include/png.h with them, a link into libpng16/).
hide_dirs=(/usr/include/opencv4 /usr/include/eigen3 /usr/include/nlohmann /usr/include/stb /usr/include/gtest
           /usr/include/gmock /usr/include/libpng16 /usr/lib/x86_64-linux-gnu/cmake/opencv4 /usr/share/eigen3
           /usr/share/cmake/nlohmann_json /usr/lib/x86_64-linux-gnu/cmake/GTest)
hide_files=(/usr/include/zlib.h /usr/include/zconf.h /usr/lib/x86_64-linux-gnu/libz.so /usr/lib/x86_64-linux-gnu/libz.a
            /usr/lib/x86_64-linux-gnu/libopencv_{core,imgproc,calib3d,features2d,flann}.*
            /usr/lib/x86_64-linux-gnu/libstb.* /usr/lib/x86_64-linux-gnu/libpng16.a /usr/lib/x86_64-linux-gnu/libgtest*
            /usr/lib/x86_64-linux-gnu/libgmock*)
if [ "$(id -u)" = 0 ] && unshare --mount --propagation private true 2>/dev/null; then
  echo "check-on-cpu.sh: building against the unpacked packages only (system copies hidden)" >&2
  # shellcheck disable=SC2016
  unshare --mount --propagation private bash -c '
    set -e
    n=0
    for d in '"${hide_dirs[*]}"'; do [ -d "$d" ] && mount -t tmpfs -o ro,size=4k none "$d" && n=$((n + 1)); done
    # Regular files only: a bind mount follows a link (libz.so -> the runtime libz.so.1, which stays).
    for f in '"${hide_files[*]}"'; do [ -f "$f" ] && [ ! -L "$f" ] && mount --bind /dev/null "$f" && n=$((n + 1)); done
    echo "check-on-cpu.sh: hid $n system folders and files" >&2
    exec "$@"' check "${run[@]}"
else
  echo "check-on-cpu.sh: WARNING: not root or no mount namespace: the system copies stay visible, so a package" >&2
  echo "missing from scripts/gpu/packages.txt would not be noticed here" >&2
  "${run[@]}"
fi
