PY := /usr/bin/python3

.PHONY: setup test test-core test-freecad test-gui demo bench

setup:
	@bash tools/setup.sh

test: setup
	$(PY) -m pytest -q -p no:cacheprovider tests

test-core: setup
	$(PY) -m pytest -q -p no:cacheprovider tests/core

test-freecad: setup
	$(PY) -m pytest -q -p no:cacheprovider tests/freecad

test-gui: setup
	$(PY) -m pytest -q -p no:cacheprovider tests/gui

demo: setup
	$(PY) -m TrussWorkbench demo

bench: setup
	$(PY) benchmarks/run_all.py
