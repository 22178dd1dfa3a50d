# The two commands of the README: `make reproduce` and `make test`.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
# One BLAS thread everywhere: the matrices are small, threads only contend on 2 cores, and the
# round-off that notebooks 08 and 11 display depends on the thread count.
export OPENBLAS_NUM_THREADS := 1
# Notebooks show their figures inline, as when they were executed (whatever MPLBACKEND says)
INLINE := module://matplotlib_inline.backend_inline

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

## All tests: lint (ruff, import layers, mypy), unit/property tests with doctests, then the
## notebooks under nbval.
test: venv lint
	$(PY) -m pytest -q
	MPLBACKEND=$(INLINE) $(PY) -m pytest -q -p nbval --nbval --nbval-current-env \
		--nbval-sanitize-with tests/nbval_sanitize.cfg notebooks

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
