# The two commands of the README: `make play` and `make test`. Every target
# first installs whatever it is missing (scripts/ensure-tools.sh).

SHELL := bash
.SHELLFLAGS := -euo pipefail -c
# One thing at a time: the machine has two cores and the output stays readable.
.NOTPARALLEL:
.DEFAULT_GOAL := help

# wasm-pack runs the first wasm-opt on PATH: ours (npm's binaryen, see
# tools/package.json), not Debian's, which breaks the package. cargo install
# puts wasm-pack and wasm-bindgen in cargo's bin, which a fresh shell may not
# have on PATH yet.
export PATH := $(CURDIR)/tools/node_modules/.bin:$(or $(CARGO_HOME),$(HOME)/.cargo)/bin:$(PATH)
export DEBIAN_FRONTEND := noninteractive

ENSURE := scripts/ensure-tools.sh

# The web package is rebuilt only when the Rust sources or the build settings
# change; its .wasm file stands for the whole package.
PKG_DIR := www/pkg
PKG_WASM := $(PKG_DIR)/a2c_playground_bg.wasm
RUST_INPUTS := $(shell find src -type f) bench/claims.json Cargo.toml Cargo.lock $(wildcard .cargo/config.toml) tools/package-lock.json

# Each target's header says what it does.
HEADER := @printf '\n==> %s\n'

.PHONY: metric-fields help play test test-rust test-site test-native test-wasm test-example test-fuzz test-web test-package test-browser-stress dist package pictures fuzz bench bench-web soak clean \
	tools browser-tools npm-packages

help:
	@echo "make play       build the wasm package and serve the playground (prints the URL)"
	@echo "make test       the Rust tests natively and in wasm (Node), beside the web app's tests"
	@echo "make dist       static site in www/dist/ (works from any static server or sub-path)"
	@echo "make package    the npm package in www/dist-package/ and its tarball (npm pack) in www/"
	@echo "make pictures   the README's screenshots in docs/, from the built site"
	@echo "make fuzz       every entry point that takes data, on seeded random and broken inputs"
	@echo "make bench      native and wasm throughput and learning benchmarks"
	@echo "make metric-fields  the page's copy of the metrics' rows (www/src/worker/metric-fields.js), from the learner"
	@echo "make bench-web  the playground's targets in headless Chromium"
	@echo "make soak       10M env steps at max speed in headless Chromium: throughput, memory, fps"
	@echo "make test-browser-stress  the browser suite 3 times in a row beside two busy processes"
	@echo "make clean      remove www/pkg, www/dist, the package and test artifacts (not cargo's target/)"

tools:
	$(HEADER) "Checking tools (installing what is missing)"
	@$(ENSURE) wasm

browser-tools:
	@$(ENSURE) browser

npm-packages: $(PKG_WASM)
	@$(ENSURE) npm

$(PKG_WASM): $(RUST_INPUTS) | tools
	$(HEADER) "Building the wasm package (release) into $(PKG_DIR)/"
	wasm-pack build --release --target web --out-dir $(PKG_DIR)
	@# A wasm-opt that mangles the module makes it fail here, at load, rather than in the page.
	node --input-type=module -e "import {readFileSync} from 'node:fs'; \
	  const pkg = await import('./$(PKG_DIR)/a2c_playground.js'); \
	  pkg.initSync({module: readFileSync('$@')}); console.log('  $(PKG_DIR) loads in Node')"
	@touch $@

play: npm-packages
	$(HEADER) "Starting the Vite dev server (it prints the URL; Ctrl-C stops it)"
	npm --prefix www run dev

# Two lanes at once, since either alone leaves a core idle much of the time
# (the release build's last, link-time step is one thread): the Rust tests
# (native, then wasm), and the site's (the release package, the README's Node
# example, the web and browser tests, the npm package, the fuzzers). They
# build different cargo profiles, so neither waits on the other's build. The
# Rust lane's output is kept and printed once both are done.
RUST_LANE_LOG := target/test-rust.log
test: | tools
	@mkdir -p target
	@echo "  the Rust tests run beside the site's; their output follows at the end ($(RUST_LANE_LOG))"
	@( $(MAKE) --no-print-directory test-rust >$(RUST_LANE_LOG) 2>&1; echo $$? >$(RUST_LANE_LOG).status ) & \
	site=0; $(MAKE) --no-print-directory test-site || site=$$?; wait; \
	printf '\n==> The Rust lane (%s)\n' $(RUST_LANE_LOG); cat $(RUST_LANE_LOG); rust=$$(cat $(RUST_LANE_LOG).status); \
	[ "$$site" -eq 0 ] || echo "make test: the site's tests failed (above the Rust lane)"; \
	[ "$$rust" -eq 0 ] || echo "make test: the Rust tests failed (just above)"; \
	[ "$$site" -eq 0 ] && [ "$$rust" -eq 0 ]

test-rust: test-native test-wasm

test-site: test-example test-web test-package test-fuzz

test-native: | tools
	$(HEADER) "Native tests: cargo test"
	cargo test

test-wasm: | tools
	$(HEADER) "The same tests compiled to wasm, run in Node: wasm-pack test --node --no-default-features"
	wasm-pack test --node --no-default-features

test-example: $(PKG_WASM)
	$(HEADER) "The README's Node example: node examples/node.mjs"
	node examples/node.mjs

# The fuzzers' cases are seeded: every run tries the same ones. make test
# runs a tenth of them; the native ones in the test profile, which cargo test
# has built and which catches panics; a tenth as many through the wasm
# package's JS API, and a quarter on the page's parsers, in Node.
FUZZ_CASES := 200000
fuzz: $(PKG_WASM)
	$(HEADER) "Fuzzing every entry point that takes data: natively, in wasm via JS, the page's parsers"
	cargo run --profile test --bin fuzz -- --cases $(FUZZ_CASES)
	node www/test/fuzz/wasm.mjs --cases $$(( $(FUZZ_CASES) / 10 ))
	node www/test/fuzz/parsers.mjs --cases $$(( $(FUZZ_CASES) / 4 ))

test-fuzz:
	@$(MAKE) --no-print-directory fuzz FUZZ_CASES=$$(( $(FUZZ_CASES) / 10 ))

# The page's copy of the metrics' declaration rows, written from the learner.
metric-fields: $(PKG_WASM)
	node www/scripts/metric-fields.mjs

test-web: dist browser-tools
	$(HEADER) "Web app unit tests (Node's test runner): npm --prefix www test"
	npm --prefix www test
	$(HEADER) "Browser tests against www/dist/: Chromium (playwright-core), Firefox ESR and WebKitGTK (engines.test.mjs)"
	npm --prefix www run test:browser

test-browser-stress: dist browser-tools
	$(HEADER) "The browser suite 3 times in a row beside two busy processes: npm --prefix www run test:browser-stress"
	npm --prefix www run test:browser-stress

dist: npm-packages
	$(HEADER) "Building the static site into www/dist/"
	npm --prefix www run build

package: dist
	$(HEADER) "The npm package a2c-playground in www/dist-package/, packed into www/ (npm pack)"
	node www/package/build.mjs
	cd www && npm pack ./dist-package

test-package: package browser-tools
	$(HEADER) "The package installed offline into a Vite project and a plain page, its types, the course snippets"
	npm --prefix www run test:package

pictures: dist browser-tools
	$(HEADER) "Screenshots of the playground and the lesson into docs/"
	node www/test/browser/pictures.mjs docs
# The JAX peer the throughput is compared with: a script kept beside the
# checkout, not part of it (src/bin/bench/jax.rs says more). The bench installs
# JAX into a virtual environment of its own when the script is there; without
# the script it says so and leaves the JAX columns out.
export JAX_PEER ?= ../shared/peers/jax_a2c_speed.py
JAX_VENV := target/jax-venv
export JAX_PYTHON ?= $(JAX_VENV)/bin/python

bench:
	$(HEADER) "Benchmarks: cargo run --release --bin bench"
	@$(ENSURE) wasm
	@if [ ! -f "$(JAX_PEER)" ]; then echo "  no JAX peer at $(JAX_PEER) (set JAX_PEER): the JAX columns stay empty"; \
	elif ! "$(JAX_PYTHON)" -c 'import jax, gymnax, optax' 2>/dev/null; then \
	  echo "  installing JAX, gymnax and optax from PyPI into $(JAX_VENV)/"; \
	  python3 -m venv $(JAX_VENV) && $(JAX_VENV)/bin/pip install --quiet jax gymnax optax; fi
	@# The wasm half runs in Node from its own build (bench/wasm_throughput.mjs reads it).
	@# A part alone: make bench BENCH_ARGS="--learning --presets fast --seeds 0-4" (see src/bin/bench.rs).
	wasm-pack build --release --target nodejs --out-dir target/pkg-node
	cargo run --release --bin bench -- --out bench/results.md $(BENCH_ARGS)
	cargo run --release --bin failure_modes
	scripts/critic_too_fast_search.sh
	cargo run --release --bin scatter_ev
	cargo run --release --bin reinforce -- --out bench/reinforce.md

bench-web: dist browser-tools
	$(HEADER) "Playground benchmarks in headless Chromium: npm --prefix www run bench"
	npm --prefix www run bench

soak: dist browser-tools
	$(HEADER) "Soak: the page at max speed for 10,000,000 env steps in headless Chromium: npm --prefix www run soak"
	npm --prefix www run soak

clean:
	$(HEADER) "Removing www/pkg, www/dist and test artifacts (cargo clean removes Rust's build cache)"
	rm -rf $(PKG_DIR) www/dist www/dist-package www/a2c-playground-*.tgz test-results www/test-results
