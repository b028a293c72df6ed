# Debian roots for the test lanes and the setup trials, sourced by tools/freecad-lane.sh and
# tools/setup-trials.sh.  The caller sets:
#   root    the root's folder          inside  where the checkout is mounted in it (or empty)
#   here    the checkout               log     a function that prints one line to stderr
# A root is made with `debootstrap --variant=minbase` from the mirror the machine's own apt
# sources name (read at run time, never written into the repository); the host's CA bundle and
# pip settings are copied in so that pip works inside as it does outside.  Mounts are undone by
# the EXIT trap whatever happens.

sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
host_ca=/etc/truss-host-ca.crt

host_mirror() {
  # The first Debian archive URI of the host's apt sources (deb822 .sources or one-line .list),
  # skipping the security archive.  awk, not head: under pipefail `| head -n 1` may kill the
  # writer with SIGPIPE and fail at random.
  local uri
  uri=$( { cat /etc/apt/sources.list.d/*.sources 2>/dev/null | awk '/^URIs:/ {for (i = 2; i <= NF; i++) print $i}'
           grep -hE '^deb ' /etc/apt/sources.list /etc/apt/sources.list.d/*.list 2>/dev/null \
             | sed -E 's/^deb (\[[^]]*\] )?//' | awk '{print $1}'; } \
         | awk '!/-security/ && /\/debian\/?$/ && !found {print; found = 1}')
  [ -n "$uri" ] || { log "no Debian mirror in /etc/apt/sources.list*; set TRUSS_DEBIAN_MIRROR"; exit 2; }
  echo "$uri"
}

# debootstrap 1.0.128 (Debian 12) has no script for suites newer than trixie: those are
# bootstrapped with the sid script, which is what testing is made from.
debootstrap_script_for() {
  [ -e "/usr/share/debootstrap/scripts/$1" ] || echo /usr/share/debootstrap/scripts/sid
}

mounted=()
unmount_all() {
  local i
  for ((i = ${#mounted[@]} - 1; i >= 0; i--)); do
    "${sudo_cmd[@]}" umount -l "${mounted[$i]}" 2>/dev/null || true
  done
  mounted=()
}
trap unmount_all EXIT
# Ctrl-C or a kill ends the whole run (after unmounting), not just the command it interrupted
trap 'unmount_all; exit 130' INT
trap 'unmount_all; exit 143' TERM

# Delete a root: first whatever is still mounted under it (a run killed with SIGKILL never ran
# its trap, and its /dev is the host's, bound), deepest first, then the files, never crossing
# into another file system.
remove_root() {
  local dir="$1" point
  [ -e "$dir" ] || return 0
  while read -r point; do
    "${sudo_cmd[@]}" umount -l "$point" 2>/dev/null || true
  done < <(awk -v root="$(realpath "$dir")" '$2 == root || index($2, root "/") == 1 {print $2}' \
             /proc/mounts | sort -r)
  "${sudo_cmd[@]}" rm -rf --one-file-system "$dir"
}

mount_into_root() {
  mkdir -p "$root/proc" "$root/dev" "$root/sys"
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
  if [ -n "${inside:-}" ]; then
    mkdir -p "$root$inside"
    if ! mountpoint -q "$root$inside"; then
      "${sudo_cmd[@]}" mount --bind "$here" "$root$inside"; mounted+=("$root$inside")
    fi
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

make_base_root() {
  # A minbase root of suite $1 in $root, once (marked by .truss-base-ok).
  local suite="$1"
  [ -f "$root/.truss-base-ok" ] && return 0
  command -v debootstrap >/dev/null || {
    log "installing debootstrap"
    "${sudo_cmd[@]}" apt-get update -qq -o DPkg::Lock::Timeout=600
    DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq \
      -o DPkg::Lock::Timeout=600 debootstrap >/dev/null
  }
  local mirror="${TRUSS_DEBIAN_MIRROR:-$(host_mirror)}"
  local script
  script=$(debootstrap_script_for "$suite")
  log "debootstrap $suite into $root (about 30 s)"
  remove_root "$root"
  mkdir -p "$(dirname "$root")"
  local out
  out=$(mktemp)
  # shellcheck disable=SC2086  # $script: empty or one path
  if ! "${sudo_cmd[@]}" debootstrap --variant=minbase "$suite" "$root" "$mirror" $script >"$out" 2>&1; then
    tail -n 20 "$out" >&2; log "debootstrap failed (log above)"; exit 1
  fi
  rm -f "$out"
  # A dated mirror's Release of a testing suite may be past its Valid-Until.
  echo 'Acquire::Check-Valid-Until "false";' > "$root/etc/apt/apt.conf.d/99truss-no-valid-until"
  # No services start inside the root while packages install.
  printf '#!/bin/sh\nexit 101\n' > "$root/usr/sbin/policy-rc.d"
  chmod +x "$root/usr/sbin/policy-rc.d"
  touch "$root/.truss-base-ok"
}

install_in_root() {
  # apt-get install the packages given, inside the root (its log shown only on failure).
  local out
  out=$(mktemp)
  if ! { in_root apt-get update -qq &&
         in_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq \
           --no-install-recommends "$@"; } >"$out" 2>&1; then
    tail -n 30 "$out" >&2; log "apt-get inside the root failed (log above)"; exit 1
  fi
  rm -f "$out"
}
