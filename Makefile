# YORI developer targets. `make test` is what CI runs (.ci/run); `make demo` is the quickstart.
PY ?= python3
VENV ?= .venv
BIN := $(VENV)/bin
RECIPE ?= recipes/steak_frites.yaml

.PHONY: install demo test lint pytest wheel clean

$(BIN)/yori-cli: pyproject.toml
	$(PY) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip
	# torch: the CPU wheel this machine keeps on disk (a bare `torch` would pull a multi-GB CUDA build)
	$(BIN)/pip install -q "torch==2.13.0"
	$(BIN)/pip install -q -e ".[dev]"
	touch $@

install: $(BIN)/yori-cli

demo: install
	$(BIN)/yori-cli execute $(RECIPE) --record runs/$(basename $(notdir $(RECIPE))).mcap

lint: install
	$(BIN)/ruff check src tests benchmarks
	$(BIN)/ruff format --check src tests benchmarks
	$(BIN)/mypy

pytest: install
	$(BIN)/python -m pytest

test: lint pytest

wheel: install
	$(BIN)/pip wheel --no-deps -q -w dist .

clean:
	rm -rf $(VENV) dist build runs .pytest_cache .mypy_cache .ruff_cache
