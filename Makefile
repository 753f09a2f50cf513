# Strata's two commands. Both install missing Debian packages first (scripts/install-deps.sh), then build.
#   make run   - build Release and run the main job (`strata run office`: simulate the office, map it, score it)
#   make test  - build and run the whole test suite with ctest
# Checked builds (docs/testing.md), with clang:
#   make sanitize  - the unit tests under AddressSanitizer and UndefinedBehaviorSanitizer
#   make fuzz      - every reader's libFuzzer target for FUZZ_SECONDS each (FUZZ_TARGETS: some of them)
#   make tsan      - the unit tests under ThreadSanitizer (TSAN_TESTS: other ctest label options)
BUILD_DIR ?= build
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
OUT_DIR ?= $(BUILD_DIR)/out
CMAKE_ARGS ?=
CHECKED_DIR ?= build-checked
TSAN_DIR ?= build-tsan
FUZZ_SECONDS ?= 60
FUZZ_TARGETS ?=
FUZZ_SEED ?=
# The tests the sanitizer runs take (ctest's label options): all but the install test, which builds a project of
# its own against the library; CI takes -L unit (no whole mapper runs, no shared data) and builds only what those
# need (SANITIZED_BUILD=unit_tests).
SANITIZED_TESTS ?= -LE install
SANITIZED_BUILD ?= all
# ThreadSanitizer takes the unit tests: those that run threads (the loop closer's worker, Ceres' and the mapper's
# parallel solves, the serial worker's own tests) among them, at TSan's 5-15x cost (TSAN_TESTS='-LE install' for all).
TSAN_TESTS ?= -L unit
TSAN_BUILD ?= unit_tests
# Optimized as Release is, with line tables for the reports' stacks.
CHECKED_CMAKE = -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO='-O2 -gline-tables-only -DNDEBUG' \
  -DCMAKE_CXX_COMPILER=clang++ -DSTRATA_BUILD_BENCH=OFF -DSTRATA_BUILD_EXAMPLES=OFF

# Reports with stacks; libraries' own lifetime allocations are not Strata's leaks (tests/sanitizers/lsan.supp).
SANITIZER_ENV = UBSAN_OPTIONS=print_stacktrace=1 LSAN_OPTIONS=suppressions=$(CURDIR)/tests/sanitizers/lsan.supp

# Debian's OpenMP runtime (CHOLMOD's threads), OpenBLAS, TBB and OpenCV are not built for ThreadSanitizer, which
# takes their thread pools' synchronization for races: their reports are suppressed (tests/sanitizers/tsan.supp);
# Strata's own threads are checked.
TSAN_ENV = TSAN_OPTIONS='halt_on_error=1 suppressions=$(CURDIR)/tests/sanitizers/tsan.supp' 

.PHONY: all deps configure build run test bench clean deps-checked checked-configure sanitize fuzz tsan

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

deps-checked:
	@bash scripts/install-deps.sh checked

checked-configure: deps-checked
	@cmake -S . -B $(CHECKED_DIR) $(CHECKED_CMAKE) -DSTRATA_SANITIZE=address,undefined -DSTRATA_BUILD_FUZZERS=ON \
	  > $(CHECKED_DIR).configure.log 2>&1 || (cat $(CHECKED_DIR).configure.log; exit 1)

sanitize: checked-configure
	@cmake --build $(CHECKED_DIR) -j $(JOBS) --target $(SANITIZED_BUILD)
	@cd $(CHECKED_DIR) && $(SANITIZER_ENV) ctest $(SANITIZED_TESTS) --output-on-failure -j $(JOBS)

fuzz: checked-configure
	@cmake --build $(CHECKED_DIR) -j $(JOBS) --target fuzzers
	@$(SANITIZER_ENV) FUZZ_SEED=$(FUZZ_SEED) scripts/fuzz.sh $(CHECKED_DIR) $(FUZZ_SECONDS) $(FUZZ_TARGETS)

tsan: deps-checked
	@cmake -S . -B $(TSAN_DIR) $(CHECKED_CMAKE) -DSTRATA_SANITIZE=thread > $(TSAN_DIR).configure.log 2>&1 \
	  || (cat $(TSAN_DIR).configure.log; exit 1)
	@cmake --build $(TSAN_DIR) -j $(JOBS) --target $(TSAN_BUILD)
	@cd $(TSAN_DIR) && $(SANITIZER_ENV) $(TSAN_ENV) ctest $(TSAN_TESTS) --output-on-failure -j $(JOBS)

bench: build
	$(BUILD_DIR)/bench/pgo

clean:
	rm -rf $(BUILD_DIR) $(BUILD_DIR).configure.log $(CHECKED_DIR) $(CHECKED_DIR).configure.log $(TSAN_DIR) \
	  $(TSAN_DIR).configure.log
