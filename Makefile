# make demo: set up .venv and generate the bundled templates into out/
# make test: set up .venv and run the whole test suite
PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed-stamp
DEMO_TEMPLATES := seedmeter

.PHONY: demo test bench clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --disable-pip-version-check -e '.[test]'
	touch $(STAMP)

demo: $(STAMP)
	@for t in $(DEMO_TEMPLATES); do \
		$(BIN)/geomgen generate templates/$$t.toml || exit $$?; \
	done

test: $(STAMP)
	$(BIN)/python -m pytest -q -p no:cacheprovider

bench: $(STAMP)
	$(BIN)/python benchmarks/stages.py

clean:
	rm -rf $(VENV) out/*/ *.egg-info
