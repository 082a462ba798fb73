# Tabor — the two commands of the README, plus a few more.
#   make demo   install missing Debian packages, build (Release), run the main job on the PA6 data
#               (the quick verification, a settled bed, and the PA6 gap diagnosis from its committed run cache)
#   make test   same set-up, then every test through ctest
#   make bench  the speed benchmarks (not tests)
#   make sanitize-test  the fast tests and the mutation test under ASan + UBSan (CI runs it after make test)
#   make fuzz   the libFuzzer targets for FUZZ_SECONDS each (docs/robustness.md)
BUILD     ?= build
JOBS      ?= $(shell nproc)
CMAKE_ARGS ?=
TABOR      = $(BUILD)/cli/tabor
DEMO_OUT  ?= out/demo

.PHONY: all deps build demo test sanitize-test fuzz bench clean

all: build

deps:
	@scripts/install_deps.sh core

$(BUILD)/CMakeCache.txt:
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_ARGS)

build: deps $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(JOBS)

demo: build
	$(TABOR) verify --quick --out $(DEMO_OUT)/verify
	$(TABOR) run examples/demo/settle_pa6.toml --out $(DEMO_OUT) --threads $(JOBS)
	$(TABOR) report $(DEMO_OUT)
	$(TABOR) diagnose examples/calibration/pa6_quick.toml --out $(DEMO_OUT)/diagnosis --cache reports/pa6/calibration/cache --cached-only --quiet
	@echo "Verification report: $(abspath $(DEMO_OUT))/verify/verification.html"
	@echo "Report: $(abspath $(DEMO_OUT))/report.html"
	@echo "PA6 gap diagnosis: $(abspath $(DEMO_OUT))/diagnosis/diagnosis.html"

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS) --timeout 1500

# sanitize-test: a second build (build-asan: g++ with -fsanitize=address,undefined,float-cast-overflow,
# no recovery; without the FEM reference and the benchmarks) and the tests
# of core, laws, dem and cli (the CLI contract, hostile input, the mutation test) under it. A
# sanitizer report aborts the test that triggers it.
ASAN_BUILD ?= build-asan
SANITIZE_ENV = ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:abort_on_error=1
sanitize-test: deps
	@[ -f $(ASAN_BUILD)/CMakeCache.txt ] || cmake -S . -B $(ASAN_BUILD) -DCMAKE_BUILD_TYPE=Release -DTABOR_SANITIZE=ON \
	    -DTABOR_WITH_FEM=OFF -DTABOR_BUILD_BENCH=OFF
	cmake --build $(ASAN_BUILD) -j $(JOBS)
	cd $(ASAN_BUILD) && $(SANITIZE_ENV) ctest --output-on-failure -j $(JOBS) --timeout 1500 -L '^(core|laws|dem|cli)$$'

# fuzz: build-fuzz (clang) and each libFuzzer target for FUZZ_SECONDS
FUZZ_SECONDS ?= 60
fuzz:
	scripts/fuzz.sh $(FUZZ_SECONDS)

# bench: Tabor at N = 2 000 and 20 000 on 1 and 2 threads, unsorted and with the spatial sort (the
# default of tabor run); the cost per particle-step against N
# (the N = 2 000 bed tiled up to 7 x 7 = 98 000 particles); then LAMMPS and LIGGGHTS on the same
# beds, ending with the `ratio tabor/<peer> N=... threads=1: R` lines; last, the three codes' cost
# against N on the N = 2 000 bed tiled 1x1, 3x3 and 7x7 (`scaling <code> ...` lines). About 30 min
# on 2 cores once the beds are cached (preparing them the first time: about 30 min more).
bench: build
	@scripts/install_deps.sh core bench
	cd $(BUILD) && ./bench/bench_settle --cache bench_cache --n 2000,20000 --threads 1,2 --steps 2000 --repeats 3 --sort both
	cd $(BUILD) && ./bench/bench_settle --cache bench_cache --n 2000 --tiles 1,2,3,5,7 --threads 1 --steps 1000 --repeats 3
	/usr/bin/python3 bench/peers/run_peers.py --n 2000,20000 --steps 2000 --repeats 5 --bench $(BUILD)/bench/bench_settle \
	    --cache $(BUILD)/bench_cache --workdir $(BUILD)/bench_peers
	/usr/bin/python3 bench/peers/run_peers.py --n 2000 --tiles 1,3,7 --steps 1000 --repeats 3 --bench $(BUILD)/bench/bench_settle \
	    --cache $(BUILD)/bench_cache --workdir $(BUILD)/bench_peers

clean:
	rm -rf $(BUILD) $(ASAN_BUILD) build-fuzz
