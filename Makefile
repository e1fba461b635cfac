# droplet: `make demo` runs the main job, `make test` runs the tests. Both create .venv on first use.
#
#   make test        engine + add-on tests (bpy 5.0.1, Python 3.11) + the add-on suite again under
#                    bpy 5.2 (Python 3.13, .venv313) + the real-window test (Debian's Blender, Xvfb)
#   make test-engine engine tests only (no Blender)
#   make demo        build, install into a fresh profile, run examples/relax_droplet.py -> out/
#   make extension   dist/droplet-VERSION-<platform>.zip (x4, validated) + dist/droplet-legacy-VERSION.zip
#   make bench       python -m bench (bench-blender: the add-on's tick and create timings)
SHELL := /bin/bash
# The first interpreter of each version that really runs (a pyenv shim may exist without working).
find_python = $(shell for p in $$(command -v python$(1)) $$(ls -d $$HOME/.pyenv/versions/$(1)*/bin/python$(1) \
                /root/.pyenv/versions/$(1)*/bin/python$(1) 2>/dev/null); do \
                "$$p" -c "import sys" >/dev/null 2>&1 && { echo "$$p"; break; }; done)
PYTHON311 ?= $(call find_python,3.11)
PYTHON313 ?= $(call find_python,3.13)
VENV := .venv
PY := $(VENV)/bin/python
VENV313 := .venv313
PY313 := $(VENV313)/bin/python
PINS = $(shell $(PYTHON311) -c "import tomllib; print(' '.join(tomllib.load(open('pyproject.toml','rb'))['tool']['droplet']['$(1)']))")
VERSION = $(shell $(PYTHON311) -c "import tomllib; print(tomllib.load(open('blender_manifest.toml','rb'))['version'])")
PLATFORM ?= linux_x64
EXTENSION_ZIP = dist/droplet-$(VERSION)-$(PLATFORM).zip
# Debian packages the real-window test needs (a fresh CI machine has none of them)
GUI_PACKAGES := blender xvfb xauth xdotool python3-scipy
OUT := out

.PHONY: all venv venv313 test test-engine test-addon test-addon313 test-gui gui-deps demo extension \
        bench bench-blender loft-table clean distclean

all: test

$(VENV)/.ready: pyproject.toml
	$(PYTHON311) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip==26.0.1 2>/dev/null || true
	$(PY) -m pip install --quiet $(call PINS,venv) $(call PINS,bench)
	touch $@

venv: $(VENV)/.ready

$(VENV313)/.ready: pyproject.toml
	$(PYTHON313) -m venv $(VENV313)
	$(PY313) -m pip install --quiet $(call PINS,venv313)
	touch $@

venv313: $(VENV313)/.ready

# Always rebuilt (about 3 s once the wheels are in wheels/): the zips never lag behind the sources.
extension: venv
	$(PY) -m addon_build.build all

gui-deps:
	@missing=""; for p in $(GUI_PACKAGES); do dpkg -s $$p >/dev/null 2>&1 || missing="$$missing $$p"; done; \
	if [ -n "$$missing" ]; then \
	  echo "installing with apt-get:$$missing"; \
	  apt-get update -q && DEBIAN_FRONTEND=noninteractive apt-get install -y -q $$missing; \
	fi

test-engine: venv
	$(PY) -m pytest tests -m "not bpy and not gui" -q

test-addon: venv extension
	$(PY) -m pytest tests/addon -q

test-addon313: venv313 extension
	$(PY313) -m pytest tests/addon -q -p no:cacheprovider

test-gui: venv extension gui-deps
	DROPLET_GUI_ARTEFACTS=$(CURDIR)/$(OUT)/gui $(PY) -m pytest tests/gui -q

# Every part runs even if an earlier one failed; the exit status is non-zero if any failed.
test: venv venv313 extension gui-deps
	@status=0; \
	echo "== engine, add-on (bpy 5.0.1, Python 3.11) and real-window tests"; \
	DROPLET_GUI_ARTEFACTS=$(CURDIR)/$(OUT)/gui $(PY) -m pytest tests -q || status=1; \
	echo "== add-on tests again under bpy 5.2 (Python 3.13, cp313 scipy wheel)"; \
	$(PY313) -m pytest tests/addon -q -p no:cacheprovider || status=1; \
	if [ $$status -ne 0 ]; then echo "make test: FAILED"; else echo "make test: all passed"; fi; \
	exit $$status

demo: venv extension
	@if $(PY) -m engine --help 2>/dev/null | grep -q loft-table; then \
	  echo "== lofting table (python -m engine loft-table)"; $(PY) -m engine loft-table; fi
	@echo "== installing $(EXTENSION_ZIP) into a fresh Blender profile and running examples/relax_droplet.py"
	@profile=$$(mktemp -d -t droplet-profile-XXXXXX); \
	trap 'rm -rf "$$profile"' EXIT; \
	$(PY) -m addon_build.install $(EXTENSION_ZIP) "$$profile" && \
	BLENDER_USER_RESOURCES="$$profile" $(PY) examples/relax_droplet.py --out $(OUT) --gravity 3

loft-table: venv
	$(PY) -m engine loft-table

bench: venv
	$(PY) -m bench

bench-blender: venv extension
	$(PY) -m bench blender_tick

clean:
	rm -rf $(VENV) $(VENV313) dist build out .pytest_cache

distclean: clean  # also the downloaded scipy wheels (about 300 MB; `make extension` fetches them again)
	rm -rf wheels
