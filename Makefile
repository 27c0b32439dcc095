# Two commands for a new user: `make demo` and `make test`. Everything they need is installed
# here when missing (rustup target, the wasm-bindgen CLI, Debian packages for the tests).

SHELL := /bin/bash
.SHELLFLAGS := -eu -o pipefail -c

# Must equal the `wasm-bindgen` crate version pinned in Cargo.toml.
WASM_BINDGEN_VERSION := 0.2.130
WASM_TARGET := wasm32-unknown-unknown
# What `make test` runs, in order (`make test-times` times each).
TEST_PARTS := setup-test lint test-native test-native-swiftshader test-web test-types test-scenes test-e2e test-soak
PORT ?= 8000
# binaryen's wasm-opt, for the modules the pages load: npm's `binaryen` (pinned in
# package-lock.json). Debian's binaryen 108 exports the wrong table from wasm-bindgen's output
# (its externref table becomes the funcref one) and the browser refuses the module. The
# features are those wasm-bindgen's output uses (`wasm-opt --print-features`).
WASM_OPT := node_modules/.bin/wasm-opt
WASM_OPT_FEATURES := --enable-bulk-memory --enable-nontrapping-float-to-int --enable-sign-ext --enable-mutable-globals --enable-reference-types --enable-multivalue
# The component's two builds, what a page downloads: the smallest (-Oz). The lab's module,
# which only the benchmark pages load and nobody ships: -O1, 21 s on the build machine
# against -Oz's 95 s, for a module 7% larger (3.86 against 3.59 MB).
WASM_OPT_SHIPPED := -Oz
WASM_OPT_LAB := -O1
SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)
TEST_PACKAGES := chromium chromium-driver mesa-vulkan-drivers
# SwiftShader's Vulkan driver, shipped inside Debian's chromium package: the native rendering
# tests run on it too, a second software rasteriser beside lavapipe.
SWIFTSHADER_ICD := /usr/lib/chromium/vk_swiftshader_icd.json

# Mesa warns on every start without it.
export XDG_RUNTIME_DIR ?= /tmp/video-reflection-runtime
export CHROMEDRIVER ?= /usr/bin/chromedriver
# Software rendering is slow: give each browser test room instead of shrinking the work.
export WASM_BINDGEN_TEST_TIMEOUT ?= 180
# The property tests' cases from one fixed seed in `make test`, so that CI meets the cases this
# seed was run with on both rasterisers: proptest 1.12's f32 range sampler fails its own
# assertion (`self.low - result < initial.step`, float_samplers.rs) on rare random draws, which
# a fresh-clone run met once in tests/geometry.rs. `cargo test` by hand still draws anew
# (PROPTEST_RNG_SEED unset); a case it finds goes into the test as a case of its own.
export PROPTEST_RNG_SEED ?= 20261221

.PHONY: demo test setup setup-test setup-npm setup-e2e wasm-modules web web-lab package lint test-native test-native-swiftshader test-web test-types test-scenes scenes ltc test-e2e test-soak soak screenshots bench startup bench-quick bench-scene bench-sweeps bench-glossy wasm-size failure-table mutants docs test-times

## demo: set up, build the page, serve it on http://127.0.0.1:$(PORT)
demo: web web-lab
	@echo "Serving the demo at http://127.0.0.1:$(PORT)/  (Ctrl-C stops it)"
	python3 -m http.server $(PORT) --bind 127.0.0.1

## test: set up, then formatting, clippy (native and wasm32), native tests (on lavapipe, then
## again on SwiftShader), browser tests, the component's TypeScript declarations, end-to-end
## tests of the page and the component, the one-minute soak
test: $(TEST_PARTS)

## test-times: the parts of `make test`, in its order, one after another, each timed: writes
## "PART rc=N SECONDS s" lines and the total to target/test-times.txt (stops at a failure)
test-times:
	@mkdir -p target; : > target/test-times.txt; start=$$(date +%s); \
	for part in $(TEST_PARTS); do \
		s=$$(date +%s); rc=0; $(MAKE) --no-print-directory $$part || rc=$$?; \
		echo "$$part rc=$$rc $$(( $$(date +%s) - s )) s" | tee -a target/test-times.txt; \
		[ $$rc = 0 ] || exit $$rc; \
	done; \
	echo "total $$(( $$(date +%s) - start )) s" | tee -a target/test-times.txt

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

# Optimises the .wasm $(1), written by wasm-bindgen, in place at level $(2); the result is kept
# by content and level in target/wasm-opt/, so an unchanged build is not optimised again.
define wasm_optimise
	@sum=$$(sha256sum $(1) | cut -c1-64); cached=target/wasm-opt/$$sum$(2).wasm; \
	if [ ! -f $$cached ]; then mkdir -p target/wasm-opt; echo "wasm-opt $(2) $(1)"; $(WASM_OPT) $(2) $(WASM_OPT_FEATURES) $(1) -o $$cached.part && mv $$cached.part $$cached; fi; \
	cp $$cached $(1)
endef

# The component's and the lab's wasm, release, in one cargo run: built apart, the lab's
# dependencies (num-traits' std, two more web-sys types for plotters-canvas) would change the
# features of the wgpu stack under both, and it would be compiled twice (76 s of a fresh make
# test). The browser tests (test-web) build on the same release dependencies.
wasm-modules: setup
	cargo build --release --target $(WASM_TARGET) -p video-reflection -p video-reflection-lab --lib

## web: the component's wasm (the root package: renderer and platform glue, no lab), bound
## by wasm-bindgen and optimised by wasm-opt, in two builds: www/pkg/ (WebGPU and WebGL2) and
## www/pkg-webgpu/ (WebGPU only, several times smaller; video-reflection.js loads it where the
## browser gives a WebGPU adapter). The second has its own target folder, so that neither
## build undoes the other's.
web: setup setup-npm wasm-modules
	wasm-bindgen --target web --out-dir www/pkg target/$(WASM_TARGET)/release/video_reflection.wasm
	$(call wasm_optimise,www/pkg/video_reflection_bg.wasm,$(WASM_OPT_SHIPPED))
	cargo build --release --target $(WASM_TARGET) -p video-reflection --lib --no-default-features --target-dir target/webgpu-only
	wasm-bindgen --target web --out-dir www/pkg-webgpu target/webgpu-only/$(WASM_TARGET)/release/video_reflection.wasm
	$(call wasm_optimise,www/pkg-webgpu/video_reflection_bg.wasm,$(WASM_OPT_SHIPPED))

## web-lab: the in-page benchmark's own module (the lab crate), in www/lab-pkg/; only
## benchmark.js loads it
web-lab: setup setup-npm wasm-modules
	wasm-bindgen --target web --out-dir www/lab-pkg target/$(WASM_TARGET)/release/video_reflection_lab.wasm
	$(call wasm_optimise,www/lab-pkg/video_reflection_lab_bg.wasm,$(WASM_OPT_LAB))

## package: the npm package (`npm pack`): the <video-reflection> element and the component
## (www/video-reflection-element.js, www/video-reflection.js, their types) over the two builds
## make web writes, no lab code, with package/README.md and LICENSE, staged in
## target/package/stage/ (package/pack.mjs); writes target/package/video-reflection-VERSION.tgz
## and size.json, and prints the sizes
package: web
	node package/pack.mjs

lint:
	cargo fmt --all -- --check
	cargo clippy --workspace --all-targets -- -D warnings
	cargo clippy --workspace --all-targets --target $(WASM_TARGET) -- -D warnings

# EXPECT_ADAPTER makes the tests fail when the driver asked for is not the one they get.
test-native:
	EXPECT_ADAPTER=llvmpipe cargo test --workspace

test-native-swiftshader: setup-test
	@test -f $(SWIFTSHADER_ICD) || { echo "$(SWIFTSHADER_ICD) is missing: the chromium package ships it"; exit 1; }
	VK_ICD_FILENAMES=$(SWIFTSHADER_ICD) EXPECT_ADAPTER=SwiftShader cargo test --workspace --tests

# In release, the build the page ships (and the dependencies make web builds, not a third
# compile of the wgpu stack for wasm).
test-web: setup
	cargo test --release --target $(WASM_TARGET) -p video-reflection --test web

# playwright-core (no browser download: it drives Debian's /usr/bin/chromium), pngjs,
# typescript and binaryen (wasm-opt), by `npm ci` from package-lock.json, only when
# node_modules is missing or older than the lock.
setup-npm:
	@node -e 'process.exit(Number(process.versions.node.split(".")[0]) >= 20 ? 0 : 1)' 2>/dev/null \
		|| { echo "The end-to-end tests need Node.js 20 or newer with npm (playwright-core requires it)."; exit 1; }
	@if [ ! -f node_modules/.package-lock.json ] || [ package-lock.json -nt node_modules/.package-lock.json ]; then \
		npm ci --no-audit --no-fund; \
	fi

setup-e2e: setup-test setup-npm

## test-types: tsc --strict checks www/video-reflection.d.ts (over the generated www/pkg/ types)
## against tests/types/usage.ts, the API used as an embedding page uses it, wrong usage refused
test-types: setup-e2e web
	node_modules/.bin/tsc -p tests/types

## test-scenes: the sample scenes (www/scenes/*.glb) through the Khronos glTF validator
test-scenes: setup-npm
	node --test tests/scenes/

## scenes: writes the sample scenes into www/scenes/ (lab/src/bin/scenes.rs; CC0)
scenes:
	cargo run --quiet -p video-reflection-lab --bin scenes

## ltc: fits the glossy floor's LTC table to our GGX lobe (lab/src/ltc_fit.rs) and writes
## src/glossy/ltc/table.rs and its fit error, docs/bench/ltc-fit.json
ltc:
	cargo run --release --quiet -p video-reflection-lab --bin fit-ltc

## test-e2e: the page, the component and embed.html in headless Chromium, on WebGPU and
## WebGL2, and the npm package (make package) installed offline into a fresh project, in a
## plain page and a Vite build; screenshots go to target/e2e/
test-e2e: setup-e2e web web-lab package
	node --test --test-concurrency=1 tests/e2e/*.test.js

## soak: the demo plays in headless Chromium for SOAK_SECONDS (default 600: ten minutes, half
## on WebGPU, half on WebGL2) while methods and views are switched; wasm memory, JS heap and
## live GPU objects must stay within 5% after warm-up, with no error logged; writes
## docs/bench/soak.json (the table in docs/tests.md, by make docs)
SOAK_SECONDS ?= 600
soak: setup-e2e web
	SOAK_SECONDS=$(SOAK_SECONDS) SOAK_OUT=docs/bench/soak.json node tests/e2e/soak.mjs

# The one-minute soak of `make test` (30 s a backend).
test-soak: setup-e2e web
	SOAK_SECONDS=60 node tests/e2e/soak.mjs

## docs: rewrites the docs' generated parts (between `<!-- generated: NAME -->` markers in
## README.md and docs/tests.md) from the registry and the committed results files
## (docs/mutants.json); a native test checks that the committed docs are what this writes
docs:
	cargo run --quiet -p video-reflection-lab --bin docs

## mutants: the deliberate faults of lab/mutants/mutants.json (corners swapped, an affine map,
## the wrong resolution scale, drei's blur off, the clip plane dropped, occluders not mirrored,
## ...) applied one at a time, the native rendering tests run on each; writes which test caught
## each to docs/mutants.json and fails if one survives. Edits the tree in place and restores
## it. Outside `make test`: a rebuild per mutant, about 3 minutes each on 2 cores
mutants: setup-test
	node lab/mutants/run.mjs

## screenshots: the README's pictures, rendered natively on the software adapter
screenshots: setup-test
	mkdir -p docs
	for m in stencil geometric; do \
		cargo run --quiet -p video-reflection-lab --bin render -- --method $$m --size 640x360 --eye 0,2,6 --look-at 0,1.4,-4 --frame 120 --out docs/$$m.png; \
	done
	for m in geometric texture@1 texture@1-footprint texture@256-kawase; do \
		cargo run --quiet --release -p video-reflection-lab --bin render -- --method $$m --roughness 0.3 --size 640x360 --eye 0,2,6 --look-at 0,1.4,-4 --frame 120 --out docs/$$(echo $$m | tr -d @)-glossy.png; \
	done
	cargo run --quiet --release -p video-reflection-lab --bin render -- --method geometric --roughness 0.3 --ground-truth --samples 256 --size 640x360 --eye 0,2,6 --look-at 0,1.4,-4 --frame 120 --out docs/truth-glossy.png

## bench: the full matrix (methods x resolutions x complexity x views) on the native software
## adapter, written to docs/bench/ (results.json, results.csv, chart.svg, table.md,
## methods.md), the crowded room (docs/bench/crowded/), the showroom (docs/bench/showroom/,
## as make bench-scene), the rough floor (docs/bench/glossy/: results.json, glossy.md), the
## sweeps (as make bench-sweeps); the release wasm's size; then in
## headless Chromium on each backend the start-up step by step (docs/bench/startup.*), the
## quick matrix (docs/bench/browser.json), and three.js side by side (docs/bench/three.*). BROWSER_FRAMES:
## timed frames per method and browser cell (SwiftShader needs about a second per frame at
## 1,000,000 vertices); BENCH_FRAMES: timed frames per method and native cell, two per round.
BROWSER_FRAMES ?= 20
BENCH_FRAMES ?= 100
# GLOSSY_FRAMES: timed frames per roughness and cell of the rough floor (docs/bench/glossy/),
# each tens of mirror frames on a software rasteriser.
GLOSSY_FRAMES ?= 20
bench: setup-e2e wasm-size web-lab
	cargo run --release -p video-reflection-lab --bin bench -- --frames $(BENCH_FRAMES) --out-dir docs/bench
	cargo run --release -p video-reflection-lab --bin bench -- --crowded --frames $(BENCH_FRAMES) --out-dir docs/bench/crowded
	$(MAKE) --no-print-directory bench-scene SCENE_OUT=docs/bench/showroom
	$(MAKE) --no-print-directory bench-sweeps
	cargo run --release -p video-reflection-lab --bin bench -- --glossy --frames $(GLOSSY_FRAMES) --out-dir docs/bench/glossy
	node tests/e2e/startup.mjs --out docs/bench
	node tests/e2e/bench.mjs --frames $(BROWSER_FRAMES) --out docs/bench
	node tests/e2e/compare.mjs --frames $(BROWSER_FRAMES) --out docs/bench

## startup: where the demo's start-up goes in headless Chromium, each backend, step by step
## (navigation, wasm download and compile, adapter, renderer, first frame, first video frame)
startup: setup-e2e web
	node tests/e2e/startup.mjs --out target/bench

## bench-quick: a few cells at 1280x1024; the last line is a JSON summary
bench-quick: setup-test
	cargo run --release -p video-reflection-lab --bin bench -- --quick --out-dir target/bench-quick

## bench-sweeps: frame time over none's as one thing grows (1280x1024, view (b)): the scene's
## vertices, 10,494 to 1,000,000 (docs/bench/sweep-vertices/), its screens, 1 to 16
## (docs/bench/sweep-screens/), its mirrors, 1 to 8 (docs/bench/sweep-mirrors/), and the mirrors
## again with 16 screens and a million vertices (docs/bench/sweep-crowded-mirrors/, the slowest:
## CROWDED_FRAMES frames a method and step, about 7 minutes): results.json, table.md, chart.svg each
CROWDED_FRAMES ?= 60
bench-sweeps: setup-test
	cargo run --release -p video-reflection-lab --bin bench -- --sweep vertices --frames $(BENCH_FRAMES) --out-dir docs/bench/sweep-vertices
	cargo run --release -p video-reflection-lab --bin bench -- --sweep screens --frames $(BENCH_FRAMES) --out-dir docs/bench/sweep-screens
	cargo run --release -p video-reflection-lab --bin bench -- --sweep mirrors --frames $(BENCH_FRAMES) --out-dir docs/bench/sweep-mirrors
	cargo run --release -p video-reflection-lab --bin bench -- --sweep crowded-mirrors --frames $(CROWDED_FRAMES) --out-dir docs/bench/sweep-crowded-mirrors

## bench-scene: every method timed and scored against the ground truth in a glTF scene of
## yours, `make bench-scene SCENE=their.glb` (default: the showroom), from its camera at
## 1280x1024: into SCENE_OUT (default target/bench-scene/: results.json, methods.md, chart.svg)
SCENE ?= www/scenes/showroom.glb
SCENE_OUT ?= target/bench-scene
bench-scene: setup-test
	cargo run --release -p video-reflection-lab --bin bench -- --scene $(SCENE) --quick --frames $(BENCH_FRAMES) --out-dir $(SCENE_OUT)

## bench-glossy: the rough floor alone, one cell (1280x1024, the paper's complexity), accuracy
## at 400x300: into docs/bench/glossy-quick/ (results.json, glossy.md)
bench-glossy: setup-test
	cargo run --release -p video-reflection-lab --bin bench -- --glossy --quick --frames $(GLOSSY_FRAMES) --out-dir docs/bench/glossy-quick

## failure-table: regenerate docs/failure-cases.md and .png (the test checks that the .md
## lists the same cases and outcomes; its figures are this machine's)
failure-table:
	UPDATE_FAILURE_TABLE=1 cargo test -p video-reflection --test failure_cases

## wasm-size: what a page downloads, into docs/bench/wasm-size.json: each of the component's
## two builds unoptimised (wasm-bindgen's output), after wasm-opt (as served), and that
## gzipped; the benchmark's own lab module as served; and the npm package (make package's
## size.json: the tarball, unpacked, and its files)
wasm-size: web web-lab package
	mkdir -p docs/bench target/wasm-size
	wasm-bindgen --target web --out-dir target/wasm-size/full target/$(WASM_TARGET)/release/video_reflection.wasm
	wasm-bindgen --target web --out-dir target/wasm-size/webgpu-only target/webgpu-only/$(WASM_TARGET)/release/video_reflection.wasm
	@size() { printf '{"wasm_bytes": %s, "wasm_opt_bytes": %s, "wasm_opt_gzip_bytes": %s}' \
		$$(stat -c %s $$1) $$(stat -c %s $$2) $$(gzip -9 -c $$2 | wc -c); }; \
	printf '{"component": %s, "component_webgpu_only": %s, "lab": %s, "package": %s}\n' \
		"$$(size target/wasm-size/full/video_reflection_bg.wasm www/pkg/video_reflection_bg.wasm)" \
		"$$(size target/wasm-size/webgpu-only/video_reflection_bg.wasm www/pkg-webgpu/video_reflection_bg.wasm)" \
		"$$(printf '{"wasm_opt_bytes": %s, "wasm_opt_gzip_bytes": %s}' $$(stat -c %s www/lab-pkg/video_reflection_lab_bg.wasm) $$(gzip -9 -c www/lab-pkg/video_reflection_lab_bg.wasm | wc -c))" \
		"$$(node -p 'const s = require("./target/package/size.json"); JSON.stringify({ tarball_bytes: s.tarball_bytes, unpacked_bytes: s.unpacked_bytes, files: s.files })')" \
		| tee docs/bench/wasm-size.json
