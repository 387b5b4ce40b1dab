# Fuzzing (issue 16 item 10): libFuzzer targets, one per decoder, in tools/fuzz/<target>.cc
# (the .cc suffix keeps them out of the module and tool builds). They link against the
# fuzz library: the whole of libkeel built by clang with coverage feedback, ASan and UBSan
# with float-cast-overflow (SAN=fuzz, in build/fuzz; Debian's clang and libclang-rt-14-dev).
#   make fuzz [FUZZ_SECONDS=60] [FUZZ_TARGETS="dis can_console"] [FUZZ_JOBS=N] [FUZZ_NICE=10]
#       each target FUZZ_SECONDS seconds of wall time (nice -n FUZZ_NICE), FUZZ_JOBS targets
#       at once (default: the number of cores), on its seed corpus
#       tests/fuzz/corpus/<target>/, growing a work corpus in build/fuzz/corpus/<target>/;
#       a crash leaves its input in build/fuzz/artifacts/ and fails the run.
#       tools/fuzz/run.sh prints runs, execs/s, CPU seconds, coverage and features per target.
#   make fuzz-build     the targets only (build/fuzz/bin/fuzz/<target>)
#   make fuzz-dis       the DIS target alone (as before)
# `make test` builds them and tests/fuzz/fuzz_smoke_test.sh replays every seed and
# regression input and fuzzes each target briefly. A crash found becomes a file in
# tests/fuzz/corpus/<target>/ (replayed by the smoke test) or a unit test, with its fix.
FUZZ_SECONDS ?= 60
FUZZ_ALL_TARGETS := $(sort $(patsubst tools/fuzz/%.cc,%,$(wildcard tools/fuzz/*.cc)))
FUZZ_TARGETS ?= $(FUZZ_ALL_TARGETS)
FUZZ_BIN := build/fuzz/bin/fuzz
export KEEL_FUZZ_BIN := $(CURDIR)/$(FUZZ_BIN)

.PHONY: fuzz fuzz-build fuzz-dis
ifeq ($(SAN),fuzz)
fuzz-build: $(FUZZ_ALL_TARGETS:%=$(BIN)/fuzz/%)
$(BIN)/fuzz/%: tools/fuzz/%.cc $(wildcard tools/fuzz/*.hpp) $(BUILD)/lib/libkeel.a | $(GEN_HDRS)
	@mkdir -p $(@D)
	$(call Q,LD )$(CXX) $(CPPFLAGS) $(CXXFLAGS) -fsanitize=fuzzer $(FORCE_ALLOC) $< $(BUILD)/lib/libkeel.a \
	  $(ALL_LDLIBS) -o $@
else
fuzz-build:
	@$(MAKE) --no-print-directory SAN=fuzz fuzz-build
endif

fuzz: fuzz-build
	@tools/fuzz/run.sh $(FUZZ_BIN) $(FUZZ_SECONDS) $(FUZZ_TARGETS)

fuzz-dis:
	@$(MAKE) --no-print-directory fuzz FUZZ_TARGETS=dis
