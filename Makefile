# Two commands do all the set-up on a fresh machine (Python >= 3.10 and a C compiler):
#   make paper   builds the FMUs if needed, runs the paper's scenarios, writes the HTML report
#   make test    runs the test suite (in parallel, one worker per core)
PYTHON ?= python3
VENV   ?= .venv
OUT    ?= runs/paper
BIN     = $(VENV)/bin

.PHONY: paper test bench clean

$(BIN)/activate:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip

# the main job needs only the package; the tests and benchmarks add their extras
$(VENV)/.installed-run: pyproject.toml | $(BIN)/activate
	$(BIN)/pip install --quiet -e .
	touch $@

$(VENV)/.installed-test: pyproject.toml | $(BIN)/activate
	$(BIN)/pip install --quiet -e '.[test]'
	touch $@ $(VENV)/.installed-run

$(VENV)/.installed-bench: pyproject.toml | $(BIN)/activate
	$(BIN)/pip install --quiet -e '.[test,bench]'
	touch $@ $(VENV)/.installed-test $(VENV)/.installed-run

paper: $(VENV)/.installed-run
	$(BIN)/robocosim paper --out $(OUT)

test: $(VENV)/.installed-test
	$(BIN)/python -m pytest -q -n auto

bench: $(VENV)/.installed-bench
	$(BIN)/python -m benchmarks

clean:
	rm -rf fmus/build runs .pytest_cache
