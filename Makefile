# Two commands for a new user: `make demo` and `make test`. Everything they need is installed
# here when missing (rustup target, the wasm-bindgen CLI, Debian packages for the tests).

SHELL := /bin/bash
.SHELLFLAGS := -eu -o pipefail -c

# Must equal the `wasm-bindgen` crate version pinned in Cargo.toml.
WASM_BINDGEN_VERSION := 0.2.130
WASM_TARGET := wasm32-unknown-unknown
PORT ?= 8000
SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)
TEST_PACKAGES := chromium chromium-driver mesa-vulkan-drivers

# Mesa warns on every start without it.
export XDG_RUNTIME_DIR ?= /tmp/video-reflection-runtime
export CHROMEDRIVER ?= /usr/bin/chromedriver
# Software rendering is slow: give each browser test room instead of shrinking the work.
export WASM_BINDGEN_TEST_TIMEOUT ?= 180

.PHONY: demo test setup setup-test web lint test-native test-web screenshots

## demo: set up, build the page, serve it on http://127.0.0.1:$(PORT)
demo: web
	@echo "Serving the demo at http://127.0.0.1:$(PORT)/  (Ctrl-C stops it)"
	python3 -m http.server $(PORT) --bind 127.0.0.1

## test: set up, then formatting, clippy (native and wasm32), native tests, browser tests
test: setup-test lint test-native test-web

setup:
	@rustup target list --installed | grep -qx $(WASM_TARGET) || rustup target add $(WASM_TARGET)
	@wasm-bindgen --version 2>/dev/null | grep -qF "$(WASM_BINDGEN_VERSION)" \
		|| cargo install wasm-bindgen-cli --version $(WASM_BINDGEN_VERSION)

setup-test: setup
	@missing=""; for p in $(TEST_PACKAGES); do dpkg -s $$p >/dev/null 2>&1 || missing="$$missing $$p"; done; \
	if [ -n "$$missing" ]; then \
		echo "Installing$$missing"; \
		$(SUDO) apt-get update && $(SUDO) env DEBIAN_FRONTEND=noninteractive apt-get install -y $$missing; \
	fi
	@mkdir -p "$$XDG_RUNTIME_DIR" && chmod 700 "$$XDG_RUNTIME_DIR"

web: setup
	cargo build --release --target $(WASM_TARGET) --lib
	wasm-bindgen --target web --out-dir www/pkg target/$(WASM_TARGET)/release/video_reflection.wasm

lint:
	cargo fmt --all -- --check
	cargo clippy --all-targets -- -D warnings
	cargo clippy --all-targets --target $(WASM_TARGET) -- -D warnings

test-native:
	cargo test

test-web: setup
	cargo test --target $(WASM_TARGET) --test web

## screenshots: the README's pictures, rendered natively on the software adapter
screenshots: setup-test
	mkdir -p docs
	for m in stencil geometric; do \
		cargo run --quiet --bin render -- --method $$m --size 640x360 --eye 0,2,6 --look-at 0,1.4,-4 --frame 120 --out docs/$$m.png; \
	done
