# fdslam: the two commands of the quick start are `make demo` and `make test`.
BUILD ?= build
JOBS ?= 2
CMAKE_FLAGS ?=

.PHONY: all deps configure build demo test bench crossval hard-cases fault-injection fuzz format clean

all: build

deps:
	@bash scripts/install_deps.sh

configure: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS) > $(BUILD).configure.log 2>&1 \
	  || { cat $(BUILD).configure.log; exit 1; }

build: configure
	@cmake --build $(BUILD) -j$(JOBS)

demo: configure
	@cmake --build $(BUILD) --target fdslam -j$(JOBS)
	@bash scripts/demo.sh $(BUILD)/src/fdslam/app/fdslam

test: build
	@cd $(BUILD) && ctest --output-on-failure -j$(JOBS)

bench: configure
	@cmake --build $(BUILD) -j$(JOBS) --target fdslam bench_tsdf_vs_open3d bench_descriptors bench_volume_codec bench_frame_to_frame
	@bash scripts/bench.sh $(BUILD)

crossval: configure
	@cmake --build $(BUILD) -j$(JOBS) --target fdslam
	@bash scripts/crossval.sh $(BUILD)

# Loop and relocalisation decisions on the hard cases, counted against the ground truth (issue 41; ~25 min).
hard-cases: configure
	@cmake --build $(BUILD) -j$(JOBS) --target fdslam
	@bash scripts/hard_cases.sh $(BUILD)

# Wrong loop candidates injected into the verification and into the back-end (issue 41; ~10 min).
fault-injection: configure
	@cmake --build $(BUILD) -j$(JOBS) --target fdslam
	@bash scripts/fault_injection.sh $(BUILD)

fuzz: deps
	@bash scripts/fuzz.sh

format:
	@clang-format -i $$(git ls-files '*.cpp' '*.hpp')

clean:
	@rm -rf $(BUILD) $(BUILD).configure.log out/
