#!/usr/bin/env bash
# Installs the Debian (bookworm) packages scr-studio needs. Idempotent: packages already present are not
# touched and apt is not called at all when nothing is missing.
#   scripts/install-deps.sh          everything (engine, scr, scr-studio, tests)
#   scripts/install-deps.sh --no-gui without GLFW / ImGui / Xvfb (servers)
set -euo pipefail

gui=1
for arg in "$@"; do
  case "$arg" in
    --no-gui) gui=0 ;;
    -h|--help) sed -n '2,6p' "$0"; exit 0 ;;
    *) echo "install-deps.sh: unknown argument '$arg'" >&2; exit 2 ;;
  esac
done

pkgs=(build-essential cmake pkg-config ccache git clang-format
      libtorch-dev libopenblas0-openmp libopencv-dev libeigen3-dev libgtest-dev libstb-dev nlohmann-json3-dev zlib1g-dev
      python3-numpy)
# libopenblas0-openmp: LibTorch's CPU convolutions (backward) call BLAS; without it Debian falls back to the
# reference libblas and training is ~10x slower (docs/training.md).
# python3-numpy: the export tests read the PLY and TUM files back with numpy too (docs/exports.md). Not
# installed: python3-torch (about 160 MB with its dependencies), which net.python_reads_a_saved_model_... needs.
if [ "$gui" = 1 ]; then
  pkgs+=(libglfw3-dev libimgui-dev libgl-dev libgl1-mesa-dri xvfb xauth)
fi

missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -eq 0 ]; then
  exit 0
fi

echo "install-deps.sh: installing ${missing[*]}" >&2
sudo=""
if [ "$(id -u)" != 0 ]; then
  command -v sudo >/dev/null || { echo "install-deps.sh: need root (or sudo) to install: ${missing[*]}" >&2; exit 1; }
  sudo=sudo
fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
