# asvsim: two commands for a newcomer: `make run` and `make test`.
# Needs python3 (>= 3.11), make and git. Camera rendering needs the EGL/Mesa runtime, the viewer's
# browser test Debian's chromium:
#   apt-get install -y libegl1 libegl-mesa0 libgl1 libgl1-mesa-dri libgbm1 chromium
# (`make apt-deps` installs them when run as root and they are missing.)
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
PIP := $(PY) -m pip
STAMP := $(VENV)/.installed
# The project's shared folder (DESIGN.md, tools/check_layers.py) lies beside the checkout.
SHARED ?= ../shared

.PHONY: install run test lint bench apt-deps clean

$(PY):
	$(PYTHON) -m venv $(VENV)
	$(PIP) install --upgrade pip setuptools wheel

$(STAMP): $(PY) pyproject.toml
	$(PIP) install -e ".[dev,rl,viz]"
	touch $(STAMP)

install: apt-deps $(STAMP)

apt-deps:
	@if [ "$$(id -u)" = "0" ] && command -v apt-get >/dev/null 2>&1; then \
	  missing=""; for p in libegl1 libegl-mesa0 libgl1 libgl1-mesa-dri libgbm1 chromium; do \
	    dpkg -s $$p >/dev/null 2>&1 || missing="$$missing $$p"; done; \
	  if [ -n "$$missing" ]; then echo "installing:$$missing"; apt-get update -qq && \
	    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $$missing >/dev/null || \
	    echo "warning: could not install$$missing (camera rendering and the browser test need them)"; fi; \
	fi

run: install
	$(VENV)/bin/asvsim demo --out out

test: install
	$(PY) -m pytest -q

# ruff (incl. docstring rules), mypy on src/ ([tool.mypy] in pyproject.toml), the layer check, doctests.
lint: install
	$(VENV)/bin/ruff check src tests benchmarks examples
	$(PY) -m mypy
	@test -f $(SHARED)/tools/check_layers.py || { \
	  echo "lint: $(SHARED)/tools/check_layers.py not found (shared/ beside the checkout; or make lint SHARED=DIR)"; \
	  exit 1; }
	$(PY) $(SHARED)/tools/check_layers.py src/asvsim
	$(PY) -m pytest -q -p no:cacheprovider --doctest-modules src/asvsim

bench: install
	$(VENV)/bin/asvsim bench dynamics --json

clean:
	rm -rf $(VENV) out .pytest_cache
