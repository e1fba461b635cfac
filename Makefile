# droplet: `make demo` runs the main job, `make test` runs the tests. Both create .venv on first use.
SHELL := /bin/bash
PYTHON311 ?= $(shell command -v python3.11 || echo /root/.pyenv/versions/3.11.7/bin/python3.11)
VENV := .venv
PY := $(VENV)/bin/python
PINS = $(shell $(PYTHON311) -c "import tomllib; print(' '.join(tomllib.load(open('pyproject.toml','rb'))['tool']['droplet']['$(1)']))")

.PHONY: all venv test test-engine demo bench loft-table clean

all: test

$(VENV)/.ready: pyproject.toml
	$(PYTHON311) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip==26.0.1 2>/dev/null || true
	$(PY) -m pip install --quiet $(call PINS,venv) $(call PINS,bench)
	touch $@

venv: $(VENV)/.ready

test-engine: venv
	$(PY) -m pytest tests -m "not bpy and not gui" -q

test: venv
	$(PY) -m pytest tests -q

loft-table: venv
	$(PY) -m engine loft-table

bench: venv
	$(PY) -m bench

clean:
	rm -rf $(VENV) dist build out .pytest_cache
