# Two commands set up a fresh machine: `make demo` and `make test`.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
DEMO_STAMP := $(VENV)/.installed-demo
SOURCES := $(shell find samplers raytrace analysis -name '*.py' -o -name '*.toml' -o -name '*.npy')

PEERS  := .venv-peers
LLVM19 := /usr/lib/$(shell uname -m)-linux-gnu/libLLVM-19.so

.PHONY: demo test test-fast lab explore chromium bench bench-peers clean

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip

# samplab before 2026-12-24 let numba cache its kernels inside site-packages; pip's
# uninstall (and the switch between the two installs below) left those folders behind as
# empty namespace packages that shadow the reinstalled samplab. Remove such leftovers (a
# folder of the three names with no __init__.py) before either install.
SITE_DEBRIS = site=$$($(BIN)/python -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])'); \
	for name in samplers raytrace analysis; do \
	  if [ -d "$$site/$$name" ] && [ ! -e "$$site/$$name/__init__.py" ]; then \
	    rm -rf "$$site/$$name"; echo "make: removed $$site/$$name (kernel caches an old samplab left)"; \
	  fi; \
	done

# the developers' install: editable, with the test extras, and Debian's chromium for the
# explorer's browser test (`playwright install` cannot download a browser here)
$(STAMP): $(BIN)/python pyproject.toml
	@$(SITE_DEBRIS)
	$(BIN)/python -m pip install --quiet -e '.[test,explore]'
	@$(SITE_DEBRIS)
	@$(MAKE) --no-print-directory chromium
	rm -f $(DEMO_STAMP)
	touch $(STAMP)

chromium:
	@if ! command -v chromium >/dev/null 2>&1; then \
	  echo "make: Debian's chromium is missing; installing it with apt-get"; \
	  apt-get install -y chromium >/dev/null || { apt-get update >/dev/null && apt-get install -y chromium >/dev/null; } || \
	  { echo "make: could not install chromium (as root: apt-get install chromium)"; exit 1; }; \
	fi

# the explorer page on a local port (opens the browser; EXPLORE_ARGS="--no-browser --port 5006")
explore: $(BIN)/python
	$(BIN)/python -m pip install --quiet -e '.[explore]'
	$(BIN)/samplab explore $(EXPLORE_ARGS)

# a newcomer's install is a user's: the built package, as a wheel would install it (no
# editable install's warning about the flat layout); where the developers' editable
# install is already there, the demo runs on it
$(DEMO_STAMP): $(BIN)/python pyproject.toml $(SOURCES)
	@$(SITE_DEBRIS)
	$(BIN)/python -m pip install --quiet .
	rm -rf build samplab.egg-info
	touch $(DEMO_STAMP)

# an editable samplab installed by hand (no $(STAMP)) is kept: `pip install .` over it
# would quietly replace the checkout's code with a copy
EDITABLE = $(BIN)/python -I -c 'import importlib.metadata as m, json, sys; \
	text = m.distribution("samplab").read_text("direct_url.json") or "{}"; \
	sys.exit(not json.loads(text).get("dir_info", {}).get("editable"))' 2>/dev/null

demo: $(BIN)/python
	@if [ -e $(STAMP) ]; then $(MAKE) --no-print-directory $(STAMP); \
	 elif $(EDITABLE); then echo "make: samplab is installed editable in $(VENV); the demo runs on it"; \
	 else $(MAKE) --no-print-directory $(DEMO_STAMP); fi
	$(BIN)/samplab demo

# the whole suite on every core (pytest-xdist; a group of tests that must run in order,
# the tour's, stays on one worker); `make test-fast` leaves out the tests marked slow
PYTEST_WORKERS ?= -n auto --dist loadgroup
test: $(STAMP)
	$(BIN)/python -m pytest -q $(PYTEST_WORKERS)

test-fast: $(STAMP)
	$(BIN)/python -m pytest -q $(PYTEST_WORKERS) -m "not slow"

# the lecture notebooks in JupyterLab (installs the [lab] extra into .venv first)
lab: $(STAMP)
	$(BIN)/python -m pip install --quiet -e '.[lab]'
	$(BIN)/jupyter lab notebooks $(LAB_ARGS)    # e.g. LAB_ARGS="--no-browser --allow-root"

bench: $(STAMP)
	$(BIN)/python benchmarks/samplers.py
	$(BIN)/python benchmarks/spectrum.py
	$(BIN)/python benchmarks/render.py
	$(BIN)/python benchmarks/kernel.py
	$(BIN)/python benchmarks/table.py
	$(BIN)/python benchmarks/sweep.py
	$(BIN)/python benchmarks/pointset.py
	$(BIN)/python benchmarks/tour.py
	$(BIN)/python benchmarks/explore.py
	$(BIN)/python benchmarks/startup.py
	$(BIN)/python benchmarks/repeats.py

# samplab against Mitsuba 3, in its own environment; not part of `make test`.
# drjit's LLVM backend needs LLVM 19 (14 is refused as too old, 15 crashes on the first
# kernel) and keeps its kernel cache under $$HOME, here inside build/.
bench-peers: $(PEERS)/.installed
	rm -rf build/peers-home/.drjit    # a cold kernel cache: the first render shows the JIT
	DRJIT_LIBLLVM_PATH=$(LLVM19) HOME=$(CURDIR)/build/peers-home \
	  $(PEERS)/bin/python benchmarks/peers.py --out build/peers

$(PEERS)/.installed: pyproject.toml
	@if [ ! -e $(LLVM19) ]; then \
	  echo "bench-peers: $(LLVM19) is missing; installing Debian's libllvm19 with apt-get"; \
	  apt-get install -y libllvm19 || { apt-get update && apt-get install -y libllvm19; } || \
	  { echo "bench-peers: could not install libllvm19 (as root: apt-get install libllvm19)"; exit 1; }; \
	fi
	$(PYTHON) -m venv $(PEERS)
	$(PEERS)/bin/python -m pip install --quiet --upgrade pip
	$(PEERS)/bin/python -m pip install --quiet -e '.[peers]' drjit==1.5.0
	mkdir -p build/peers-home
	touch $@

clean:
	rm -rf $(VENV) $(PEERS) build *.egg-info
