# csgen: the two quick-start commands are `make demo` and `make test`.
BUILD_DIR ?= build
JOBS ?= $(shell nproc 2>/dev/null || echo 2)

.PHONY: all deps configure build test demo bench install clean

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

clean:
	rm -rf $(BUILD_DIR)
