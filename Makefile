# csgen: the two quick-start commands are `make demo` and `make test`.
BUILD_DIR ?= build
JOBS ?= $(shell nproc 2>/dev/null || echo 2)

.PHONY: all deps configure build test demo bench install clean fuzz sanitize sanitize-quick

all: build

# Installs missing Debian packages (quiet when all are there).
deps:
	@scripts/install-deps

configure: deps
	@cmake -S . -B $(BUILD_DIR) -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null

build: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS)

test: build
	@cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

# The main job: the certified LN graph of the paper's example (Tang & Xiao
# 2007, Fig. 10), the built-in default scene.
demo: build
	@echo "== csgen generate --threads $(JOBS) -o $(BUILD_DIR)/paper-graph.json --dot $(BUILD_DIR)/paper-graph.dot"
	@$(BUILD_DIR)/csgen generate --threads $(JOBS) -o $(BUILD_DIR)/paper-graph.json --dot $(BUILD_DIR)/paper-graph.dot
	@echo
	@echo "== csgen verify $(BUILD_DIR)/paper-graph.json --threads $(JOBS)"
	@$(BUILD_DIR)/csgen verify $(BUILD_DIR)/paper-graph.json --threads $(JOBS)
	@echo
	@echo "== csgen report $(BUILD_DIR)/paper-graph.json -o $(BUILD_DIR)/report.html"
	@$(BUILD_DIR)/csgen report $(BUILD_DIR)/paper-graph.json -o $(BUILD_DIR)/report.html -q
	@echo "Open it in a browser (offline, self-contained): file://$(abspath $(BUILD_DIR))/report.html"

# Benchmarks (medians of 5 repetitions); numbers go into docs/performance.md.
bench: build
	@$(BUILD_DIR)/bench/csgen_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
	@bench/generate.sh $(BUILD_DIR)/csgen

# The library, headers, executable, Python module and CMake package
# (find_package(csgen)) into PREFIX.
PREFIX ?= /usr/local
install: build
	@cmake --install $(BUILD_DIR) --prefix $(PREFIX)

# Fuzzing (fuzz/README.md, docs/reliability.md): clang-16 and libFuzzer
# (installed here, not by `make test`), the libraries with ASan and UBSan,
# each target run for a fixed number of executions (FUZZ_RUNS_<target>,
# FUZZ_SCALE) with a per-input time limit, a memory limit and leak checks.
FUZZ_DIR ?= build-fuzz
FUZZ_CXX ?= clang++-16
FUZZ_TARGETS := number scene cf foreign verify
fuzz:
	@scripts/install-deps --fuzz
	@nice -n 10 cmake -S . -B $(FUZZ_DIR) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=$(FUZZ_CXX) \
	  -DCSGEN_FUZZ=ON -DCSGEN_BUILD_TESTS=OFF -DCSGEN_BUILD_BENCH=OFF -DCSGEN_BUILD_PYTHON=OFF >/dev/null
	@nice -n 10 cmake --build $(FUZZ_DIR) -j $(JOBS) --target $(addprefix fuzz_,$(FUZZ_TARGETS))
	@nice -n 10 fuzz/run.sh $(FUZZ_DIR) $(FUZZ_TARGETS)

# The whole test suite built with AddressSanitizer and UndefinedBehaviorSanitizer
# (gcc's; stops at the first report). The Python tests run with gcc's
# libasan preloaded into Debian's python3 (tests/CMakeLists.txt); the
# install/consumer test is left out: the installed static libraries carry
# the instrumentation, which an uninstrumented consumer project cannot link
# (the normal build tests the package).
# (csgen-mpi is not built there: Open MPI is not built with the sanitizers;
# its tests run in `make test`.)
SANITIZE_DIR ?= build-sanitize
sanitize: deps
	@nice -n 10 cmake -S . -B $(SANITIZE_DIR) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCSGEN_SANITIZE=ON \
	  -DCSGEN_BUILD_BENCH=OFF -DCSGEN_MPI=OFF >/dev/null
	@nice -n 10 cmake --build $(SANITIZE_DIR) -j $(JOBS)
	@cd $(SANITIZE_DIR) && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1 \
	  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 nice -n 10 ctest --output-on-failure -j $(JOBS) -E '^Install\.'

# A fast subset under the same sanitizers, which CI runs after `make test`
# (.ci/run): the kernel's tests (exact numbers, scene reading and
# validation, predicates) and the checker and the number reader replaying
# every fuzz seed and regression; kernel/ and proofs/ only, a few minutes
# where the whole of `make sanitize` takes several hours on 2 cores (heavy
# generation runs about 18 times slower under ASan; docs/reliability.md).
SANITIZE_QUICK_DIR ?= build-sanitize-quick
SANITIZE_ENV := ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
sanitize-quick: deps
	@cmake -S . -B $(SANITIZE_QUICK_DIR) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCSGEN_SANITIZE=ON \
	  -DCSGEN_BUILD_BENCH=OFF -DCSGEN_BUILD_PYTHON=OFF -DCSGEN_MPI=OFF >/dev/null
	@cmake --build $(SANITIZE_QUICK_DIR) -j $(JOBS) --target kernel_tests fuzz_replay_number fuzz_replay_verify
	@$(SANITIZE_ENV) RC_PARAMS="max_success=300 seed=20261212" $(SANITIZE_QUICK_DIR)/tests/kernel_tests --gtest_brief=1
	@$(SANITIZE_ENV) $(SANITIZE_QUICK_DIR)/fuzz/fuzz_replay_number fuzz/corpus/number fuzz/regressions/number
	@$(SANITIZE_ENV) $(SANITIZE_QUICK_DIR)/fuzz/fuzz_replay_verify fuzz/corpus/verify fuzz/regressions/verify

clean:
	rm -rf $(BUILD_DIR)
