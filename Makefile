# Thin wrapper over CMake/CTest; every target does its own set-up on a fresh Debian 12 machine.
BUILD   ?= build
# Engine runs (and build jobs) at a time: JOBS=N, or `make -jN`, else 2.
JOBS    ?=
jobs     = $(or $(JOBS),$(patsubst -j%,%,$(filter -j%,$(MAKEFLAGS))),2)
PROFILE ?= quick
LAUNCHER ?= local
# Seed of each point's first run: FIRST_SEED=11 gives another realisation of every figure.
FIRST_SEED ?= 1
# The figures: the [figN] tables of paper_params/figures.toml (CMake and the tests read the same list).
FIGURES := $(shell sed -n 's/^\[\(fig[0-9]*\)\]$$/\1/p' paper_params/figures.toml)

.PHONY: all help deps build test bench clean format format-check figures discrepancies fig1-movie speed-accuracy nightly reference $(FIGURES)

all: build

help:
	@echo "granseg: make TARGET [PROFILE=quick|nightly|paper] [JOBS=2] [LAUNCHER=local|slurm] [FIRST_SEED=1] [BUILD=build]"
	@echo "  build          install missing Debian packages, configure and build into $(BUILD)/"
	@echo "  test           build, then every CTest test (README's second command; .ci/run)"
	@echo "  fig1 ... fig15 one figure at PROFILE (default quick): simulate what runs/cache lacks, tables, plot"
	@echo "  figures        all fifteen; discrepancies: the sensitivity studies (paper_params/studies.toml)"
	@echo "  nightly        every figure at the nightly profile, outcomes and drift (scripts/nightly.sh)"
	@echo "  reference      accept the paper profile's measures as figures/reference/"
	@echo "  fig1-movie     Fig. 1's run as figures/out/fig1.mp4"
	@echo "  speed-accuracy the speed-against-accuracy chart; bench: the benchmarks"
	@echo "  format, format-check, clean, deps"
	@echo "Profiles: $$(ls paper_params/profiles | sed 's/\.toml$$//' | tr '\n' ' ')(docs/profiles.md)"
	@echo "Cost first: build/bin/granseg-figure plan fig5 --profile paper --jobs 2"

# A target that does not exist names the ones that do.
.DEFAULT:
	@echo "make: no target '$@' (figures: $(FIGURES); 'make help' lists the others)" >&2; exit 2

deps:
	@bash scripts/install-deps.sh

$(BUILD)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release

build: deps $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(jobs)

# The tests also want munge and slurm-wlm: the Slurm test runs a one-node cluster of its own.
test: build
	@bash scripts/install-deps.sh --test
	ctest --test-dir $(BUILD) --output-on-failure -j $(jobs)

# make fig5 [PROFILE=quick|paper] [JOBS=2] [FIRST_SEED=1]: simulate what the run cache lacks,
# then data and plot.
# make discrepancies [PROFILE=paper]: the sensitivity studies of paper_params/studies.toml, the
# readings tried for the figures that do not reproduce (docs/discrepancies.md).
$(FIGURES) figures discrepancies: build
	PROFILE=$(PROFILE) JOBS=$(jobs) LAUNCHER=$(LAUNCHER) FIRST_SEED=$(FIRST_SEED) cmake --build $(BUILD) --target $@

# make fig1-movie [PROFILE=paper]: Fig. 1's coarsening run as figures/out/fig1.mp4, drawn as its panels.
fig1-movie: build
	@bash scripts/install-deps.sh --movie
	$(BUILD)/bin/granseg-figure movie fig1 --profile $(PROFILE) --first-seed $(FIRST_SEED) --launcher $(LAUNCHER) -o figures/out/fig1.mp4

# make nightly: every figure at the nightly profile (paper scale, paper_params/profiles/nightly.toml),
# every outcome judged and every figure's measures compared with figures/reference/, in
# figures/out/REPORT.md and figures/out/index.html (scripts/nightly.sh); exits non-zero when an
# outcome differs or a figure drifts (the report is written first, so it shows which).
nightly: build
	BUILD=$(BUILD) JOBS=$(jobs) LAUNCHER=$(LAUNCHER) bash scripts/nightly.sh

# make reference: accept the paper profile's tables as figures/reference/ (after a model change):
# every figure at first seed 1 and, for the realisations' scatter, the figures of one run per
# point at first seed 2 (figures/reference/README.md).
reference: build
	$(BUILD)/bin/granseg-figure reference all --profile paper --make --jobs $(jobs) --launcher $(LAUNCHER) --to figures/reference

# make speed-accuracy [JOBS=2]: figures/out/speed_accuracy.{dat,png,pdf} (bench/speed_accuracy.sh).
speed-accuracy: build
	bash bench/speed_accuracy.sh $(BUILD) figures/out --jobs $(jobs)

# make format: apply .clang-format to the C++ sources; make format-check: fail where they differ.
format:
	git ls-files '*.cpp' '*.hpp' | xargs clang-format --style=file:.clang-format -i

format-check:
	git ls-files '*.cpp' '*.hpp' | xargs clang-format --style=file:.clang-format --dry-run --Werror

bench: build
	bash bench/run_all.sh $(BUILD)

clean:
	rm -rf $(BUILD)
