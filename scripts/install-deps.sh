#!/usr/bin/env bash
# Installs the Debian (bookworm) packages scr-studio needs. Idempotent: packages already present are not
# touched and apt is not called at all when nothing is missing.
#   scripts/install-deps.sh          everything (engine, scr, scr-studio, tests)
#   scripts/install-deps.sh --no-gui without GLFW / ImGui / Xvfb (servers)
# With the GUI it also makes sure Dear ImGui's backend sources are there: libimgui-dev ships them under
# /usr/share/doc, which minimal images tell dpkg to leave out; then the package is reinstalled with that folder
# kept (a --path-include given to dpkg on the command line, which outranks the images' dpkg.cfg.d files).
# SCR_DEPS_DRY_RUN=1 prints the apt commands instead of running them; SCR_IMGUI_BACKEND_DIR (tests) is the
# folder looked at (default /usr/share/doc/libimgui-dev/examples/backends).
#   scripts/install-deps.sh --slurm  also Slurm and munge, for the test of `scr bench scenes --slurm` on a
#                                    one-node cluster (scripts/slurm-local.sh; scripts/test.sh asks for them)
#   scripts/install-deps.sh --tests  also what only tests need: python3-torch, with which
#                                    net.python_reads_a_saved_model_and_predicts_the_same runs scripts/scr_model.py
#                                    against LibTorch's own prediction (scripts/test.sh asks for it)
set -euo pipefail

gui=1
slurm=0
tests=0
for arg in "$@"; do
  case "$arg" in
    --no-gui) gui=0 ;;
    --slurm) slurm=1 ;;
    --tests) tests=1 ;;
    -h|--help) sed -n '2,15p' "$0"; exit 0 ;;
    *) echo "install-deps.sh: unknown argument '$arg'" >&2; exit 2 ;;
  esac
done

pkgs=(build-essential cmake pkg-config ccache git clang-format
      libtorch-dev libopenblas0-openmp libopencv-dev libeigen3-dev libgtest-dev libstb-dev libpng-dev nlohmann-json3-dev
      zlib1g-dev python3-numpy)
# libopenblas0-openmp: LibTorch's CPU convolutions (backward) call BLAS; without it Debian falls back to the
# reference libblas and training is ~10x slower (docs/training.md).
# python3-numpy: the export tests read the PLY and TUM files back with numpy too (docs/exports.md).
if [ "$gui" = 1 ]; then
  # x11-xserver-utils: xrdb, with which a GUI test sets Xft.dpi (the monitor's scale) on its Xvfb server.
  pkgs+=(libglfw3-dev libimgui-dev libgl-dev libgl1-mesa-dri xvfb xauth x11-xserver-utils)
fi
if [ "$tests" = 1 ]; then
  # Debian's PyTorch (1.13, the same release as libtorch-dev; about 160 MB with its dependencies): the test of
  # scripts/scr_model.py, the reader of saved models for Python users.
  pkgs+=(python3-torch)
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
backends="${SCR_IMGUI_BACKEND_DIR:-/usr/share/doc/libimgui-dev/examples/backends}"
backends_present() { [ -f "$backends/imgui_impl_glfw.cpp" ] && [ -f "$backends/imgui_impl_opengl3.cpp" ]; }
reinstall_imgui=0
# Only when libimgui-dev is already installed: a fresh install below gets the folder from the same option.
if [ "$gui" = 1 ] && [[ " ${missing[*]} " != *" libimgui-dev "* ]] && ! backends_present; then
  reinstall_imgui=1
fi
if [ "${#missing[@]}" -eq 0 ] && [ "$reinstall_imgui" = 0 ]; then
  exit 0
fi

run() {
  if [ "${SCR_DEPS_DRY_RUN:-0}" = 1 ]; then
    echo "install-deps.sh: would run: $*"
  else
    "$@"
  fi
}
sudo=""
if [ "$(id -u)" != 0 ] && [ "${SCR_DEPS_DRY_RUN:-0}" != 1 ]; then
  todo="${missing[*]}"
  [ "$reinstall_imgui" = 1 ] && todo="$todo libimgui-dev (reinstall)"
  command -v sudo >/dev/null || { echo "install-deps.sh: need root (or sudo) to install: $todo" >&2; exit 1; }
  sudo=sudo
fi
export DEBIAN_FRONTEND=noninteractive
# Keeps libimgui-dev's backend sources whatever path-exclude the system's dpkg.cfg.d holds.
keep_backends=(-o "Dpkg::Options::=--path-include=/usr/share/doc/libimgui-dev/*")
run $sudo apt-get update -qq
if [ "${#missing[@]}" -gt 0 ]; then
  echo "install-deps.sh: installing ${missing[*]}" >&2
  run $sudo apt-get install -y -qq --no-install-recommends "${keep_backends[@]}" "${missing[@]}"
fi
if [ "$reinstall_imgui" = 1 ]; then
  excluding="$(grep -ls '^[[:space:]]*path-exclude.*/usr/share/doc' /etc/dpkg/dpkg.cfg.d/* 2>/dev/null | paste -sd ' ' || true)"
  why="no path-exclude of /usr/share/doc found in /etc/dpkg/dpkg.cfg.d"
  [ -n "$excluding" ] && why="dpkg leaves /usr/share/doc out: $excluding"
  echo "install-deps.sh: libimgui-dev is installed but $backends is missing ($why);" \
       "reinstalling it with that folder kept" >&2
  run $sudo apt-get install -y -qq --no-install-recommends --reinstall "${keep_backends[@]}" libimgui-dev
fi
if [ "$gui" = 1 ] && [ "${SCR_DEPS_DRY_RUN:-0}" != 1 ] && ! backends_present; then
  echo "install-deps.sh: $backends is still missing after installing libimgui-dev; the GUI cannot be built" \
       "(configure with -DSCR_BUILD_GUI=OFF for scr alone)" >&2
  exit 1
fi
