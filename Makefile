# Thin wrapper for the README quick start. Everything real lives in CMake and scripts/.
BUILD ?= build
JOBS  ?= 2

.PHONY: deps build run test clean

deps:
	bash scripts/install-deps.sh

build: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release >/dev/null
	cmake --build $(BUILD) -j$(JOBS)

# The main job: every paper example with its default planner, base reactions measured.
run: build
	bash scripts/run-default.sh $(BUILD)/basereact runs

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j$(JOBS)

clean:
	rm -rf $(BUILD)
