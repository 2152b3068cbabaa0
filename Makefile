# make demo  : create .venv, install, run the main job on the bundled catalogs
# make test  : create .venv, install, run the whole test suite
# make bench : create .venv, install, run the benchmarks (minutes); make bench ARGS=--huge adds the
#              1e9-design sweep (or make bench-huge for that one alone)
# make check : the quick lane: every test but the slow ones (under a minute)
PYTHON ?= python3.11
VENV   ?= .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed

.PHONY: demo test check bench bench-huge clean bytecode

$(STAMP): pyproject.toml
	@command -v $(PYTHON) >/dev/null 2>&1 || { echo "make: $(PYTHON) not found; set PYTHON=/path/to/python3.11"; exit 2; }
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[test,bench]'
	@touch $(STAMP)

# The package's bytecode, written here as a non-editable pip install writes it: where
# PYTHONDONTWRITEBYTECODE is set (CI machines, containers) Python would otherwise compile every
# optim module from source at each start (about 40 ms of `optim design`). Fresh files are skipped.
bytecode: $(STAMP)
	@$(PY) -m compileall -q -j0 optim >/dev/null

demo: bytecode
	$(VENV)/bin/optim study selection-paper
	$(VENV)/bin/optim rank --distance 100 --cell 25 --hops paper
	$(VENV)/bin/optim study cost-vs-tjt

# Tests run on TEST_WORKERS processes (pytest-xdist); TEST_WORKERS=0 runs them in this process.
TEST_WORKERS ?= 2

test: bytecode
	$(PY) -m pytest -q -n $(TEST_WORKERS)

check: bytecode
	$(PY) -m pytest -q -n $(TEST_WORKERS) -m 'not slow'

ARGS ?=

bench: bytecode
	$(PY) benchmarks/run.py $(ARGS)

bench-huge: bytecode
	$(PY) benchmarks/run.py --huge --only huge --out benchmarks/results/bench-huge.json

clean:
	rm -rf $(VENV) out
