PY := /usr/bin/python3

.PHONY: setup lint test test-core test-freecad test-gui test-freecad1 freecad1-shell test-freecad11 freecad11-shell test-no-openmesh demo bench

setup:
	@bash tools/setup.sh

# ruff (ruff.toml), installed at its pinned version into the cache by tools/lint.sh
lint:
	@bash tools/lint.sh

test: setup
	$(PY) -m pytest -q -p no:cacheprovider tests

test-core: setup
	$(PY) -m pytest -q -p no:cacheprovider tests/core

test-freecad: setup
	$(PY) -m pytest -q -p no:cacheprovider tests/freecad

test-gui: setup
	$(PY) -m pytest -q -p no:cacheprovider tests/gui

# The whole suite again inside a cached Debian root per FreeCAD release (tools/freecad-lane.sh):
# Debian 13 (trixie) with FreeCAD 1.0 (Qt 5), Debian forky with FreeCAD 1.1 (Qt 6, Python 3.14).
test-freecad1:
	@bash tools/freecad-lane.sh 1.0 test

freecad1-shell:
	@bash tools/freecad-lane.sh 1.0 shell

test-freecad11:
	@bash tools/freecad-lane.sh 1.1 test

freecad11-shell:
	@bash tools/freecad-lane.sh 1.1 shell

# openmesh blocked (also in child processes): the workbench on the numpy mesh readers alone
test-no-openmesh: setup
	TRUSS_BLOCK_OPENMESH=1 PYTHONPATH=$(CURDIR)/tests/no_openmesh \
		$(PY) -m pytest -q -p no:cacheprovider -rs tests/core tests/freecad

demo: setup
	$(PY) -m TrussWorkbench demo

bench: setup
	$(PY) benchmarks/run_all.py
