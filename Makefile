# Strata's two commands. Both install missing Debian packages first (scripts/install-deps.sh), then build.
#   make run   - build Release and run the main job (`strata run office`: simulate the office, map it, score it)
#   make test  - build and run the whole test suite with ctest
BUILD_DIR ?= build
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
OUT_DIR ?= $(BUILD_DIR)/out
CMAKE_ARGS ?=

.PHONY: all deps configure build run test bench clean

all: build

deps:
	@bash scripts/install-deps.sh

configure: deps
	@cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release $(CMAKE_ARGS) > $(BUILD_DIR).configure.log 2>&1 \
	  || (cat $(BUILD_DIR).configure.log; exit 1)

build: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS)

run: build
	@mkdir -p $(OUT_DIR)
	$(BUILD_DIR)/apps/strata run office -o $(OUT_DIR)/office

test: build
	@cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

bench: build
	$(BUILD_DIR)/bench/pgo

clean:
	rm -rf $(BUILD_DIR) $(BUILD_DIR).configure.log
