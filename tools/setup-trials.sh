#!/usr/bin/env bash
# `make setup` as a new user runs it, N times on a new Debian machine of a release:
#
#   bash tools/setup-trials.sh SUITE [N]      # SUITE: bookworm (12), trixie (13), forky
#
# Each trial is a fresh copy of a minbase root of SUITE with only what a user needs to get the
# checkout (git, make, ca-certificates), a `git clone` of this checkout's HEAD, a new HOME (no
# wheel cache), `make setup`, and then `freecadcmd -t TestTrussApp` from the clone.  Downloaded
# .deb files are shared between the trials (the same bytes apt would fetch again).  Prints one
# line a trial and a last line `setup trials SUITE: K of N passed`; exits 1 unless all passed.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cache="${TRUSS_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/trussworkbench}"
suite="${1:-}"
trials="${2:-5}"
case "$suite" in
  bookworm|trixie|forky) ;;
  *) echo "setup-trials: the first argument is the suite: bookworm, trixie or forky" >&2; exit 2 ;;
esac
[[ "$trials" =~ ^[1-9][0-9]*$ ]] || { echo "setup-trials: N is a whole number from 1 (got '$trials')" >&2; exit 2; }
log() { echo "setup-trials $suite: $*" >&2; }
mkdir -p "$cache"
# one run per suite at a time: two would share, then delete, each other's trial root
exec 9>"$cache/trial-$suite.lock"
flock -n 9 || { log "another setup-trials run of $suite holds $cache/trial-$suite.lock"; exit 1; }
inside=
# shellcheck source=tools/debian-root.sh
source "$here/tools/debian-root.sh"

base="$cache/trial-base-$suite"
archives="$cache/trial-debs-$suite"
root="$base"
make_base_root "$suite"
if [ ! -f "$base/.truss-trial-ok" ]; then
  copy_host_settings
  mount_into_root
  install_in_root ca-certificates git make
  unmount_all
  touch "$base/.truss-trial-ok"
fi
mkdir -p "$archives/partial"
passed=0
for ((i = 1; i <= trials; i++)); do
  root="$cache/trial-$suite"
  remove_root "$root"
  cp -a "$base" "$root"
  copy_host_settings
  mount_into_root
  "${sudo_cmd[@]}" mount --bind "$archives" "$root/var/cache/apt/archives"
  mounted+=("$root/var/cache/apt/archives")
  git -C "$here" bundle create "$root/checkout.bundle" HEAD >/dev/null 2>&1
  started=$(date +%s)
  log_file="$cache/trial-$suite-$i.log"
  if in_root bash -c 'git clone -q /checkout.bundle /root/TrussWorkbench &&
                      cd /root/TrussWorkbench && make setup &&
                      freecadcmd -t TestTrussApp' >"$log_file" 2>&1; then
    passed=$((passed + 1))
    verdict="passed"
  else
    verdict="FAILED (log: $log_file)"
  fi
  ready=$(awk '/^setup: ready/ {line = $0} END {print line}' "$log_file")
  echo "trial $i of $trials: $verdict in $(( $(date +%s) - started )) s; ${ready:-no 'setup: ready' line}"
  unmount_all
  remove_root "$root"
done
echo "setup trials $suite: $passed of $trials passed"
[ "$passed" -eq "$trials" ]
