# GNP-TSRL: one plain Makefile.  `make help` lists the targets.
#
# Products:
#   build/host/libgnp.a   the firmware core for the host (simulator, trainer)
#   build/test/libgnp.a   the same core with sanitizers, for the unit tests
#   build/arm/libgnp.a    the core for Cortex-M0+ (-Os -mthumb)
#   build/small/...       the unit tests against a small-limits core

# ---- settings ---------------------------------------------------------------

CC       ?= cc
CXX      ?= c++
AR       ?= ar
ARM_CC   ?= arm-none-eabi-gcc
ARM_AR   ?= arm-none-eabi-ar
ARM_SIZE ?= arm-none-eabi-size
ARM_NM   ?= arm-none-eabi-nm
NM       ?= nm
PYTHON   ?= /usr/bin/python3
B        := build
# make V=1 shows the full command lines.
V        ?= 0
ifeq ($(V),0)
Q        := @
msg       = @printf '  %-6s %s\n' $(1) $(2)
else
Q        :=
msg       = @true
endif

# Debian packages the project needs (make deps installs the missing ones).
DEPS_PKGS := libbox2d-dev libcmocka-dev libcjson-dev qemu-system-arm \
             gcc-arm-none-eabi python3-matplotlib python3-scipy python3-numpy graphviz

# The firmware core's flags (STYLE.md): C99, warnings as errors.
STRICT   := -std=c99 -pedantic -Wall -Wextra -Wconversion -Wshadow \
            -Wstrict-prototypes -Wmissing-prototypes -Werror
# Host floating point stays bit-reproducible: no fast-math, no fused multiply-add.
HOST_FP  := -ffp-contract=off -fno-fast-math
SAN      := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
DEPFLAGS  = -MMD -MP

FW_INC   := -Ifirmware/include
FW_SRCS  := firmware/src/gnp_rng.c firmware/src/gnp_fuzzy.c firmware/src/gnp_reward.c \
            firmware/src/gnp_sarsa.c firmware/src/gnp_genome.c firmware/src/gnp_agent.c

HOST_CFLAGS := $(STRICT) -O2 -g $(HOST_FP) $(FW_INC)
TEST_CFLAGS := $(STRICT) -O1 -g $(HOST_FP) $(SAN) $(FW_INC)
ARM_CFLAGS  := $(STRICT) -mcpu=cortex-m0plus -mthumb -Os -ffunction-sections \
               -fdata-sections -ffreestanding -fstack-usage $(FW_INC)
# The small-limits build shakes out edge cases of the capacities.
SMALL_DEFS  := -DGNP_MAX_NODES=6 -DGNP_SUBNODES=3 -DGNP_CONNECTIONS=1

# $$(VAR) in prerequisites: lists that later sections extend.
.SECONDEXPANSION:
.PHONY: all help deps test unit-test firmware-lib check-nomalloc sizes clean
all: firmware-lib gnp

help:
	@echo "make deps           install the Debian packages the project needs"
	@echo "make test           build and run every test (ends with 'N passed, N failed')"
	@echo "make firmware-lib   the core for the host and for Cortex-M0+, with sizes"
	@echo "make check-nomalloc fail if the core uses heap, stdio, floats or mutable globals"
	@echo "make sizes          agent RAM (sizeof) and the Cortex-M0+ library size"
	@echo "make clean          remove build/"

# ---- deps -------------------------------------------------------------------

# Quick when everything is present: one dpkg-query.  As root, installs what
# is missing (running apt-get update once if the package lists are empty);
# otherwise prints the exact command and fails.
deps:
	@missing=$$(for p in $(DEPS_PKGS); do \
	    dpkg-query -W -f='$${db:Status-Status}\n' $$p 2>/dev/null | grep -qx installed || echo $$p; \
	  done); \
	if [ -z "$$missing" ]; then exit 0; fi; \
	missing=$$(echo $$missing); \
	if [ "$$(id -u)" != 0 ]; then \
	  echo "missing Debian packages: $$missing" >&2; \
	  echo "run: sudo apt-get update && sudo apt-get install -y $$missing" >&2; exit 1; \
	fi; \
	echo "deps: installing $$missing" >&2; \
	export DEBIAN_FRONTEND=noninteractive; \
	apt-get install -y -q --no-install-recommends $$missing >/dev/null 2>&1 || \
	  { apt-get update -q >/dev/null && apt-get install -y -q --no-install-recommends $$missing; }

# ---- the firmware core --------------------------------------------------------

FW_HOST_OBJS  := $(FW_SRCS:%.c=$(B)/host/%.o)
FW_TEST_OBJS  := $(FW_SRCS:%.c=$(B)/test/%.o)
FW_SMALL_OBJS := $(FW_SRCS:%.c=$(B)/small/%.o)
FW_ARM_OBJS   := $(FW_SRCS:%.c=$(B)/arm/%.o)

$(B)/host/%.o: %.c
	@mkdir -p $(@D)
	$(call msg,CC-host,$<)
	$(Q)$(CC) $(HOST_CFLAGS) $(DEPFLAGS) -c $< -o $@

$(B)/test/%.o: %.c
	@mkdir -p $(@D)
	$(call msg,CC-test,$<)
	$(Q)$(CC) $(TEST_CFLAGS) $(DEPFLAGS) -c $< -o $@

$(B)/small/%.o: %.c
	@mkdir -p $(@D)
	$(call msg,CC-small,$<)
	$(Q)$(CC) $(TEST_CFLAGS) $(SMALL_DEFS) $(DEPFLAGS) -c $< -o $@

$(B)/arm/%.o: %.c
	@mkdir -p $(@D)
	$(call msg,CC-arm,$<)
	$(Q)$(ARM_CC) $(ARM_CFLAGS) $(DEPFLAGS) -c $< -o $@

$(B)/host/libgnp.a: $(FW_HOST_OBJS)
	$(Q)$(AR) rcs $@ $^
$(B)/test/libgnp.a: $(FW_TEST_OBJS)
	$(Q)$(AR) rcs $@ $^
$(B)/small/libgnp.a: $(FW_SMALL_OBJS)
	$(Q)$(AR) rcs $@ $^
$(B)/arm/libgnp.a: $(FW_ARM_OBJS)
	$(Q)$(ARM_AR) rcs $@ $^

firmware-lib: $(B)/host/libgnp.a $(B)/arm/libgnp.a
	@echo "Cortex-M0+ core library (-Os), bytes:"
	@$(ARM_SIZE) -t $(B)/arm/libgnp.a | awk 'NR==1 || /TOTALS/'

# Heap, stdio, soft-float routines and writable file-scope data are all
# forbidden in the core (tests/check_nomalloc.sh says how they are found).
check-nomalloc: $(B)/host/libgnp.a $(B)/arm/libgnp.a
	$(Q)tests/check_nomalloc.sh $(ARM_NM) $(B)/arm/libgnp.a
	$(Q)tests/check_nomalloc.sh $(NM) $(B)/host/libgnp.a
	@echo "check-nomalloc: ok (no heap, stdio, floating point or mutable globals in the core)"

# ---- tests --------------------------------------------------------------------
#
# Every area appends to these: TEST_BINS (cmocka binaries, built by `make
# test`), TEST_SCRIPTS (shell checks, run after them; they see B in their
# environment) and TEST_PREREQS (anything else the scripts need built).
# tests/run.sh counts them all into the final "N passed, N failed".

CMOCKA_LIBS := -lcmocka
CORE_TESTS  := fixed rng fuzzy reward sarsa genome agent
TEST_BINS   := $(CORE_TESTS:%=$(B)/test/tests/test_%)
# The small-limits build runs the core's tests again with other capacities.
TEST_BINS   += $(CORE_TESTS:%=$(B)/small/tests/test_%)
TEST_SCRIPTS := tests/test_check_nomalloc.sh
TEST_PREREQS := $(B)/arm/libgnp.a

$(B)/test/tests/test_%: $(B)/test/tests/test_%.o $(B)/test/tests/gnp_test_util.o $(B)/test/libgnp.a
	$(call msg,LINK,$@)
	$(Q)$(CC) $(SAN) $^ $(CMOCKA_LIBS) -lm -o $@
$(B)/small/tests/test_%: $(B)/small/tests/test_%.o $(B)/small/tests/gnp_test_util.o $(B)/small/libgnp.a
	$(call msg,LINK,$@)
	$(Q)$(CC) $(SAN) $^ $(CMOCKA_LIBS) -lm -o $@

# Test files are not held to the core's strict prototype rules (cmocka's
# test functions are static; its headers need stdarg/setjmp first).
$(B)/test/tests/%.o: TEST_CFLAGS += -Itests -Ihost_sim -Wno-missing-prototypes
$(B)/small/tests/%.o: TEST_CFLAGS += -Itests -Wno-missing-prototypes

unit-test: $(TEST_BINS) $(TEST_PREREQS)

test: deps
	@$(MAKE) --no-print-directory unit-test check-nomalloc sizes
	@B=$(B) tests/run.sh $(TEST_BINS) $(TEST_SCRIPTS)

# ---- host_sim: shared rules -----------------------------------------------------
#
# Host code (simulator, trainer, CLI) is C11 plus one C++ bridge to Box2D.
# It is built twice like the core: $(B)/host (optimised, for the programs)
# and $(B)/test (sanitizers, for the tests).  Each area below appends its
# sources to HOST_SRCS (C) or HOST_CXX_SRCS (C++) and its libraries to
# HOST_LIBS; the gnp program links them all with the core.

HOST_WARN   := -Wall -Wextra -Wshadow -Wstrict-prototypes -Wmissing-prototypes -Werror
HOST_SIM_CFLAGS := -std=c11 -D_POSIX_C_SOURCE=200809L $(HOST_WARN) -pthread $(FW_INC) -Ihost_sim
CXXFLAGS_HOST   := -std=c++17 -Wall -Wextra -Wshadow -Werror $(HOST_FP) -Ihost_sim $(FW_INC)
$(B)/host/host_sim/%.o: HOST_CFLAGS := $(HOST_SIM_CFLAGS) -O2 -g $(HOST_FP)
$(B)/test/host_sim/%.o: TEST_CFLAGS := $(HOST_SIM_CFLAGS) -O1 -g $(HOST_FP) $(SAN)

$(B)/host/%.o: %.cpp
	@mkdir -p $(@D)
	$(call msg,CXX,$<)
	$(Q)$(CXX) $(CXXFLAGS_HOST) -O2 -g $(DEPFLAGS) -c $< -o $@
$(B)/test/%.o: %.cpp
	@mkdir -p $(@D)
	$(call msg,CXX-test,$<)
	$(Q)$(CXX) $(CXXFLAGS_HOST) -O1 -g $(SAN) $(DEPFLAGS) -c $< -o $@

HOST_SRCS     :=
HOST_CXX_SRCS :=
HOST_LIBS     := -lm -pthread

# ---- host_sim: simulator (host_sim/sim) -----------------------------------------

# ---- host_sim: genome files and export (host_sim/io) --------------------------
#
# Genome files are JSON read with cJSON (libcjson-dev); export writes the
# C header the firmware compiles in (docs/genome-format.md).
# `make genomes/NAME.h` exports genomes/NAME.json with the gnp program.

IO_SRCS   := host_sim/io/io_file.c host_sim/io/io_genome.c host_sim/io/io_export.c
HOST_SRCS += $(IO_SRCS) host_sim/cli/cmd_export.c host_sim/cli/cmd_validate.c
HOST_LIBS += -lcjson
IO_TEST_OBJS := $(IO_SRCS:%.c=$(B)/test/%.o)

IO_TESTS  := io_genome io_export
TEST_BINS += $(IO_TESTS:%=$(B)/test/tests/test_%)
# unit-test's own prerequisite list is expanded before this section, so
# this section names what it needs built.
unit-test: $(IO_TESTS:%=$(B)/test/tests/test_%)
$(IO_TESTS:%=$(B)/test/tests/test_%): $(B)/test/tests/test_%: $(B)/test/tests/test_%.o \
    $(B)/test/tests/gnp_test_util.o $(IO_TEST_OBJS) $(B)/test/libgnp.a
	$(call msg,LINK,$@)
	$(Q)$(CC) $(SAN) $^ $(CMOCKA_LIBS) -lcjson -lm -o $@

# The exported-header check (tests/test_io_export_header.sh) compiles a
# header with the core's own flags, so the flags are written where it finds
# them; io_export_run_json is the same run done from the JSON file.
TEST_SCRIPTS += tests/test_io_export_header.sh
# ($(B)/gnp, not $(GNP): that name is defined further down.)
IO_TEST_PREREQS := $(B)/gnp $(B)/host/libgnp.a $(B)/io-test/flags.sh $(B)/io-test/io_export_run_json
TEST_PREREQS += $(IO_TEST_PREREQS)
unit-test: $(IO_TEST_PREREQS)
$(B)/io-test/flags.sh: Makefile
	@mkdir -p $(@D)
	$(Q)printf "CC='%s'\nSTRICT='%s'\nFW_INC='%s'\nARM_CC='%s'\nARM_CFLAGS='%s'\n" \
	    '$(CC)' '$(STRICT)' '$(FW_INC)' '$(ARM_CC)' '$(ARM_CFLAGS)' > $@
$(B)/io-test/io_export_run_json: tests/io_export_run.c $(IO_SRCS:%.c=$(B)/host/%.o) $(B)/host/libgnp.a
	@mkdir -p $(@D)
	$(call msg,LINK,$@)
	$(Q)$(CC) $(HOST_SIM_CFLAGS) -O2 $(HOST_FP) -DIO_RUN_FROM_JSON $^ -lcjson -lm -o $@

genomes/%.h: genomes/%.json $(B)/gnp
	$(Q)$(B)/gnp export $< -o $@

# libFuzzer on the genome reader, seeded with the test files (not part of
# make test): make B=... fuzz-io-genome FUZZ_SECONDS=60
FUZZ_SECONDS ?= 60
$(B)/fuzz/fuzz_io_genome: tests/fuzz_io_genome.c $(IO_SRCS) $(FW_SRCS)
	@mkdir -p $(@D)
	$(Q)clang -std=c11 -D_POSIX_C_SOURCE=200809L -O1 -g -fsanitize=fuzzer,address,undefined \
	    $(FW_INC) -Ihost_sim $^ -lcjson -lm -o $@
fuzz-io-genome: $(B)/fuzz/fuzz_io_genome
	@mkdir -p $(B)/fuzz/corpus
	@cp tests/data/genomes/*.json $(B)/fuzz/corpus/
	$(B)/fuzz/fuzz_io_genome -max_total_time=$(FUZZ_SECONDS) -max_len=65536 $(B)/fuzz/corpus
.PHONY: fuzz-io-genome

# ---- host_sim: trainer (host_sim/ga) ----------------------------------------------

# ---- the gnp program (host_sim/cli) -----------------------------------------------

HOST_SRCS += host_sim/cli/gnp_main.c
GNP := $(B)/gnp

HOST_OBJS = $(HOST_SRCS:%.c=$(B)/host/%.o) $(HOST_CXX_SRCS:%.cpp=$(B)/host/%.o)
$(GNP): $$(HOST_OBJS) $(B)/host/libgnp.a
	$(call msg,LINK,$@)
	$(Q)$(CXX) $^ $(HOST_LIBS) -o $@

gnp: $(GNP)
.PHONY: gnp

# ---- firmware images and emulation (firmware/port) --------------------------------

# ---- reports ------------------------------------------------------------------

$(B)/host/tools/gnp_sizes: tests/gnp_sizes.c $(B)/host/libgnp.a
	@mkdir -p $(@D)
	$(Q)$(CC) $(HOST_CFLAGS) $^ -o $@

sizes: $(B)/host/tools/gnp_sizes $(B)/arm/libgnp.a
	@$(B)/host/tools/gnp_sizes
	@$(ARM_SIZE) -t $(B)/arm/libgnp.a | awk '/TOTALS/ {printf "Cortex-M0+ core: text %d, data %d, bss %d bytes\n", $$1, $$2, $$3}'

clean:
	rm -rf $(B)

-include $(shell find $(B) -name '*.d' 2>/dev/null)
