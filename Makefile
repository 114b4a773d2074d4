# csgen: the two quick-start commands are `make demo` and `make test`.
BUILD_DIR ?= build
JOBS ?= $(shell nproc 2>/dev/null || echo 2)

.PHONY: all deps configure build test demo bench clean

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

# The main job on the paper's example (Tang & Xiao 2007, Fig. 10).
demo: build
	@echo "== csgen hypothesize paper --cf '{v0-e0, v1-e1, v2-e2}'"
	@$(BUILD_DIR)/csgen hypothesize paper --cf "{v0-e0, v1-e1, v2-e2}"
	@echo
	@echo "== csgen classify scenes/notch_two_links.json --vertices '24/5,76/15 3,8/3 9/5,64/15'"
	@$(BUILD_DIR)/csgen classify scenes/notch_two_links.json --vertices "24/5,76/15 3,8/3 9/5,64/15"
	@echo
	@echo "== csgen certify paper --cf '{v0-e0, v1-e1, v2-e2}'"
	@$(BUILD_DIR)/csgen certify paper --cf "{v0-e0, v1-e1, v2-e2}"

# Benchmarks (medians of 5 repetitions); numbers go into docs/performance.md.
bench: build
	@$(BUILD_DIR)/bench/csgen_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

clean:
	rm -rf $(BUILD_DIR)
