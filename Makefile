# The README's commands. `make demo` and `make test` work from a fresh clone: they create
# the virtual environment, install what the project needs and build the extension.
SHELL := /bin/bash
PYTHON ?= python3
VENV := $(CURDIR)/.venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed-v4
PY_DEPS := maturin numpy scipy pytest hypothesis meshio tqdm matplotlib ray ipctk==1.6.1
# Proptest cases per property; raise it for a deeper run: make test PROPTEST_CASES=2000
PROPTEST_CASES ?= 64
export PROPTEST_CASES

.PHONY: demo test bench develop develop-release rust-test py-test wheel-test clean

$(STAMP):
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet $(PY_DEPS)
	touch $@

# The extension in the dev profile (dependencies are optimised, see Cargo.toml): the test build.
develop: $(STAMP)
	VIRTUAL_ENV=$(VENV) PATH=$(VENV)/bin:$$PATH maturin develop --quiet -m python/Cargo.toml

# The extension optimised (lto = "fat"): what the demo and the benchmarks run.
develop-release: $(STAMP)
	VIRTUAL_ENV=$(VENV) PATH=$(VENV)/bin:$$PATH maturin develop --quiet --release -m python/Cargo.toml

rust-test:
	cargo test --workspace

py-test: develop
	$(PY) -m pytest python/tests -q

test: rust-test py-test

demo: develop-release
	cargo run --release --example tutorial
	cargo run --release --example verify_derivatives
	$(PY) -m diffipc.verify
	$(PY) python/examples/distances_and_barriers.py
	$(PY) python/examples/drop_cube.py
	$(PY) python/examples/fit_material.py

bench: develop-release
	cargo bench --bench kernels --bench broad_phase
	$(PY) python/benchmarks/run.py
	$(PY) python/benchmarks/hot_loop.py
	$(PY) python/benchmarks/sim.py
	$(PY) python/benchmarks/backward.py
	$(PY) python/benchmarks/batch.py

# The release wheel, installed into a fresh virtual environment of its own, passes the
# tutorial test there (run from outside the source tree, so the wheel is what is imported).
WHEEL_DIR := $(CURDIR)/target/wheels-test
WHEEL_VENV := $(CURDIR)/target/venv-wheel
wheel-test: $(STAMP)
	rm -rf $(WHEEL_DIR) $(WHEEL_VENV)
	VIRTUAL_ENV=$(VENV) PATH=$(VENV)/bin:$$PATH maturin build --quiet --release -m python/Cargo.toml -o $(WHEEL_DIR)
	$(PYTHON) -m venv $(WHEEL_VENV)
	$(WHEEL_VENV)/bin/python -m pip install --quiet $(WHEEL_DIR)/*.whl pytest meshio ipctk==1.6.1
	cd $(WHEEL_DIR) && $(WHEEL_VENV)/bin/python -c "import diffipc, sys; assert diffipc.__file__.startswith('$(WHEEL_VENV)'), diffipc.__file__"
	cd $(WHEEL_DIR) && $(WHEEL_VENV)/bin/python -m pytest -q -p no:cacheprovider $(CURDIR)/python/tests/test_tutorial.py

clean:
	cargo clean
	rm -rf $(VENV)
