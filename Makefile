# servo-z: the two commands of the README.
#   make handouts   -- the main job (sets up .venv on first use)
#   make test       -- every test (sets up .venv on first use)
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed

.PHONY: handouts test bench clean

# (Re)install when the pins or the package metadata change.
$(STAMP): environment.txt pyproject.toml
	@test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --disable-pip-version-check -r environment.txt
	$(PY) -m pip install --quiet --disable-pip-version-check --no-deps --no-build-isolation -e .
	@touch $@

handouts: $(STAMP)
	$(PY) -m derivations

test: $(STAMP)
	$(PY) -m pytest -q

bench: $(STAMP)
	$(PY) bench/bench_core.py

clean:
	rm -rf build
