# cellmatrix — the two quick-start commands and friends.
#   make run    install missing Debian packages, build the CLI (Release), run the default scenario
#   make test   the same install and build, then the whole test suite
#   make bench  build and run the benchmarks (prints `bench: NAME VALUE UNIT` lines)
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=

.PHONY: deps configure build run test test-fast bench asan format format-check clean install package

deps:
	@bash scripts/install-deps.sh

configure: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS) > $(BUILD).configure.log 2>&1 \
	  || (cat $(BUILD).configure.log; exit 1)

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

# Only the CLI: a newcomer's first result should not wait for the test suite to compile.
run: configure
	@cmake --build $(BUILD) -j $(JOBS) --target cellmatrix_cli
	./$(BUILD)/cellmatrix run --out runs/default --overwrite
	./$(BUILD)/cellmatrix movie runs/default
	./$(BUILD)/cellmatrix report runs/default

# The CLI to PREFIX/bin and the Python package to PREFIX/lib/python3.X/dist-packages
# (PREFIX=/usr/local by default: `cellmatrix` on PATH, `import cellmatrix` in Debian's python3).
PREFIX ?= /usr/local
install: build
	cmake --install $(BUILD) --prefix $(PREFIX)

# A .deb of the install (build/cellmatrix_VERSION_ARCH.deb): `apt install ./build/cellmatrix_*.deb`.
package: build
	cd $(BUILD) && cpack -G DEB

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

test-fast: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS) -L fast

bench: build
	@bash bench/run_benchmarks.sh $(BUILD)

# AddressSanitizer + UBSan build running the fast tests (CI runs this too).
asan: deps
	@cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug -DCELLMATRIX_SANITIZE=ON \
	  -DCELLMATRIX_WERROR=ON -DCELLMATRIX_BUILD_BENCH=OFF > build-asan.configure.log 2>&1 \
	  || (cat build-asan.configure.log; exit 1)
	@cmake --build build-asan -j $(JOBS)
	cd build-asan && ctest --output-on-failure -j $(JOBS) -L fast

format:
	@git ls-files '*.cpp' '*.hpp' | xargs clang-format -i

format-check:
	@git ls-files '*.cpp' '*.hpp' | xargs clang-format --dry-run --Werror

clean:
	rm -rf $(BUILD) build-asan build-libfuzzer $(BUILD).configure.log build-asan.configure.log \
	  build-libfuzzer.configure.log

# Thesis fig. 5.2E: x_signal(t) of the Nodal/FurinA model for F = 0 ... 5e-6 mol/L
# (scripts/nodal_furin_sweep.sh); writes runs/figure_nodal/x_signal.png.
.PHONY: figure-nodal
figure-nodal: build
	@bash scripts/nodal_furin_sweep.sh $(BUILD) runs/figure_nodal

# Thesis figures (scripts/figures/reproduce.py, docs/validation.md):
#   make figure FIG=4.2 [SIZE=quick|full]   one figure: ensemble, CSV, plot, PASS/FAIL
#   make validate [SIZE=quick|full]         every figure, then writes docs/validation.md
#   LAUNCHER="srun --mpi=pmix" (or "mpirun -np 8") runs every sweep over MPI ranks (Slurm);
#   RESUME=1 makes `validate` resume the figures' sweeps instead of starting them afresh (for a
#   job resubmitted after its time limit).
SIZE ?= quick
LAUNCHER ?=
RESUME ?=
.PHONY: figure validate
figure: build
	/usr/bin/python3 scripts/figures/reproduce.py $(FIG) --size $(SIZE) --build $(BUILD) --jobs $(JOBS) \
	  --launcher "$(LAUNCHER)"

validate: build
	/usr/bin/python3 scripts/figures/reproduce.py --all $(if $(RESUME),,--fresh) --size $(SIZE) --jobs $(JOBS) \
	  --build $(BUILD) --launcher "$(LAUNCHER)" --validation docs/validation.md

# Every shipped scenario for 3 MCS with every output on, digested and compared with
# tests/golden/scenario_outputs.json (scripts/scenario_snapshot.py; CI runs it). After a change
# of output that is meant: `make snapshot-record` and commit the manifest with the change.
.PHONY: snapshot-check snapshot-record
snapshot-check:
	@cmake --build $(BUILD) -j $(JOBS) --target cellmatrix_cli
	/usr/bin/python3 scripts/scenario_snapshot.py check --build $(BUILD)

snapshot-record:
	@cmake --build $(BUILD) -j $(JOBS) --target cellmatrix_cli
	/usr/bin/python3 scripts/scenario_snapshot.py record --build $(BUILD)

# One example frame per chapter into docs/frames/ (scripts/docs_frames.sh, a few minutes).
.PHONY: docs-frames
docs-frames:
	@cmake --build $(BUILD) -j $(JOBS) --target cellmatrix_cli
	scripts/docs_frames.sh $(BUILD)

# The mutation fuzzer for FUZZ_SECONDS (default an hour) from FUZZ_SEED; failures are kept in
# runs/fuzz/failures (scripts/fuzz_scenarios.py).
FUZZ_SECONDS ?= 3600
FUZZ_SEED ?= 7
.PHONY: fuzz
fuzz:
	@cmake --build $(BUILD) -j $(JOBS) --target cellmatrix_cli
	/usr/bin/python3 scripts/fuzz_scenarios.py --build $(BUILD) --seconds $(FUZZ_SECONDS) --seed $(FUZZ_SEED)

# The libFuzzer target for the TOML -> validated-scenario path (fuzz/scenario_fuzzer.cpp), built
# with clang under ASan + UBSan in build-libfuzzer and run for LIBFUZZER_SECONDS (CI: 120);
# findings are kept in runs/libfuzzer/crashes (scripts/libfuzzer.sh).
LIBFUZZER_SECONDS ?= 600
LIBFUZZER_SEED ?= 0
.PHONY: libfuzzer
libfuzzer:
	@bash scripts/install-deps.sh fuzz
	@cmake -S . -B build-libfuzzer -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  -DCELLMATRIX_LIBFUZZER=ON -DCELLMATRIX_BUILD_TESTS=OFF -DCELLMATRIX_BUILD_BENCH=OFF \
	  -DCELLMATRIX_PYTHON=OFF -DCELLMATRIX_MPI=OFF $(CMAKE_FLAGS) > build-libfuzzer.configure.log 2>&1 \
	  || (cat build-libfuzzer.configure.log; exit 1)
	@cmake --build build-libfuzzer -j $(JOBS) --target scenario_fuzzer
	LIBFUZZER_SEED=$(LIBFUZZER_SEED) scripts/libfuzzer.sh build-libfuzzer $(LIBFUZZER_SECONDS)
