#!/usr/bin/env bash
# Installs the Debian (bookworm) packages scr-studio needs. Idempotent: packages already present are not
# touched and apt is not called at all when nothing is missing.
#   scripts/install-deps.sh          everything (engine, scr, scr-studio, tests)
#   scripts/install-deps.sh --no-gui without GLFW / ImGui / Xvfb (servers)
#   scripts/install-deps.sh --slurm  also Slurm and munge, for the test of `scr bench scenes --slurm` on a
#                                    one-node cluster (scripts/slurm-local.sh; CI's .ci/run asks for them)
set -euo pipefail

gui=1
slurm=0
for arg in "$@"; do
  case "$arg" in
    --no-gui) gui=0 ;;
    --slurm) slurm=1 ;;
    -h|--help) sed -n '2,8p' "$0"; exit 0 ;;
    *) echo "install-deps.sh: unknown argument '$arg'" >&2; exit 2 ;;
  esac
done

pkgs=(build-essential cmake pkg-config ccache git clang-format
      libtorch-dev libopenblas0-openmp libopencv-dev libeigen3-dev libgtest-dev libstb-dev nlohmann-json3-dev zlib1g-dev)
# libopenblas0-openmp: LibTorch's CPU convolutions (backward) call BLAS; without it Debian falls back to the
# reference libblas and training is ~10x slower (docs/training.md).
if [ "$gui" = 1 ]; then
  pkgs+=(libglfw3-dev libimgui-dev libgl-dev libgl1-mesa-dri xvfb xauth)
fi
if [ "$slurm" = 1 ]; then
  # slurmctld, slurmd and the client commands (sbatch, squeue), munge for their authentication. Installing
  # them starts no daemon here (scripts/slurm-local.sh starts its own and stops them).
  pkgs+=(slurm-wlm munge)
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
