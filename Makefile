# The two commands of the README: `make run` and `make test`. Each installs what
# is missing (Debian packages), configures, builds, then runs.
#   make run    compile the maglev example into C and a report in out/maglev
#   make test   build and run every test with ctest, then the unit,
#               adversarial, fuzz and sanitize tests again under ASan+UBSan
#               (build-asan, clang)
#   make test-release / make test-sanitize  one of the two alone
#   make bench  build and run the benchmarks (Google Benchmark, callgrind)
#   make fuzz   run the libFuzzer target for FUZZ_SECONDS (default 600)

# Debian packages the build and the tests need. `setup` installs the missing ones.
PACKAGES := cmake g++ clang pkg-config libeigen3-dev libfmt-dev nlohmann-json3-dev \
  coinor-libipopt-dev libgtest-dev libkainjow-mustache-dev libslicot-dev liblapack-dev \
  libginac-dev libplplot-dev librsvg2-bin python3-jsonschema python3-numpy python3-scipy valgrind \
  libbenchmark-dev gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm \
  libclang-rt-14-dev cppcheck

BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=

.PHONY: setup configure build run test test-release test-sanitize bench fuzz clean

setup:
	@missing=$$(for p in $(PACKAGES); do \
	    dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q 'install ok installed' || echo $$p; \
	  done); \
	if [ -n "$$missing" ]; then \
	  echo "qlcc setup: installing $$missing"; \
	  SUDO=$$( [ "$$(id -u)" = 0 ] || echo sudo ); \
	  $$SUDO apt-get update -qq && \
	  DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq --no-install-recommends $$missing; \
	fi

$(BUILD)/CMakeCache.txt: | setup
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)

configure: setup $(BUILD)/CMakeCache.txt

build: configure
	cmake --build $(BUILD) -j $(JOBS)

# Only the qlcc executable is needed here (not the tests): the build stays short.
run: configure
	cmake --build $(BUILD) -j $(JOBS) --target qlcc
	$(BUILD)/compiler/qlcc compile examples/maglev/maglev.json -o out/maglev

# `make test` runs the Release suite (build/, every test), then the sanitizer
# pass: the tests labelled unit, adversarial, fuzz and sanitize (one compile
# per architecture and numeric type, the diagnostics goldens) built with
# AddressSanitizer + UndefinedBehaviorSanitizer (LeakSanitizer included) in
# $(ASAN_BUILD), which does not build the toolchain tests (the emitted C does
# not depend on how qlcc was built). Both must pass; the times are in the
# README. Third-party frames only (Ipopt, GiNaC/CLN, SLICOT, LAPACK) are
# suppressed: tests/sanitizers/*.supp says which and why.
ASAN_BUILD ?= build-asan
SANITIZER_LABELS := unit|adversarial|fuzz|sanitize
SANITIZER_ENV := \
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=0:check_initialization_order=1 \
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1:suppressions=$(CURDIR)/tests/sanitizers/ubsan.supp \
  LSAN_OPTIONS=suppressions=$(CURDIR)/tests/sanitizers/lsan.supp:print_suppressions=0

# One after the other even under `make -j`: each build uses every core.
test: test-release
	$(MAKE) --no-print-directory test-sanitize

test-release: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# -O1 with assertions on (no NDEBUG); -g1: the line tables are all the
# sanitizers' stack traces need. Built with clang: it compiles this code base
# with the sanitizers in about half the time GCC takes (7.6 against 13.3 min
# on the 2-core machine), and the Release build is GCC's, so both compilers'
# warnings are seen.
# A $(ASAN_BUILD) configured with another compiler is removed first: CMake
# would otherwise drop the cache, and with it QLCC_SANITIZE, on the switch.
test-sanitize: setup
	@if [ -f $(ASAN_BUILD)/CMakeCache.txt ] && \
	    ! grep -q '^CMAKE_CXX_COMPILER:[A-Z]*=.*clang++' $(ASAN_BUILD)/CMakeCache.txt; then \
	  echo "qlcc: $(ASAN_BUILD) was configured with another compiler: removing it"; rm -rf $(ASAN_BUILD); \
	fi
	cmake -S . -B $(ASAN_BUILD) -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1" "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O1 -g1" -DQLCC_SANITIZE=ON $(CMAKE_FLAGS)
	$(SANITIZER_ENV) cmake --build $(ASAN_BUILD) -j $(JOBS)
	cd $(ASAN_BUILD) && $(SANITIZER_ENV) ctest --output-on-failure -j $(JOBS) -L '$(SANITIZER_LABELS)'

# `make fuzz`: the libFuzzer target tests/fuzz/spec_fuzzer.cc (clang, with
# the whole library instrumented) for FUZZ_SECONDS, seeded from examples/ and
# tests/golden/**/bad-*.json, one process. What it finds lands in
# $(FUZZ_BUILD)/artifacts/; a crash is fixed and its input kept in
# tests/fuzz/regressions/ (replayed by ctest).
FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 600
FUZZ_MAX_LEN ?= 8192
# Per input: the instrumented build runs ~50x slower than Release, so a design
# of 3 s (a legitimate search, not a hang) takes minutes there.
FUZZ_TIMEOUT ?= 300
FUZZ_SANITIZE := -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
fuzz: setup
	cmake -S . -B $(FUZZ_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DQLCC_FUZZ=ON \
	  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
	  "-DCMAKE_CXX_FLAGS=$(FUZZ_SANITIZE)" "-DCMAKE_C_FLAGS=$(FUZZ_SANITIZE)" \
	  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g" "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O1 -g"
	cmake --build $(FUZZ_BUILD) -j $(JOBS) --target qlcc_spec_fuzzer
	rm -rf $(FUZZ_BUILD)/seeds && mkdir -p $(FUZZ_BUILD)/seeds $(FUZZ_BUILD)/corpus $(FUZZ_BUILD)/artifacts
	find examples tests/golden -name '*.json' \( -path 'examples/*' -o -name 'bad-*.json' \) \
	  -exec sh -c 'cp "$$1" "$(FUZZ_BUILD)/seeds/$$(echo "$$1" | tr / _)"' _ {} \;
	$(SANITIZER_ENV) $(FUZZ_BUILD)/tests/fuzz/qlcc_spec_fuzzer $(FUZZ_BUILD)/corpus $(FUZZ_BUILD)/seeds \
	  tests/fuzz/regressions -dict=tests/fuzz/spec.dict -max_total_time=$(FUZZ_SECONDS) \
	  -max_len=$(FUZZ_MAX_LEN) -timeout=$(FUZZ_TIMEOUT) -rss_limit_mb=4096 -print_final_stats=1 \
	  -artifact_prefix=$(FUZZ_BUILD)/artifacts/

bench: setup
	cmake -S . -B build-bench -DCMAKE_BUILD_TYPE=Release -DQLCC_BENCHMARKS=ON -DQLCC_TESTS=OFF
	cmake --build build-bench -j $(JOBS) --target qlcc_bench qlcc
	build-bench/bench/qlcc_bench
	bench/maglev_steps.sh build-bench/compiler/qlcc build-bench/maglev-steps
	python3 bench/design_suite.py build-bench/compiler/qlcc build-bench/design-suite --markdown build-bench/design-suite.md

clean:
	rm -rf $(BUILD) out
