#!/usr/bin/env bash
# `make lint`: ruff (ruff.toml) over every Python file of the repository.  Ruff is installed
# once, at the pinned version, into the cache (no system change): a new ruff release must not
# turn CI red by itself.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cache="${TRUSS_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/trussworkbench}"
RUFF_VERSION=0.17.8
target="$cache/ruff-$RUFF_VERSION"
if [ ! -x "$target/bin/ruff" ]; then
  echo "lint: installing ruff $RUFF_VERSION into $target" >&2
  rm -rf "$target.partial"
  /usr/bin/python3 -m pip install -q --disable-pip-version-check --root-user-action=ignore \
    --target "$target.partial" "ruff==$RUFF_VERSION"
  mv "$target.partial" "$target"
fi
cd "$here"
"$target/bin/ruff" check --no-cache TrussWorkbench tests tools benchmarks InitGui.py Init.py
