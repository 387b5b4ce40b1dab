# Keel build. GNU make, out of tree into $(BUILD), binaries in $(BUILD)/bin.
#   make            build everything
#   make run        run Keel on its embedded demo: a three-person crew (installs deps first)
#   make test       build and run every test; last line "N passed, N failed"
#   make SAN=1 test the same under ASan + UBSan (in build/san)
#   make SAN=thread test-unit   the unit suites under ThreadSanitizer (in build/tsan)
#   make SAN=clang test-unit    the unit suites built by clang under ASan + UBSan with
#                   float-cast-overflow (in build/clang-san)
#   make test-under-load  make test three times with two CPU hogs running (tools/test/under_load.sh)
#   make fuzz       every libFuzzer target FUZZ_SECONDS (default 60) each (mk/fuzz.mk)
#   make bench      benchmarks (ratios against a baseline measured in the same run)
#   make deps       install missing Debian packages
# Modules are discovered: every .cpp/.c under a module folder goes into libkeel.a,
# every tools/<name>/ with a main.cpp becomes $(BIN)/<name>, every tests/<module>/
# with *_test.cpp becomes $(BIN)/tests/<module>_tests. Fragments in mk/*.mk add
# generated code and extra rules.

SHELL := /bin/bash
.DEFAULT_GOAL := all
.SUFFIXES:
.DELETE_ON_ERROR:

SAN ?= 0
# V=1 shows full command lines.
ifeq ($(V),1)
Q :=
else
Q = @echo "  $(1) $@";
endif
ifeq ($(SAN),1)
BUILD ?= build/san
else ifeq ($(SAN),thread)
BUILD ?= build/tsan
else ifeq ($(SAN),clang)
BUILD ?= build/clang-san
else ifeq ($(SAN),fuzz)
BUILD ?= build/fuzz
else
BUILD ?= build
endif
BIN := $(BUILD)/bin
OBJ := $(BUILD)/obj
GEN := $(BUILD)/gen

MODULES := io kernel hal dynamics net panels_can config app

CXX ?= g++
CC ?= gcc
ifneq ($(filter clang fuzz,$(SAN)),)
# Clang from Debian (clang, libclang-rt-14-dev), through ccache when the caller uses it.
override CXX := $(if $(findstring ccache,$(CXX)),ccache )clang++
override CC := $(if $(findstring ccache,$(CC)),ccache )clang
endif
WARN := -Wall -Wextra -Werror -pedantic -Wconversion -Wsign-conversion -Wdouble-promotion \
        -Wshadow -Wundef -Wcast-align
OPT ?= -O2
# CppUTest: no new/malloc macros in test code (they break the standard headers).
CPPFLAGS += -I. -I$(GEN) -isystem /usr/include/eigen3 -MMD -MP -DCPPUTEST_MEM_LEAK_DETECTION_DISABLED
CXXFLAGS += -std=c++20 $(OPT) -g $(WARN) -fno-fast-math
CFLAGS += -std=gnu11 $(OPT) -g -Wall -Wextra -Werror
LDFLAGS +=
LDLIBS += -lssl -lcrypto -lpthread
ifeq ($(SAN),1)
SANFLAGS := -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
# GCC 12's -Wmaybe-uninitialized gives false positives on sanitizer-instrumented code
# (std::regex, std::function internals); the normal build keeps it as an error.
CXXFLAGS += $(SANFLAGS) -DKEEL_SAN=1 -Wno-maybe-uninitialized
CFLAGS += $(SANFLAGS)
LDFLAGS += $(SANFLAGS)
else ifeq ($(SAN),thread)
# ThreadSanitizer (in build/tsan): the I/O threads, rings and mailboxes. The allocation
# counter uses the sanitizer runtime's malloc hooks, as under ASan.
SANFLAGS := -fsanitize=thread -fno-omit-frame-pointer
CXXFLAGS += $(SANFLAGS) -DKEEL_SAN=1 -Wno-maybe-uninitialized -Wno-tsan
CFLAGS += $(SANFLAGS)
LDFLAGS += $(SANFLAGS)
export TSAN_OPTIONS ?= suppressions=$(CURDIR)/tools/test/tsan.supp halt_on_error=0 exitcode=66
else ifeq ($(SAN),clang)
# Clang's ASan + UBSan (in build/clang-san), with the checks GCC lacks: float-cast-overflow
# (a double outside an integer's range converted to it: undefined behaviour, e.g. an absurd
# angle wrapped through an integer). Every report aborts the test (no recovery).
SANFLAGS := -fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all \
  -fno-omit-frame-pointer
CXXFLAGS += $(SANFLAGS) -DKEEL_SAN=1
CFLAGS += $(SANFLAGS)
LDFLAGS += $(SANFLAGS)
export UBSAN_OPTIONS ?= print_stacktrace=1 halt_on_error=1
else ifeq ($(SAN),fuzz)
# The libFuzzer library (in build/fuzz): the same clang checks, plus coverage feedback for
# libFuzzer (fuzzer-no-link); mk/fuzz.mk links the targets in tools/fuzz/ against it.
SANFLAGS := -fsanitize=fuzzer-no-link,address,undefined,float-cast-overflow -fno-sanitize-recover=all \
  -fno-omit-frame-pointer
OPT := -O1
CXXFLAGS += $(SANFLAGS) -DKEEL_SAN=1
CFLAGS += $(SANFLAGS)
LDFLAGS += $(SANFLAGS)
endif

# Extra objects (generated code) and libraries that fragments add.
GEN_SRCS :=
GEN_HDRS :=
EXTRA_LDLIBS :=
-include mk/*.mk

find_srcs = $(shell find $(1) -type f \( -name '*.cpp' -o -name '*.c' \) 2>/dev/null | sort)
LIB_SRCS := $(foreach m,$(MODULES),$(call find_srcs,$(m)))
LIB_OBJS := $(patsubst %,$(OBJ)/%.o,$(LIB_SRCS)) $(patsubst %,%.o,$(GEN_SRCS))
LIB := $(BUILD)/lib/libkeel.a

TOOLS := $(sort $(patsubst tools/%/main.cpp,%,$(wildcard tools/*/main.cpp)))
TOOL_BINS := $(addprefix $(BIN)/,$(TOOLS))

TEST_MODULES := $(sort $(patsubst tests/%/,%,$(dir $(wildcard tests/*/*_test.cpp))))
TEST_BINS := $(patsubst %,$(BIN)/tests/%_tests,$(TEST_MODULES))
TEST_SUPPORT_OBJS := $(patsubst %,$(OBJ)/%.o,$(call find_srcs,tests/support))

ALL_LDLIBS = $(EXTRA_LDLIBS) $(LDLIBS)

.PHONY: all deps run test test-unit test-under-load bench soak clean format lint
all: $(TOOL_BINS) $(TEST_BINS)

deps:
	@tools/deps/install.sh

# Generated headers must exist before anything that includes them compiles.
$(OBJ)/%.cpp.o: %.cpp | $(GEN_HDRS)
	@mkdir -p $(@D)
	$(call Q,CXX)$(CXX) $(CPPFLAGS) $(CXXFLAGS) -c $< -o $@
$(OBJ)/%.c.o: %.c | $(GEN_HDRS)
	@mkdir -p $(@D)
	$(call Q,CC )$(CC) $(CPPFLAGS) $(CFLAGS) -c $< -o $@

$(LIB): $(LIB_OBJS)
	@mkdir -p $(@D)
	@rm -f $@
	$(call Q,AR )ar rcs $@ $^

# Every binary links the whole library with the allocation counter forced in,
# so the malloc interposer is present in every build.
FORCE_ALLOC := -Wl,--undefined=keel_alloc_counter_anchor

define tool_rule
$(BIN)/$(1): $$(patsubst %,$$(OBJ)/%.o,$$(call find_srcs,tools/$(1))) $$(LIB)
	@mkdir -p $$(@D)
	$$(call Q,LD )$$(CXX) $$(LDFLAGS) $(FORCE_ALLOC) $$(filter %.o,$$^) $$(LIB) $$(LDLIBS_$(subst -,_,$(1))) $$(ALL_LDLIBS) -o $$@
endef
$(foreach t,$(TOOLS),$(eval $(call tool_rule,$(t))))

define test_rule
$(BIN)/tests/$(1)_tests: $$(patsubst %,$$(OBJ)/%.o,$$(call find_srcs,tests/$(1))) $$(TEST_SUPPORT_OBJS) $$(LIB)
	@mkdir -p $$(@D)
	$$(call Q,LD )$$(CXX) $$(LDFLAGS) $(FORCE_ALLOC) $$(filter %.o,$$^) $$(LIB) -lCppUTest -lCppUTestExt $$(ALL_LDLIBS) -o $$@
endef
$(foreach m,$(TEST_MODULES),$(eval $(call test_rule,$(m))))

export CYCLONEDDS_URI := file://$(CURDIR)/config/cyclonedds-loopback.xml
export KEEL_BIN := $(CURDIR)/$(BIN)
export KEEL_BUILD := $(CURDIR)/$(BUILD)

# The embedded demo: a scripted three-person crew on the console CAN bus (keel run --demo).
run: deps
	@$(MAKE) --no-print-directory $(BIN)/keel $(BIN)/keel-console $(BIN)/keel-listen
	$(BIN)/keel run --demo

test: deps
	@$(MAKE) --no-print-directory all
	@$(MAKE) --no-print-directory fuzz-build
	@tools/test/run_all.sh $(BIN)

# Unit suites only (no VM, no external tools): fast inner loop.
test-unit: all
	@KEEL_TEST_UNIT_ONLY=1 tools/test/run_all.sh $(BIN)

# The suite with CPU hogs running (KEEL_LOAD_HOGS=2, KEEL_LOAD_REPEAT=3): nothing may
# depend on the machine being idle.
test-under-load: deps
	@$(MAKE) --no-print-directory all
	@tools/test/under_load.sh $(BIN)

bench: deps
	@$(MAKE) --no-print-directory all
	@tools/bench/run_all.sh $(BIN)

# The issue-16 soak: SOAK_HOURS simulated hours (default 24) at 50 Hz with seeded random crew
# orders and 1,000 remote entities; no allocation, nothing non-finite, replay identical.
# make test runs the same script for half an hour.
SOAK_HOURS ?= 24
soak: deps
	@$(MAKE) --no-print-directory $(BIN)/keel
	@SOAK_HOURS=$(SOAK_HOURS) KEEL_BIN=$(CURDIR)/$(BIN) KEEL_ROOT=$(CURDIR) bash tests/app/soak_test.sh

format:
	@clang-format -i $$(git ls-files '*.cpp' '*.hpp' '*.h' '*.c')

lint:
	@tools/lint.sh

clean:
	rm -rf build

-include $(shell find $(OBJ) -name '*.d' 2>/dev/null)
