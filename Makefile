# ccflutter: the make targets of DESIGN.md §6.
#   make deps    install missing Debian packages (apt-get; as root or through sudo)
#   make build   configure and build (Release) into build/
#   make test    deps + build + every test (.ci/run calls this)
#   make paper   build, run every study in studies/, plots and results/REPORT.md
#   make bench   benchmarks (not part of make test)
#   make test-mpi  the MPI build (-DCCFLUTTER_MPI=ON) and its mpirun test (.ci/run)

BUILD_DIR ?= build
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_FLAGS ?=
PYTHON ?= /usr/bin/python3
CCFLUTTER := $(BUILD_DIR)/ccflutter
# The MPI variant reuses the main build: only src/study/mpi_runner.cpp recompiles.
MPI_BUILD_DIR ?= $(BUILD_DIR)
BENCH_REPETITIONS ?= 3
BENCH_ARGS ?=

.PHONY: deps build test paper bench clean configure test-mpi

deps:
	@scripts/deps.sh

configure:
	@cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release -DCCFLUTTER_BENCH=OFF $(CMAKE_FLAGS) >/dev/null

build: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS)

test: deps build
	@cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

# Only the ccflutter target: the test drives the executable with mpirun.
test-mpi: deps
	@cmake -S . -B $(MPI_BUILD_DIR) -DCMAKE_BUILD_TYPE=Release -DCCFLUTTER_MPI=ON -DCCFLUTTER_TESTS=ON $(CMAKE_FLAGS) >/dev/null
	@cmake --build $(MPI_BUILD_DIR) -j $(JOBS) --target ccflutter
	@cd $(MPI_BUILD_DIR) && ctest --output-on-failure --no-tests=error -L mpi

paper: deps build
	@$(MAKE) --no-print-directory -f scripts/paper.mk CCFLUTTER=$(CCFLUTTER) PYTHON=$(PYTHON)

bench: deps
	@cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release -DCCFLUTTER_BENCH=ON $(CMAKE_FLAGS) >/dev/null
	@cmake --build $(BUILD_DIR) -j $(JOBS) --target ccflutter_bench
	@$(BUILD_DIR)/ccflutter_bench --benchmark_repetitions=$(BENCH_REPETITIONS) --benchmark_report_aggregates_only=true $(BENCH_ARGS)

clean:
	rm -rf $(BUILD_DIR)
