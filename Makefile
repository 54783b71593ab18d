# Orbitwright: the two commands of the README.
#   make run   - start the service at http://127.0.0.1:8000
#   make test  - lint, type-check and run every test
SHELL := /bin/bash
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed-stamp
HOST ?= $(or $(ORBITWRIGHT_HOST),127.0.0.1)
PORT ?= $(or $(ORBITWRIGHT_PORT),8000)

.PHONY: run test lint typecheck pytest schema presets bench

$(STAMP): backend/pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet -e 'backend[dev]'
	touch $(STAMP)

run: $(STAMP)
	$(BIN)/uvicorn orbitwright.api:app --host $(HOST) --port $(PORT)

lint: $(STAMP)
	$(BIN)/ruff check --config backend/pyproject.toml backend tests bench

typecheck: $(STAMP)
	$(BIN)/mypy --config-file backend/pyproject.toml backend/src

pytest: $(STAMP)
	$(BIN)/pytest -q tests

test: lint typecheck pytest

# Regenerate the committed JSON Schema of the plan and the preset plans from the code.
schema: $(STAMP)
	$(BIN)/python -m orbitwright.plan.export schema shared/plan.schema.json

presets: $(STAMP)
	$(BIN)/python -m orbitwright.plan.export presets shared/presets

bench: $(STAMP)
	$(BIN)/python bench/bench_analyze.py
	$(BIN)/python bench/bench_api.py
