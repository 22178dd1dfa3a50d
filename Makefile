# The two commands of the README: `make reproduce` and `make test`.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python

.PHONY: reproduce test venv lint format notebooks clean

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

## All tests: lint, unit/property tests with doctests, then the notebooks under nbval.
## One BLAS thread: the matrices are small, and threads only contend on a loaded 2-core machine.
test: export OPENBLAS_NUM_THREADS = 1
test: venv lint
	$(PY) -m pytest -q
	$(PY) -m pytest -q --nbval --nbval-current-env --nbval-sanitize-with tests/nbval_sanitize.cfg notebooks

lint: venv
	$(PY) -m ruff check .
	$(PY) -m ruff format --check .

format: venv
	$(PY) -m ruff check --fix .
	$(PY) -m ruff format .

clean:
	rm -rf $(VENV) .pytest_cache .ruff_cache .hypothesis
