#!/usr/bin/env bash
# install_deps_test.sh <scripts/install-deps.sh> <scratch>: install-deps.sh's check of Dear ImGui's backend
# sources, in dry-run mode (SCR_DEPS_DRY_RUN=1 prints the apt commands instead of running them) against folders of
# our own (SCR_IMGUI_BACKEND_DIR), so nothing on this machine changes: a folder without the sources gets the
# reinstall of libimgui-dev with /usr/share/doc/libimgui-dev kept; a complete folder, or --no-gui, gets none.
set -uo pipefail
script="$1"
work="$2"
rm -rf "$work"
mkdir -p "$work/empty" "$work/full"
touch "$work/full/imgui_impl_glfw.cpp" "$work/full/imgui_impl_opengl3.cpp"
status=0
check() {  # check NAME WANT_REINSTALL(0|1) ARGS...: runs the script with SCR_IMGUI_BACKEND_DIR=$work/NAME
  local name="$1" want="$2"
  shift 2
  local out rc
  out="$(SCR_DEPS_DRY_RUN=1 SCR_IMGUI_BACKEND_DIR="$work/$name" "$script" "$@" 2>&1)"
  rc=$?
  local reinstall=0
  grep -q -- "would run: .*apt-get install .*--reinstall .*Dpkg::Options::=--path-include=/usr/share/doc/libimgui-dev/\* libimgui-dev" \
    <<<"$out" && reinstall=1
  if [ "$rc" != 0 ] || [ "$reinstall" != "$want" ]; then
    echo "FAIL: $name $*: exit $rc, reinstall $reinstall (want $want):"
    echo "$out"
    status=1
  else
    echo "ok: $name $*: exit 0, reinstall $reinstall"
  fi
  if [ "$want" = 1 ] && ! grep -q "is missing" <<<"$out"; then
    echo "FAIL: $name $*: the reinstall is not explained:"
    echo "$out"
    status=1
  fi
}
if ! dpkg-query -W -f='${Status}' libimgui-dev 2>/dev/null | grep -q "install ok installed"; then
  echo "libimgui-dev is not installed here: the script installs it (with the folder kept) instead of reinstalling"
  check full 0
  check empty 0 --no-gui
  exit "$status"
fi
check empty 1
check full 0
check empty 0 --no-gui
rm -rf "$work"
exit "$status"
