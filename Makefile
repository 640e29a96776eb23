# bpsim - beam-pendulum-cable transient simulator.  Plain GNU make; see README.md.
#
#   make run      deps + build + run cases/paper.ini into out/paper/ (CSV, JSON, PNG)
#   make check    deps + build + every test
#   make test T=NAME   one suite (tests/test_NAME.c or tests/test_NAME.sh)
#   make deps     apt-get install the Debian packages that are missing (silent otherwise)
#   make sanitize ASan+UBSan build of everything, then the test suite
#   make bench    benchmarks (ratios measured in one run)
#   make install  PREFIX=/usr/local DESTDIR= (docs/install.md); make uninstall

CC      ?= gcc
BUILD   ?= build
OPT     ?= -O2 -g

# -- warnings, grouped ------------------------------------------------------
WARN_BASE  = -Wall -Wextra -Werror
WARN_EXTRA = -Wshadow -Wpointer-arith -Wstrict-prototypes -Wmissing-prototypes \
             -Wformat=2 -Wundef -Wvla
WARN       = $(WARN_BASE) $(WARN_EXTRA)

# MPI=1: bpsim sweep's MPI task farm (OpenMPI); build it in its own BUILD directory
ifeq ($(MPI),1)
CC       = mpicc
CPPFLAGS += -DBPSIM_MPI
DEB_PKGS_MPI = libopenmpi-dev openmpi-bin
endif

CPPFLAGS += -Iinclude -Isrc -I/usr/include/suitesparse -D_DEFAULT_SOURCE
# generated header dependencies (BUILD/**/*.d, included below)
DEPFLAGS  = -MMD -MP
# -fPIC everywhere: the same objects make libbpsim.a, libbpsim.so and the executable
CFLAGS   += -std=c11 $(OPT) -fPIC $(WARN) $(XCFLAGS)
LDLIBS   += -lsundials_cvode -lsundials_arkode -lsundials_nvecserial \
            -lsundials_sunmatrixdense -lsundials_sunlinsoldense \
            -lsundials_sunmatrixsparse -lsundials_sunlinsolklu -lklu \
            -lsundials_sunnonlinsolnewton -lsundials_sunnonlinsolfixedpoint \
            -llapacke -lopenblas -linih -lcjson -lm

# -- Debian packages the build, the tests and the plots need ----------------
DEB_PKGS = libsundials-dev libsuitesparse-dev liblapacke-dev libopenblas-dev \
           libinih-dev libcjson-dev gnuplot-nox parallel python3-numpy $(DEB_PKGS_MPI)

# -- the version: written once, in the public header ---------------------------
VERSION  := $(shell sed -n 's/^\#define BPSIM_VERSION "\(.*\)"/\1/p' include/bpsim/bpsim.h)
SOMAJOR  := $(shell sed -n 's/^\#define BPSIM_VERSION_MAJOR \([0-9]*\)/\1/p' include/bpsim/bpsim.h)

# -- sources ------------------------------------------------------------------
# the library: src/LAYER/*.c but src/cli (docs/architecture.md); the command layer:
# src/cli/*.c, only in
# the executable
LIB_SRC   = $(filter-out src/cli/%,$(wildcard src/*/*.c))
LIB_OBJ   = $(LIB_SRC:src/%.c=$(BUILD)/obj/%.o)
LIB       = $(BUILD)/libbpsim.a
CLI_SRC   = $(wildcard src/cli/*.c)
CLI_OBJ   = $(CLI_SRC:src/%.c=$(BUILD)/obj/%.o)
SONAME    = libbpsim.so.$(SOMAJOR)
SO        = $(BUILD)/libbpsim.so.$(VERSION)
BIN       = $(BUILD)/bpsim
SUP_SRC   = $(wildcard tests/support/*.c)
SUP_OBJ   = $(SUP_SRC:tests/support/%.c=$(BUILD)/obj/support/%.o)
TEST_SRC  = $(wildcard tests/test_*.c)
TEST_BIN  = $(TEST_SRC:tests/%.c=$(BUILD)/tests/%)
TEST_SH   = $(wildcard tests/test_*.sh)
DEPS      = $(LIB_OBJ:.o=.d) $(CLI_OBJ:.o=.d) $(SUP_OBJ:.o=.d) $(TEST_BIN:=.d)

# make test T=NAME: only the suite NAME (test_NAME or NAME: a tests/*.c binary or a
# tests/*.sh script), e.g. make test T=cli
ifdef T
RUN_BIN   = $(filter $(BUILD)/tests/$(T) $(BUILD)/tests/test_$(T),$(TEST_BIN))
RUN_SH    = $(filter tests/$(T).sh tests/test_$(T).sh,$(TEST_SH))
ifeq ($(RUN_BIN)$(RUN_SH),)
$(error T=$(T): no such test suite (tests/test_*.c, tests/test_*.sh))
endif
else
RUN_BIN   = $(TEST_BIN)
RUN_SH    = $(TEST_SH)
endif

.PHONY: all deps deps-qa run check test sanitize valgrind bench fuzz fuzz-replay clean plots \
        install uninstall
# an LD_PRELOAD library that makes large allocations fail (out-of-memory tests)
FAILALLOC = $(BUILD)/tests/failalloc.so
all: $(BIN) $(SO) $(BUILD)/bpsim.1 $(TEST_BIN) $(FAILALLOC)

# Quality-gate tools (make valgrind, make fuzz), installed by those targets when missing.
DEB_PKGS_QA = valgrind clang libclang-rt-14-dev

deps-qa:
	@$(MAKE) --no-print-directory deps DEB_PKGS="$(DEB_PKGS) $(DEB_PKGS_QA)"

deps:
	@missing=""; for p in $(DEB_PKGS); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q 'ok installed' || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  echo "bpsim: installing missing Debian packages:$$missing"; \
	  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $$missing; \
	fi

$(BUILD)/obj/%.o: src/%.c
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS) $(DEPFLAGS) $(CFLAGS) -c $< -o $@
$(BUILD)/obj/support/%.o: tests/support/%.c | $(BUILD)/obj/support
	$(CC) $(CPPFLAGS) $(DEPFLAGS) -Itests $(CFLAGS) -c $< -o $@
$(LIB): $(LIB_OBJ)
	rm -f $@; $(AR) rcs $@ $^
# the shared library exports the public interface only (bpsim.h: bpsim_*)
$(SO): $(LIB_OBJ) src/api/libbpsim.map
	$(CC) $(CFLAGS) -shared -Wl,-soname,$(SONAME) -Wl,--version-script=src/api/libbpsim.map \
	  $(LIB_OBJ) $(LDLIBS) -o $@
	ln -sf $(notdir $@) $(BUILD)/$(SONAME)
	ln -sf $(SONAME) $(BUILD)/libbpsim.so
$(BIN): $(CLI_OBJ) $(LIB)
	$(CC) $(CFLAGS) $(CLI_OBJ) $(LIB) $(LDLIBS) -o $@
# the manual page, generated from the tables of bpsim help and bpsim keys (tests/test_man.sh)
$(BUILD)/bpsim.1: $(BIN)
	$(BIN) help --man > $@.tmp && mv $@.tmp $@
$(BUILD)/tests/%: tests/%.c $(LIB) $(SUP_OBJ) | $(BUILD)/tests
	$(CC) $(CPPFLAGS) $(DEPFLAGS) -MF $@.d -MT $@ -Itests $(CFLAGS) $< $(SUP_OBJ) $(LIB) \
	  $(LDLIBS) -o $@
$(FAILALLOC): tests/preload/failalloc.c | $(BUILD)/tests
	$(CC) -std=c11 -O2 -fPIC -shared $(WARN) $< -o $@ -ldl
$(BUILD)/obj $(BUILD)/obj/cli $(BUILD)/obj/support $(BUILD)/tests:
	mkdir -p $@
-include $(DEPS)

run: deps
	$(MAKE) --no-print-directory $(BIN)
	$(BIN) run cases/paper.ini -o out/paper
	$(BIN) run cases/paper-gravity.ini -o out/paper-gravity
	$(BIN) run cases/lone-beam.ini -o out/lone-beam
	$(BIN) modes cases/modes-fig2.ini -o out/modes-fig2
	$(BIN) modes --kappa-o 0.05:10:400 --mu-r 50 --modes 3 -o out/modes-fig3-mu50
	$(BIN) modes --kappa-o 0.05:10:400 --mu-r 5 --modes 3 -o out/modes-fig3-mu5
	$(BIN) modes --kappa-o 0.05:10:400 --mu-r 50 --modes 3 --gravity hanging \
	  -o out/modes-fig3-mu50-hanging
	$(BIN) run cases/cable-fig7.ini -o out/cable-fig7
	$(BIN) run cases/cable-fig7.ini --set cable.paper_projection=true -o out/cable-fig7-paper
	$(BIN) run cases/axial-fig9.ini -o out/axial-fig9
	$(BIN) compare cases/coupling-fig8.ini --delays 0,0.001,0.01 -o out/coupling-fig8-compare
	sh scripts/plot-compare.sh out/coupling-fig8-compare
	$(BIN) sweep cases/stiffness-sweep.ini --vary beam.kappa_o=log:0.2:10:60 \
	  --vary beam.mu_r=50,5 --no-progress -o out/stiffness-sweep
	sh scripts/plot-sweep.sh out/stiffness-sweep
	$(BIN) run cases/record.ini -o out/record
	$(BIN) run cases/crane-move.ini -o out/crane-move
	sh scripts/plot-motion.sh out/record out/crane-move
	sh scripts/plot-all.sh out
	sh scripts/plot-gravity.sh out

check: deps
	$(MAKE) --no-print-directory all
	$(MAKE) --no-print-directory test

# the C tests run the library with one BLAS thread, as bpsim runs (docs/reliability.md
# §10), so what they compute in-process is what the executable computes
test: $(BIN) $(SO) $(RUN_BIN) $(FAILALLOC)
	@fail=0; for t in $(RUN_BIN); do \
	  echo "== $$t"; OPENBLAS_NUM_THREADS=1 $$t || { echo "FAILED: $$t"; fail=1; }; \
	done; \
	for s in $(RUN_SH); do \
	  echo "== $$s"; BPSIM=$(BIN) BPSIM_XCFLAGS="$(XCFLAGS)" BP_FAILALLOC=$(FAILALLOC) sh $$s || \
	    { echo "FAILED: $$s"; fail=1; }; \
	done; \
	if [ $$fail -ne 0 ]; then echo "bpsim: some tests FAILED"; exit 1; fi; \
	echo "bpsim: all tests passed"

sanitize: deps
	$(MAKE) --no-print-directory BUILD=build-san OPT="-O1 -g" \
	  XCFLAGS="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all" \
	  test

# Benchmarks (not part of check; about 4 min on 2 cores): ratios measured in one run,
# best of >= 3 interleaved repetitions -> out/bench/bench.md (docs/bench.md)
bench: deps
	BUILD=$(BUILD) CC=$(CC) sh scripts/bench.sh

# libFuzzer targets (clang) for the case parser, --set and a whole run: SECONDS per target;
# 0 only replays the seed corpora and regressions under ASan + UBSan (tests/fuzz/run.sh).
FUZZ_SECONDS ?= 60
fuzz: deps-qa
	sh tests/fuzz/run.sh $(FUZZ_SECONDS)
fuzz-replay: deps-qa
	sh tests/fuzz/run.sh 0

# Every shipped case under valgrind (modes-* cases through `modes`, the others through `run`).
valgrind: deps-qa
	$(MAKE) --no-print-directory $(BIN)
	@command -v valgrind >/dev/null || { echo "valgrind not found"; exit 1; }
	@set -e; for c in cases/*.ini; do \
	  case $$c in cases/modes-*) cmd=modes;; *) cmd=run;; esac; \
	  echo "== valgrind bpsim $$cmd $$c"; \
	  OPENBLAS_NUM_THREADS=1 valgrind -q --error-exitcode=1 --leak-check=full --errors-for-leak-kinds=definite,indirect \
	    $(BIN) $$cmd $$c -o $(BUILD)/valgrind/$$(basename $$c .ini) >/dev/null; \
	done; echo "bpsim: valgrind clean"

# Install into $(DESTDIR)$(PREFIX) (layout: docs/install.md); uninstall removes exactly
# the files the install listed in share/bpsim/install-manifest.txt.
PREFIX  ?= /usr/local
DESTDIR ?=
install: $(BIN) $(LIB) $(SO) $(BUILD)/bpsim.1
	BUILD=$(BUILD) VERSION=$(VERSION) SONAME=$(SONAME) LDLIBS="$(LDLIBS)" \
	  sh scripts/install.sh install "$(DESTDIR)" "$(PREFIX)"
uninstall:
	sh scripts/install.sh uninstall "$(DESTDIR)" "$(PREFIX)"

clean:
	rm -rf build build-san build-fuzz build-mpi out
.SECONDARY:
