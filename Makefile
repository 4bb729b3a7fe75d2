# interceptor: the two commands are `make run` and `make test`; both install what is missing first.
BUILD      ?= build
ASAN_BUILD ?= build-asan
JOBS       ?= $(shell nproc)
# Compiles and links take one more job than there are cores (the link's I/O overlaps a compile);
# tests run one per core.
BUILD_JOBS ?= $(shell echo $$(( $$(nproc) + 1 )))
SCENARIO   ?=
RUN_ARGS   ?=

.PHONY: all deps deps-test binary build run test test-fast test-asan lint bench clean

all: build

# What the binary needs, and (deps-test) what only the tests, benchmarks, fuzzer and linter use.
deps:
	./scripts/install-deps.sh

deps-test:
	./scripts/install-deps.sh --test

# The binary alone: `make run` builds nothing else (no tests, benchmarks or fuzzer). A build tree
# configured by `make build` keeps its test options; a new one is configured without them.
$(BUILD)/CMakeCache.txt:
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DINTERCEPTOR_BUILD_TESTS=OFF -DINTERCEPTOR_BUILD_BENCH=OFF \
	  -DINTERCEPTOR_BUILD_FUZZ=OFF

binary: deps $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(BUILD_JOBS) --target interceptor

# The binary, the test programs and the fuzz target (the benchmarks are `make bench`'s).
build: deps-test $(BUILD)/CMakeCache.txt
	cmake -S . -B $(BUILD) -DINTERCEPTOR_BUILD_TESTS=ON -DINTERCEPTOR_BUILD_BENCH=ON -DINTERCEPTOR_BUILD_FUZZ=ON
	cmake --build $(BUILD) -j $(BUILD_JOBS)

# The default mission (the embedded challenge1 scenario): three interceptors, the ball and five
# balloons, with the camera pipeline in the loop; run folder (report.html included) in runs/latest.
run: binary
	./$(BUILD)/bin/interceptor run $(if $(SCENARIO),--scenario $(SCENARIO)) --perception camera --out runs/latest $(RUN_ARGS)

# The whole suite, then again under AddressSanitizer and UndefinedBehaviorSanitizer.
test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS) --timeout 900 -LE long
	$(MAKE) test-asan

test-fast: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS) -LE 'fuzz|long'

$(ASAN_BUILD)/CMakeCache.txt:
	cmake -S . -B $(ASAN_BUILD) -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1" \
	  -DINTERCEPTOR_SANITIZE=ON -DINTERCEPTOR_BUILD_BENCH=OFF -DINTERCEPTOR_BUILD_FUZZ=OFF

test-asan: deps-test $(ASAN_BUILD)/CMakeCache.txt
	cmake --build $(ASAN_BUILD) -j $(BUILD_JOBS)
	cd $(ASAN_BUILD) && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  ctest --output-on-failure -j $(JOBS) -LE 'fuzz|long|closed_loop|gl|distributed|slurm|cli' --timeout 900

# clang-tidy over src/ (.clang-tidy: bugprone checks, function size and cognitive complexity).
lint: deps-test
	./scripts/lint.sh

# Google Benchmark programs, then the long closed-loop campaigns (ctest label `long`).
bench: build
	cmake --build $(BUILD) -j $(BUILD_JOBS) --target benchmarks
	@for b in $(BUILD)/bench/*_bench; do echo "== $$b"; $$b --benchmark_repetitions=5 --benchmark_report_aggregates_only=true || exit 1; done
	cd $(BUILD) && ctest --output-on-failure -L long --timeout 3600

clean:
	rm -rf $(BUILD) $(ASAN_BUILD) build-lint
