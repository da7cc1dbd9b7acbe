# The two commands of the README:  make demo  and  make test.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
# A working Python 3.9 (pyenv's shim answers even when 3.9 is not selected, so try it).
PY39   ?= $(shell for p in python3.9 $$HOME/.pyenv/versions/3.9*/bin/python3.9 /usr/bin/python3.9; do \
            $$p -c 'import sys; assert sys.version_info[:2] == (3, 9)' 2>/dev/null && echo $$p && break; done)
export PY39

.PHONY: system-test-deps demo test install install-demo install-test check39 typecheck wheel bench bench-compare samples clean

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip

# Stamp files so that a second run does not reinstall. The core install is the kernel
# alone (numpy); each extra is what one feature needs (setup.cfg).
$(VENV)/.installed: $(BIN)/python setup.cfg pyproject.toml
	$(BIN)/python -m pip install -q -e .
	touch $@

# The demo reads a .3dm: the [3dm] extra (rhino3dm).
$(VENV)/.installed-demo: $(VENV)/.installed
	$(BIN)/python -m pip install -q -e ".[3dm]"
	touch $@

# The booklet tests render HTML in headless Chromium and read the PDF with poppler's
# pdftoppm/pdftotext: Debian packages, installed here where missing (CI runs on a fresh
# machine; sudo when not root).
SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)
system-test-deps:
	@command -v chromium >/dev/null 2>&1 && command -v pdftoppm >/dev/null 2>&1 || \
	  ($(SUDO) apt-get update -qq && \
	   DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq chromium poppler-utils)

$(VENV)/.installed-test: $(VENV)/.installed
	$(BIN)/python -m pip install -q -e ".[test]"
	touch $@

install: $(VENV)/.installed
install-demo: $(VENV)/.installed-demo
install-test: $(VENV)/.installed-test system-test-deps

demo: install-demo
	$(BIN)/trihydro hydrostatics samples/trimaran.3dm --drafts 0.8:7.0:0.1

# Python 3.9 is the CPython inside Rhino 8: a static check here on every machine; the
# suite's tests/test_wheel.py installs the wheel into a fresh 3.9 venv wherever a
# python3.9 exists ($(PY39), passed on to it).
check39: install-test
	$(BIN)/vermin -t=3.9- --no-tips --violations --eval-annotations engine/ plugin/ grasshopper/

# The plugin and the Grasshopper components against RhinoCommon's real signatures
# (rhino-stubs-typed); pyrightconfig.json says what is checked.
typecheck: install-test
	$(BIN)/pyright --pythonpath $(BIN)/python

# The suite on every core (pytest-xdist); tests never share files or ports.
test: check39 typecheck
	$(BIN)/python -m pytest -q -n auto --dist worksteal

# The sdist and the wheel in dist/, checked by twine. The wheel is what Rhino's Python
# installs (plugin/README.md).
wheel: install-test
	rm -rf dist build
	$(BIN)/python -m build --outdir dist .
	$(BIN)/twine check --strict dist/*

bench: install-test
	$(BIN)/python benchmarks/bench_kernel.py
	$(BIN)/python benchmarks/bench_stability.py
	$(BIN)/python benchmarks/bench_tanks.py
	$(BIN)/python benchmarks/bench_damage.py
	$(BIN)/python benchmarks/bench_scale.py
	$(BIN)/python benchmarks/bench_startup.py
	$(BIN)/python benchmarks/bench_batch.py

# The kernel's benchmarks of this tree and of the commit before the layer subpackages,
# side by side in one run (benchmarks/side_by_side.py --help).
bench-compare: install-test
	$(BIN)/python benchmarks/side_by_side.py

samples: install-test
	$(BIN)/python samples/build.py

clean:
	rm -rf $(VENV) .venv39 build dist *.egg-info engine/*.egg-info
