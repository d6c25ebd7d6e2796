# ccflutter: the make targets of DESIGN.md §6.
#   make deps    install missing Debian packages (apt-get; as root or through sudo)
#   make build   configure and build (Release) into build/
#   make test    deps + build + every test (.ci/run calls this)
#   make paper   build, run every study in studies/, plots and results/REPORT.md
#   make bench   benchmarks (not part of make test)

BUILD_DIR ?= build
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_FLAGS ?=
PYTHON ?= /usr/bin/python3
CCFLUTTER := $(BUILD_DIR)/ccflutter
BENCH_REPETITIONS ?= 3
BENCH_ARGS ?=

.PHONY: deps build test paper bench clean configure

deps:
	@scripts/deps.sh

configure:
	@cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS) >/dev/null

build: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS)

test: deps build
	@cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

paper: deps build
	@$(MAKE) --no-print-directory -f scripts/paper.mk CCFLUTTER=$(CCFLUTTER) PYTHON=$(PYTHON)

bench: deps
	@cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release -DCCFLUTTER_BENCH=ON >/dev/null
	@cmake --build $(BUILD_DIR) -j $(JOBS)
	@$(BUILD_DIR)/ccflutter_bench --benchmark_repetitions=$(BENCH_REPETITIONS) --benchmark_report_aggregates_only=true $(BENCH_ARGS)

clean:
	rm -rf $(BUILD_DIR)
