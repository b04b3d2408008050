# facetrack - top-level entry points. `make demo` and `make test` work on a
# fresh Debian 12 machine as root: both install the dependencies first.
BUILD ?= build
JOBS  ?= 2
CMAKE_FLAGS ?=

.PHONY: deps build test demo bench clean

deps:
	scripts/install-deps.sh

build: deps
	cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)
	cmake --build $(BUILD) -j$(JOBS)

test: build
	scripts/run-tests.sh $(BUILD)

demo: build
	scripts/demo.sh $(BUILD)

bench: build
	scripts/bench.sh $(BUILD)

clean:
	rm -rf $(BUILD) build-asan build-tsan build-fuzz
