# uavcover: every target sets up .venv from pyproject.toml on first use.
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
BENCH_STAMP := $(VENV)/.bench-installed

.DEFAULT_GOAL := help
.PHONY: help venv test test-all bench reproduce reproduce-wind figures lint clean

help: ## List the targets
	@grep -E '^[a-zA-Z_-]+:.*## ' $(MAKEFILE_LIST) | awk 'BEGIN {FS = ":.*## "}; {printf "  %-12s %s\n", $$1, $$2}'

# constraints.txt pins the versions the committed results were computed with
$(STAMP): pyproject.toml constraints.txt
	$(PY) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip
	$(BIN)/python -m pip install -q -c constraints.txt -e '.[dev,cluster,mavsdk]'
	touch $(STAMP)

$(BENCH_STAMP): $(STAMP)
	$(BIN)/python -m pip install -q -c constraints.txt -e '.[dev,cluster,bench]'
	touch $(BENCH_STAMP)

venv: $(STAMP) ## Create and fill .venv from pyproject.toml

test: $(STAMP) ## Run the test suite (not the slow tests) on both cores
	$(BIN)/python -m pytest -n 2 --dist worksteal -q

test-all: $(STAMP) ## Run every test, the slow ones too
	$(BIN)/python -m pytest -n 2 --dist worksteal -q -m ''

bench: $(BENCH_STAMP) ## Measure speed: one JSON line per figure
	$(BIN)/python experiments/bench_planner.py
	$(BIN)/python experiments/bench_sixdof.py
	$(BIN)/python experiments/bench_sweeps.py

reproduce: $(STAMP) ## Run every sweep (both cores), then Figures 10-15, Table 1 and docs/results.md
	$(BIN)/python experiments/reproduce.py

reproduce-wind: $(STAMP) ## Run the wind sweeps (2,640 6-DOF runs), then the figures and docs/results.md
	$(BIN)/python experiments/reproduce.py --experiments wind wind_safety

figures: $(STAMP) ## Redraw the figures and the report from results/*.csv (no flying)
	$(BIN)/python figures/make_all.py
	$(BIN)/python experiments/report.py

lint: $(STAMP) ## ruff check and format check
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .

clean: ## Remove outputs and caches (keeps .venv)
	rm -rf outputs multirun .pytest_cache
	find . -name __pycache__ -type d -prune -exec rm -rf {} +
