# GNP-TSRL: one plain Makefile.  `make help` lists the targets.
#
# Products:
#   build/gnp             the gnp program (simulator, trainer, export, traces)
#   build/host/libgnp.a   the firmware core for the host (simulator, trainer)
#   build/test/libgnp.a   the same core with sanitizers, for the unit tests
#   build/small/...       the unit tests against a small-limits core
#   build/arm/libgnp.a    the core for Cortex-M0+ (-Os -mthumb)
#   build/fw/...          firmware images: the robot's and QEMU's (docs/firmware.md)
#
# The file reads top-down: the settings a user may override, then every
# other name (packages, flags, sources, products, test lists), then the
# rules, one section per area.  Make expands a rule's prerequisites when it
# reads the rule, so a name used there before its definition is silently
# empty and the target loses its dependency: every name is defined above
# the first rule.  Nothing is decided by probing the machine when make reads
# this file: a missing tool is a failure of the target that needs it, with
# a message, never a test left out (docs/build.md).

# ==== user settings: override on the command line (make train PRESET=case_b) ====

# Tools.
CC       ?= cc
CXX      ?= c++
AR       ?= ar
NM       ?= nm
ARM_CC   ?= arm-none-eabi-gcc
ARM_AR   ?= arm-none-eabi-ar
ARM_SIZE ?= arm-none-eabi-size
ARM_NM   ?= arm-none-eabi-nm
RV_CC    ?= riscv64-unknown-elf-gcc
RV_SIZE  ?= riscv64-unknown-elf-size
RV_NM    ?= riscv64-unknown-elf-nm
AVR_CC   ?= avr-gcc
AVR_SIZE ?= avr-size
AVR_NM   ?= avr-nm
AVR_OBJDUMP ?= avr-objdump
QEMU     ?= qemu-system-arm
QEMU_RV32 ?= qemu-system-riscv32
CLANG    ?= clang
# Open MPI's compiler wrapper: only asked for its flags (docs/cluster.md).
MPICC    ?= mpicc
MPIRUN   ?= mpirun
# Debian's own python3: Debian's matplotlib and scipy install for it, not
# for a python3 that comes earlier on PATH (pyenv).
PYTHON   ?= /usr/bin/python3

# Where everything is built (B=DIR builds elsewhere); V=1 shows the full
# command lines.
B        := build
V        ?= 0

# make train (docs/training.md): configs/$(PRESET).ini; the others override
# the preset when set; RUN is the run directory (default runs/<preset>-<date>).
PRESET      ?= default
GENERATIONS ?=
POPULATION  ?=
SEED        ?=
THREADS     ?=
RUN         ?=

# make firmware and firmware-bench (docs/firmware.md): the genome compiled in.
GENOME   ?= trained
GENOME_H ?= genomes/$(GENOME).h

# make reproduce, reproduce-quick, analysis (docs/experiments.md): the
# results directory results/$(RESULTS) and the scale (empty: the defaults of
# host_sim/reproduce.sh; GENERATIONS, POPULATION, SEED, THREADS as above).
RESULTS           ?= paper
CASES             ?=
RUNS              ?=
REPS              ?=
IMPL_STEPS        ?=
TRAIN_TRACE_STEPS ?=

# make behaviour: GENOME's behaviour metrics from every start of this arena,
# BEHAVIOUR_REPS repetitions each.
BEHAVIOUR_ARENA ?= host_sim/arenas/implementation.arena
BEHAVIOUR_REPS  ?= 3

# make study, study-quick, study-plan, study-report (docs/experiments.md,
# "The study"): configs/study_$(STUDY).ini into results/study-$(STUDY); THREADS
# as for make train.  For make reproduce too: SHARD=I/N runs one shard of
# the units (SHARD=auto: the one the MPI or Slurm launcher says), STAGE=name
# one stage only (train, eval, trace, report), POLL the seconds between
# looks at other shards (docs/cluster.md).
STUDY ?= paper
SHARD ?=
STAGE ?=
POLL  ?=

# make bench: episodes timed, and episodes run under callgrind.
BENCH_EPISODES    ?= 1000
BENCH_CG_EPISODES ?= 50
# make bench-train: the generations of the full run it resumes from.
BENCH_TRAIN_GENERATIONS ?= 200
# make bench-mpi: generations of each run, and the rank counts to time.
BENCH_MPI_GENERATIONS ?= 20
BENCH_MPI_RANKS       ?= 1 2 3
# make firmware-bench: steps of each synthetic trace.
FW_BENCH_STEPS    ?= 20000
# make fuzz: seconds of fuzzing per harness, and which harnesses (of
# genome arena config checkpoint trace core; tests/fuzz/).
FUZZ_SECONDS      ?= 60
FUZZ              ?= $(FUZZ_HARNESSES)
# make test's bounded pass: inputs each harness generates after replaying
# its seed corpus and regression files.
FUZZ_TEST_RUNS    ?= 2000
# make mutation (tests/mutate.py): MUTATIONS=id,id,... runs those entries
# of the catalogue only (empty: all of them); MUTATION_JOBS is make -j of
# each rebuild.
MUTATIONS     ?=
MUTATION_JOBS ?= 2
# make soak (tests/soak_agent.c): the agent's steps under adversarial input.
SOAK_STEPS    ?= 10000000
# make docs-figures: 0 keeps the trainer's figures (make bench-train, about
# 6 minutes) as docs/bench-figures.txt has them instead of measuring them.
DOCS_FIGURES_TRAIN ?= 1

# make install, uninstall (docs/install.md): gnp into $(DESTDIR)$(PREFIX)/bin,
# its manual page, and its data into $(DESTDIR)$(PREFIX)/share/gnp-tsrl.
# DESTDIR stages a package; the installed gnp finds its data beside its
# bin/, so it works wherever the tree ends up.
PREFIX  ?= /usr/local
DESTDIR ?=

# make check-targets: make -j of each target it runs.
CHECK_JOBS     ?= 2
# make check-fresh-machine: the cached pristine root (make clean removes it
# with build/; put it elsewhere to keep it), the Debian release and mirrors.
FRESH_ROOT     ?= $(B)/fresh-root
FRESH_SUITE    ?= bookworm
FRESH_MIRROR   ?= http://deb.debian.org/debian
FRESH_SECURITY ?= http://deb.debian.org/debian-security

# ==== END OF USER SETTINGS ====

ifeq ($(V),0)
Q        := @
msg       = @printf '  %-6s %s\n' $(1) $(2)
else
Q        :=
msg       = @true
endif

# $(call median3_bytes,NM,OBJECTS,WHAT), a recipe line: the code bytes of
# the on-board median-of-3 filter (gnp_median3_*), which an image links
# only when it uses it (make sizes, make firmware-bench).
median3_bytes = s=0; for h in $$($(1) -S $(2) | awk '$$4 ~ /^gnp_median3_/ {print $$2}'); do \
	          s=$$((s + 0x$$h)); done; echo "$(3) core: of which the median-of-3 filter (gnp_median3_*) $$s bytes"

# A comma, for a make function's argument.
comma := ,

# ---- Debian packages ------------------------------------------------------------
#
# make deps installs DEPS_PKGS: everything make test and make train need,
# and every target shares (groff-base: the test that renders gnp.1;
# valgrind: make test checks the docs' callgrind figures; clang and its
# fuzzer runtime: make test runs a bounded pass of every fuzz harness).  A
# package that one target alone needs is installed by that target, with the
# same check: debootstrap (check-fresh-machine), Slurm, munge and iproute2
# (test-cluster).
# libnewlib-arm-none-eabi is only a Recommends of gcc-arm-none-eabi, which
# --no-install-recommends drops: the core needs no libc, but
# tests/test_check_nomalloc.sh compiles an object that includes <stdio.h>.
# gcc-avr, avr-libc (its start-up and register headers; no libc is linked)
# and libsimavr-dev (simavr as a library, which the AVR runner links): the
# AVR replay image and its emulator; simavr's own command line is not used.

DEPS_PKGS  := libbox2d-dev libcmocka-dev libcjson-dev libinih-dev qemu-system-arm qemu-system-misc \
              gcc-arm-none-eabi libnewlib-arm-none-eabi gcc-riscv64-unknown-elf \
              gcc-avr avr-libc libsimavr-dev \
              python3-matplotlib python3-scipy python3-numpy graphviz fonts-dejavu-core groff-base \
              clang libclang-rt-dev openmpi-bin libopenmpi-dev valgrind
BENCH_MPI_PKGS := time
FRESH_PKGS := debootstrap
CLUSTER_PKGS := iproute2 slurm-wlm munge

# $(call need_pkgs,WHO,PACKAGES), a recipe line: quick when everything is
# present (one dpkg-query per package).  As root it installs what is missing
# (running apt-get update when that fails, as on a machine whose package
# lists are empty); otherwise it prints the exact command and fails.
need_pkgs = missing=$$(for p in $(2); do \
	      dpkg-query -W -f='$${db:Status-Status}\n' $$p 2>/dev/null | grep -qx installed || echo $$p; \
	    done); \
	    if [ -n "$$missing" ]; then \
	      missing=$$(echo $$missing); \
	      if [ "$$(id -u)" != 0 ]; then \
	        echo "$(1): missing Debian packages: $$missing" >&2; \
	        echo "run: sudo apt-get update && sudo apt-get install -y $$missing" >&2; exit 1; \
	      fi; \
	      echo "$(1): installing $$missing" >&2; \
	      export DEBIAN_FRONTEND=noninteractive; \
	      apt-get install -y -q --no-install-recommends $$missing >/dev/null 2>&1 || \
	        { apt-get update -q >/dev/null && apt-get install -y -q --no-install-recommends $$missing; } || \
	        exit 1; \
	    fi

# ---- flags ------------------------------------------------------------------------

# The firmware core's flags (STYLE.md): C99, warnings as errors.
STRICT   := -std=c99 -pedantic -Wall -Wextra -Wconversion -Wshadow \
            -Wstrict-prototypes -Wmissing-prototypes -Werror
# Host floating point stays bit-reproducible: no fast-math, no fused multiply-add.
HOST_FP  := -ffp-contract=off -fno-fast-math
SAN      := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
DEPFLAGS  = -MMD -MP
FW_INC   := -Ifirmware/include

HOST_CFLAGS := $(STRICT) -O2 -g $(HOST_FP) $(FW_INC)
# The tests' and the small-limits builds check the core's programming
# errors (gnp_assert.h); no other build does.
TEST_CFLAGS := $(STRICT) -O1 -g $(HOST_FP) $(SAN) $(FW_INC) -DGNP_ENABLE_ASSERT=1
ARM_CFLAGS  := $(STRICT) -mcpu=cortex-m0plus -mthumb -Os -ffunction-sections \
               -fdata-sections -ffreestanding -fstack-usage $(FW_INC)
# The small-limits build shakes out edge cases of the capacities.
SMALL_DEFS  := -DGNP_MAX_NODES=6 -DGNP_SUBNODES=3 -DGNP_CONNECTIONS=1
CMOCKA_LIBS := -lcmocka

# Host code (simulator, trainer, CLI) is C11 plus one C++ bridge to Box2D.
HOST_WARN       := -Wall -Wextra -Wshadow -Wstrict-prototypes -Wmissing-prototypes -Werror
HOST_SIM_CFLAGS := -std=c11 -D_POSIX_C_SOURCE=200809L $(HOST_WARN) -pthread $(FW_INC) -Ihost_sim
CXXFLAGS_HOST   := -std=c++17 -Wall -Wextra -Wshadow -Werror $(HOST_FP) -Ihost_sim $(FW_INC)
# The determinism test at -O0 and -O2 (the -O0 build with SIM_NO_SIMD: the
# simulator's portable code instead of its SSE2 paths, which must give the
# same golden hash); the arena files the simulator's tests load, and the bad
# ones the parser must reject.
SIM_TEST_DEFS := -DSIM_ARENA_DIR='"host_sim/arenas"' -DSIM_BAD_ARENA_DIR='"tests/data/arenas"'
SIM_DET_FLAGS := -std=c11 -D_POSIX_C_SOURCE=200809L $(HOST_WARN) -Wno-missing-prototypes -pthread \
                 $(HOST_FP) -g $(FW_INC) -Ihost_sim -Itests $(SIM_TEST_DEFS)

# ---- sources ------------------------------------------------------------------------

# The core: what runs on every target, the boot check and control step
# (gnp_control.c) included.
FW_SRCS  := firmware/src/gnp_rng.c firmware/src/gnp_fuzzy.c firmware/src/gnp_reward.c \
            firmware/src/gnp_genome.c firmware/src/gnp_agent.c firmware/src/gnp_control.c
# Board code only: start-up, linker scripts, semihosting, the ports, the images' mains.
PORT     := firmware/port
# The trace and result formats and the replay, shared by the emulator
# images and the host (gnp record / replay); the host builds them with -I$(TRACE).
TRACE    := firmware/trace
TRACE_SRCS := $(TRACE)/gnp_trace.c $(TRACE)/gnp_replay.c
# The firmware report (sizes, worst-case stack, budgets).
FW_REPORT := firmware/tools/fw_report.py

# Box2D 2.4.1 behind a C API (sim_box2d.cpp is the only C++ file), the
# Khepera robot, IR sensors, arena files, the episode runner and the thread
# pool (docs/simulator.md).  It reads arena files with host_sim/io's base
# (IO_BASE_SRCS): the layers go firmware <- io <- sim <- ga <- cli.
SIM_SRCS     := host_sim/sim/sim_rng.c host_sim/sim/sim_robot.c host_sim/sim/sim_ir.c \
                host_sim/sim/sim_arena.c host_sim/sim/sim_world.c host_sim/sim/sim_episode.c \
                host_sim/sim/sim_batch.c host_sim/sim/sim_behaviour.c
SIM_CXX_SRCS := host_sim/sim/sim_box2d.cpp
# Genome files are JSON read with cJSON; export writes the C header the
# firmware compiles in (docs/genome-format.md).
IO_BASE_SRCS := host_sim/io/io_file.c host_sim/io/io_name.c
IO_SRCS      := $(IO_BASE_SRCS) host_sim/io/io_json.c host_sim/io/io_genome.c host_sim/io/io_export.c \
                host_sim/io/io_progress.c
# The genetic algorithm (docs/training.md); settings are INI files read with libinih.
GA_SRCS      := host_sim/ga/ga_rand.c host_sim/ga/ga_config.c host_sim/ga/ga_ops.c \
                host_sim/ga/ga_population.c host_sim/ga/ga_log.c host_sim/ga/ga_checkpoint.c \
                host_sim/ga/ga_eval.c host_sim/ga/ga_train.c
# Distributed evaluation (docs/cluster.md): the wire format (plain C, unit
# tested) and the MPI transport, built with Open MPI's flags as mpicc gives
# them when the rule runs (after make deps has installed it).
DIST_SRCS    := host_sim/dist/dist_wire.c
MPI_SRCS     := host_sim/dist/dist_mpi.c
MPI_FLAGS    := $(B)/host/mpi.flags

# The gnp program: every area and the commands (host_sim/cli): one flag
# vocabulary and parser for every command, its help and manual page, the
# data directory; then one file per command.
CLI_SRCS      := host_sim/cli/gnp_main.c host_sim/cli/cli_flags.c host_sim/cli/cli_parse.c \
                 host_sim/cli/cli_help.c host_sim/cli/cli_args.c host_sim/cli/cli_learning.c \
                 host_sim/cli/cli_model.c host_sim/cli/cli_data.c \
                 host_sim/cli/cmd_train.c host_sim/cli/cmd_run.c host_sim/cli/cmd_eval.c \
                 host_sim/cli/cmd_export.c host_sim/cli/cmd_validate.c host_sim/cli/cmd_record.c \
                 host_sim/cli/cmd_replay.c host_sim/cli/cmd_bench.c
HOST_SRCS     := $(SIM_SRCS) $(IO_SRCS) $(GA_SRCS) $(DIST_SRCS) $(MPI_SRCS) $(TRACE_SRCS) host_sim/io/io_trace.c \
                 host_sim/io/io_firmware.c $(CLI_SRCS)
HOST_CXX_SRCS := $(SIM_CXX_SRCS)
HOST_LIBS     := -lm -pthread -lbox2d -lcjson -linih
# Host files that include the trace format's headers (firmware/trace).
TRACE_USERS   := host_sim/io/io_trace host_sim/io/io_firmware host_sim/cli/cmd_record host_sim/cli/cmd_replay \
                 host_sim/cli/cmd_run

# ---- products -----------------------------------------------------------------------

GNP           := $(B)/gnp
HOST_OBJS     := $(HOST_SRCS:%.c=$(B)/host/%.o) $(HOST_CXX_SRCS:%.cpp=$(B)/host/%.o)
FW_HOST_OBJS  := $(FW_SRCS:%.c=$(B)/host/%.o)
FW_TEST_OBJS  := $(FW_SRCS:%.c=$(B)/test/%.o)
FW_SMALL_OBJS := $(FW_SRCS:%.c=$(B)/small/%.o)
FW_ARM_OBJS   := $(FW_SRCS:%.c=$(B)/arm/%.o)
SIM_TEST_OBJS := $(SIM_SRCS:%.c=$(B)/test/%.o) $(SIM_CXX_SRCS:%.cpp=$(B)/test/%.o) \
                 $(IO_BASE_SRCS:%.c=$(B)/test/%.o)
# The libFuzzer harnesses (tests/fuzz/fuzz_NAME.c).
FUZZ_HARNESSES := genome arena config checkpoint trace core
FUZZ_BINS      := $(FUZZ_HARNESSES:%=$(B)/fuzz/fuzz_%)
IO_TEST_OBJS  := $(IO_SRCS:%.c=$(B)/test/%.o)
GA_TEST_OBJS  := $(GA_SRCS:%.c=$(B)/test/%.o)

# make bench and make sim-plots measure and draw the hand-written wall
# follower, a genome file committed with the project (not optional).
WALL_FOLLOWER := genomes/wall_follower.json
# The per-part instruction counts make bench compares with (committed).
BENCH_FIGURES := docs/bench-figures.txt
BENCH_TRAIN   := $(B)/bench/train
SIM_PLOTS     := $(B)/sim-plots
# make arena-plots: every shipped arena (the figure of docs/experiments.md).
ARENA_FILES   := $(addprefix host_sim/arenas/,training.arena implementation.arena open_room.arena \
                 maze.arena cluttered.arena)

# make install: the program, its manual page (written by gnp help --man), and
# the data it reads (host_sim/cli/cli_data.h) in the source tree's layout:
# the arenas, the training presets, the wall follower, the analysis scripts.
BINDIR           = $(PREFIX)/bin
MANDIR           = $(PREFIX)/share/man/man1
DATADIR          = $(PREFIX)/share/gnp-tsrl
GNP_MAN         := $(B)/gnp.1
PRESET_FILES    := $(addprefix configs/,case_a.ini case_b.ini default.ini tiny.ini)
ANALYSIS_SCRIPTS := $(addprefix analysis/,analyze.py behaviour.py fig8.py genome_dot.py gnp_stats.py \
                    plot_arenas.py plot_trajectory.py sensor_response.py study_report.py)
INSTALL_DATA    := $(ARENA_FILES) $(PRESET_FILES) $(WALL_FOLLOWER) $(ANALYSIS_SCRIPTS)

# ---- firmware images (firmware/port) --------------------------------------------------
#
# The core and genome run on six images (docs/firmware.md):
#   robot     NXP KL02 (Cortex-M0+, 32 KB flash, 4 KB RAM): control loop + port_kl02.c
#   microbit  QEMU -M microbit (Cortex-M0): trace replay over semihosting
#   mps2      QEMU -M mps2-an385 (Cortex-M3): the same replay
#   netduino  QEMU -M netduinoplus2 (STM32F405, Cortex-M4): the same replay
#   rv32      QEMU -M virt (RV32IMC, riscv64-unknown-elf-gcc): the same replay
#   avr       simavr's ATmega1284P (avr-gcc, 16-bit int), run by
#             firmware/tools/simavr_semihost.c: the same replay
#   robotemu  the robot firmware on QEMU microbit, its board port fed by a trace
# Objects shared by all images of a target go to $(B)/fw/<target>/; the main
# object, which compiles a genome in, to $(B)/fw/<target>/<tag>/, where tag
# is g-<GENOME> for genomes/<GENOME>.h and t-<name> for the tests' genomes.

EMU_DIR          := $(B)/emu
FW_TARGETS       := robot microbit mps2 netduino rv32 avr robotemu
FW_CPU_robot     := cortex-m0plus
FW_CPU_microbit  := cortex-m0
FW_CPU_mps2      := cortex-m3
FW_CPU_netduino  := cortex-m4
FW_CPU_rv32      := rv32imc
FW_CPU_avr       := atmega1284p
FW_CPU_robotemu  := cortex-m0
FW_LD_robot      := $(PORT)/robot_kl02.ld
FW_LD_microbit   := $(PORT)/emu_microbit.ld
FW_LD_mps2       := $(PORT)/emu_mps2.ld
FW_LD_netduino   := $(PORT)/emu_netduino.ld
FW_LD_rv32       := $(PORT)/emu_rv32.ld
FW_LD_robotemu   := $(PORT)/emu_microbit.ld
# Compiler, architecture flags and binutils per target: the Cortex-M ones
# with arm-none-eabi, RV32 with riscv64-unknown-elf (no small-data
# sections: gnp_sections.ld places .data and .bss only).
FW_ARM_TARGETS   := robot microbit mps2 netduino robotemu
$(foreach t,$(FW_ARM_TARGETS),$(eval FW_CC_$(t) = $$(ARM_CC))$(eval FW_ARCH_$(t) = -mcpu=$$(FW_CPU_$(t)) -mthumb) \
    $(eval FW_SIZE_$(t) = $$(ARM_SIZE))$(eval FW_NM_$(t) = $$(ARM_NM)))
FW_CC_rv32       = $(RV_CC)
FW_ARCH_rv32     := -march=rv32imc -mabi=ilp32 -mcmodel=medany -msmall-data-limit=0
FW_SIZE_rv32     = $(RV_SIZE)
FW_NM_rv32       = $(RV_NM)
# Each target's call-graph files for the stack report and its link: GCC's
# -fcallgraph-info and the project's linker scripts, except on AVR (below).
$(foreach t,robot microbit mps2 netduino rv32 robotemu,$(eval FW_CG_$(t) := -fcallgraph-info=su)\
    $(eval FW_CG_FILE_$(t) := ci)$(eval FW_LINK_$(t) = $$(FW_LDFLAGS) -T$$(FW_LD_$(t))))
# AVR: avr-gcc 5 has no -fcallgraph-info, so the stack report reads the
# image's disassembly and the -fstack-usage files; avr-libc's start-up
# (vectors, stack pointer, .data and .bss) with avr-gcc's default linker
# script, no libc (-nodefaultlibs), and the ATmega1284P's 128 KB flash and
# 16 KB RAM as the linker's regions, so that .data and .bss must fit.
FW_CC_avr        = $(AVR_CC)
FW_ARCH_avr      := -mmcu=$(FW_CPU_avr)
FW_SIZE_avr      = $(AVR_SIZE)
FW_NM_avr        = $(AVR_NM)
FW_CG_avr        :=
FW_CG_FILE_avr   := su
FW_AVR_FLASH     := 131072
FW_AVR_RAM       := 16384
FW_LINK_avr      := -nodefaultlibs -Wl,--gc-sections -Wl,--defsym=__TEXT_REGION_LENGTH__=$(FW_AVR_FLASH) \
                    -Wl,--defsym=__DATA_REGION_ORIGIN__=0x800100 -Wl,--defsym=__DATA_REGION_LENGTH__=$(FW_AVR_RAM)
FW_REPORT_ARGS_avr = --objdump $(AVR_OBJDUMP) --flash-budget $(FW_AVR_FLASH) --ram-budget $(FW_AVR_RAM)
FW_BASE_SRCS     := $(FW_SRCS) $(PORT)/gnp_startup.c $(PORT)/gnp_mem.c
FW_SRCS_robot    := $(FW_BASE_SRCS) $(PORT)/port_kl02.c
FW_SRCS_microbit := $(FW_BASE_SRCS) $(TRACE_SRCS) $(PORT)/gnp_semihost.c
FW_SRCS_mps2     := $(FW_SRCS_microbit)
FW_SRCS_netduino := $(FW_SRCS_microbit)
FW_SRCS_rv32     := $(FW_SRCS_microbit)
# No gnp_startup.c on AVR (avr-libc's start-up); gnp_rom_avr.c reads the
# genome from program memory (gnp/gnp_rom.h).
FW_SRCS_avr      := $(FW_SRCS) $(PORT)/gnp_mem.c $(TRACE_SRCS) $(PORT)/gnp_semihost.c $(PORT)/gnp_rom_avr.c
# The robot firmware itself on an emulated board (port_semihost.c).
FW_SRCS_robotemu := $(FW_BASE_SRCS) $(PORT)/port_semihost.c $(TRACE)/gnp_trace.c $(PORT)/gnp_semihost.c
FW_MAIN_robot    := robot_main
FW_MAIN_replay   := emu_main
FW_MAIN_bench    := emu_main
FW_DEFS_bench    := -DGNP_EMU_BENCH
# Calls through pointers, for the stack analysis: the observer is never set
# on a target, the replay's callbacks are the emulator's byte movers.
FW_INDIRECT_robot  := --indirect gnp_agent_step=
FW_INDIRECT_replay := --indirect gnp_agent_step= --indirect gnp_replay_run=emu_read,emu_write \
                      --indirect metered_step=
FW_INDIRECT_bench  := $(subst metered_step=,metered_step=bench_clock,$(FW_INDIRECT_replay))
# avr-gcc inlines metered_step into gnp_replay_run.
FW_INDIRECT_bench_avr := $(subst emu_read,emu_read$(comma)bench_clock,$(FW_INDIRECT_replay))
FW_IMG_CFLAGS := $(STRICT) -Os -ffunction-sections -fdata-sections -ffreestanding \
                 -fstack-usage $(FW_INC) -I$(TRACE) -I$(PORT)
FW_LDFLAGS    := -nostdlib -L$(PORT) -Wl,--gc-sections
# Budgets of the robot image (issue 6) and the goals reported against.
FW_FLASH_BUDGET := 32768
FW_RAM_BUDGET   := 4096
FW_FLASH_GOAL   := 8192
FW_RAM_GOAL     := 2048
# fw_report.py fails an image over a budget or missing a goal; the robot
# image's report and tests/test_emu.sh check these.
FW_ROBOT_LIMITS := --flash-budget $(FW_FLASH_BUDGET) --ram-budget $(FW_RAM_BUDGET) \
                   --flash-goal $(FW_FLASH_GOAL) --ram-goal $(FW_RAM_GOAL)
RV_FLAGS := $(STRICT) -march=rv32imc -mabi=ilp32 -Os -ffreestanding -nostdlib -ffunction-sections \
            -fdata-sections $(FW_INC)

# The learning signal GENOME was trained with (its config.learning.signal,
# noisy when it has none): GENOME's robot images compute the same on board
# (gnp_robot.h, GNP_ROBOT_MEDIAN3).  Read only when such an image is compiled.
GENOME_SIGNAL = $(shell $(PYTHON) -c "import json, sys; d = json.load(open(sys.argv[1])); \
    print(((d.get('config') or {}).get('learning') or {}).get('signal', 'noisy'))" $(GENOME_H:.h=.json) 2>/dev/null)
FW_TAG_DEFS_g-$(GENOME) = $(if $(filter median3,$(GENOME_SIGNAL)),-DGNP_ROBOT_MEDIAN3=1)

# make firmware's reports for GENOME.
FW_EMU_TARGETS := microbit mps2 netduino rv32 avr
# The AVR's emulator: simavr (Debian's libsimavr) with the semihosting
# calls of the replay images (docs/firmware.md, "AVR").
SIMAVR_SEMIHOST := $(EMU_DIR)/tools/simavr_semihost
SIMAVR_CFLAGS   := -std=c11 -D_POSIX_C_SOURCE=200809L $(HOST_WARN) -O2 -isystem /usr/include/simavr -I$(PORT)
FW_REPORTS := $(B)/fw/robot/g-$(GENOME)/robot.report \
              $(FW_EMU_TARGETS:%=$(B)/fw/%/g-$(GENOME)/replay.report)
# The tests' genomes: a random 61-node genome and the worst case of the
# core's work bound (only judgment nodes), written by a test tool and
# exported with gnp export like any other genome.
EMU_GENOMES := emu-rand1 emu-rand2 emu-worst
# What emu-test needs built; tests/test_emu.sh does the comparisons.
EMU_TEST_PREREQS := $(GNP) $(FW_REPORT) $(SIMAVR_SEMIHOST) \
    $(foreach g,emu-rand1 emu-rand2,$(foreach t,$(FW_EMU_TARGETS),$(B)/fw/$(t)/t-$(g)/replay.elf)) \
    $(B)/fw/robot/t-emu-rand1/robot.elf $(B)/fw/robotemu/t-emu-rand1/robot.elf \
    $(B)/fw/robotemu/t-emu-rand1-median3/robot.elf \
    $(EMU_DIR)/genomes/emu-rand1.json $(EMU_DIR)/genomes/emu-rand2.json
# make firmware-bench: the tests' genomes always; GENOME's images as well
# when genomes/$(GENOME).json exists, decided when the target runs (a user's
# genome is optional data: the recipe says when it is not measured).
BENCH_IMAGES        := $(foreach g,emu-rand1 emu-worst,$(foreach t,$(FW_EMU_TARGETS),$(B)/fw/$(t)/t-$(g)/bench.elf))
GENOME_BENCH_IMAGES := $(foreach t,$(FW_EMU_TARGETS),$(B)/fw/$(t)/g-$(GENOME)/bench.elf)
RV_OBJS             := $(FW_SRCS:%.c=$(B)/rv32/%.o) $(B)/rv32/$(PORT)/gnp_mem.o
# What make check-nomalloc scans besides the core: every object of every
# image, on its own processor (ARM, RV32), each kind of main included (the
# robot's, with and without the median filter; the replay's and the
# benchmark's), compiled with the tests' genome.  The images of other
# genomes differ from these by the genome's const data only.
FW_CHECK_MAINS := $(B)/fw/robot/t-emu-rand1/robot.o $(B)/fw/robotemu/t-emu-rand1/robot.o \
                  $(B)/fw/robotemu/t-emu-rand1-median3/robot.o \
                  $(foreach t,$(FW_EMU_TARGETS),$(B)/fw/$(t)/t-emu-rand1/replay.o $(B)/fw/$(t)/t-emu-rand1/bench.o)
FW_CHECK_OBJS  := $(foreach t,$(FW_TARGETS),$(FW_SRCS_$(t):%.c=$(B)/fw/$(t)/%.o)) $(FW_CHECK_MAINS)

# ---- tests --------------------------------------------------------------------------
#
# TEST_BINS: cmocka binaries; TEST_SCRIPTS: shell checks, run after them
# (they see B in their environment); TEST_PREREQS: what else the scripts
# need built.  tests/run.sh counts them all into the final "N passed, N
# failed".  The lists are fixed: every test runs on every machine, and one
# whose tool is missing fails saying so.

CORE_TESTS    := fixed rng fuzzy reward sarsa genome agent
SIM_TESTS     := sim_rng sim_ir sim_robot sim_arena sim_world sim_episode sim_determinism sim_behaviour
IO_TESTS      := io_genome io_export
GA_TESTS      := ga_ops ga_config ga_population ga_train
DIST_TESTS    := dist_wire
SIM_TEST_BINS := $(SIM_TESTS:%=$(B)/test/tests/test_%)
IO_TEST_BINS  := $(IO_TESTS:%=$(B)/test/tests/test_%)
GA_TEST_BINS  := $(GA_TESTS:%=$(B)/test/tests/test_%)
DIST_TEST_BINS := $(DIST_TESTS:%=$(B)/test/tests/test_%)
SIM_DET_TEST  := tests/test_sim_determinism.o tests/gnp_test_util.o

# The soak (tests/soak_agent.c): make test's short pass with the
# sanitizers and the core's asserts; make soak's SOAK_STEPS at -O2.
SOAK_TEST     := $(B)/test/tests/soak_agent
SOAK          := $(B)/host/tools/soak_agent

# The core's tests, again against the small-limits core; the simulator's,
# with the determinism test also at -O0 and at -O2 (the gnp program's
# objects: all three must give the same golden trace hash); genome files;
# the trainer; distributed evaluation's messages; traces.
TEST_BINS := $(CORE_TESTS:%=$(B)/test/tests/test_%) $(CORE_TESTS:%=$(B)/small/tests/test_%) \
             $(SIM_TEST_BINS) $(B)/sim-O0/tests/test_sim_determinism \
             $(B)/sim-O2/tests/test_sim_determinism \
             $(IO_TEST_BINS) $(GA_TEST_BINS) $(DIST_TEST_BINS) $(B)/test/tests/test_trace $(B)/test/tests/test_port_kl02 \
             $(SOAK_TEST)
# The no-malloc check bites (a float in the robot's main fails it and the
# robot's flash goal, on a scratch copy); gnp run / bench and the plot scripts; one
# flag vocabulary across every command's --help, the manual page and
# docs/cli.md, old spellings, the error path; every bad input of
# docs/errors.md with its exit status and message;
# plot_arenas.py on the shipped arenas; the exported header compiled
# strictly and run; gnp train (resume after kill
# -9, thread counts, bad input, under mpirun with 1-3 ranks); host vs QEMU byte for byte; the analysis
# on a fixed results directory; gnp eval; make install and the installed
# gnp from unrelated directories (resume included); the study's report on a fixed
# results directory (tests/data/study_small), and its driver: the plan,
# --list, refusals, shards, an interrupted run resumed; the shard a
# process of a distributed study takes from its launcher (mpirun included);
# the mutation catalogue matches the sources and a sample of it is killed.
TEST_SCRIPTS := tests/test_check_nomalloc.sh tests/test_sim_cli.sh tests/test_cli_flags.sh tests/test_errors.sh \
                tests/test_arenas.sh \
                tests/test_io_export_header.sh \
                tests/test_train_resume.sh tests/test_train_threads.sh tests/test_train_cli.sh \
                tests/test_train_mpi.sh \
                tests/test_emu.sh tests/test_closed_loop.sh tests/test_analysis.sh tests/test_eval_cli.sh \
                tests/test_install.sh \
                tests/test_study_report.sh tests/test_study_driver.sh tests/test_fuzz.sh \
                tests/test_shard.sh tests/test_docs_figures.sh tests/test_mutation.sh
# make test-cluster's: several hosts in network namespaces, and Slurm.
CLUSTER_TESTS := tests/test_cluster_netns.sh tests/test_cluster_slurm.sh
# The exported-header check compiles a header with the core's own flags,
# which are written where it finds them; io_export_run_json is the same
# run done from the JSON file.
IO_TEST_PREREQS := $(GNP) $(B)/host/libgnp.a $(B)/io-test/flags.sh $(B)/io-test/io_export_run_json
TEST_PREREQS    := $(B)/arm/libgnp.a $(GNP) $(IO_TEST_PREREQS) $(EMU_TEST_PREREQS) $(FUZZ_BINS)

# ---- lint and coverage (docs/lint.md) ------------------------------------------------
#
# make lint: cppcheck's MISRA C:2012 addon and clang-tidy on everything that
# goes into a firmware image (FW_LINT_SRCS, checked for the Cortex-M0+ it
# is built for), and clang-tidy on host_sim.  Each tool writes one report a
# translation unit under $(B)/lint/ (a host report is remade only when its
# object is, so its headers count); tests/lint_summary.sh counts them, and
# any finding fails.  A MISRA deviation is a line of LINT_MISRA_SUPP, each
# explained in docs/misra-deviations.md (tests/test_lint.sh checks both say
# the same; cppcheck reports a suppression that no longer matches).  The
# clang-tidy checks and their documented exclusions are in LINT_TIDY_FW and
# LINT_TIDY_HOST.
CPPCHECK   ?= cppcheck
CLANG_TIDY ?= clang-tidy
LINT_PKGS := cppcheck clang-tidy gcovr
DEPS_PKGS += $(LINT_PKGS)
FW_LINT_SRCS := $(FW_SRCS) $(TRACE_SRCS) $(addprefix $(PORT)/,gnp_startup.c gnp_mem.c gnp_semihost.c \
                port_kl02.c port_semihost.c robot_main.c emu_main.c)
LINT_FW_HDRS := $(addprefix firmware/include/gnp/,gnp_agent.h gnp_assert.h gnp_config.h gnp_control.h \
                gnp_fixed.h gnp_fuzzy.h gnp_genome.h gnp_reward.h gnp_rng.h gnp_rom.h gnp_sarsa.h gnp_wheels.h) \
                $(TRACE)/gnp_trace.h $(TRACE)/gnp_replay.h \
                $(addprefix $(PORT)/,gnp_genome_select.h gnp_port.h gnp_robot.h gnp_semihost.h gnp_semihost_ops.h)
# Every host C file: the gnp program's (less the trace format, which is
# firmware's) and the ziggurat's table writer.
HOST_LINT_SRCS := $(filter-out $(TRACE_SRCS),$(HOST_SRCS)) host_sim/sim/sim_zig_gen.c
LINT_MISRA_SUPP := firmware/misra-suppressions.txt
LINT_TIDY_FW    := firmware/.clang-tidy
LINT_TIDY_HOST  := host_sim/.clang-tidy
# The genome the images' mains are checked with: the committed trained one
# (named from the top of the tree, as the deviations of genomes/*.h are).
LINT_GENOME_H   := genomes/trained.h
LINT_FW_DEFS    := -I. -Ifirmware/include -I$(TRACE) -I$(PORT) -DGNP_GENOME_HEADER='"$(LINT_GENOME_H)"'
CPPCHECK_FLAGS  := --addon=misra --std=c99 --platform=arm32-wchar_t4 $(LINT_FW_DEFS) \
                   --suppressions-list=$(LINT_MISRA_SUPP) --suppress=missingIncludeSystem \
                   --enable=style,warning,performance,portability,information --error-exitcode=0 \
                   --template={file}:{line}:{column}:{severity}:{id}:{message} -q
TIDY_FW_FLAGS   := --config-file=$(LINT_TIDY_FW) --header-filter='.*/firmware/.*' --quiet -- \
                   --target=arm-none-eabi -mcpu=cortex-m0plus -mthumb -ffreestanding -std=c99 $(LINT_FW_DEFS)
TIDY_HOST_FLAGS  = --config-file=$(LINT_TIDY_HOST) --header-filter='.*/host_sim/.*' --quiet -- \
                   -std=c11 -D_POSIX_C_SOURCE=200809L -pthread $(FW_INC) -Ihost_sim -I$(TRACE) -I$(B)/host \
                   -DGNP_BUILD_DIR='"$(abspath $(B))"' -DGNP_SOURCE_DIR='"$(CURDIR)"'
TIDY_CXX_FLAGS  := --config-file=$(LINT_TIDY_HOST) --header-filter='.*/host_sim/.*' --quiet -- \
                   -std=c++17 -Ihost_sim $(FW_INC)
LINT_FW_REPORTS   := $(FW_LINT_SRCS:%.c=$(B)/lint/tidy/%.txt)
LINT_HOST_REPORTS := $(HOST_LINT_SRCS:%.c=$(B)/lint/tidy/%.txt) $(HOST_CXX_SRCS:%.cpp=$(B)/lint/tidy/%.txt)
LINT_REPORTS := $(B)/lint/cppcheck-firmware.txt $(LINT_FW_REPORTS) $(LINT_HOST_REPORTS)
TEST_SCRIPTS += tests/test_lint.sh
TEST_PREREQS += $(LINT_REPORTS) $(B)/lint/flags.sh

# make coverage: the unit tests (TEST_BINS, less the determinism test's
# -O0/-O2 builds, which are the simulator's tests again) built again in
# COV_B with gcov's instrumentation at -O0 and without the sanitizers, then
# gcovr's line and branch coverage of firmware/ and host_sim/ into
# $(B)/coverage/ (tests/coverage.sh).  It fails below 100 % of the lines or
# the branches of firmware/src.  COVERAGE=1 is that build's own setting.
COVERAGE ?= 0
COV_B    := $(B)/cov
COV_OUT  := $(B)/coverage
ifeq ($(COVERAGE),1)
COV_FLAGS   := --coverage -fprofile-update=atomic -O0
TEST_CFLAGS := $(filter-out $(SAN),$(TEST_CFLAGS)) $(COV_FLAGS)
SAN         := $(COV_FLAGS)
endif
COV_TEST_BINS = $(filter-out $(B)/sim-O0/% $(B)/sim-O2/%,$(TEST_BINS))
# What make test measures of it (tests/test_coverage.sh): the core's tests,
# at both sizes, and the trace test (the control step), which reach every
# line and branch of firmware/src.
COV_CORE_BINS = $(CORE_TESTS:%=$(B)/test/tests/test_%) $(CORE_TESTS:%=$(B)/small/tests/test_%) \
                $(B)/test/tests/test_trace
TEST_SCRIPTS += tests/test_coverage.sh
# make mutation's two stages (tests/mutate.py): the core's unit tests, the
# small-limits build's, the robot port's and the trace's, and the soak's
# short run; then make emu-test, whose prerequisites are built first so
# that a mutation which does not compile is told apart from one a test
# kills.
MUTATION_UNIT_TESTS := $(CORE_TESTS:%=$(B)/test/tests/test_%) $(CORE_TESTS:%=$(B)/small/tests/test_%) \
                       $(B)/test/tests/test_port_kl02 $(B)/test/tests/test_trace $(SOAK_TEST)
MUTATION_ENV = B=$(B) MAKE=$(MAKE) MUTATION_JOBS=$(MUTATION_JOBS) \
               MUTATION_UNIT_TESTS="$(MUTATION_UNIT_TESTS)" MUTATION_EMU_PREREQS="$(EMU_TEST_PREREQS)"

# What the scripts get besides B, PYTHON and QEMU: the robot's budgets
# (tests/test_emu.sh), and mutate.py's lists for its sample
# (tests/test_mutation.sh).
TEST_SCRIPT_ENV = FW_ROBOT_LIMITS="$(FW_ROBOT_LIMITS)" MUTATION_UNIT_TESTS="$(MUTATION_UNIT_TESTS)" \
                  SIMAVR_SEMIHOST=$(SIMAVR_SEMIHOST)

# make train's and make reproduce's command lines.
TRAIN_FLAGS = --preset $(PRESET) $(if $(GENERATIONS),--generations $(GENERATIONS)) \
              $(if $(POPULATION),--population $(POPULATION)) $(if $(SEED),--seed $(SEED)) \
              $(if $(THREADS),--threads $(THREADS))
# The paper does not state its generations: the presets' 1000, the GNP-RL
# lineage's 300,000 evaluations (docs/experiments.md).
STUDY_FLAGS = --gnp $(GNP) $(if $(SHARD),--shard $(SHARD)) $(if $(THREADS),--threads $(THREADS)) \
              $(if $(STAGE),--stage $(STAGE)) $(if $(POLL),--poll $(POLL))
REPRO_VARS = RESULTS=results/$(RESULTS) GNP=$(GNP) PYTHON=$(PYTHON) GENERATIONS=$(GENERATIONS) \
             $(foreach v,CASES RUNS POPULATION REPS IMPL_STEPS TRAIN_TRACE_STEPS SEED THREADS SHARD STAGE POLL,\
               $(if $($(v)),$(v)="$($(v))"))

# ==== rules ==========================================================================

.DEFAULT_GOAL := all
# Keep intermediate objects (test .o files) so a second make test rebuilds nothing.
.SECONDARY:

.PHONY: all help deps test unit-test gnp firmware-lib check-nomalloc sizes clean train \
        bench bench-train bench-mpi zig-table sim-plots fuzz firmware emu-test firmware-bench closed-loop reproduce \
        reproduce-quick analysis behaviour study study-quick study-plan study-report arena-plots docs-figures \
        check-targets check-fresh-machine install uninstall test-cluster mutation soak

all: firmware-lib gnp

help:
	@echo "make deps            install the Debian packages the project needs"
	@echo "make test            build and run every test (ends with 'N passed, N failed')"
	@echo "make test-cluster    several hosts (netns + Open MPI over TCP) and a Slurm cluster (root)"
	@echo "make train           train a controller (PRESET GENERATIONS POPULATION SEED THREADS RUN)"
	@echo "make gnp             the gnp program (build/gnp; gnp --help lists its commands)"
	@echo "make firmware        robot and emulator images for GENOME (default trained), sizes, stack"
	@echo "make emu-test        replay traces on the host, under QEMU (M0, M3, M4, RV32) and simavr (AVR), byte for byte"
	@echo "make firmware-bench  instructions per control step on the emulated Cortex-M0 / M3 / M4 and RV32, AVR cycles"
	@echo "make closed-loop     GENOME's robot firmware under QEMU drives the simulated robot; CSV = host run's"
	@echo "make bench           simulator robot-steps/s and callgrind instructions per step, by part"
	@echo "make bench-train     the same split for the default training's own episodes (6 min)"
	@echo "make bench-mpi       training evaluations/s on 1, 2, 3 MPI ranks, bytes and sync per generation"
	@echo "make docs-figures    write the docs' sizes and instruction counts from the measuring targets"
	@echo "make zig-table       write the ziggurat's const tables again (host_sim/sim/sim_zig_table.h)"
	@echo "make reproduce       the paper's experiment into results/RESULTS (RUNS GENERATIONS ...)"
	@echo "make reproduce-quick every stage of it at a small scale (a few minutes)"
	@echo "make analysis        remake tables, figures and REPORT.md of results/RESULTS"
	@echo "make behaviour       does GENOME follow walls? metrics per start, trajectories"
	@echo "make study           the factorial study of configs/study_STUDY.ini into results/STUDY"
	@echo "make study-quick     every stage of the study at a small scale (under a minute)"
	@echo "make study-plan      the study's plan, units and compute estimate (STUDY)"
	@echo "make study-report    remake the study's report from results/STUDY"
	@echo "make sim-plots       the simulator's documentation figures"
	@echo "make arena-plots     every arena with its start poses (docs/img/arenas.png)"
	@echo "make firmware-lib    the core for the host and for Cortex-M0+, with sizes"
	@echo "make check-nomalloc  fail if the core or any firmware image uses heap, stdio or floats (core: globals)"
	@echo "make sizes           agent RAM (sizeof) and the Cortex-M0+ library size"
	@echo "make fuzz            libFuzzer on every reader and the core (FUZZ_SECONDS FUZZ)"
	@echo "make lint            cppcheck MISRA C:2012 and clang-tidy on firmware/, clang-tidy on host_sim/"
	@echo "make coverage        line and branch coverage of firmware/ and host_sim/ (build/coverage/)"
	@echo "make mutation        mutate the core one change at a time; every one must fail a test (1 h; MUTATIONS)"
	@echo "make soak            the agent for SOAK_STEPS (10^7) steps of adversarial sensors and rewards, checked"
	@echo "make check-targets   every target above from a fresh clone and an empty build/"
	@echo "make check-fresh-machine  make test and make train in a fresh Debian 12 chroot (root)"
	@echo "make install         gnp, gnp.1 and its data under PREFIX (/usr/local), DESTDIR for staging"
	@echo "make uninstall       remove what make install installed (same PREFIX, DESTDIR)"
	@echo "make clean           remove build/"
	@echo "V=1 shows full command lines; B=DIR builds elsewhere than build/"

# ---- deps ---------------------------------------------------------------------------
#
# Every rule that runs a compiler has `| deps`, so that under -j nothing is
# compiled before the packages are there (an order-only prerequisite never
# makes a file out of date); the targets whose recipes run a tool list deps
# first.

deps:
	@$(call need_pkgs,deps,$(DEPS_PKGS))

# ---- the firmware core ----------------------------------------------------------------

$(B)/host/%.o: %.c | deps
	@mkdir -p $(@D)
	$(call msg,CC-host,$<)
	$(Q)$(CC) $(HOST_CFLAGS) $(DEPFLAGS) -c $< -o $@

$(B)/test/%.o: %.c | deps
	@mkdir -p $(@D)
	$(call msg,CC-test,$<)
	$(Q)$(CC) $(TEST_CFLAGS) $(DEPFLAGS) -c $< -o $@

$(B)/small/%.o: %.c | deps
	@mkdir -p $(@D)
	$(call msg,CC-small,$<)
	$(Q)$(CC) $(TEST_CFLAGS) $(SMALL_DEFS) $(DEPFLAGS) -c $< -o $@

$(B)/arm/%.o: %.c | deps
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
# forbidden in the core (tests/check_nomalloc.sh says how they are found);
# heap, stdio and soft float in every object of every firmware image too,
# each scanned with its own processor's nm (x86 does floating point
# inline, so only the targets' objects show it as a libgcc call).
check-nomalloc: $(B)/host/libgnp.a $(B)/arm/libgnp.a $(FW_CHECK_OBJS)
	$(Q)tests/check_nomalloc.sh $(ARM_NM) $(B)/arm/libgnp.a
	$(Q)tests/check_nomalloc.sh $(NM) $(B)/host/libgnp.a
	$(Q)$(foreach t,$(FW_TARGETS),tests/check_nomalloc.sh --image $(FW_NM_$(t)) \
	    $(filter $(B)/fw/$(t)/%,$(FW_CHECK_OBJS)) &&) true
	@echo "check-nomalloc: ok (no heap, stdio, floating point or mutable globals in the core;" \
	    "no heap, stdio or floating point in the $(words $(FW_CHECK_OBJS)) objects of the firmware images)"

# ---- tests ----------------------------------------------------------------------------

$(B)/test/tests/test_%: $(B)/test/tests/test_%.o $(B)/test/tests/gnp_test_util.o $(B)/test/libgnp.a
	$(call msg,LINK,$@)
	$(Q)$(CC) $(SAN) $^ $(CMOCKA_LIBS) -lm -o $@
$(B)/small/tests/test_%: $(B)/small/tests/test_%.o $(B)/small/tests/gnp_test_util.o $(B)/small/libgnp.a
	$(call msg,LINK,$@)
	$(Q)$(CC) $(SAN) $^ $(CMOCKA_LIBS) -lm -o $@

# make soak: the agent for SOAK_STEPS steps of adversarial sensors and
# rewards, every step checked (tests/soak_agent.c says what); make test
# runs 10^6 of them under the sanitizers (about 2 s), make soak 10^7 at
# -O2 (about 5 s on a shared core).
$(SOAK): $(B)/host/tests/soak_agent.o $(B)/host/tests/gnp_test_util.o $(B)/host/libgnp.a
	@mkdir -p $(@D)
	$(call msg,LINK,$@)
	$(Q)$(CC) $^ $(CMOCKA_LIBS) -lm -o $@
$(B)/host/tests/%.o: HOST_CFLAGS += -Itests -Ihost_sim -Wno-missing-prototypes
$(SOAK_TEST): $(B)/test/tests/soak_agent.o $(B)/test/tests/gnp_test_util.o $(B)/test/libgnp.a
	$(call msg,LINK,$@)
	$(Q)$(CC) $(SAN) $^ $(CMOCKA_LIBS) -lm -o $@
soak: deps $(SOAK)
	$(Q)$(SOAK) --steps $(SOAK_STEPS)

# Test files are not held to the core's strict prototype rules (cmocka's
# test functions are static; its headers need stdarg/setjmp first).
$(B)/test/tests/%.o: TEST_CFLAGS += -Itests -Ihost_sim -Wno-missing-prototypes
$(B)/small/tests/%.o: TEST_CFLAGS += -Itests -Ihost_sim -Wno-missing-prototypes

# unit-test builds what make test runs, without running it.
unit-test: $(TEST_BINS) $(TEST_PREREQS)

test: deps unit-test check-nomalloc sizes
	@B=$(B) PYTHON=$(PYTHON) QEMU=$(QEMU) QEMU_RV32=$(QEMU_RV32) $(TEST_SCRIPT_ENV) \
	  tests/run.sh $(TEST_BINS) $(TEST_SCRIPTS)

# make test-cluster (docs/cluster.md), as root, not part of make test (about
# 2 minutes on 2 busy cores): three hosts made of network namespaces
# joined by veth pairs, Open MPI over TCP between them (training, a study and
# a reproduction across them, a host's rank killed); a one-node Slurm
# cluster from slurm-wlm and munge, configured and started in a temporary
# directory and stopped at the end (a reproduction as chained job arrays
# with a requeued task, the study as one 3-task job).  Each compares its
# results with the one-machine run.
test-cluster: deps $(GNP)
	@$(call need_pkgs,test-cluster,$(CLUSTER_PKGS))
	@B=$(B) PYTHON=$(PYTHON) tests/run.sh $(CLUSTER_TESTS)

# ---- host_sim: shared rules -----------------------------------------------------------
#
# Host code is built twice like the core: $(B)/host (optimised, for the
# programs) and $(B)/test (sanitizers, for the tests).

$(B)/host/host_sim/%.o: HOST_CFLAGS := $(HOST_SIM_CFLAGS) -O2 -g $(HOST_FP)
$(B)/test/host_sim/%.o: TEST_CFLAGS := $(HOST_SIM_CFLAGS) -O1 -g $(HOST_FP) $(SAN)

$(B)/host/%.o: %.cpp | deps
	@mkdir -p $(@D)
	$(call msg,CXX,$<)
	$(Q)$(CXX) $(CXXFLAGS_HOST) -O2 -g $(DEPFLAGS) -c $< -o $@
$(B)/test/%.o: %.cpp | deps
	@mkdir -p $(@D)
	$(call msg,CXX-test,$<)
	$(Q)$(CXX) $(CXXFLAGS_HOST) -O1 -g $(SAN) $(DEPFLAGS) -c $< -o $@

# ---- host_sim: simulator (host_sim/sim) -----------------------------------------------

$(SIM_TEST_BINS): $(B)/test/tests/test_%: $(B)/test/tests/test_%.o \
    $(B)/test/tests/gnp_test_util.o $(SIM_TEST_OBJS) $(B)/test/libgnp.a
	$(call msg,LINK,$@)
	$(Q)$(CXX) $(SAN) $^ -lbox2d $(CMOCKA_LIBS) -lm -pthread -o $@
$(B)/test/tests/test_sim_%.o: TEST_CFLAGS += $(SIM_TEST_DEFS)

$(B)/sim-O0/%.o: %.c | deps
	@mkdir -p $(@D)
	$(call msg,CC-O0,$<)
	$(Q)$(CC) $(SIM_DET_FLAGS) -O0 -DSIM_NO_SIMD $(DEPFLAGS) -c $< -o $@
$(B)/sim-O0/%.o: %.cpp | deps
	@mkdir -p $(@D)
	$(call msg,CXX-O0,$<)
	$(Q)$(CXX) $(CXXFLAGS_HOST) -O0 -g $(DEPFLAGS) -c $< -o $@
$(B)/sim-O2/%.o: %.c | deps
	@mkdir -p $(@D)
	$(call msg,CC-O2,$<)
	$(Q)$(CC) $(SIM_DET_FLAGS) -O2 $(DEPFLAGS) -c $< -o $@
$(B)/sim-O0/tests/test_sim_determinism: $(SIM_DET_TEST:%=$(B)/sim-O0/%) \
    $(SIM_SRCS:%.c=$(B)/sim-O0/%.o) $(SIM_CXX_SRCS:%.cpp=$(B)/sim-O0/%.o) $(FW_SRCS:%.c=$(B)/sim-O0/%.o) \
    $(IO_BASE_SRCS:%.c=$(B)/sim-O0/%.o)
	$(call msg,LINK,$@)
	$(Q)$(CXX) $^ -lbox2d $(CMOCKA_LIBS) -lm -pthread -o $@
$(B)/sim-O2/tests/test_sim_determinism: $(SIM_DET_TEST:%=$(B)/sim-O2/%) \
    $(SIM_SRCS:%.c=$(B)/host/%.o) $(SIM_CXX_SRCS:%.cpp=$(B)/host/%.o) $(IO_BASE_SRCS:%.c=$(B)/host/%.o) \
    $(B)/host/libgnp.a
	$(call msg,LINK,$@)
	$(Q)$(CXX) $^ -lbox2d $(CMOCKA_LIBS) -lm -pthread -o $@

# `make bench`: robot steps per second of the training workload (random
# paper-shaped genomes, 8 noisy sensors, 1000-step episodes), one thread
# and through the pool on 1 and on all cores (the scaling efficiency); then
# instructions per robot step under callgrind, counting only
# bench_measured_episodes() and what it calls (no start-up, no loading),
# split by part (host_sim/bench_split.py: sensing, noise, motion, Box2D,
# agent, the rest) beside the committed figures of $(BENCH_FIGURES), for
# random genomes and for the hand-written wall follower.
bench: deps $(GNP)
	@$(GNP) bench --episodes $(BENCH_EPISODES)
	@mkdir -p $(B)/bench
	@set -e; for g in random $(WALL_FOLLOWER); do \
	  if [ $$g = random ]; then opt=; what="random genomes"; name=random; \
	  else opt="--genome $$g"; what=$$g; name=$$(basename $$g .json); fi; \
	  valgrind --tool=callgrind --callgrind-out-file=$(B)/bench/callgrind-$$name.out \
	    --toggle-collect=bench_measured_episodes $(GNP) bench --episodes $(BENCH_CG_EPISODES) \
	    --single-only $$opt > $(B)/bench/callgrind-$$name.txt 2> $(B)/bench/callgrind-$$name.log; \
	  steps=$$(sed -n 's/^single thread: \([0-9]*\) robot steps.*/\1/p' $(B)/bench/callgrind-$$name.txt); \
	  ir=$$(sed -n 's/^summary: \([0-9]*\)$$/\1/p' $(B)/bench/callgrind-$$name.out); \
	  sed -n "s|^  steps through|  ($$what) steps through|p" $(B)/bench/callgrind-$$name.txt; \
	  echo "callgrind ($$what): $$ir instructions / $$steps robot steps = $$((ir / steps)) instructions per robot step"; \
	  $(PYTHON) host_sim/bench_split.py $(B)/bench/callgrind-$$name.out $$steps $$name \
	    --previous $(BENCH_FIGURES); \
	done

# `make bench-train`: the same split for the trainer's own episodes (the
# default preset, 1 thread, under callgrind counting sim_episode_run):
# generations 0-2 (random and first-evolved genomes), and the three after
# a BENCH_TRAIN_GENERATIONS-generation default run (evolved ones), resumed
# from its end.  About 6 minutes.
bench-train: deps $(GNP)
	@mkdir -p $(BENCH_TRAIN)
	$(Q)valgrind --tool=callgrind --callgrind-out-file=$(BENCH_TRAIN)/early.out --toggle-collect=sim_episode_run \
	    $(GNP) train --preset default --generations 3 --threads 1 --run $(BENCH_TRAIN)/early --force --quiet \
	    > $(BENCH_TRAIN)/early.txt 2> $(BENCH_TRAIN)/early.log
	$(Q)$(GNP) train --preset default --generations $(BENCH_TRAIN_GENERATIONS) --run $(BENCH_TRAIN)/late \
	    --force --quiet > $(BENCH_TRAIN)/full.txt
	$(Q)valgrind --tool=callgrind --callgrind-out-file=$(BENCH_TRAIN)/late.out --toggle-collect=sim_episode_run \
	    $(GNP) train --resume --run $(BENCH_TRAIN)/late --generations $$(($(BENCH_TRAIN_GENERATIONS) + 3)) \
	    --threads 1 --quiet > $(BENCH_TRAIN)/late.txt 2> $(BENCH_TRAIN)/late.log
	@sed -n 's/^throughput: /  default training, $(BENCH_TRAIN_GENERATIONS) generations (all cores): /p' \
	    $(BENCH_TRAIN)/full.txt
	@set -e; for g in early late; do \
	  steps=$$(sed -n 's/.*evaluations, \([0-9]*\) robot steps.*/\1/p' $(BENCH_TRAIN)/$$g.txt); \
	  echo "callgrind (trainer, generations $$(sed -n 's/.*generations \([0-9.]*\),.*/\1/p' $(BENCH_TRAIN)/$$g.txt)): $$steps robot steps"; \
	  $(PYTHON) host_sim/bench_split.py $(BENCH_TRAIN)/$$g.out $$steps train-$$g --previous $(BENCH_FIGURES); \
	done

# `make bench-mpi` (docs/cluster.md): gnp train --preset default for
# BENCH_MPI_GENERATIONS generations, 1 thread per process, as one process
# and under mpirun with each of BENCH_MPI_RANKS ranks: wall and CPU time,
# evaluations/s, bytes and synchronisation per generation; every MPI run
# must give the one-process result (host_sim/bench_mpi.sh).
bench-mpi: deps $(GNP)
	@$(call need_pkgs,bench-mpi,$(BENCH_MPI_PKGS))
	@GNP=$(GNP) MPIRUN=$(MPIRUN) GENERATIONS=$(BENCH_MPI_GENERATIONS) RANKS="$(BENCH_MPI_RANKS)" \
	  OUT=$(B)/bench-mpi host_sim/bench_mpi.sh

# The ziggurat's const tables (host_sim/sim/sim_zig_table.h, committed) and
# the program that wrote them: make zig-table writes them again.
$(B)/host/tools/sim_zig_gen: host_sim/sim/sim_zig_gen.c | deps
	@mkdir -p $(@D)
	$(call msg,CC-host,$<)
	$(Q)$(CC) -std=c11 $(HOST_WARN) -O2 $(HOST_FP) $< -lm -o $@
zig-table: $(B)/host/tools/sim_zig_gen
	$(Q)$< > host_sim/sim/sim_zig_table.h

# `make sim-plots`: the figures of docs/simulator.md, remade from the
# simulator: the hand-written wall follower (a genome file, not C) in both
# arenas, and the IR sensor's value against distance.
sim-plots: deps $(GNP)
	@mkdir -p $(SIM_PLOTS)
	$(Q)for s in south_east east_north north_west box_north; do \
	  $(GNP) run -g $(WALL_FOLLOWER) -a host_sim/arenas/training.arena --start $$s -n 1000 \
	    -o $(SIM_PLOTS)/wf-training-$$s.csv || exit 1; done
	$(Q)$(PYTHON) analysis/plot_trajectory.py $(SIM_PLOTS)/wf-training-*.csv \
	    -o $(SIM_PLOTS)/wall-follower-training.png
	$(Q)for s in p01 p07 p09; do \
	  $(GNP) run -g $(WALL_FOLLOWER) -a host_sim/arenas/implementation.arena --start $$s -n 3000 \
	    -o $(SIM_PLOTS)/wf-implementation-$$s.csv || exit 1; done
	$(Q)$(PYTHON) analysis/plot_trajectory.py $(SIM_PLOTS)/wf-implementation-*.csv \
	    -o $(SIM_PLOTS)/wall-follower-implementation.png
	$(Q)$(GNP) bench --ir-sweep $(SIM_PLOTS)/ir-sweep.csv
	$(Q)$(PYTHON) analysis/sensor_response.py $(SIM_PLOTS)/ir-sweep.csv -o $(SIM_PLOTS)/ir-response.png
	@echo "sim-plots: $(SIM_PLOTS)/wall-follower-training.png wall-follower-implementation.png ir-response.png"

# `make arena-plots`: every arena with its start poses, the figure of
# docs/experiments.md (docs/img/arenas.png is a copy of it).
arena-plots: deps
	@mkdir -p $(B)/arena-plots
	$(Q)$(PYTHON) analysis/plot_arenas.py $(ARENA_FILES) -o $(B)/arena-plots/arenas.png
	@echo "arena-plots: $(B)/arena-plots/arenas.png"

# ---- host_sim: genome files and export (host_sim/io) ----------------------------------
#
# `make genomes/NAME.h` exports genomes/NAME.json with the gnp program.

$(IO_TEST_BINS): $(B)/test/tests/test_%: $(B)/test/tests/test_%.o \
    $(B)/test/tests/gnp_test_util.o $(IO_TEST_OBJS) $(B)/test/libgnp.a
	$(call msg,LINK,$@)
	$(Q)$(CC) $(SAN) $^ $(CMOCKA_LIBS) -lcjson -lm -o $@

$(B)/io-test/flags.sh: Makefile
	@mkdir -p $(@D)
	$(Q)printf "CC='%s'\nSTRICT='%s'\nFW_INC='%s'\nARM_CC='%s'\nARM_CFLAGS='%s'\n" \
	    '$(CC)' '$(STRICT)' '$(FW_INC)' '$(ARM_CC)' '$(ARM_CFLAGS)' > $@
$(B)/io-test/io_export_run_json: tests/io_export_run.c $(IO_SRCS:%.c=$(B)/host/%.o) $(B)/host/libgnp.a
	@mkdir -p $(@D)
	$(call msg,LINK,$@)
	$(Q)$(CC) $(HOST_SIM_CFLAGS) -O2 $(HOST_FP) -DIO_RUN_FROM_JSON $^ -lcjson -lm -o $@

# The header follows its genome file; gnp itself is only needed, not a
# reason to re-export (a format change is caught by the header's #error
# checks), so a fresh checkout leaves the committed headers as they are.
genomes/%.h: genomes/%.json | $(GNP)
	$(Q)$(GNP) export $< -o $@

# ---- fuzzing (tests/fuzz/README.md) ---------------------------------------------------
#
# One libFuzzer harness per reader of outside data and one for the core:
# tests/fuzz/fuzz_NAME.c, seeded from tests/fuzz/corpus/NAME/, with every
# input that ever broke it kept in tests/fuzz/regressions/NAME/.  The code
# under test is built once with the sanitizers into an archive, so each
# harness links only what it calls.  make test replays the seeds and the
# regressions and fuzzes FUZZ_TEST_RUNS inputs per harness
# (tests/test_fuzz.sh); make fuzz runs each for FUZZ_SECONDS.

# The config reader names the simulator's models, which pulls in the
# simulator and its Box2D bridge.
FUZZ_LIB_SRCS  := $(FW_SRCS) $(IO_SRCS) host_sim/io/io_trace.c $(TRACE)/gnp_trace.c $(SIM_SRCS) \
                  host_sim/ga/ga_rand.c host_sim/ga/ga_config.c host_sim/ga/ga_ops.c \
                  host_sim/ga/ga_population.c host_sim/ga/ga_checkpoint.c
FUZZ_LIB_OBJS  := $(FUZZ_LIB_SRCS:%.c=$(B)/fuzz/obj/%.o) $(SIM_CXX_SRCS:%.cpp=$(B)/fuzz/obj/%.o)
FUZZ_CFLAGS    := -std=c11 -D_POSIX_C_SOURCE=200809L -O1 -g $(HOST_FP) \
                  -fsanitize=address,undefined -fno-sanitize-recover=all \
                  $(FW_INC) -Ihost_sim -I$(TRACE)

$(B)/fuzz/obj/%.o: %.c | deps
	@mkdir -p $(@D)
	$(call msg,CC-fuzz,$<)
	$(Q)$(CLANG) $(FUZZ_CFLAGS) -fsanitize=fuzzer-no-link $(DEPFLAGS) -c $< -o $@
$(B)/fuzz/obj/%.o: %.cpp | deps
	@mkdir -p $(@D)
	$(call msg,CXX-fuzz,$<)
	$(Q)$(CLANG)++ $(CXXFLAGS_HOST) -O1 -g -fsanitize=address,undefined,fuzzer-no-link \
	    -fno-sanitize=vptr -fno-sanitize-recover=all $(DEPFLAGS) -c $< -o $@
$(B)/fuzz/libfuzzed.a: $(FUZZ_LIB_OBJS)
	$(Q)rm -f $@ && $(AR) rcs $@ $^
$(B)/fuzz/fuzz_%: tests/fuzz/fuzz_%.c tests/fuzz/fuzz_util.h $(B)/fuzz/libfuzzed.a | deps
	$(call msg,LINK,$@)
	$(Q)$(CLANG) $(FUZZ_CFLAGS) -fsanitize=fuzzer $(DEPFLAGS) $< $(B)/fuzz/libfuzzed.a \
	    -lcjson -linih -lbox2d -lstdc++ -lm -o $@
fuzz: $(FUZZ_BINS)
	@FUZZ_SECONDS=$(FUZZ_SECONDS) B=$(B) tests/fuzz/run.sh $(FUZZ)

# ---- host_sim: trainer (host_sim/ga) ----------------------------------------------------
#
# `gnp train` writes a run directory (config.ini, log.csv, checkpoint.bin,
# best.json, best.h).  make train: a real training on configs/$(PRESET).ini;
# the run goes to $(RUN), the best genome to genomes/trained.json and
# genomes/trained.h.

$(GA_TEST_BINS): $(B)/test/tests/test_%: $(B)/test/tests/test_%.o \
    $(B)/test/tests/gnp_test_util.o $(GA_TEST_OBJS) $(IO_TEST_OBJS) $(SIM_TEST_OBJS) $(B)/test/libgnp.a
	$(call msg,LINK,$@)
	$(Q)$(CXX) $(SAN) $^ -lbox2d -lcjson -linih $(CMOCKA_LIBS) -lm -pthread -o $@
# The GA's tests include the trainer's C11 headers.
$(GA_TEST_BINS:%=%.o): TEST_CFLAGS := $(HOST_SIM_CFLAGS) -O1 -g $(HOST_FP) $(SAN) -Itests \
    -Wno-missing-prototypes

# The wire format of distributed evaluation, without MPI (host_sim/dist).
$(DIST_TEST_BINS): $(B)/test/tests/test_%: $(B)/test/tests/test_%.o \
    $(B)/test/tests/gnp_test_util.o $(DIST_SRCS:%.c=$(B)/test/%.o) $(SIM_TEST_OBJS) $(B)/test/libgnp.a
	$(call msg,LINK,$@)
	$(Q)$(CXX) $(SAN) $^ -lbox2d $(CMOCKA_LIBS) -lm -pthread -o $@
$(DIST_TEST_BINS:%=%.o): TEST_CFLAGS := $(HOST_SIM_CFLAGS) -O1 -g $(HOST_FP) $(SAN) -Itests \
    -Wno-missing-prototypes $(SIM_TEST_DEFS)

train: deps $(GNP)
	@run='$(RUN)'; [ -n "$$run" ] || run=runs/$(PRESET)-$$(date +%Y%m%d-%H%M%S); \
	mkdir -p genomes && \
	$(GNP) train $(TRAIN_FLAGS) --run "$$run" --export-json genomes/trained.json && \
	$(GNP) export genomes/trained.json -o genomes/trained.h && \
	echo "train: run in $$run; best genome in genomes/trained.json and genomes/trained.h"

# ---- the gnp program (host_sim/cli) -----------------------------------------------------

# The rule is for the build's own gnp: GNP=/path/to/another/gnp (a binary
# pinned for a long study) is used as it is, never rebuilt over.
$(B)/gnp: $(HOST_OBJS) $(B)/host/libgnp.a | $(MPI_FLAGS)
	$(call msg,LINK,$@)
	$(Q)$(CXX) $^ $(HOST_LIBS) $$(sed -n 2p $(MPI_FLAGS)) -o $@

# Open MPI's compile (line 1) and link (line 2) flags, asked of mpicc once
# make deps has run: a missing mpicc is an error then, never a build
# without MPI.
$(MPI_FLAGS): | deps
	@mkdir -p $(@D)
	@command -v $(MPICC) >/dev/null 2>&1 || { echo "gnp: $(MPICC) not found; make deps installs it" \
	    "(openmpi-bin, libopenmpi-dev), or name another with MPICC=" >&2; exit 1; }
	$(Q){ $(MPICC) --showme:compile && $(MPICC) --showme:link; } > $@.tmp && mv $@.tmp $@
$(MPI_SRCS:%.c=$(B)/host/%.o): $(B)/host/%.o: %.c $(MPI_FLAGS) | deps
	@mkdir -p $(@D)
	$(call msg,CC-mpi,$<)
	$(Q)$(CC) $(HOST_CFLAGS) $$(sed -n 1p $(MPI_FLAGS)) $(DEPFLAGS) -c $< -o $@

gnp: $(GNP)

# The manual page, from the same specs as every --help (host_sim/cli/cli_help.h).
$(GNP_MAN): $(GNP)
	$(call msg,GEN,$@)
	$(Q)$(GNP) help --man > $@.tmp && mv $@.tmp $@

# `make install PREFIX=/usr/local DESTDIR=`: docs/install.md.  The data keep
# their paths relative to the project's root (a preset's
# host_sim/arenas/training.arena is DATADIR/host_sim/arenas/training.arena);
# scripts keep their execute bit.
install: $(GNP) $(GNP_MAN)
	install -d "$(DESTDIR)$(BINDIR)" "$(DESTDIR)$(MANDIR)" "$(DESTDIR)$(DATADIR)"
	install -m 755 $(GNP) "$(DESTDIR)$(BINDIR)/gnp"
	install -m 644 $(GNP_MAN) "$(DESTDIR)$(MANDIR)/gnp.1"
	@for f in $(INSTALL_DATA); do \
	  if [ -x $$f ]; then m=755; else m=644; fi; \
	  install -D -m $$m $$f "$(DESTDIR)$(DATADIR)/$$f" || exit 1; \
	done
	@echo "install: $(DESTDIR)$(BINDIR)/gnp, $(DESTDIR)$(MANDIR)/gnp.1, $(DESTDIR)$(DATADIR)/"

uninstall:
	rm -f "$(DESTDIR)$(BINDIR)/gnp" "$(DESTDIR)$(MANDIR)/gnp.1"
	rm -rf "$(DESTDIR)$(DATADIR)"

# ---- firmware images and emulation (firmware/port) --------------------------------------

# The trace format's users on the host include its headers from firmware/trace.
$(TRACE_USERS:%=$(B)/host/%.o): HOST_CFLAGS += -I$(TRACE)

# gnp --version names the commit it was built from: a header rewritten only
# when `git describe` changes, so nothing rebuilds otherwise (no git: unknown).
$(B)/host/gnp_version.h: FORCE
	@mkdir -p $(@D)
	@d=$$(git describe --always --dirty 2>/dev/null || echo unknown); \
	  printf '#define GNP_GIT_DESCRIPTION "%s"\n' "$$d" > $@.tmp; \
	  if cmp -s $@.tmp $@; then rm -f $@.tmp; else mv $@.tmp $@; fi
$(B)/host/host_sim/cli/cli_help.o: $(B)/host/gnp_version.h
$(B)/host/host_sim/cli/cli_help.o: HOST_CFLAGS += -I$(B)/host
# The build tree finds its data in the source tree it was built from (when
# the program runs from this build directory: host_sim/cli/cli_data.h).
$(B)/host/host_sim/cli/cli_data.o: HOST_CFLAGS += -DGNP_BUILD_DIR='"$(abspath $(B))"' \
    -DGNP_SOURCE_DIR='"$(CURDIR)"'
# cmd_train gives every MPI rank the build's description to compare.
$(B)/host/host_sim/cli/cmd_train.o: $(B)/host/gnp_version.h
$(B)/host/host_sim/cli/cmd_train.o: HOST_CFLAGS += -I$(B)/host
.PHONY: FORCE
FORCE:
$(TRACE_USERS:%=$(B)/test/%.o) $(B)/test/tests/test_trace.o $(B)/test/tests/test_trace_genome.o: \
    TEST_CFLAGS += -I$(TRACE)

# gnp_mem.c's loops must not be turned back into memcpy/memset calls.
$(B)/fw/%/firmware/port/gnp_mem.o: FW_EXTRA := -fno-tree-loop-distribute-patterns

define FW_OBJ_RULE
$(B)/fw/$(1)/%.o: %.c | deps
	@mkdir -p $$(@D)
	$$(call msg,CC-$(1),$$<)
	$$(Q)$$(FW_CC_$(1)) $$(FW_ARCH_$(1)) $$(FW_IMG_CFLAGS) $$(FW_CG_$(1)) $$(FW_EXTRA) $$(DEPFLAGS) -c $$< -o $$@
endef
$(foreach t,$(FW_TARGETS),$(eval $(call FW_OBJ_RULE,$(t))))

# $(1) target, $(2) tag, $(3) genome header, $(4) image: robot | replay | bench.
# Defines the image's ELF and its report (sizes, stack; budgets for the robot).
define FW_IMAGE_RULE
$(B)/fw/$(1)/$(2)/$(4).o: $(PORT)/$(FW_MAIN_$(4)).c $(3) | deps
	@mkdir -p $$(@D)
	$$(call msg,CC-$(1),$$@)
	$$(Q)$$(FW_CC_$(1)) $$(FW_ARCH_$(1)) $$(FW_IMG_CFLAGS) $$(FW_CG_$(1)) $$(FW_DEFS_$(4)) $$(FW_TAG_DEFS_$(2)) \
	    -DGNP_GENOME_HEADER='"$(abspath $(3))"' $$(DEPFLAGS) -c $$< -o $$@
$(B)/fw/$(1)/$(2)/$(4).elf: $(B)/fw/$(1)/$(2)/$(4).o $$(FW_SRCS_$(1):%.c=$(B)/fw/$(1)/%.o) \
    $$(FW_LD_$(1)) $(PORT)/gnp_sections.ld
	$$(call msg,LINK,$$@)
	$$(Q)$$(FW_CC_$(1)) $$(FW_ARCH_$(1)) $$(FW_LINK_$(1)) -Wl,-Map=$$(@:.elf=.map) \
	    $$(filter %.o,$$^) -lgcc -o $$@
$(B)/fw/$(1)/$(2)/$(4).report: $(B)/fw/$(1)/$(2)/$(4).elf $(FW_REPORT)
	$$(Q)$(PYTHON) $(FW_REPORT) --name "$(1) ($(FW_CPU_$(1)), $(4), $(2))" --elf $$< \
	    --size $$(FW_SIZE_$(1)) --nm $$(FW_NM_$(1)) $(or $(FW_INDIRECT_$(4)_$(1)),$(FW_INDIRECT_$(4))) \
	    $(if $(filter robot,$(1)),$(FW_ROBOT_LIMITS)) $$(FW_REPORT_ARGS_$(1)) \
	    $$(@:.report=.$(FW_CG_FILE_$(1))) $$(FW_SRCS_$(1):%.c=$(B)/fw/$(1)/%.$(FW_CG_FILE_$(1))) > $$@.tmp || \
	    { cat $$@.tmp; rm -f $$@.tmp; exit 1; }
	$$(Q)mv $$@.tmp $$@
endef

$(B)/emu/tools/test_trace_genome: $(B)/test/tests/test_trace_genome.o $(B)/test/tests/gnp_test_util.o \
    $(IO_SRCS:%.c=$(B)/test/%.o) $(B)/test/libgnp.a
	@mkdir -p $(@D)
	$(call msg,LINK,$@)
	$(Q)$(CC) $(SAN) $^ $(CMOCKA_LIBS) -lcjson -lm -o $@
$(SIMAVR_SEMIHOST): firmware/tools/simavr_semihost.c $(PORT)/gnp_semihost_ops.h | deps
	@mkdir -p $(@D)
	$(call msg,CC,$<)
	$(Q)$(CC) $(SIMAVR_CFLAGS) $< -o $@ -lsimavr
$(EMU_DIR)/genomes/emu-rand%.json: $(B)/emu/tools/test_trace_genome
	@mkdir -p $(@D)
	$(Q)$< random $* $@
$(EMU_DIR)/genomes/emu-worst.json: $(B)/emu/tools/test_trace_genome
	@mkdir -p $(@D)
	$(Q)$< worst $@
$(EMU_DIR)/genomes/%.h: $(EMU_DIR)/genomes/%.json $(GNP)
	$(Q)$(GNP) export $< -o $@
.PRECIOUS: $(EMU_DIR)/genomes/%.json $(EMU_DIR)/genomes/%.h

# Images: make firmware's and make firmware-bench's for GENOME, the emulator
# tests', the benchmark's.
$(eval $(call FW_IMAGE_RULE,robot,g-$(GENOME),$(GENOME_H),robot))
$(foreach t,$(FW_EMU_TARGETS),$(eval $(call FW_IMAGE_RULE,$(t),g-$(GENOME),$(GENOME_H),replay)))
$(foreach t,$(FW_EMU_TARGETS),$(eval $(call FW_IMAGE_RULE,$(t),g-$(GENOME),$(GENOME_H),bench)))
$(foreach g,emu-rand1 emu-rand2,$(foreach t,$(FW_EMU_TARGETS),\
    $(eval $(call FW_IMAGE_RULE,$(t),t-$(g),$(EMU_DIR)/genomes/$(g).h,replay))))
$(eval $(call FW_IMAGE_RULE,robot,t-emu-rand1,$(EMU_DIR)/genomes/emu-rand1.h,robot))
$(eval $(call FW_IMAGE_RULE,robotemu,t-emu-rand1,$(EMU_DIR)/genomes/emu-rand1.h,robot))
$(eval $(call FW_IMAGE_RULE,robotemu,g-$(GENOME),$(GENOME_H),robot))
$(eval $(call FW_IMAGE_RULE,robotemu,t-emu-rand1-median3,$(EMU_DIR)/genomes/emu-rand1.h,robot))
FW_TAG_DEFS_t-emu-rand1-median3 := -DGNP_ROBOT_MEDIAN3=1
$(foreach g,emu-rand1 emu-worst,$(foreach t,$(FW_EMU_TARGETS),\
    $(eval $(call FW_IMAGE_RULE,$(t),t-$(g),$(EMU_DIR)/genomes/$(g).h,bench))))

$(B)/test/tests/test_trace: $(B)/test/tests/test_trace.o $(B)/test/tests/gnp_test_util.o \
    $(TRACE_SRCS:%.c=$(B)/test/%.o) $(B)/test/host_sim/io/io_trace.o $(IO_SRCS:%.c=$(B)/test/%.o) \
    $(B)/test/libgnp.a
	$(call msg,LINK,$@)
	$(Q)$(CC) $(SAN) $^ $(CMOCKA_LIBS) -lcjson -lm -o $@

# The robot's board port and control loop on the host, every register
# access going to the register model of tests/test_port_kl02.c
# (-DGNP_KL02_HOST_MODEL); robot_main's main() is renamed for the test.
KL02_MODEL_GENOME := $(EMU_DIR)/genomes/emu-rand1.h
KL02_MODEL_DEFS    = -I$(PORT) -DGNP_KL02_HOST_MODEL -DGNP_GENOME_HEADER='"$(abspath $(KL02_MODEL_GENOME))"'
$(B)/kl02-model/port_kl02.o: $(PORT)/port_kl02.c | deps
	@mkdir -p $(@D)
	$(call msg,CC-model,$<)
	$(Q)$(CC) $(TEST_CFLAGS) $(KL02_MODEL_DEFS) $(DEPFLAGS) -c $< -o $@
$(B)/kl02-model/robot_main.o: $(PORT)/robot_main.c $(KL02_MODEL_GENOME) | deps
	@mkdir -p $(@D)
	$(call msg,CC-model,$<)
	$(Q)$(CC) $(TEST_CFLAGS) $(KL02_MODEL_DEFS) -Dmain=gnp_robot_main -Wno-missing-prototypes \
	    $(DEPFLAGS) -c $< -o $@
$(B)/test/tests/test_port_kl02.o: $(KL02_MODEL_GENOME)
$(B)/test/tests/test_port_kl02.o: TEST_CFLAGS += $(KL02_MODEL_DEFS)
$(B)/test/tests/test_port_kl02: $(B)/test/tests/test_port_kl02.o $(B)/test/tests/gnp_test_util.o \
    $(B)/kl02-model/port_kl02.o $(B)/kl02-model/robot_main.o $(B)/test/libgnp.a
	$(call msg,LINK,$@)
	$(Q)$(CC) $(SAN) $^ $(CMOCKA_LIBS) -lm -o $@

# The default genome is the one make train leaves; a fresh clone has it
# (genomes/trained.*), and without it make firmware trains first.
firmware: deps
	@if [ ! -f $(GENOME_H) ] && [ ! -f $(GENOME_H:.h=.json) ]; then \
	  if [ "$(GENOME)" = trained ]; then \
	    echo "make firmware: no genomes/trained.h yet: running make train first" >&2; \
	    $(MAKE) --no-print-directory train B=$(B) || exit 1; \
	  else \
	    echo "make firmware: no genome $(GENOME_H) (nor $(GENOME_H:.h=.json))" >&2; exit 2; \
	  fi; \
	fi
	@$(MAKE) --no-print-directory $(FW_REPORTS)
	@cat $(FW_REPORTS)

emu-test: deps $(EMU_TEST_PREREQS)
	@B=$(B) QEMU=$(QEMU) QEMU_RV32=$(QEMU_RV32) PYTHON=$(PYTHON) FW_ROBOT_LIMITS="$(FW_ROBOT_LIMITS)" \
	    SIMAVR_SEMIHOST=$(SIMAVR_SEMIHOST) tests/test_emu.sh

# make mutation (docs/testing.md): every mutation of tests/mutate.py's
# catalogue, one at a time on a temporary copy of the tree (this tree is
# never written), must be killed by the core's unit tests or by make
# emu-test; it prints the kill rate.  Each mutation rebuilds what it
# touches: about an hour on 2 shared cores, so it is not part of make test
# (which checks the catalogue's patterns and kills a sample of 3).
mutation: deps $(MUTATION_UNIT_TESTS) $(EMU_TEST_PREREQS)
	@$(MUTATION_ENV) nice -n 10 $(PYTHON) tests/mutate.py $(if $(MUTATIONS),--only $(MUTATIONS))

# make closed-loop: GENOME's robot firmware (robot_main.c on the emulated
# board of port_semihost.c) chooses the wheel speeds of a
# CLOSED_LOOP_STEPS-step implementation episode under QEMU, live, learning
# on; the trajectory CSV must equal the host run's byte for byte
# (host_sim/closed_loop.sh, docs/firmware.md "Closed loop").  make test
# runs the same on a test genome.
CLOSED_LOOP_STEPS ?= 3000
closed-loop: deps $(GNP)
	@if [ ! -f $(GENOME_H:.h=.json) ] || [ ! -f $(GENOME_H) ]; then \
	  echo "make closed-loop: needs $(GENOME_H:.h=.json) and $(GENOME_H) (make train, gnp export)" >&2; exit 2; \
	fi
	@$(MAKE) --no-print-directory $(B)/fw/robotemu/g-$(GENOME)/robot.elf
	@host_sim/closed_loop.sh $(GNP) $(GENOME_H:.h=.json) $(B)/fw/robotemu/g-$(GENOME)/robot.elf $(CLOSED_LOOP_STEPS)

$(B)/rv32/%.o: %.c | deps
	@mkdir -p $(@D)
	$(call msg,CC-rv32,$<)
	$(Q)$(RV_CC) $(RV_FLAGS) $(DEPFLAGS) -c $< -o $@
$(B)/rv32/$(PORT)/gnp_mem.o: RV_FLAGS += -fno-tree-loop-distribute-patterns

firmware-bench: deps $(GNP) $(BENCH_IMAGES) $(RV_OBJS) $(SIMAVR_SEMIHOST) \
    $(EMU_DIR)/genomes/emu-rand1.json $(EMU_DIR)/genomes/emu-worst.json
	@if [ -f $(GENOME_H:.h=.json) ]; then $(MAKE) --no-print-directory $(GENOME_BENCH_IMAGES); fi
	@if [ -f $(GENOME_H:.h=.json) ]; then g=$(GENOME); else g=; \
	  echo "firmware-bench: no $(GENOME_H:.h=.json): GENOME=$(GENOME) is not measured, only the tests' genomes" \
	       "(make train writes genomes/trained.json)"; \
	fi; \
	B=$(B) QEMU=$(QEMU) QEMU_RV32=$(QEMU_RV32) SIMAVR_SEMIHOST=$(SIMAVR_SEMIHOST) GENOME=$$g \
	    BENCH_STEPS=$(FW_BENCH_STEPS) tests/test_emu_bench.sh
	@$(RV_SIZE) -t $(FW_SRCS:%.c=$(B)/rv32/%.o) | \
	    awk '/TOTALS/ {printf "RISC-V rv32imc core (-Os): text %d, data %d, bss %d bytes\n", $$1, $$2, $$3}'
	@$(call median3_bytes,$(RV_NM),$(FW_SRCS:%.c=$(B)/rv32/%.o),RISC-V rv32imc)
	@# Linking proves the core needs nothing but itself, mem* and libgcc there too.
	$(Q)$(RV_CC) $(RV_FLAGS) -Wl,-e,gnp_agent_step $(RV_OBJS) -lgcc -o $(B)/rv32/core.elf
	@echo "RISC-V rv32imc core links with -nostdlib -lgcc: $(B)/rv32/core.elf"

# ---- experiments: implementation phase and reproduce (issue 5) --------------------------
#
# make reproduce RESULTS=<name>: the paper's experiment into results/<name>
# (host_sim/reproduce.sh says what each stage does).  Resumable: run it
# again after an interruption.

reproduce: deps $(GNP)
	$(REPRO_VARS) host_sim/reproduce.sh

# Every stage at a small scale: 3 minutes on 2 quiet cores (measured), 6 when shared.
reproduce-quick: deps $(GNP)
	$(MAKE) --no-print-directory reproduce RESULTS=$(if $(filter paper,$(RESULTS)),quick,$(RESULTS)) \
	  RUNS=$(or $(RUNS),10) GENERATIONS=$(or $(GENERATIONS),50) POPULATION=$(or $(POPULATION),150) \
	  REPS=$(or $(REPS),10)

# Remake the tables, figures and report of results/<name> from its files.
analysis: deps
	$(PYTHON) analysis/analyze.py results/$(RESULTS)

# make behaviour: does GENOME (default trained) follow walls?  It runs from
# every start of BEHAVIOUR_ARENA, learning on, noise on, BEHAVIOUR_REPS
# repetitions each, for 3000 steps.  It prints the behaviour metrics per start
# against the goal (analysis/behaviour.py) and draws the trajectories (seed 1)
# into $(B)/behaviour/.  A goal not met is reported, not a make failure.
behaviour: deps $(GNP)
	@mkdir -p $(B)/behaviour
	$(Q)$(GNP) eval -a $(BEHAVIOUR_ARENA) -r $(BEHAVIOUR_REPS) -o $(B)/behaviour/$(GENOME).csv \
	    $(GENOME_H:.h=.json) 2>/dev/null
	$(Q)rm -f $(B)/behaviour/$(GENOME)-*.csv
	$(Q)for s in $$(sed -n 's/^start \([^ ]*\).*/\1/p' $(BEHAVIOUR_ARENA)); do \
	  $(GNP) run -g $(GENOME_H:.h=.json) -a $(BEHAVIOUR_ARENA) --start $$s -n 3000 \
	    -o $(B)/behaviour/$(GENOME)-$$s.csv >/dev/null || exit 1; done
	$(Q)$(PYTHON) analysis/plot_trajectory.py $(B)/behaviour/$(GENOME)-*.csv \
	    -o $(B)/behaviour/$(GENOME).png
	@echo "behaviour: trajectories in $(B)/behaviour/$(GENOME).png"
	@# A goal not met is a finding (exit 1 of behaviour.py), not a failure of make.
	$(Q)$(PYTHON) analysis/behaviour.py $(B)/behaviour/$(GENOME).csv || [ $$? -eq 1 ]

# ---- the study (issue 10 item 4) ----------------------------------------------------------
#
# make study STUDY=name: the factorial study that configs/study_<name>.ini
# declares, trained, evaluated and reported into results/<name>/ by
# host_sim/study.py.  Resumable unit by unit: run it again after an
# interruption.  study-plan: the plan and its compute estimate;
# study-report: remake the report from the files.

study: deps $(GNP)
	$(PYTHON) host_sim/study.py configs/study_$(STUDY).ini --results results/study-$(STUDY) $(STUDY_FLAGS)
# Every stage of the study's design at a small scale (configs/study_quick.ini).
study-quick: deps $(GNP)
	$(PYTHON) host_sim/study.py configs/study_quick.ini --results results/study-quick $(STUDY_FLAGS)
study-plan: deps
	$(PYTHON) host_sim/study.py configs/study_$(STUDY).ini --results results/study-$(STUDY) --dry-run
study-report: deps
	$(PYTHON) analysis/study_report.py results/study-$(STUDY)

# ---- reports ------------------------------------------------------------------------------

$(B)/host/tools/gnp_sizes: tests/gnp_sizes.c $(B)/host/libgnp.a
	@mkdir -p $(@D)
	$(Q)$(CC) $(HOST_CFLAGS) $^ -o $@

# The agent's size on the target itself (pointers are 4 bytes there): the
# size of an object declared as sizeof(gnp_agent_t) bytes, read back by nm.
$(B)/arm/tools/agent_size.o: firmware/include/gnp/gnp_agent.h | deps
	@mkdir -p $(@D)
	$(Q)printf '#include "gnp/gnp_agent.h"\nconst char gnp_agent_size[sizeof(gnp_agent_t)] = {0};\n' | \
	  $(ARM_CC) $(ARM_CFLAGS) -x c -c - -o $@

# The same on AVR, whose 16-bit int and byte alignment pack it tighter.
$(B)/avr/tools/agent_size.o: firmware/include/gnp/gnp_agent.h | deps
	@mkdir -p $(@D)
	$(Q)printf '#include "gnp/gnp_agent.h"\nconst char gnp_agent_size[sizeof(gnp_agent_t)] = {0};\n' | \
	  $(AVR_CC) $(FW_ARCH_avr) $(STRICT) $(FW_INC) -x c -c - -o $@

sizes: $(B)/host/tools/gnp_sizes $(B)/arm/libgnp.a $(B)/arm/tools/agent_size.o $(B)/avr/tools/agent_size.o
	@$(B)/host/tools/gnp_sizes
	@hex=$$($(ARM_NM) -S $(B)/arm/tools/agent_size.o | awk '/gnp_agent_size/ {print $$2}'); \
	  printf 'agent state on Cortex-M0+: %d bytes RAM\n' "0x$$hex"
	@hex=$$($(AVR_NM) -S $(B)/avr/tools/agent_size.o | awk '/gnp_agent_size/ {print $$2}'); \
	  printf 'agent state on AVR: %d bytes RAM\n' "0x$$hex"
	@$(ARM_SIZE) -t $(B)/arm/libgnp.a | awk '/TOTALS/ {printf "Cortex-M0+ core: text %d, data %d, bss %d bytes\n", $$1, $$2, $$3}'
	@$(call median3_bytes,$(ARM_NM),$(B)/arm/libgnp.a,Cortex-M0+)

# `make docs-figures`: the sizes and instruction counts the docs quote, in
# their marked blocks, and docs/bench-figures.txt, written again from the
# targets that measure them (tests/docs_figures.py says which); make test
# fails when a committed block differs (tests/test_docs_figures.sh).  With
# DOCS_FIGURES_TRAIN=0 the trainer's workloads keep their committed figures
# instead of being measured again by make bench-train (about 6 minutes).
docs-figures: deps $(GNP)
	@B=$(B) MAKE=$(MAKE) $(PYTHON) tests/docs_figures.py --write --build $(B) \
	    $(if $(filter 1,$(DOCS_FIGURES_TRAIN)),--train)

# ---- lint (docs/lint.md) ------------------------------------------------------------------
#
# One report a tool and translation unit; a report holds the tool's
# findings (none when clean) and a line of its own when the tool itself
# failed.  tests/lint_summary.sh counts them: make lint fails on any
# finding, make test counts each tool and tree as a test (tests/test_lint.sh).

# $(call lint_tidy,SOURCE,FLAGS), a recipe line: the report $@ of clang-tidy on SOURCE.
lint_tidy = mkdir -p $(@D); $(CLANG_TIDY) $(1) $(2) > $@.tmp 2> $@.log; rc=$$?; \
	    [ $$rc -eq 0 ] || echo "$(1):0:0: error: clang-tidy exited $$rc (see $@.log) [lint-tool]" >> $@.tmp; \
	    mv $@.tmp $@
$(B)/lint/cppcheck-firmware.txt: $(FW_LINT_SRCS) $(LINT_FW_HDRS) $(LINT_MISRA_SUPP) $(LINT_GENOME_H) | deps
	@mkdir -p $(@D)
	$(call msg,CPPCHECK,firmware)
	$(Q)$(CPPCHECK) $(CPPCHECK_FLAGS) $(FW_LINT_SRCS) 2> $@.tmp; rc=$$?; \
	    [ $$rc -eq 0 ] || echo "cppcheck:0:0:error:lint-tool:cppcheck exited $$rc" >> $@.tmp; mv $@.tmp $@
$(LINT_FW_REPORTS): $(B)/lint/tidy/%.txt: %.c $(LINT_FW_HDRS) $(LINT_TIDY_FW) $(LINT_GENOME_H) | deps
	$(call msg,TIDY,$<)
	$(Q)$(call lint_tidy,$<,$(TIDY_FW_FLAGS))
# A host report is remade when its object is: the object's dependency file
# knows its headers.
$(filter-out %/sim_zig_gen.txt %/sim_box2d.txt %/dist_mpi.txt,$(LINT_HOST_REPORTS)): \
    $(B)/lint/tidy/%.txt: $(B)/host/%.o $(LINT_TIDY_HOST)
	$(call msg,TIDY,$*.c)
	$(Q)$(call lint_tidy,$*.c,$(TIDY_HOST_FLAGS))
$(B)/lint/tidy/host_sim/dist/dist_mpi.txt: $(B)/host/host_sim/dist/dist_mpi.o $(LINT_TIDY_HOST)
	$(call msg,TIDY,$(MPI_SRCS))
	$(Q)$(call lint_tidy,$(MPI_SRCS),$(TIDY_HOST_FLAGS) $$(sed -n 1p $(MPI_FLAGS)))
$(B)/lint/tidy/host_sim/sim/sim_box2d.txt: $(B)/host/host_sim/sim/sim_box2d.o $(LINT_TIDY_HOST)
	$(call msg,TIDY,$(SIM_CXX_SRCS))
	$(Q)$(call lint_tidy,$(SIM_CXX_SRCS),$(TIDY_CXX_FLAGS))
$(B)/lint/tidy/host_sim/sim/sim_zig_gen.txt: host_sim/sim/sim_zig_gen.c $(LINT_TIDY_HOST) | deps
	$(call msg,TIDY,$<)
	$(Q)$(call lint_tidy,$<,$(TIDY_HOST_FLAGS))

# The tools and their flags, for tests/test_lint.sh's check that a planted
# finding is reported (each value quoted for the shell).
lint_sq = '$(subst ','\'',$(1))'
$(B)/lint/flags.sh: Makefile
	@mkdir -p $(@D)
	$(Q){ for v in CPPCHECK=$(call lint_sq,$(call lint_sq,$(CPPCHECK))) \
	      CPPCHECK_FLAGS=$(call lint_sq,$(call lint_sq,$(CPPCHECK_FLAGS))) \
	      CLANG_TIDY=$(call lint_sq,$(call lint_sq,$(CLANG_TIDY))) \
	      TIDY_FW_FLAGS=$(call lint_sq,$(call lint_sq,$(TIDY_FW_FLAGS))) \
	      TIDY_HOST_FLAGS=$(call lint_sq,$(call lint_sq,$(TIDY_HOST_FLAGS))); do printf '%s\n' "$$v"; done; } > $@

.PHONY: lint coverage
lint: deps $(LINT_REPORTS)
	@tests/lint_summary.sh $(B)/lint

# ---- coverage (docs/lint.md) ----------------------------------------------------------------

coverage: deps
	@$(MAKE) --no-print-directory B=$(COV_B) COVERAGE=1 coverage-bins
	@B=$(COV_B) OUT=$(COV_OUT) tests/coverage.sh $(patsubst $(B)/%,$(COV_B)/%,$(COV_TEST_BINS))
# The instrumented builds, in COV_B (make coverage and tests/test_coverage.sh
# run them with COVERAGE=1).
.PHONY: coverage-bins coverage-core-bins
coverage-bins: $(COV_TEST_BINS)
coverage-core-bins: $(COV_CORE_BINS)
.PHONY: print-coverage-core-bins
print-coverage-core-bins:
	@echo $(COV_CORE_BINS)

# ---- checks of the build itself (docs/build.md) ---------------------------------------------
#
# Neither is part of make test.  check-targets: every target of make help
# from a fresh clone of HEAD with an empty build/, at a small scale where
# the target is long.  check-fresh-machine: the README's two commands in a
# Debian 12 minbase chroot (root only; 10-15 minutes on 2 cores).

check-targets:
	@CHECK_JOBS=$(CHECK_JOBS) CHECK_LOGS=$(B)/check-targets tests/check_targets.sh

check-fresh-machine:
	@$(call need_pkgs,check-fresh-machine,$(FRESH_PKGS))
	@FRESH_ROOT=$(FRESH_ROOT) FRESH_SUITE=$(FRESH_SUITE) FRESH_MIRROR=$(FRESH_MIRROR) \
	  FRESH_SECURITY=$(FRESH_SECURITY) tests/check_fresh_machine.sh

# --one-file-system: never descend into a mount (a chroot of
# check-fresh-machine has /dev bind-mounted while it runs).
clean:
	rm -rf --one-file-system $(B)

# The compilers' dependency files (-MMD), not those of a chroot's files.
-include $(shell find $(B) -path $(FRESH_ROOT) -prune -o -type f -name '*.d' -print 2>/dev/null)
