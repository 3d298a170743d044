# servo-z: the two commands of the README.
#   make handouts   -- the main job: PDF handouts in build/handouts/ (sets up .venv on first use)
#   make test       -- every test, lint included (sets up .venv on first use; what CI runs):
#                      make test-main, then make test-min
# and, for developers:
#   make test-main  -- every test of the main suite in .venv/ (not the minimum-versions job);
#                      installs Debian's chromium for the browser tests where apt-get can
#   make check      -- the fast loop: lint + every test not marked slow (no notebooks, PDFs, site, wheel)
#   make lint       -- ruff check + ruff format --check + mypy (the public signatures)
#   make format     -- ruff format + ruff check --fix
#   make notebooks  -- re-execute the notebooks in place (refresh their stored outputs)
#   make translations -- update the Japanese catalogs from the notebooks, list what to translate
#   make docs       -- the HTML site with the API reference in build/site/
#   make bench      -- the benchmarks -> bench/RESULTS.md, bench/RESULTS_plants.md
#   make test-min   -- the fast core and lab tests with the oldest supported dependencies
#                      (requirements-min.txt) in .venv-min/
#   make test-pythons -- the fast suite on Python 3.11, 3.12, 3.13 (pyenv's, when present)
# Without make (Windows): python -m tools.tasks <task>, see CONTRIBUTING.md.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed
PYTEST := $(PY) -m pytest -q -n 2 --dist loadscope

.PHONY: handouts test test-main check lint format notebooks translations docs bench clean test-min test-pythons

# (Re)install when the pins or the package metadata change.
$(STAMP): environment.txt pyproject.toml
	@test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --disable-pip-version-check -r environment.txt
	PYTHONWARNINGS=ignore $(PY) -m pip install --quiet --disable-pip-version-check --no-deps --no-build-isolation -e .
	@# build matplotlib's font cache now, so no notebook prints "building the font cache"
	@$(PY) -c "import matplotlib.pyplot" 2>/dev/null
	@touch $@

handouts: $(STAMP)
	$(PY) -m tools.handouts

test: test-main
	@$(MAKE) --no-print-directory test-min

test-main: lint
	$(PY) -m tools.browser install
	$(PYTEST)

check: lint
	SERVO_Z_EXAMPLES=5 $(PY) -m pytest -q -n 2 --dist load -m "not slow"

lint: $(STAMP)
	$(VENV)/bin/ruff check .
	$(VENV)/bin/ruff format --check .
	$(VENV)/bin/mypy

format: $(STAMP)
	$(VENV)/bin/ruff format .
	$(VENV)/bin/ruff check --fix .

# Re-execute every notebook in place (after a library change); nbval in
# `make test` then compares the stored outputs with fresh runs.
notebooks: $(STAMP)
	$(PY) -m tools.run_notebooks

# After `make notebooks`: new English -> empty entries, changed English -> fuzzy;
# then list every entry left to translate (exit 1 while any is left).
translations: $(STAMP)
	$(PY) -m tools.catalogs update
	$(PY) -m tools.catalogs check

docs: $(STAMP)
	$(PY) -m tools.build_site

# Benchmarks (never part of the tests): the core timings, then servo-z side by
# side with lcapy, python-control, scipy and nbconvert -> bench/RESULTS.md.
bench: $(STAMP)
	$(PY) -m pip install --quiet --disable-pip-version-check -r bench/requirements.txt
	$(PY) -m bench.bench_core
	$(PY) -m bench.bench_plants
	$(PY) -m bench.bench_stability_order
	$(PY) -m bench.bench_frequency
	$(PY) -m bench.bench_steady_state
	$(PY) -m bench.bench_controllers
	$(PY) -m bench.bench_fractional_delay
	$(PY) -m bench.bench_compare
	$(PY) -m bench.bench_lab
	$(PY) -m bench.bench_builder
	$(PY) -m bench.bench_handouts

# The fast tests (not the notebooks, PDFs, site or tools) in a given venv: the
# doctests of derivations/ (but the notebook helpers, which need the `notebook`
# extra) and tests/ outside tests/tools; no nbval, no xdist;
# hypothesis with 5 examples per property, as in `make check`.
FAST_TESTS := -m pytest -q -p no:cacheprovider -o addopts= --strict-markers --doctest-modules \
	-m "not slow" tests derivations --ignore=tests/tools --ignore=derivations/presentation/notebook.py

# The floors of pyproject.toml's dependencies, tested: .venv-min/ from
# requirements-min.txt (exact pins), the package installed without its deps.
MIN_VENV := .venv-min
test-min:
	@test -x $(MIN_VENV)/bin/python || $(PYTHON) -m venv $(MIN_VENV)
	$(MIN_VENV)/bin/python -m pip install --quiet --disable-pip-version-check -r requirements-min.txt
	PYTHONWARNINGS=ignore $(MIN_VENV)/bin/python -m pip install --quiet --disable-pip-version-check --no-deps -e .
	$(MIN_VENV)/bin/python -m pip check
	SERVO_Z_EXAMPLES=5 $(MIN_VENV)/bin/python $(FAST_TESTS)

# The fast suite on each supported Python (the pins of environment.txt that the
# tests need); an interpreter that is not installed is skipped with a message.
PYTHONS ?= 3.11:python3.11 3.12:/root/.pyenv/versions/3.12.1/bin/python3 3.13:/root/.pyenv/versions/3.13.0/bin/python3
test-pythons:
	$(PYTHON) -m tools.tasks test-pythons $(PYTHONS)

clean:
	rm -rf build
