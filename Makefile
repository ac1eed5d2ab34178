# sdre: the two commands of the quick start are `make demo` and `make test`.
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=

.PHONY: all deps configure build test demo bench format lint clean test-sanitize test-thread fuzz

all: build

deps:
	@scripts/install-deps

configure: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS) > /dev/null

build: configure
	@cmake --build $(BUILD) -j $(JOBS) -- --no-print-directory

test: build
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

OUT ?= out

demo: build
	@$(BUILD)/bin/sdre model data/arms/nakayama2015-printed.yaml
	@echo
	@echo "== Nakayama (2015) section 5: SDRE vs LQR on the nonlinear arm"
	@$(BUILD)/bin/sdre run experiments/nakayama2015/paper.yaml --out $(OUT)/nakayama2015/paper --force
	@echo
	@echo "== Theorem 2.1 along the runs and over a box of (dq_2, dqdot_2)"
	@$(BUILD)/bin/sdre certify experiments/nakayama2015/certificate.yaml --out $(OUT)/nakayama2015/certificate --force
	@echo
	@echo "Reports: $(OUT)/nakayama2015/paper/report.html"
	@echo "         $(OUT)/nakayama2015/certificate/certificate.html"

bench: build
	@for b in $(BUILD)/bin/*_bench; do echo "== $$b"; $$b; done

format:
	@clang-format -i $$(git ls-files '*.cpp' '*.hpp')

# clang-tidy (.clang-tidy) with the build's compile_commands.json, and the clang-format check.
lint: configure
	@JOBS=$(JOBS) scripts/lint $(BUILD)

clean:
	@rm -rf $(BUILD)

# Every experiment of the paper's folder (paper.yaml and its variants), with reports.
study-nakayama2015: build
	@for e in experiments/nakayama2015/*.yaml; do \
	  case $$e in *tune*|*certificate*) continue;; esac; \
	  n=$$(basename $$e .yaml); echo "== $$n"; \
	  $(BUILD)/bin/sdre run $$e --out $(OUT)/nakayama2015/$$n --force || true; done

# The issue-4 speed comparison: `sdre run` end to end against the same loop in SciPy; with
# BASELINE=OTHER_BUILD_DIR also that build's sdre, in the same alternation.
bench-loop: build
	@/usr/bin/python3 benchmarks/compare_python_loop.py $(BUILD) $(if $(BASELINE),--baseline $(BASELINE))

# The whole suite under AddressSanitizer + UndefinedBehaviorSanitizer (CMakePresets.json preset
# asan-ubsan, tree build-asan; the test preset sets ASAN/UBSAN/LSAN_OPTIONS so that any report
# fails its test, with the third-party leak suppressions of tests/sanitizers/lsan.supp).
# intercept_tls_get_addr=0: LeakSanitizer's tracer misreads a dynamic TLS block's range with
# Debian 12's glibc and crashes at exit after a test has passed ("Tracer caught signal 11",
# "DTLS 7 at 0x000000000479"; google/sanitizers#1322). It then scans static TLS only.
test-sanitize: deps
	@cmake --preset asan-ubsan > /dev/null
	@cmake --build --preset asan-ubsan -j $(JOBS) -- --no-print-directory
	@ctest --preset asan-ubsan -j $(JOBS)

# ThreadSanitizer over the one part of sdre that runs on two threads, TrajectoryCsvStream
# (analysis/trajectory.cpp), and its tests ([csv]): g++ on the two files, about 30 s.
test-thread: deps
	@mkdir -p $(BUILD)-tsan
	@printf '#define CATCH_CONFIG_MAIN\n#include <catch2/catch.hpp>\n' > $(BUILD)-tsan/catch_main.cpp
	@g++ -std=c++20 -O1 -g -fsanitize=thread -DSDRE_CLI_PATH='""' -I. -I/usr/include/eigen3 \
	  $(BUILD)-tsan/catch_main.cpp tests/analysis/trajectory_test.cpp analysis/trajectory.cpp \
	  analysis/shortest_double.cpp \
	  -o $(BUILD)-tsan/trajectory_test -pthread
	@TSAN_OPTIONS=halt_on_error=1 $(BUILD)-tsan/trajectory_test "[csv]"

# libFuzzer targets of tests/fuzz (clang++, preset fuzz, tree build-fuzz), each for FUZZ_SECONDS
# (0: no limit) or FUZZ_RUNS executions, whichever comes first. New inputs go to
# build-fuzz/corpus/<target>, crashes to build-fuzz/crashes/; the seeds in tests/fuzz/corpus.
FUZZ_SECONDS ?= 60
FUZZ_RUNS ?=
FUZZ_TARGETS ?= arm_file experiment_file care_problem
fuzz: deps
	@cmake --preset fuzz > /dev/null
	@cmake --build --preset fuzz -j $(JOBS) -- --no-print-directory
	@for t in $(FUZZ_TARGETS); do \
	  echo "== fuzz $$t"; mkdir -p build-fuzz/corpus/$$t build-fuzz/crashes; \
	  build-fuzz/bin/$${t}_fuzz -max_total_time=$(FUZZ_SECONDS) $(if $(FUZZ_RUNS),-runs=$(FUZZ_RUNS)) \
	    -timeout=10 -rss_limit_mb=2048 -max_len=8192 -print_final_stats=1 \
	    -dict=tests/fuzz/$$t.dict -artifact_prefix=build-fuzz/crashes/$$t- \
	    build-fuzz/corpus/$$t tests/fuzz/corpus/$$t || exit 1; done
