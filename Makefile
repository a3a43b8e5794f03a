# The README's two commands are `make demo` and `make test`; both run `setup` first.
SHELL := /bin/bash
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
PIP := $(PY) -m pip
STAMP := $(VENV)/.setup-stamp
PKGS := packages/legsim packages/legctl packages/ptreg packages/pcpolicy integration
PYPROJECTS := $(foreach p,$(PKGS),$(p)/pyproject.toml)

export MUJOCO_GL ?= egl
export PYOPENGL_PLATFORM ?= egl

.PHONY: setup test test-slow demo bench lint clean

setup: $(STAMP)

# Idempotent: re-runs only when a pyproject changes or the venv is missing.
$(STAMP): $(PYPROJECTS) Makefile
	@bash tools/ensure_system_deps.sh
	@test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PIP) install -q --upgrade pip
	$(PIP) install -q torch==2.13.0
	$(PIP) install -q $(foreach p,$(PKGS),-e '$(p)[test]')
	@touch $(STAMP)

test: setup
	$(PY) -m pytest -q; rc=$$?; if [ $$rc -eq 5 ]; then echo "pytest collected no tests" >&2; exit 1; fi; exit $$rc

test-slow: setup
	$(PY) -m pytest -q -m slow; rc=$$?; if [ $$rc -eq 5 ]; then echo "pytest collected no slow tests" >&2; exit 1; fi; exit $$rc

demo: setup
	$(VENV)/bin/legmanip demo

bench: setup
	$(PY) -m legsim bench --json
	$(PY) -m legctl bench --json
	$(PY) -m ptreg bench --json
	$(PY) -m pcpolicy bench --json
	$(PY) -m legmanip bench --json

lint: setup
	$(PY) -m ruff check .

clean:
	rm -rf $(VENV) out
