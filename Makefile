# The README's quick start: `make run` (main job) and `make test` (test suite).
# Each creates .venv if it is missing; torch==2.13.0 (the CPU build on local disk) goes in first so
# that the project's torch range is met without a multi-GB download.
PY := .venv/bin/python
STAMP := .venv/.installed
export NUMBA_CACHE_DIR ?= $(CURDIR)/.numba_cache

.PHONY: setup run test test-slow lint validation results results-v0 clean

setup: $(STAMP)

$(STAMP): pyproject.toml
	test -x $(PY) || python3 -m venv .venv
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet torch==2.13.0
	$(PY) -m pip install --quiet -e '.[dev]'
	touch $(STAMP)

run: $(STAMP)
	$(PY) -m agents run --out out

test: $(STAMP)
	$(PY) -m pytest -q

test-slow: $(STAMP)
	$(PY) -m pytest -q -m slow

validation: $(STAMP)   # regenerate docs/validation_v0.md and docs/validation.md from an empty trim cache
	$(PY) -m validation --fresh --model v0
	$(PY) -m validation --fresh --model v1

results: $(STAMP)      # regenerate docs/results.md (v1, from the committed learned_medium.json; seconds)
	$(PY) -m agents.results_v1

results-v0: $(STAMP)   # regenerate docs/results_v0.md from the shipped v0 policies (about 2 minutes)
	$(PY) -m agents.results

lint: $(STAMP)
	$(PY) -m ruff check .

clean:
	rm -rf .venv .numba_cache out
