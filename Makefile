# Two commands for a newcomer:  make verify  (the report)  and  make test  (the tests).
# The environment (.venv, pip install -e .[test]) is built on first use.
PYTHON ?= python3
VENV   ?= .venv
PY      = $(VENV)/bin/python
STAMP   = $(VENV)/.installed-stamp

.PHONY: verify verify-quick test test-all bench env clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[test]'
	touch $(STAMP)

env: $(STAMP)

verify: $(STAMP)            ## full report -> reports/build/index.html
	$(PY) -m sph verify

verify-quick: $(STAMP)      ## the quick subset CI checks, in a few minutes
	$(PY) -m sph verify --quick

test: $(STAMP)              ## unit + quick verification tests (what CI runs), 2 processes (pytest-xdist)
	$(PY) -m pytest -q -m "not slow" -n 2 --dist loadfile --no-loadscope-reorder

test-all: $(STAMP)          ## also the slow tests (full spacings, sweeps)
	$(PY) -m pytest -q

bench: $(STAMP)
	$(PY) -m sph bench --scaling

clean:
	rm -rf reports/build out .pytest_cache $${XDG_CACHE_HOME:-$$HOME/.cache}/sph-workbench

# ---------------------------------------------------------------- browser GUI (issue 15)
.PHONY: gui
gui: $(STAMP)               ## browser GUI on http://127.0.0.1:8765 (set up, run, post-process)
	$(PY) -m sph gui
# OpenFOAM side by side (issue 19): Debian's openfoam package (root: apt-get), then the stored
# results of reference/data/openfoam/ regenerated, one run at a time (OpenFOAM and SPH serial).
OPENFOAM_RUNS = "dam-break-2d --set n_across=20" "dam-break-2d --set n_across=40" "dam-break-2d --set n_across=60" \
                "conduction-2d --set dx=0.004" "conduction-2d --set dx=0.002" "conduction-2d --set dx=0.001"
.PHONY: openfoam
openfoam: $(STAMP)
	test -f /usr/share/openfoam/etc/bashrc || (apt-get update && apt-get install -y openfoam)
	for run in $(OPENFOAM_RUNS); do NUMBA_NUM_THREADS=1 $(PY) -m sph openfoam $$run --store --with-sph --no-progress || exit 1; done
