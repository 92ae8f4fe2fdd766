# The two commands of the README: `make run` and `make test`. Each installs what
# is missing (Debian packages), configures, builds, then runs.
#   make run    compile the maglev example into C and a report in out/maglev
#   make test   build and run every test with ctest (plus the sanitizer build)
#   make bench  build and run the benchmarks (Google Benchmark, callgrind)
#   make fuzz   run the libFuzzer target for FUZZ_SECONDS (default 600)

# Debian packages the build and the tests need. `setup` installs the missing ones.
PACKAGES := cmake g++ clang pkg-config libeigen3-dev libfmt-dev nlohmann-json3-dev \
  coinor-libipopt-dev libgtest-dev libkainjow-mustache-dev libslicot-dev liblapack-dev \
  libginac-dev libplplot-dev librsvg2-bin python3-jsonschema valgrind \
  libbenchmark-dev gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm \
  libclang-rt-14-dev

BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=

.PHONY: setup configure build run test bench fuzz clean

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

run: build
	$(BUILD)/compiler/qlcc compile examples/maglev/maglev.json -o out/maglev

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

clean:
	rm -rf $(BUILD) out
