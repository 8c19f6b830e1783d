# Two commands do all the set-up on a fresh machine (Python >= 3.10 and a C compiler):
#   make paper   builds the FMUs if needed, runs the paper's scenarios, writes the HTML report
#   make test    runs the test suite
PYTHON ?= python3
VENV   ?= .venv
OUT    ?= runs/paper
BIN     = $(VENV)/bin

.PHONY: paper test bench clean

$(BIN)/activate:
	$(PYTHON) -m venv $(VENV)

$(VENV)/.installed: pyproject.toml | $(BIN)/activate
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -e '.[test,bench]'
	touch $@

paper: $(VENV)/.installed
	$(BIN)/robocosim paper --out $(OUT)

test: $(VENV)/.installed
	$(BIN)/python -m pytest -q

bench: $(VENV)/.installed
	$(BIN)/python -m benchmarks

clean:
	rm -rf fmus/build runs .pytest_cache
