# Thin entry points; CMake does the work. On a fresh Debian 12 machine (as root) each installs
# what is missing and builds: `make demo` runs the main job on simulated data (demo/), `make
# test` runs the suite twice, a Release build and an address/undefined-sanitizer build.

JOBS ?= $(shell nproc)
BUILD ?= build
ASAN_BUILD ?= build-asan
CMAKE_FLAGS ?=
# The sanitizer build: -O1 as ASan advises, line tables only (file:line in its reports); about
# 40 % less compile time than -O2 -g, most of that build's cost.
ASAN_OPT_FLAGS ?= -O1 -g1 -DNDEBUG

.PHONY: all deps build demo test test-release test-sanitize bench docs install-python fuzz clean

all: build

deps:
	@bash scripts/install-deps.sh

build: deps
	cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release -DIMD_WERROR=ON $(CMAKE_FLAGS)
	cmake --build $(BUILD) -j $(JOBS)

test-release: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

test-sanitize: deps
	cmake -S . -B $(ASAN_BUILD) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=$(ASAN_OPT_FLAGS)" \
		-DIMD_WERROR=ON -DIMD_SANITIZE=ON -DIMD_BUILD_BENCH=OFF $(CMAKE_FLAGS)
	cmake --build $(ASAN_BUILD) -j $(JOBS)
	cd $(ASAN_BUILD) && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
		ctest --output-on-failure -j $(JOBS)

test: test-release test-sanitize

# The paper's protocol on built-in simulated data; results in demo/.
demo: build
	bash scripts/demo.sh demo

# The C++ API reference (Doxygen, the public headers) into $(BUILD)/docs/html.
docs: build
	cmake --build $(BUILD) --target docs

# The Python package (built with the rest) into Debian's python3 (/usr/local/lib/python3.*/dist-packages).
install-python: build
	cmake --install $(BUILD) --component python

# The parsers under libFuzzer (clang, ASan, UBSan), FUZZ_SECONDS each; prints a table per target.
FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 60
fuzz:
	@bash scripts/install-deps.sh fuzz
	CC=clang CXX=clang++ cmake -S . -B $(FUZZ_BUILD) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1" \
		-DIMD_FUZZ=ON -DIMD_BUILD_BENCH=OFF $(CMAKE_FLAGS)
	cmake --build $(FUZZ_BUILD) -j $(JOBS) --target fuzz_targets imd
	bash scripts/fuzz.sh $(FUZZ_BUILD) $(FUZZ_SECONDS)

bench: build
	$(BUILD)/bin/bench_readers

clean:
	rm -rf $(BUILD) $(ASAN_BUILD) $(FUZZ_BUILD)
