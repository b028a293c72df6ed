#!/usr/bin/env bash
# The FreeCAD test lanes beside the host's: a Debian root per FreeCAD release, made once with
# debootstrap and cached, in which this checkout's own `make test` runs.
#
#   lane   suite    FreeCAD  Python  Qt
#   1.0    trixie   1.0.0    3.13    Qt 5 (PySide2)
#   1.1    forky    1.1.x    3.14    Qt 6 (PySide6)
#
#   bash tools/freecad-lane.sh LANE            # build the root if needed, then make test inside
#   bash tools/freecad-lane.sh LANE setup      # only build / update the root and run make setup
#   bash tools/freecad-lane.sh LANE shell      # an interactive shell in the root, checkout mounted
#   bash tools/freecad-lane.sh LANE run CMD..  # any command inside, in the checkout
#
# The root lives in $TRUSS_CACHE/freecad1-root (1.0) or freecad11-root (1.1), default cache
# ~/.cache/trussworkbench: about 6 minutes and 3 GB the first time, seconds after.  How a root
# is made and entered: tools/debian-root.sh.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cache="${TRUSS_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/trussworkbench}"
lane="${1:-}"
[ $# -gt 0 ] && shift
case "$lane" in
  1.0) suite=trixie; root="${TRUSS_FREECAD1_ROOT:-$cache/freecad1-root}" ;;
  1.1) suite=forky; root="${TRUSS_FREECAD11_ROOT:-$cache/freecad11-root}" ;;
  *) echo "freecad-lane: the first argument is the lane, 1.0 or 1.1 (got '$lane')" >&2; exit 2 ;;
esac
inside=/work/checkout
log() { echo "freecad-lane $lane: $*" >&2; }
# shellcheck source=tools/debian-root.sh
source "$here/tools/debian-root.sh"

# What `make setup` needs inside besides what it installs itself: the OpenMesh wheel build needs
# setuptools and wheel, which pip no longer pulls in from Debian 13 on.
packages=(ca-certificates make git python3-setuptools python3-wheel freecad-python3 freecad
          python3-numpy python3-scipy python3-pytest python3-pip python3-matplotlib
          python3-hypothesis xvfb xauth cmake g++ python3-dev)

build_root() {
  make_base_root "$suite"
  copy_host_settings
  local wanted
  wanted=$(printf '%s\n' "${packages[@]}" | sort | tr '\n' ' ')
  if [ "$(cat "$root/.truss-packages-ok" 2>/dev/null)" != "$wanted" ]; then
    mount_into_root
    log "installing FreeCAD and the test packages into the $suite root (about 4 minutes)"
    install_in_root "${packages[@]}"
    in_root apt-get clean
    echo "$wanted" > "$root/.truss-packages-ok"
  fi
  copy_host_settings
}

command="${1:-test}"
[ $# -gt 0 ] && shift
# One lane at a time: a second run would share, then unmount, the first one's mounts.
mkdir -p "$(dirname "$root")"
exec 9>"$root.lock"
flock -w 3600 9 || { log "another lane run holds $root.lock"; exit 1; }
build_root
mount_into_root
case "$command" in
  setup)
    in_root bash -c "cd $inside && bash tools/setup.sh" ;;
  test)
    start=$(date +%s)
    in_root bash -c "cd $inside && make test"
    log "FreeCAD $lane lane passed in $(( $(date +%s) - start )) s" ;;
  shell)
    in_root bash -c "cd $inside && exec bash -i" ;;
  run)
    in_root bash -c "cd $inside && \"\$@\"" bash "$@" ;;
  *)
    log "unknown command '$command'; use test, setup, shell or run CMD"; exit 2 ;;
esac
