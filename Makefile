# balance-compiler: `make demo` sets everything up, then compiles and verifies every spec;
# `make test` runs the quality gates and the test suite. Both work on a fresh machine.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
SPECS  := $(sort $(wildcard specs/*.yaml))
STAMP  := $(VENV)/.installed

.PHONY: setup demo test lint generated check-generated bench fuzz clean

setup: $(STAMP)

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[dev]'
	touch $@

demo: setup
	$(BIN)/balance compile $(SPECS)
	$(BIN)/balance verify $(SPECS)

lint: setup
	$(BIN)/ruff check compiler tests benchmarks
	$(BIN)/ruff format --check compiler tests benchmarks
	$(BIN)/mypy compiler
	$(BIN)/ruff check --no-cache generated/*/plant.py
	$(BIN)/ruff format --check --no-cache generated/*/plant.py

check-generated: setup
	$(BIN)/balance compile --check $(SPECS)

test: lint check-generated
	$(BIN)/python -m pytest -q

generated: setup
	$(BIN)/balance compile $(SPECS)

bench: setup
	$(BIN)/python benchmarks/run.py
	$(BIN)/python benchmarks/spatial.py
	$(BIN)/python benchmarks/robots.py specs/rpr3_idler.yaml specs/rpr3_scott_russell.yaml specs/scott_russell.yaml
	$(BIN)/python benchmarks/arms.py
	$(BIN)/python benchmarks/studies.py

# The robustness property tests at 20x their CI size: 5,640 in-process compiles and
# verifications, 10,000 command-line runs (counted in the output: 8,000 spec compiles and
# checks, 2,000 crafted directories, study files and odd command lines), 300 scaled designs.
fuzz: setup
	BALANCE_FUZZ_SCALE=20 $(BIN)/python -m pytest -q tests/test_robustness.py \
		tests/test_robustness_inputs.py tests/test_reliability_scale.py

clean:
	rm -rf build .pytest_cache .mypy_cache .ruff_cache
