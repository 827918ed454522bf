# One-command targets. `make test` and the dataset targets set up .venv/ themselves.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.datagen-installed
OUT    ?= out/tote
SCENES ?= 4

.PHONY: setup llvm test smoke bench dataset clean distclean

setup: $(STAMP)

$(STAMP): pyproject.toml
	@bash tools/install_llvm.sh
	@test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[test]'
	@touch $(STAMP)

llvm:
	@bash tools/install_llvm.sh

test: setup
	$(BIN)/python -m pytest -q

smoke: setup
	$(BIN)/python -m pytest -q -m smoke

bench: setup
	$(BIN)/python tools/bench.py
	$(BIN)/python tools/bench_integrator.py

# A small default dataset: $(SCENES) tote scenes into $(OUT), then a contact sheet per scene.
dataset: setup
	$(BIN)/datagen render --recipe scenes/tote.yaml --scenes $(SCENES) --out $(OUT)
	$(BIN)/datagen preview $(OUT)

clean:
	rm -rf out bench-out bench .pytest_cache build *.egg-info
	find . -name __pycache__ -type d -prune -exec rm -rf {} +

distclean: clean
	rm -rf $(VENV)
