# Two commands on a fresh Debian 12 machine: `make run` and `make test`.
BUILD ?= build
JOBS ?= 2

.PHONY: deps build run test bench bench-quick clean
deps:
	@bash scripts/install-deps.sh

$(BUILD)/CMakeCache.txt:
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release

build: deps $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j$(JOBS)

# The viewer when a display is available; otherwise one line and the headless demo.
run: build
	@if [ -n "$$DISPLAY$$WAYLAND_DISPLAY" ]; then $(BUILD)/ofs-viewer; \
	else echo "make run: no display, so running the headless demo (ofs demo) instead of ofs-viewer"; \
	$(BUILD)/ofs demo --out out; fi

test: build
	cd $(BUILD) && ctest --output-on-failure -j$(JOBS)

# Every benchmark (about 10 minutes on 2 cores): writes benchmarks/REPORT.md and its plots.
bench: build
	bash scripts/bench.sh $(BUILD)

bench-quick: build
	bash scripts/bench.sh --quick $(BUILD)

clean:
	rm -rf $(BUILD)

# The C++ files in the style of .clang-format (ctest Style.TheCodeFollowsClangFormat checks it).
.PHONY: format
format:
	bash scripts/format.sh

# ---- hardening (issue 7): fuzzing, sanitizers, soak ----
# fuzz: libFuzzer on load_scene for FUZZ_SECONDS (needs clang + libclang-rt-14-dev).
# test-asan: the whole suite under ASan+UBSan in ASAN_BUILD, except the viewer tests (under
#   xvfb-run, LeakSanitizer reports 112 bytes in libubsan's own allocations at the viewer's
#   exit, which turns its exit status into 23).
# soak: the full 10,000-step random-drag soak (CI runs the 1,000-step default in `make test`).
.PHONY: fuzz test-asan soak
FUZZ_SECONDS ?= 60
ASAN_BUILD ?= build-asan
ASAN_EXCLUDE ?= Viewer
fuzz:
	bash scripts/fuzz.sh $(FUZZ_SECONDS)

test-asan: deps
	cmake -S . -B $(ASAN_BUILD) -DCMAKE_BUILD_TYPE=Release -DOFS_SANITIZE=ON
	cmake --build $(ASAN_BUILD) -j$(JOBS)
	cd $(ASAN_BUILD) && ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 \
	  LSAN_OPTIONS=suppressions=$(CURDIR)/scripts/sanitizers/lsan.supp:print_suppressions=0 \
	  UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
	  ctest --output-on-failure -j$(JOBS) -E '$(ASAN_EXCLUDE)'

soak: build
	cd $(BUILD) && OFS_SOAK_STEPS=10000 ./test_soak
