#!/usr/bin/env bash
# The FreeCAD 1.0 test lane: a Debian 13 (trixie) root with Debian's FreeCAD 1.0.0 (Python 3.13,
# Qt5), made once with debootstrap and cached, in which this checkout's own `make test` runs.
#
#   bash tools/freecad1-lane.sh            # build the root if needed, then make test inside it
#   bash tools/freecad1-lane.sh setup      # only build / update the root
#   bash tools/freecad1-lane.sh shell      # an interactive shell in the root, checkout mounted
#   bash tools/freecad1-lane.sh run CMD..  # any command inside, in the checkout
#
# The root lives in $TRUSS_CACHE/freecad1-root (default ~/.cache/trussworkbench): about 5
# minutes and 2.6 GB the first time, seconds after.  The Debian mirror is the one the machine's
# own apt sources name (read at run time, never written into the repository); the host's CA
# bundle and pip settings are copied in so that pip works inside as it does outside.  proc, dev
# and the checkout are mounted for the run and unmounted by a trap, whatever happens.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cache="${TRUSS_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/trussworkbench}"
root="${TRUSS_FREECAD1_ROOT:-$cache/freecad1-root}"
suite=trixie
inside=/work/checkout
host_ca=/etc/truss-host-ca.crt
# What `make setup` needs inside besides what it installs itself: the OpenMesh wheel build needs
# setuptools and wheel, which trixie's python3-pip no longer pulls in.
packages=(ca-certificates make git python3-setuptools python3-wheel freecad-python3 freecad
          python3-numpy python3-scipy python3-pytest python3-pip python3-matplotlib
          python3-hypothesis xvfb xauth cmake g++ python3-dev)

sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)

log() { echo "freecad1-lane: $*" >&2; }

host_mirror() {
  # The first Debian archive URI of the host's apt sources (deb822 .sources or one-line .list),
  # skipping the security archive.
  local uri
  uri=$( { cat /etc/apt/sources.list.d/*.sources 2>/dev/null | awk '/^URIs:/ {for (i = 2; i <= NF; i++) print $i}'
           grep -hE '^deb ' /etc/apt/sources.list /etc/apt/sources.list.d/*.list 2>/dev/null \
             | sed -E 's/^deb (\[[^]]*\] )?//' | awk '{print $1}'; } \
         | grep -v -- '-security' | grep -E '/debian/?$' | head -n 1)
  [ -n "$uri" ] || { log "no Debian mirror in /etc/apt/sources.list*; set TRUSS_DEBIAN_MIRROR"; exit 2; }
  echo "$uri"
}

mounted=()
unmount_all() {
  local i
  for ((i = ${#mounted[@]} - 1; i >= 0; i--)); do
    "${sudo_cmd[@]}" umount -l "${mounted[$i]}" 2>/dev/null || true
  done
  mounted=()
}
trap unmount_all EXIT INT TERM

mount_into_root() {
  mkdir -p "$root/proc" "$root/dev" "$root/dev/pts" "$root/sys" "$root$inside"
  if ! mountpoint -q "$root/proc"; then
    "${sudo_cmd[@]}" mount -t proc proc "$root/proc"; mounted+=("$root/proc")
  fi
  if ! mountpoint -q "$root/dev"; then
    # rslave: unmounting the copy must never propagate to the host's /dev (shared mounts)
    "${sudo_cmd[@]}" mount --rbind /dev "$root/dev"; mounted+=("$root/dev")
    "${sudo_cmd[@]}" mount --make-rslave "$root/dev"
  fi
  if ! mountpoint -q "$root/sys"; then
    "${sudo_cmd[@]}" mount --rbind /sys "$root/sys"; mounted+=("$root/sys")
    "${sudo_cmd[@]}" mount --make-rslave "$root/sys"
  fi
  if ! mountpoint -q "$root$inside"; then
    "${sudo_cmd[@]}" mount --bind "$here" "$root$inside"; mounted+=("$root$inside")
  fi
}

copy_host_settings() {
  # pip inside trusts the host's CA bundle (kept apart from the root's own, which its
  # ca-certificates package rewrites) and uses the host's index settings.
  local cert="${PIP_CERT:-/etc/ssl/certs/ca-certificates.crt}"
  [ -f "$cert" ] && cp -f "$cert" "$root$host_ca"
  if [ -f /etc/pip.conf ]; then cp -f /etc/pip.conf "$root/etc/pip.conf"; fi
  if [ -d /etc/xdg/pip ]; then mkdir -p "$root/etc/xdg" && cp -rf /etc/xdg/pip "$root/etc/xdg/"; fi
  cp -f /etc/resolv.conf "$root/etc/resolv.conf" 2>/dev/null || true
}

in_root() {
  # A clean environment inside: the host's PATH and Python variables do not apply there.
  local keep=()
  local name
  [ -f "$root$host_ca" ] && keep+=("PIP_CERT=$host_ca" "SSL_CERT_FILE=$host_ca" "REQUESTS_CA_BUNDLE=$host_ca")
  for name in CI PIP_DEFAULT_TIMEOUT PIP_DISABLE_PIP_VERSION_CHECK \
              PIP_INDEX_URL PIP_EXTRA_INDEX_URL HTTP_PROXY HTTPS_PROXY http_proxy https_proxy; do
    [ -n "${!name:-}" ] && keep+=("$name=${!name}")
  done
  "${sudo_cmd[@]}" chroot "$root" /usr/bin/env -i HOME=/root LANG=C.UTF-8 \
    PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin "${keep[@]}" "$@"
}

build_root() {
  if [ ! -f "$root/.truss-base-ok" ]; then
    command -v debootstrap >/dev/null || {
      log "installing debootstrap"
      "${sudo_cmd[@]}" apt-get update -qq
      DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq debootstrap >/dev/null
    }
    local mirror="${TRUSS_DEBIAN_MIRROR:-$(host_mirror)}"
    log "debootstrap $suite into $root (about 30 s)"
    "${sudo_cmd[@]}" rm -rf "$root"
    mkdir -p "$(dirname "$root")"
    local out
    out=$(mktemp)
    if ! "${sudo_cmd[@]}" debootstrap --variant=minbase "$suite" "$root" "$mirror" >"$out" 2>&1; then
      tail -n 20 "$out" >&2; log "debootstrap failed (log above)"; exit 1
    fi
    rm -f "$out"
    # No services start inside the root while packages install.
    printf '#!/bin/sh\nexit 101\n' > "$root/usr/sbin/policy-rc.d"
    chmod +x "$root/usr/sbin/policy-rc.d"
    touch "$root/.truss-base-ok"
  fi
  copy_host_settings
  local wanted
  wanted=$(printf '%s\n' "${packages[@]}" | sort | tr '\n' ' ')
  if [ "$(cat "$root/.truss-packages-ok" 2>/dev/null)" != "$wanted" ]; then
    mount_into_root
    log "installing FreeCAD 1.0 and the test packages inside (about 4 minutes)"
    local out
    out=$(mktemp)
    if ! { in_root apt-get update -qq &&
           in_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq \
             --no-install-recommends "${packages[@]}"; } >"$out" 2>&1; then
      tail -n 30 "$out" >&2; log "apt-get inside the root failed (log above)"; exit 1
    fi
    rm -f "$out"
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
    log "FreeCAD 1.0 lane passed in $(( $(date +%s) - start )) s" ;;
  shell)
    in_root bash -c "cd $inside && exec bash -i" ;;
  run)
    in_root bash -c "cd $inside && \"\$@\"" bash "$@" ;;
  *)
    log "unknown command '$command'; use test, setup, shell or run CMD"; exit 2 ;;
esac
