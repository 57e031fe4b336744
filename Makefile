# ridefrf — C11, libc and libm only.
PREFIX  ?= /usr/local
DESTDIR ?=
CC      ?= cc
CFLAGS  ?= -O2 -g
CXXFLAGS ?= -O2 -g
# C++ compiler of tests/test_cxx.cpp: clang++ beside clang, else g++
ifeq ($(origin CXX),default)
CXX = $(if $(findstring clang,$(CC)),clang++,g++)
endif
BUILD   ?= build

WARN = -std=c11 -Wall -Wextra -Wpedantic -Wconversion -Wshadow \
       -Wstrict-prototypes -Wmissing-prototypes -Wcast-qual -Wwrite-strings
ifeq ($(WERROR),1)
WARN += -Werror
endif
ifeq ($(SANITIZE),1)
SAN = -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
# clang's pointer-overflow check makes the batch kernels' straight-line
# pointer arithmetic take minutes to compile (frf_batch.c: over 4 CPU minutes
# per target clone, 27 s without it); ASan still checks every access there.
ifneq ($(findstring clang,$(CC)),)
$(BUILD)/src/engine/frf_batch.o: SAN += -fno-sanitize=pointer-overflow
endif
endif
# -pthread: the work pool (src/core/parallel.c) runs on POSIX threads
FINAL_CFLAGS  = $(WARN) $(CFLAGS) $(SAN) -pthread -D_POSIX_C_SOURCE=200809L -Iinclude -Isrc
FINAL_LDFLAGS = $(LDFLAGS) $(SAN) -pthread
LIBS = -lm

# MAJOR.MINOR.PATCH from the header, the one place it is written
VERSION := $(shell sed -n 's/^\#define RIDEFRF_VERSION_STRING "\([0-9.]*\)".*/\1/p' include/ridefrf/version.h)

LAYERS   = core vehicle engine ride rig measure diagnose
LIB_SRC  = $(foreach l,$(LAYERS),$(wildcard src/$(l)/*.c))
CLI_SRC  = $(wildcard src/cli/*.c)
TEST_SRC = $(wildcard tests/test_*.c)
LIB_OBJ  = $(LIB_SRC:%.c=$(BUILD)/%.o)
CLI_OBJ  = $(CLI_SRC:%.c=$(BUILD)/%.o)
TESTS    = $(TEST_SRC:tests/%.c=$(BUILD)/tests/%) $(BUILD)/tests/test_cxx
LIB      = $(BUILD)/libridefrf.a
# the shared library (ELF): real name, soname (MAJOR), link name
SONAME   = libridefrf.so.$(firstword $(subst ., ,$(VERSION)))
SHLIB    = $(BUILD)/libridefrf.so.$(VERSION)
BIN      = $(BUILD)/ridefrf

.PHONY: all test bench plots install uninstall clean check-layers
all: $(BIN) $(SHLIB)

# -MMD -MP: every object depends on the headers it includes. -fPIC: the same
# objects go into the static and the shared library.
$(BUILD)/%.o: %.c
	@mkdir -p $(dir $@)
	$(CC) $(FINAL_CFLAGS) -fPIC -MMD -MP -c $< -o $@

$(LIB): $(LIB_OBJ)
	@rm -f $@
	$(AR) rcs $@ $^

$(SHLIB): $(LIB_OBJ)
	$(CC) -shared -Wl,-soname,$(SONAME) $(FINAL_LDFLAGS) -o $@ $^ $(LIBS)
	ln -sf $(notdir $@) $(BUILD)/$(SONAME)
	ln -sf $(SONAME) $(BUILD)/libridefrf.so

$(BIN): $(CLI_OBJ) $(LIB)
	$(CC) $(FINAL_LDFLAGS) -o $@ $(CLI_OBJ) $(LIB) $(LIBS)

$(BUILD)/tests/%: tests/%.c $(LIB)
	@mkdir -p $(dir $@)
	$(CC) $(FINAL_CFLAGS) -MMD -MP -Itests $(FINAL_LDFLAGS) -o $@ $< $(LIB) $(LIBS)

# against the shared library, found beside the build's tests by the run path
$(BUILD)/tests/test_shared: tests/test_shared.c $(SHLIB)
	@mkdir -p $(dir $@)
	$(CC) $(FINAL_CFLAGS) -MMD -MP -Itests $(FINAL_LDFLAGS) -o $@ $< \
	    -L$(BUILD) -lridefrf -Wl,-rpath,'$$ORIGIN/..' $(LIBS)

# The public headers from C++ (CXX, g++ by default; clang++ with CC=clang):
# always -Werror, so a header that is not clean C++11 fails the suite.
$(BUILD)/tests/test_cxx: tests/test_cxx.cpp $(LIB)
	@mkdir -p $(dir $@)
	$(CXX) -std=c++11 -Wall -Wextra -Wpedantic -Werror $(CXXFLAGS) $(SAN) -pthread -Iinclude \
	    -Itests -MMD -MP $(FINAL_LDFLAGS) -o $@ $< $(LIB) $(LIBS)

# tests/headers.sh compiles each public header alone with $(CC) and $(CXX).
test: $(BIN) $(SHLIB) $(TESTS)
	@CC="$(CC)" CXX="$(CXX)" bash tests/run.sh $(BUILD)

# No layer includes a higher one (src/LAYER/ and include/ridefrf/; see
# scripts/check-layers.sh for the order).
check-layers:
	@sh scripts/check-layers.sh

# The benchmark is built with the library's flags (no -march: the kernels
# dispatch at run time) and times every engine path against a dense-LU
# baseline in the same binary; see bench/README.md.
BENCH = $(BUILD)/bench/bench
$(BENCH): bench/bench.c $(LIB)
	@mkdir -p $(dir $@)
	$(CC) $(FINAL_CFLAGS) -MMD -MP $(FINAL_LDFLAGS) -o $@ bench/bench.c $(LIB) $(LIBS)

bench: $(BIN) $(BENCH)
	$(BENCH) $(BIN) examples

# PNGs of every example and seed reproduction in $(BUILD)/plots (needs
# gnuplot; see scripts/plots.sh). CI checks them with tests/plots.sh.
plots: $(BIN)
	sh scripts/plots.sh $(BUILD)

install: $(BIN) $(LIB) $(SHLIB)
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/lib $(DESTDIR)$(PREFIX)/include/ridefrf $(DESTDIR)$(PREFIX)/lib/pkgconfig
	install -m 755 $(BIN) $(DESTDIR)$(PREFIX)/bin/ridefrf
	install -m 644 $(LIB) $(DESTDIR)$(PREFIX)/lib/libridefrf.a
	install -m 755 $(SHLIB) $(DESTDIR)$(PREFIX)/lib/
	ln -sf $(notdir $(SHLIB)) $(DESTDIR)$(PREFIX)/lib/$(SONAME)
	ln -sf $(SONAME) $(DESTDIR)$(PREFIX)/lib/libridefrf.so
	install -m 644 include/ridefrf/*.h $(DESTDIR)$(PREFIX)/include/ridefrf/
	sed -e 's|@PREFIX@|$(PREFIX)|g' -e 's|@VERSION@|$(VERSION)|g' ridefrf.pc.in > $(DESTDIR)$(PREFIX)/lib/pkgconfig/ridefrf.pc

uninstall:
	rm -f $(DESTDIR)$(PREFIX)/bin/ridefrf $(DESTDIR)$(PREFIX)/lib/libridefrf.a $(DESTDIR)$(PREFIX)/lib/pkgconfig/ridefrf.pc
	rm -f $(DESTDIR)$(PREFIX)/lib/$(notdir $(SHLIB)) $(DESTDIR)$(PREFIX)/lib/$(SONAME) $(DESTDIR)$(PREFIX)/lib/libridefrf.so
	rm -rf $(DESTDIR)$(PREFIX)/include/ridefrf

clean:
	rm -rf $(BUILD)

# ---- fuzzing (tests/fuzz/README.md) ----------------------------------------
# libFuzzer harnesses built with clang, -fsanitize=fuzzer,address,undefined;
# `make fuzz` runs each for FUZZ_SECONDS on a scratch copy of its seed corpus
# (tests/fuzz/corpus/<target>/ is only read) and ends with one
# "N passed, M failed" line (one check per harness). Crash inputs are left in
# $(BUILD)/fuzz/<target>-crash-*: add them to the corpus, where
# tests/test_fuzz_corpus.c replays them in `make test`.
FUZZ_CC      ?= clang
FUZZ_SECONDS ?= 30
FUZZ_TARGETS  = model measured table timeseries
# -O0: with -O1 clang 14 + UBSan spends minutes on frf.c's batch kernels.
FUZZ_FLAGS    = -std=c11 -g -O0 -fsanitize=address,undefined -fno-sanitize-recover=all \
                -fno-omit-frame-pointer -DRF_NO_TARGET_CLONES -pthread -D_POSIX_C_SOURCE=200809L \
                -Iinclude -Isrc -Itests/fuzz
FUZZ_OBJ      = $(LIB_SRC:%.c=$(BUILD)/fuzz/obj/%.o)
FUZZ_BIN      = $(FUZZ_TARGETS:%=$(BUILD)/fuzz/fuzz_%)

$(BUILD)/fuzz/obj/%.o: %.c
	@mkdir -p $(dir $@)
	$(FUZZ_CC) $(FUZZ_FLAGS) -MMD -MP -fsanitize=fuzzer-no-link -c $< -o $@

$(BUILD)/fuzz/fuzz_%: tests/fuzz/fuzz_%.c $(FUZZ_OBJ)
	$(FUZZ_CC) $(FUZZ_FLAGS) -MMD -MP -fsanitize=fuzzer -o $@ $< $(FUZZ_OBJ) -lm

.PHONY: fuzz fuzz-build
fuzz-build: $(FUZZ_BIN)

fuzz: $(FUZZ_BIN)
	@p=0; f=0; for t in $(FUZZ_TARGETS); do \
	    mkdir -p $(BUILD)/fuzz/corpus-$$t; \
	    if $(BUILD)/fuzz/fuzz_$$t -max_total_time=$(FUZZ_SECONDS) -timeout=10 \
	         -rss_limit_mb=2048 -max_len=8192 -print_final_stats=1 \
	         -artifact_prefix=$(BUILD)/fuzz/$$t- $(BUILD)/fuzz/corpus-$$t \
	         tests/fuzz/corpus/$$t >$(BUILD)/fuzz/$$t.log 2>&1; then \
	        p=$$((p + 1)); echo "fuzz_$$t: ok ($$(grep -m1 'stat::number_of_executed_units' \
	            $(BUILD)/fuzz/$$t.log | awk '{print $$2}') runs in $(FUZZ_SECONDS) s)"; \
	    else f=$$((f + 1)); echo "fuzz_$$t: FAILED, see $(BUILD)/fuzz/$$t.log"; \
	        tail -30 $(BUILD)/fuzz/$$t.log; fi; \
	done; echo "$$p passed, $$f failed"; [ $$f -eq 0 ]

-include $(LIB_OBJ:.o=.d) $(CLI_OBJ:.o=.d) $(TESTS:=.d) $(BENCH).d $(FUZZ_OBJ:.o=.d) $(FUZZ_BIN:=.d)
