# The three commands of the README: `make reproduce`, `make test` and `make explore`.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
# flexarm limits BLAS to one thread inside its own solves (flexarm._threads, threadpoolctl), so
# its speed does not depend on this variable; it stays as belt and braces for the rest (scipy
# and numpy calls in notebooks, whose displayed round-off depends on the thread count).
export OPENBLAS_NUM_THREADS := 1
# Python writes its bytecode caches (__pycache__/, git-ignored) even where the shell says not to:
# every pytest worker, notebook kernel and CLI subprocess of `make test` would otherwise compile
# flexarm and rewrite the tests' assertions again (2.3 s per pytest collection, measured).
unexport PYTHONDONTWRITEBYTECODE
# Notebooks show their figures inline, as when they were executed (whatever MPLBACKEND says)
INLINE := module://matplotlib_inline.backend_inline

.PHONY: reproduce test test-reruns explore bench references venv lint format notebooks clean

venv: $(VENV)/.installed

$(VENV)/.installed: environment.txt pyproject.toml
	bash tools/system_deps.sh
	$(PYTHON) -c 'import sys; assert sys.version_info >= (3, 11), "flexarm needs Python >= 3.11"'
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -r environment.txt
	touch $@

## Main job: re-execute every notebook in order; regenerate figures/ and data/results/.
reproduce: venv
	$(PY) tools/reproduce.py

## Speed, machine-dependent by nature: a new saved bench run (data/results/bench.json, in the
## environment users have: no BLAS variable set) and notebook 11 with its timing cells
## regenerated. `make reproduce` keeps those cells as committed.
bench: venv
	env -u OPENBLAS_NUM_THREADS $(PY) -m flexarm.study.bench --json --output data/results/bench.json >/dev/null
	$(PY) tools/reproduce.py --machine-outputs notebooks/11_performance.ipynb

## The cached Exudyn tip histories that the tests compare with (data/reference/exudyn_histories.*):
## rerun after a change of their inputs (tests/test_exudyn_cache.py says when; a few minutes).
references: venv
	$(PY) -m flexarm.study.verification.exudyn_cache

## All tests: lint (ruff, import layers, mypy), unit/property tests with doctests on every
## core (pytest-xdist), the notebooks under nbval, one notebook per core (loadscope keeps a
## notebook's cells in order on one worker), then the re-runs of notebooks with other
## parameters (tests/test_reruns.py, minutes of CPU; `make test-reruns` runs them alone).
## Lint runs beside the unit tests (mypy's first run is ~20 s of one core); its output
## follows theirs, and either failing fails the target.
test: venv
	@$(MAKE) --no-print-directory lint > .lint.log 2>&1 & lint=$$!; \
	$(PY) -m pytest -q -n auto -m "not reruns"; unit=$$?; \
	wait $$lint; linted=$$?; cat .lint.log; rm -f .lint.log; \
	[ $$linted -eq 0 ] || echo "make lint failed" >&2; [ $$linted -eq 0 ] && [ $$unit -eq 0 ]
	MPLBACKEND=$(INLINE) $(PY) -m pytest -q -n auto --dist loadscope -p nbval --nbval \
		--nbval-current-env --nbval-sanitize-with tests/nbval_sanitize.cfg notebooks
	$(MAKE) --no-print-directory test-reruns

## The notebooks re-run with other parameters into run folders (tests/test_reruns.py).
test-reruns: venv
	$(PY) -m pytest -q -n auto -m reruns tests/test_reruns.py

## The explorer (notebooks/00_explore.ipynb) as a web page at http://localhost:$(PORT), served
## by Voila with no code shown; Ctrl-C stops the server and its kernels.
PORT ?= 8866
explore: venv
	$(VENV)/bin/voila --no-browser --port=$(PORT) --Voila.port_retries=0 --strip_sources=True \
		notebooks/00_explore.ipynb

lint: venv
	$(PY) -m ruff check .
	$(PY) -m ruff format --check .
	$(VENV)/bin/lint-imports
	$(PY) -m mypy

format: venv
	$(PY) -m ruff check --fix .
	$(PY) -m ruff format .

clean:
	rm -rf $(VENV) .pytest_cache .ruff_cache .hypothesis
