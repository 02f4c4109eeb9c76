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
