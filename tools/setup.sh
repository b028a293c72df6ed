#!/usr/bin/env bash
# Idempotent setup for TrussWorkbench: Debian packages, the OpenMesh wheel (built once, cached),
# and the checkout linked into FreeCAD's Mod folders.  Safe to run again; fast when done.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
PY=/usr/bin/python3
OPENMESH_VERSION=1.2.1
# IfcOpenShell for the IFC export: 0.8.x, whose wheel takes any numpy (0.9 requires numpy 2, which
# breaks Debian 12's scipy 1.10 in the same interpreter); its pure-Python dependencies come from
# Debian, and the wheel is installed with --no-deps so that pip never replaces Debian's numpy.
IFCOPENSHELL_VERSION=0.8.4.post1
cache="${TRUSS_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/trussworkbench}"
# python3-setuptools and python3-wheel: the OpenMesh wheel build needs them, and Debian 13's pip
# no longer pulls them in.
packages=(freecad-python3 python3-numpy python3-scipy python3-pytest python3-pip python3-matplotlib python3-hypothesis
          xvfb xauth cmake g++ python3-dev python3-setuptools python3-wheel
          python3-shapely python3-isodate python3-dateutil python3-lark python3-typing-extensions)
# The peers, installed where the release has them: evolver-nox (Surface Evolver, the benchmarks'
# minimal-surface peer) and calculix-ccx (CalculiX, the structural check's second solver; Debian
# 13 has no calculix-ccx, and its tests then skip saying so).
optional_packages=(evolver-nox calculix-ccx)
# FreeCAD 1.1's FEM runs CalculiX through femsolver/calculix/calculixtools.py, which imports VTK's
# Python modules (Debian's freecad recommends python3-vtk9): the FEM hand-off's solve test needs
# them; FreeCAD 0.20 and 1.0 do not import them.
if grep -qs vtkmodules /usr/share/freecad/Mod/Fem/femsolver/calculix/calculixtools.py; then
  optional_packages+=(python3-vtk9)
fi

sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)

is_installed() { [ "$(dpkg-query -W -f='${Status}' "$1" 2>/dev/null || true)" = "install ok installed" ]; }

missing=()
for p in "${packages[@]}"; do
  is_installed "$p" || missing+=("$p")
done
optional_missing=()
for p in "${optional_packages[@]}"; do
  is_installed "$p" || optional_missing+=("$p")
done
if [ $(( ${#missing[@]} + ${#optional_missing[@]} )) -gt 0 ]; then
  "${sudo_cmd[@]}" apt-get update -qq -o DPkg::Lock::Timeout=600
fi
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing Debian packages: ${missing[*]}"
  log=$(mktemp)
  if ! DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq -o DPkg::Lock::Timeout=600 "${missing[@]}" >"$log" 2>&1; then
    tail -n 20 "$log" >&2; echo "setup: apt-get install failed (log above)" >&2; exit 1
  fi
  rm -f "$log"
fi
for p in "${optional_missing[@]}"; do
  # No pipe into `grep -q` here: under pipefail, grep leaving at its first match kills
  # apt-cache with SIGPIPE and the test fails at random (5 of 8 runs on Debian 13).
  policy=$(apt-cache policy "$p" 2>/dev/null || true)
  if [ -z "$policy" ] || [[ "$policy" == *"Candidate: (none)"* ]]; then
    echo "setup: note: $p is not in this release's archive; what needs it skips, saying so"
    continue
  fi
  echo "setup: installing Debian package: $p"
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq -o DPkg::Lock::Timeout=600 "$p" >/dev/null 2>&1 ||
    { echo "setup: apt-get install $p failed" >&2; exit 1; }
done

if ! "$PY" -c "import openmesh" 2>/dev/null; then
  mkdir -p "$cache/wheels"
  wheel=$(ls "$cache"/wheels/openmesh-"$OPENMESH_VERSION"-*.whl 2>/dev/null | head -n 1 || true)
  if [ -z "$wheel" ]; then
    echo "setup: building the OpenMesh $OPENMESH_VERSION wheel (about two minutes, cached in $cache)"
    # CMake 4 (forky) refuses OpenMesh's cmake_minimum_required below 3.5 unless told the
    # policy floor; older CMake ignores the variable.
    CMAKE_POLICY_VERSION_MINIMUM=3.5 \
      "$PY" -m pip wheel -q --no-deps --no-build-isolation -w "$cache/wheels" "openmesh==$OPENMESH_VERSION"
    wheel=$(ls "$cache"/wheels/openmesh-"$OPENMESH_VERSION"-*.whl | head -n 1)
  fi
  "${sudo_cmd[@]}" "$PY" -m pip install -q --no-deps --break-system-packages --root-user-action=ignore "$wheel"
  "$PY" -c "import openmesh" || { echo "setup: openmesh does not import after install" >&2; exit 1; }
fi

# IfcOpenShell: the 42 MB wheel downloaded once per Python version and cached like the others.
if ! "$PY" -c "import ifcopenshell" 2>/dev/null; then
  mkdir -p "$cache/wheels"
  tag=$("$PY" -c 'import sys; print("py%d%d" % sys.version_info[:2])')
  wheel=$(ls "$cache"/wheels/ifcopenshell-"$IFCOPENSHELL_VERSION"-"$tag"-*.whl 2>/dev/null | head -n 1 || true)
  if [ -z "$wheel" ]; then
    echo "setup: downloading the IfcOpenShell $IFCOPENSHELL_VERSION wheel (42 MB, cached in $cache)"
    "$PY" -m pip download -q --no-deps -d "$cache/wheels" "ifcopenshell==$IFCOPENSHELL_VERSION"
    wheel=$(ls "$cache"/wheels/ifcopenshell-"$IFCOPENSHELL_VERSION"-"$tag"-*.whl | head -n 1)
  fi
  "${sudo_cmd[@]}" "$PY" -m pip install -q --no-deps --break-system-packages --root-user-action=ignore "$wheel"
  "$PY" -c "import ifcopenshell" || { echo "setup: ifcopenshell does not import after install" >&2; exit 1; }
fi

# CHOLMOD (scikit-sparse 0.4.12; 0.5 does not build against Debian's SuiteSparse) is an optional
# accelerator of the linear solve: the solver falls back to scipy alone when it is missing, so
# a failed build only warns.
if ! "$PY" -c "import sksparse.cholmod" 2>/dev/null; then
  if ! is_installed libsuitesparse-dev; then
    DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq -o DPkg::Lock::Timeout=600 libsuitesparse-dev >/dev/null 2>&1 || true
  fi
  wheel=$(ls "$cache"/wheels/scikit_sparse-0.4.12-*.whl 2>/dev/null | head -n 1 || true)
  if [ -z "$wheel" ]; then
    echo "setup: building the scikit-sparse 0.4.12 wheel (CHOLMOD, about a minute, cached)"
    "$PY" -m pip wheel -q --no-deps -w "$cache/wheels" "scikit-sparse==0.4.12" >/dev/null 2>&1 || true
    wheel=$(ls "$cache"/wheels/scikit_sparse-0.4.12-*.whl 2>/dev/null | head -n 1 || true)
  fi
  if [ -n "$wheel" ]; then
    "${sudo_cmd[@]}" "$PY" -m pip install -q --no-deps --break-system-packages --root-user-action=ignore "$wheel" || true
  fi
  "$PY" -c "import sksparse.cholmod" 2>/dev/null ||
    echo "setup: note: CHOLMOD (scikit-sparse) unavailable here, the solver uses scipy alone (same results; Example 2 takes 0.98 s instead of 0.60 s)"
fi

# PySide6 (Qt6, as in FreeCAD 1.1) only for tests/core/test_qt_compat.py: the panels' enum
# handling is tested under both bindings.  FreeCAD itself keeps using PySide2.
if ! "$PY" -c "import PySide6.QtWidgets" 2>/dev/null; then
  "${sudo_cmd[@]}" "$PY" -m pip install -q --break-system-packages --root-user-action=ignore "PySide6-Essentials" || echo "setup: warning: PySide6 unavailable, test_qt_compat fails"
fi

# Each FreeCAD reads FreeCAD.getUserAppDataDir()/Mod: Debian's 0.20.2 and 1.0
# ~/.local/share/FreeCAD/Mod (Debian builds 0.20 with the XDG layout), 1.1 a folder per minor
# version, ~/.local/share/FreeCAD/v1-1/Mod, once it exists (made here; without it 1.1 reads
# ~/.local/share/FreeCAD/Mod); upstream's 0.20 builds (AppImage) ~/.FreeCAD/Mod.
for mod in "$HOME/.FreeCAD/Mod" "$HOME/.local/share/FreeCAD/Mod" "$HOME/.local/share/FreeCAD/v1-1/Mod"; do
  mkdir -p "$mod"
  ln -sfn "$here" "$mod/TrussWorkbench"
done
echo "setup: ready (FreeCAD $("$PY" -c 'import sys; sys.path.append("/usr/lib/freecad-python3/lib"); import FreeCAD; print(".".join(FreeCAD.Version()[:3]))'), openmesh $("$PY" -c 'import openmesh; print(getattr(openmesh, "__version__", "'"$OPENMESH_VERSION"'"))'), ifcopenshell $("$PY" -c 'import ifcopenshell; print(ifcopenshell.version)'))"
