# gearscope - build, test, demo, benchmark, install.
# Every library comes through pkg-config; `make demo` and `make check` first
# install whatever Debian packages are missing (tools/deps.sh).

VERSION  := 0.1.0
PREFIX   ?= /usr/local
DESTDIR  ?=
BINDIR    = $(DESTDIR)$(PREFIX)/bin
MANDIR    = $(DESTDIR)$(PREFIX)/share/man/man1
DATADIR   = $(DESTDIR)$(PREFIX)/share/gearscope

CC       ?= cc
PKGS     := gsl fftw3 readline ncursesw matio sndfile zlib
CFLAGS   ?= -O2 -g
CFLAGS   += -std=c11 -Wall -Wextra -MMD -MP -DGS_VERSION='"$(VERSION)"'
CPPFLAGS += $(shell pkg-config --cflags $(PKGS) 2>/dev/null)
LDLIBS   += $(shell pkg-config --libs $(PKGS) 2>/dev/null) -lm

B        := build
LIB_SRC  := $(filter-out src/main.c,$(wildcard src/*.c))
LIB_OBJ  := $(LIB_SRC:src/%.c=$(B)/%.o)
UNIT_SRC := $(wildcard tests/unit/*.c)
UNIT_OBJ := $(UNIT_SRC:tests/unit/%.c=$(B)/unit/%.o)
# the fuzz targets' entry points, replayed on fuzz/regress/ by the unit tests
FUZZ_SRC := $(wildcard fuzz/fuzz_*.c)
UNIT_FUZZ_OBJ := $(FUZZ_SRC:fuzz/%.c=$(B)/unit/%.o)

.PHONY: all check check-sanitize check-valgrind demo bench gallery readme install uninstall clean deps fuzz
all: gearscope man/gearscope.1

deps:
	@sh tools/deps.sh

$(B)/%.o: src/%.c | $(B)
	$(CC) $(CPPFLAGS) $(CFLAGS) -c -o $@ $<
$(B)/unit/%.o: tests/unit/%.c | $(B)/unit
	$(CC) $(CPPFLAGS) $(CFLAGS) -Isrc -c -o $@ $<
$(B)/unit/fuzz_%.o: fuzz/fuzz_%.c | $(B)/unit
	$(CC) $(CPPFLAGS) $(CFLAGS) -Isrc -c -o $@ $<
$(B) $(B)/unit:
	mkdir -p $@

# The analysis module's loops vectorise at -O3; -fno-math-errno lets sqrt
# vectorise too (errno is never read there), -fno-trapping-math the clamps
# (FP exception flags are never read either).  No -ffast-math: NaN, inf and
# the order of every sum stay as written.  Its work is shared among POSIX
# threads (OMP_NUM_THREADS; glibc's own, no other package), so every
# program linking the library links with -pthread.
HOT_OPT  ?= -O3 -fno-math-errno -fno-trapping-math
$(B)/analysis.o $(B)/ordertrack.o: CFLAGS += $(HOT_OPT) -pthread
$(B)/workpool.o: CFLAGS += -pthread
# radau's 9 x 9 solves and stage loops have fixed trip counts (-O3
# -funroll-loops), and its complex products need no C99 Annex G recovery of
# infinities and NaNs (-fcx-limited-range: the values are finite, and a
# non-finite state ends the run)
RADAU_OPT ?= -O3 -funroll-loops -fcx-limited-range
$(B)/integrate_radau.o: CFLAGS += $(RADAU_OPT)
LDLIBS   += -pthread

$(B)/libgearscope.a: $(LIB_OBJ)
	$(AR) rcs $@ $^

gearscope $(B)/gearscope: $(B)/main.o $(B)/libgearscope.a
	$(CC) $(LDFLAGS) -o $@ $^ $(LDLIBS)

$(B)/unit_tests: $(UNIT_OBJ) $(UNIT_FUZZ_OBJ) $(B)/libgearscope.a
	$(CC) $(LDFLAGS) -o $@ $^ $(LDLIBS)

$(B)/bench_%: bench/bench_%.c $(B)/libgearscope.a
	$(CC) $(CPPFLAGS) $(CFLAGS) -Isrc -o $@ $^ $(LDLIBS)

$(B)/mkman: tools/mkman.c $(B)/libgearscope.a
	$(CC) $(CPPFLAGS) $(CFLAGS) -Isrc -o $@ $^ $(LDLIBS)

# The man page's COMMANDS and PARAMETERS come from the tables themselves.
man/gearscope.1: man/gearscope.1.in $(B)/mkman
	$(B)/mkman $(VERSION) < man/gearscope.1.in > $@.tmp && mv $@.tmp $@

check: deps
	@$(MAKE) --no-print-directory all $(B)/unit_tests
	@sh tests/run.sh

# make check-sanitize: the whole suite (unit tests, layers, every expect
# test) against a build with AddressSanitizer, LeakSanitizer and UBSan in
# build-asan/ (-O1 everywhere; -DHOT_CLONES=: GCC's target_clones resolvers
# would run before the sanitizer runtime, src/hotloop.h).  Any report fails
# it: tests/sanitize.sh (docs/reliability.md, "Sanitizers and valgrind").
SAN_B    := build-asan
SANFLAGS :=
SANITIZE := -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all -g -O1
# at -O1 GCC's value ranges are coarser than at -O2, and it warns of
# truncations and overlaps the -O2 build (warning-free) proves impossible
SAN_WARN := -Wno-format-truncation -Wno-restrict
CFLAGS   += $(SANFLAGS)
LDFLAGS  += $(SANFLAGS)

check-sanitize: deps
	@$(MAKE) --no-print-directory all
	@$(MAKE) --no-print-directory B=$(SAN_B) HOT_OPT= SANFLAGS='$(SANITIZE) -DHOT_CLONES= $(SAN_WARN)' \
		$(SAN_B)/gearscope $(SAN_B)/unit_tests
	@sh tests/sanitize.sh $(SAN_B)

# make check-valgrind: memcheck on a shortened commands/paper.gsc (in .ci/run
# after check-sanitize: about 6 min; tests/valgrind.sh, docs/reliability.md)
check-valgrind: deps
	@$(MAKE) --no-print-directory all
	@sh tests/valgrind.sh

demo: deps
	@$(MAKE) --no-print-directory all
	@sh tools/demo.sh

# The README's tour, rewritten from a real run at the prompt
# (tests/readme.exp checks it on every make check).
readme: all
	@d=$$(mktemp -d) && GS_TMP=$$d expect -f tests/readme.exp write; rc=$$?; rm -rf "$$d"; exit $$rc

gallery: deps
	@$(MAKE) --no-print-directory all
	@sh tools/gallery.sh

bench: deps
	@$(MAKE) --no-print-directory all
	@sh bench/run.sh

install: all
	install -d $(BINDIR) $(MANDIR) $(DATADIR)/sessions $(DATADIR)/commands $(DATADIR)/examples
	install -m 755 gearscope $(BINDIR)/gearscope
	install -m 644 man/gearscope.1 $(MANDIR)/gearscope.1
	install -m 644 sessions/*.gss $(DATADIR)/sessions/
	install -m 644 commands/*.gsc $(DATADIR)/commands/
	install -m 644 examples/*.csv examples/README.md $(DATADIR)/examples/

uninstall:
	rm -f $(BINDIR)/gearscope $(MANDIR)/gearscope.1
	rm -rf $(DATADIR)

# ---- fuzzing (docs/reliability.md, "Fuzzing"): one libFuzzer target per
# surface (fuzz/fuzz_*.c), the library built with clang into $(FUZZ_B)/
# under ASan and UBSan.  make fuzz FUZZ_S=N runs each target for N seconds
# on its seeds (fuzz/seeds/T) and its growing corpus ($(FUZZ_B)/corpus/T)
# (make fuzz FUZZ_TARGETS="mat wav" FUZZ_RUNS=1000000: those, N executions);
# a crash is left as $(FUZZ_B)/crash-T-* and stops the run with status 1.
FUZZ_CC      ?= clang
FUZZ_S       ?= 60
FUZZ_B       := build-fuzz
FUZZ_TARGETS := lexer exec quantity session csv mat wav uff
# FUZZ_RUNS=N: N executions each instead of FUZZ_S seconds; the importers
# write each input to a file in FUZZ_SCRATCH (a tmpfs makes them faster)
FUZZ_RUNS    ?=
FUZZ_SCRATCH ?= $(CURDIR)/$(FUZZ_B)/scratch
FUZZ_CFLAGS  := -std=c11 -g -O1 -Wall -Wextra -MMD -MP -DGS_VERSION='"$(VERSION)"' -DHOT_CLONES= \
                -fsanitize=address,undefined -fno-sanitize-recover=all -fsanitize=fuzzer-no-link -pthread
FUZZ_LIB_OBJ := $(LIB_SRC:src/%.c=$(FUZZ_B)/%.o) $(FUZZ_SRC:fuzz/%.c=$(FUZZ_B)/%.o)

$(FUZZ_B)/%.o: src/%.c | $(FUZZ_B)
	$(FUZZ_CC) $(CPPFLAGS) $(FUZZ_CFLAGS) -c -o $@ $<
$(FUZZ_B)/fuzz_%.o: fuzz/fuzz_%.c | $(FUZZ_B)
	$(FUZZ_CC) $(CPPFLAGS) $(FUZZ_CFLAGS) -Isrc -c -o $@ $<
$(FUZZ_B)/entry_%.o: fuzz/entry.c | $(FUZZ_B)
	$(FUZZ_CC) $(CPPFLAGS) $(FUZZ_CFLAGS) -DFUZZ_TARGET=fuzz_$* -c -o $@ $<
$(FUZZ_B)/fuzz-%: $(FUZZ_B)/entry_%.o $(FUZZ_LIB_OBJ)
	$(FUZZ_CC) -fsanitize=fuzzer,address,undefined -pthread -o $@ $^ $(LDLIBS)
$(FUZZ_B):
	mkdir -p $@
.SECONDARY: $(FUZZ_TARGETS:%=$(FUZZ_B)/entry_%.o)

fuzz: $(FUZZ_TARGETS:%=$(FUZZ_B)/fuzz-%)
	@for t in $(FUZZ_TARGETS); do \
	    mkdir -p $(FUZZ_B)/corpus/$$t $(FUZZ_SCRATCH)/$$t; \
	    echo "fuzz $$t: $(if $(FUZZ_RUNS),$(FUZZ_RUNS) executions,$(FUZZ_S) s)"; \
	    ( cd $(FUZZ_SCRATCH)/$$t && $(CURDIR)/$(FUZZ_B)/fuzz-$$t -max_total_time=$(if $(FUZZ_RUNS),0,$(FUZZ_S)) \
	        $(if $(FUZZ_RUNS),-runs=$(FUZZ_RUNS)) -timeout=10 \
	        -rss_limit_mb=2048 -max_len=4096 -print_final_stats=1 -artifact_prefix=$(CURDIR)/$(FUZZ_B)/crash-$$t- \
	        $$(test -f $(CURDIR)/fuzz/$$t.dict && echo -dict=$(CURDIR)/fuzz/$$t.dict) \
	        $(CURDIR)/$(FUZZ_B)/corpus/$$t $(CURDIR)/fuzz/seeds/$$t ) > $(FUZZ_B)/$$t.log 2>&1; rc=$$?; \
	    grep -E '^#[0-9]+.*(DONE|pulse)|stat::number_of_executed_units|stat::peak_rss' $(FUZZ_B)/$$t.log | tail -3; \
	    if [ $$rc -ne 0 ]; then echo "fuzz $$t: failed (status $$rc), see $(FUZZ_B)/$$t.log"; exit 1; fi; \
	done

clean:
	rm -rf $(B) $(SAN_B) $(FUZZ_B) gearscope man/gearscope.1 tests/out tests/out-asan

-include $(LIB_OBJ:.o=.d) $(B)/main.d $(UNIT_OBJ:.o=.d) $(UNIT_FUZZ_OBJ:.o=.d) $(wildcard $(FUZZ_B)/*.d)
