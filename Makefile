# make demo: set up .venv and generate the bundled templates into out/
# make test: set up .venv, lint (ruff) and type-check (mypy) geomgen, and run the whole test suite
PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed-stamp
DEMO_TEMPLATES := seedmeter planter pickup

.PHONY: demo test bench clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --disable-pip-version-check -e '.[test]'
	touch $(STAMP)

# exit status 1 means "generated, interference found": the report says where
demo: $(STAMP)
	@for t in $(DEMO_TEMPLATES); do \
		$(BIN)/geomgen generate templates/$$t.toml; rc=$$?; \
		if [ $$rc -eq 1 ]; then echo "$$t: interference found, see out/$$t/report.html"; \
		elif [ $$rc -ne 0 ]; then exit $$rc; fi; \
	done

test: $(STAMP)
	$(BIN)/ruff check geomgen tests benchmarks cli.py
	$(BIN)/mypy
	$(BIN)/python -m pytest -q -p no:cacheprovider -n 2

bench: $(STAMP)
	$(BIN)/python benchmarks/stages.py
	$(BIN)/python benchmarks/sweep.py
	$(BIN)/python benchmarks/explore.py

clean:
	rm -rf $(VENV) out/*/ *.egg-info
