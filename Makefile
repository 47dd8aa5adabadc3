# Thin wrapper over the CMake presets. `make reproduce` and `make test` are the README's commands.
JOBS ?= 2
GRANPILE = build/release/app/granpile

.PHONY: all build test reproduce reproduce-disorder bench fuzz fuzz-smoke format format-check clean

all: build

build:
	cmake --preset release
	cmake --build --preset release -j $(JOBS)

SOURCES = $(shell find src app bindings tests bench fuzz -name '*.cpp' -o -name '*.hpp')

# Formatting (.clang-format), the whole suite optimised (gcc), then the C++ tests again built by
# clang under AddressSanitizer and UBSan, and a first round of fuzzing.
test: format-check build
	ctest --preset release -j $(JOBS)
	cmake --preset dev
	cmake --build --preset dev -j $(JOBS)
	ctest --preset dev -j $(JOBS) -E '^python\.'
	$(MAKE) fuzz-smoke

# The paper's piles (L = 100, e = 0 and e = 1/2), their figures and report in results/paper/.
reproduce: build
	$(GRANPILE) reproduce --out results/paper

# Luding's disorder ensembles and vacancies on the L = 100 pile, in results/disorder/.
reproduce-disorder: build
	$(GRANPILE) reproduce --disorder --out results/disorder

bench:
	cmake --preset bench
	cmake --build --preset bench -j $(JOBS)
	build/bench/bench/granpile_bench

# Fuzz the scenario parser and validator (clang + libFuzzer, in the dev build) for FUZZ_SECONDS,
# growing fuzz/corpus.
FUZZER = build/dev/fuzz/granpile_scenario_fuzz
FUZZ_FLAGS = -timeout=10 -artifact_prefix=build/dev/fuzz-
FUZZ_SECONDS ?= 600
fuzz:
	cmake --preset dev
	cmake --build --preset dev -j $(JOBS) --target granpile_scenario_fuzz
	$(FUZZER) fuzz/corpus $(FUZZ_FLAGS) -max_total_time=$(FUZZ_SECONDS)

# SMOKE_SECONDS of fuzzing from the corpus, keeping the inputs it finds out of the repository;
# its log is printed only when it finds a crash, a hang or a leak.
SMOKE_SECONDS ?= 60
fuzz-smoke:
	@rm -rf build/dev/fuzz-found && mkdir -p build/dev/fuzz-found
	@$(FUZZER) build/dev/fuzz-found fuzz/corpus $(FUZZ_FLAGS) -max_total_time=$(SMOKE_SECONDS) \
	  -print_final_stats=1 >build/dev/fuzz.log 2>&1 || { tail -n 40 build/dev/fuzz.log; exit 1; }
	@grep -E '^(Done|stat::number_of_executed_units|stat::peak_rss_mb)' build/dev/fuzz.log

format:
	clang-format -i $(SOURCES)

format-check:
	@clang-format --dry-run --Werror $(SOURCES) && echo "format-check: $(words $(SOURCES)) files formatted"

clean:
	rm -rf build
