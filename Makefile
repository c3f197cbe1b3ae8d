# The README's two commands: `make demo` and `make test`. Both install what is missing
# (Debian packages, as root or through sudo), configure in Release and build on all cores.
BUILD    ?= build
JOBS     ?= $(shell nproc)
SAN_BUILD ?= build-sanitize
TSAN_BUILD ?= build-tsan
FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 180
# Sanitizer and fuzzing trees: optimised enough to run the suite in time, line tables for reports
# (full debug info would double their build time on two cores).
SAN_FLAGS ?= -O1 -g1 -DNDEBUG
DEMO_OUT ?= results/paper
# make demo's 10-minute budget on the 2-core machine (REPRODUCTION.md): 3 seeds of rl and of rl@tuned,
# the learner's search up to 20,000 episodes (its trainings then use all 200,000), the budget-parity re-tunes.
DEMO_SEEDS ?= 3
DEMO_ARGS ?= --tune-episodes 20000

DEB_PACKAGES := cmake make g++ pkg-config libeigen3-dev libnlopt-cxx-dev libboost-dev libboost-graph-dev \
  libyaml-cpp-dev libgtest-dev libgmock-dev libbenchmark-dev libfuzzylite-dev libcli11-dev libfmt-dev \
  nlohmann-json3-dev gnuplot-nox libopenmpi-dev openmpi-bin clang libclang-rt-14-dev clang-format libmuparser-dev \
  pybind11-dev python3-pybind11 python3-dev python3-numpy python3-pytest python3-torch python3-pandas \
  python3-matplotlib python3-cloudpickle chromium chromium-driver python3-selenium python3-pil python3-optuna \
  python3-setuptools python3-wheel python3-venv python3-pip
# Commands wanted whichever package provides them: npm fetches the Chart.js that report.html carries
# (cmake/MdpChartJs.cmake; without it the pages are written without their charts).
DEB_COMMANDS := npm

SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)

.PHONY: deps configure build demo test sanitize tsan fuzz bench format-check clean

deps:
	@missing=$$(for p in $(DEB_PACKAGES); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q 'install ok installed' || echo $$p; done; \
	  for c in $(DEB_COMMANDS); do command -v $$c >/dev/null || echo $$c; done); \
	if [ -n "$$missing" ]; then \
	  echo "Installing Debian packages:" $$missing; \
	  $(SUDO) env DEBIAN_FRONTEND=noninteractive apt-get update -qq && \
	  $(SUDO) env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $$missing; \
	fi

configure: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release

build: configure
	cmake --build $(BUILD) -j $(JOBS)

demo: build
	./$(BUILD)/mdp compare examples/cabin/paper.yaml --out $(DEMO_OUT) --seeds $(DEMO_SEEDS) $(DEMO_ARGS)

# Python tests whose packages are missing are skipped; their line (what to install) is repeated
# after CTest's summary. MDP_REQUIRE_PYTHON=1 makes a skipped Python test a failure (.ci/run).
test: build
	@ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS); rc=$$?; \
	  if [ -f $(BUILD)/python_tests_skipped.txt ]; then cat $(BUILD)/python_tests_skipped.txt; fi; exit $$rc

sanitize: deps
	cmake -S . -B $(SAN_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMDP_SANITIZE=ON -DMDP_BUILD_BENCH=OFF \
	  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=$(SAN_FLAGS)"
	cmake --build $(SAN_BUILD) -j $(JOBS)
	ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp MDP_SANITIZED=1 \
	  ctest --test-dir $(SAN_BUILD) --output-on-failure -j $(JOBS)

# The multi-threaded suites (ctest label `threaded`: app, rl, optim, dp, core) under ThreadSanitizer;
# any report fails its test (halt_on_error). No suppressions for project code; MPI is left out of
# this tree (its library is not instrumented).
tsan: deps
	cmake -S . -B $(TSAN_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMDP_TSAN=ON -DMDP_BUILD_BENCH=OFF -DMDP_MPI=OFF \
	  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=$(SAN_FLAGS)"
	cmake --build $(TSAN_BUILD) -j $(JOBS)
	TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1 MDP_SANITIZED=1 \
	  ctest --test-dir $(TSAN_BUILD) --output-on-failure -j $(JOBS) -L threaded

# Every C++ file follows .clang-format (Debian's clang-format, installed by `make deps`).
format-check: deps
	git ls-files '*.cpp' '*.hpp' '*.h' | xargs clang-format --dry-run --Werror

# libFuzzer over problem loading (tests/fuzz): clang with ASan+UBSan, seeded from tests/fuzz/corpus;
# new inputs go to $(FUZZ_BUILD)/corpus, crash/leak/timeout inputs to $(FUZZ_BUILD)/artifacts.
fuzz: deps
	CC=clang CXX=clang++ cmake -S . -B $(FUZZ_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMDP_FUZZ=ON \
	  -DMDP_BUILD_TESTS=OFF -DMDP_BUILD_BENCH=OFF "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=$(SAN_FLAGS)"
	cmake --build $(FUZZ_BUILD) -j $(JOBS) --target fuzz_problem
	mkdir -p $(FUZZ_BUILD)/corpus $(FUZZ_BUILD)/artifacts
	ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp \
	  $(FUZZ_BUILD)/tests/fuzz/fuzz_problem -max_total_time=$(FUZZ_SECONDS) -timeout=10 -rss_limit_mb=2048 \
	  -max_len=16384 -dict=tests/fuzz/problem.dict -artifact_prefix=$(FUZZ_BUILD)/artifacts/ -print_final_stats=1 \
	  $(FUZZ_BUILD)/corpus tests/fuzz/corpus

bench: build
	./$(BUILD)/mdp bench examples/cabin/paper.yaml

clean:
	rm -rf $(BUILD) $(SAN_BUILD) $(TSAN_BUILD) $(FUZZ_BUILD)
