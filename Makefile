# tvcert — plain Makefile (see README.md).
#
#   make            build build/tvcert
#   make test       build and run every test; last line "N passed, N failed, N skipped"
#   make test SAN=1 the same under ASan+UBSan (objects in build-san/)
#   make dossier    run the default Saito-450 survey and write out/saito450-survey/dossier.pdf
#   make diff-demo  run revisions A and B of the survey, write out/diff-saito450-revA-revB/diff.{pdf,json}
#   make bench      benchmarks (bench/), printing tables and JSON lines
#   make inline6-harmonic  write cases/engines/inline6-diesel.harmonic.json (engine/2, harmonic) and
#                   render it into out/inline6-diesel/harmonic.pdf
#   make inline6-dossier  run cases/matrices/inline6-survey.yaml (engine/2 line, time domain, ~45 s CPU)
#                   into out/inline6-survey and write out/inline6-survey/dossier.pdf
#   make inline6-diff-demo  run the in-line six survey and its revision B (a lighter flywheel:
#                   cases/matrices/inline6-revB-survey.yaml; ~45 s CPU each, cached cases not rerun)
#                   and write out/inline6-diff/diff.pdf (tvcert diff A B -o)
#   make golden     rewrite tests/golden/smoke.json from a fresh run (a reviewed step; see tests/test_golden.c)
#   make fuzz       build the libFuzzer targets (tests/fuzz/, clang, objects in build-fuzz/) and run each
#                   for FUZZ_SECONDS (default 60) on a copy of its corpus; fails when one crashes
#   make fuzz-merge add what the last make fuzz found that adds coverage (-merge=1) to tests/fuzz/corpus/
#   make valgrind   the smoke survey, its dossier and the fuzz corpus under valgrind (tests/valgrind/run.sh;
#                   slow, not in make test)
#
# The Debian packages the build needs are installed (apt-get) when pkg-config cannot find them.

SAN ?= 0
ifeq ($(SAN),1)
BUILD ?= build-san
SANFLAGS := -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
OPT := -O1
else
BUILD ?= build
SANFLAGS :=
OPT := -O2
endif

CC ?= cc
# pkg-config modules and the Debian package that provides each
PKG_MODULES := gsl cairo pangocairo yaml-0.1 glib-2.0 jansson cmocka ompi-c zlib
DEB_gsl := libgsl-dev
DEB_cairo := libcairo2-dev
DEB_pangocairo := libpango1.0-dev
DEB_yaml-0.1 := libyaml-dev
DEB_glib-2.0 := libglib2.0-dev
DEB_jansson := libjansson-dev
DEB_cmocka := libcmocka-dev
DEB_ompi-c := libopenmpi-dev openmpi-bin
DEB_zlib := zlib1g-dev
# not known to pkg-config: SUNDIALS (header test), poppler-utils (pdfinfo, for the dossier tests),
# a font for pango (DejaVu)
SUNDIALS_HDR := /usr/include/arkode/arkode_erkstep.h

# system include directories as -isystem so that -Werror applies to our code only
sys_cflags = $(shell pkg-config --cflags $(1) 2>/dev/null | sed 's/-I/-isystem /g')
MODEL_CFLAGS := $(call sys_cflags,gsl)
ALL_CFLAGS := $(call sys_cflags,$(PKG_MODULES))
LIBS := $(shell pkg-config --libs $(PKG_MODULES) 2>/dev/null) \
        -lsundials_arkode -lsundials_cvode -lsundials_nvecserial \
        -lsundials_sunmatrixdense -lsundials_sunlinsoldense \
        -lsundials_sunmatrixband -lsundials_sunlinsolband -lm

WARN := -Wall -Wextra -Wshadow -Wconversion -Wstrict-prototypes -Wmissing-prototypes -Werror
CFLAGS_BASE := -std=c11 -D_GNU_SOURCE $(OPT) -g $(WARN) $(SANFLAGS) -MMD -MP -Imodels -Ipipeline -Ireports
LDFLAGS_BASE := $(SANFLAGS)
# quiet build lines unless V=1
ifeq ($(V),1)
Q :=
E := @true
else
Q := @
E := @echo
endif

MODEL_SRC := $(sort $(wildcard models/*.c))
PIPE_SRC := $(sort $(wildcard pipeline/*.c))
REPORT_SRC := $(sort $(wildcard reports/*.c))
# the top layer: verbs (option parsing, one call each) and main; not in libtvcert.a
CLI_SRC := $(sort $(wildcard cli/*.c))
TEST_SRC := $(sort $(wildcard tests/test_*.c))
# test scripts printing TAP (tests/layers.sh: the include direction of the layers)
TEST_SCRIPTS := $(filter-out tests/run.sh,$(sort $(wildcard tests/*.sh)))
BENCH_SRC := $(sort $(wildcard bench/bench_*.c))
# fuzz targets: tests/fuzz/fuzz_<name>.c, one reader each (tests/fuzz/fuzz.h), seeds in
# tests/fuzz/corpus/<name>/; fuzz_util.c is their shared harness, replay.c the main() of make test
FUZZ_NAMES := $(filter-out util,$(patsubst tests/fuzz/fuzz_%.c,%,$(sort $(wildcard tests/fuzz/fuzz_*.c))))

MODEL_OBJ := $(MODEL_SRC:%.c=$(BUILD)/%.o)
LIB_OBJ := $(MODEL_OBJ) $(PIPE_SRC:%.c=$(BUILD)/%.o) $(REPORT_SRC:%.c=$(BUILD)/%.o)
CLI_OBJ := $(CLI_SRC:%.c=$(BUILD)/%.o)
TEST_BIN := $(TEST_SRC:tests/%.c=$(BUILD)/tests/%)
BENCH_BIN := $(BENCH_SRC:bench/%.c=$(BUILD)/bench/%)
# the corpus replay of make test (tests/fuzz.sh runs them): the normal compiler and flags
FUZZ_REPLAY := $(FUZZ_NAMES:%=$(BUILD)/fuzz/replay_%)
LIB := $(BUILD)/libtvcert.a
TVCERT := $(BUILD)/tvcert

.SECONDARY:
.PHONY: all deps test bench dossier diff-demo golden inline6-harmonic inline6-dossier inline6-diff-demo clean fuzz fuzz-deps fuzz-build fuzz-merge valgrind install
.DEFAULT_GOAL := all

all: deps
	@$(MAKE) --no-print-directory $(TVCERT)

# Install the missing Debian -dev packages (apt-get update once, then install), only if something is missing.
deps:
	@missing=""; \
	command -v pkg-config >/dev/null 2>&1 || missing="pkg-config"; \
	for m in $(PKG_MODULES); do \
	  pkg-config --exists $$m 2>/dev/null || case $$m in \
	    gsl) missing="$$missing $(DEB_gsl)";; cairo) missing="$$missing $(DEB_cairo)";; \
	    pangocairo) missing="$$missing $(DEB_pangocairo)";; yaml-0.1) missing="$$missing $(DEB_yaml-0.1)";; \
	    glib-2.0) missing="$$missing $(DEB_glib-2.0)";; jansson) missing="$$missing $(DEB_jansson)";; \
	    cmocka) missing="$$missing $(DEB_cmocka)";; ompi-c) missing="$$missing $(DEB_ompi-c)";; \
	    zlib) missing="$$missing $(DEB_zlib)";; esac; \
	done; \
	[ -f $(SUNDIALS_HDR) ] || missing="$$missing libsundials-dev"; \
	command -v mpirun >/dev/null 2>&1 || missing="$$missing openmpi-bin"; \
	command -v pdfinfo >/dev/null 2>&1 || missing="$$missing poppler-utils"; \
	[ -n "$$(ls /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf 2>/dev/null)" ] || missing="$$missing fonts-dejavu-core"; \
	missing=$$(printf '%s\n' $$missing pkg-config | sort -u | tr '\n' ' '); \
	if [ "$$missing" != "pkg-config " ] || ! command -v pkg-config >/dev/null 2>&1; then \
	  echo "deps: installing $$missing(with their dependencies about 1.3 GiB; several minutes)"; \
	  SUDO=""; [ "$$(id -u)" = 0 ] || SUDO="sudo"; \
	  export DEBIAN_FRONTEND=noninteractive; \
	  echo "deps: apt-get update"; \
	  $$SUDO apt-get update -qq 2>&1 | grep -v '^W: ' ; \
	  $$SUDO apt-get install -y --no-install-recommends -o Dpkg::Use-Pty=0 $$missing 2>&1 \
	    | awk '/^Need to get/ {print "deps: " $$0; fflush()} /^Setting up / {n++; if (n % 10 == 1) {print "deps: setting up " $$3 " (" n " so far)"; fflush()}} /^E: / {print; fflush()}'; \
	  for p in $$missing; do dpkg -s $$p >/dev/null 2>&1 || { echo "deps: apt-get install failed for: $$p" >&2; exit 1; }; done; \
	  echo "deps: done"; \
	fi

$(BUILD)/models/%.o: models/%.c
	@mkdir -p $(@D)
	$(E) '  CC  $<'
	$(Q)$(CC) $(CFLAGS_BASE) $(MODEL_CFLAGS) -c $< -o $@

$(BUILD)/pipeline/%.o: pipeline/%.c
	@mkdir -p $(@D)
	$(E) '  CC  $<'
	$(Q)$(CC) $(CFLAGS_BASE) $(ALL_CFLAGS) -c $< -o $@

$(BUILD)/reports/%.o: reports/%.c
	@mkdir -p $(@D)
	$(E) '  CC  $<'
	$(Q)$(CC) $(CFLAGS_BASE) $(ALL_CFLAGS) -c $< -o $@

# -Icli on cli/ lines only: the layers below cannot include a cli header
$(BUILD)/cli/%.o: cli/%.c
	@mkdir -p $(@D)
	$(E) '  CC  $<'
	$(Q)$(CC) $(CFLAGS_BASE) -Icli $(ALL_CFLAGS) -c $< -o $@

$(BUILD)/tests/%.o: tests/%.c
	@mkdir -p $(@D)
	$(E) '  CC  $<'
	$(Q)$(CC) $(CFLAGS_BASE) -Itests $(ALL_CFLAGS) -c $< -o $@

$(BUILD)/bench/%.o: bench/%.c
	@mkdir -p $(@D)
	$(E) '  CC  $<'
	$(Q)$(CC) $(CFLAGS_BASE) $(ALL_CFLAGS) -c $< -o $@

$(LIB): $(LIB_OBJ)
	@rm -f $@
	$(E) '  AR  $@'
	$(Q)ar rcs $@ $^

$(TVCERT): $(CLI_OBJ) $(LIB)
	$(E) '  LD  $@'
	$(Q)$(CC) $(LDFLAGS_BASE) $^ $(LIBS) -o $@

$(BUILD)/tests/test_%: $(BUILD)/tests/test_%.o $(BUILD)/tests/tv_test.o $(LIB)
	$(E) '  LD  $@'
	$(Q)$(CC) $(LDFLAGS_BASE) $^ $(LIBS) -o $@

$(BUILD)/bench/bench_%: $(BUILD)/bench/bench_%.o $(LIB)
	$(E) '  LD  $@'
	$(Q)$(CC) $(LDFLAGS_BASE) $^ $(LIBS) -o $@

# the fuzz harness finds the shipped cases/ by absolute path (tests/fuzz/fuzz.h)
$(BUILD)/tests/fuzz/fuzz_util.o: CFLAGS_BASE += -DFUZZ_CASES_DIR='"$(abspath cases)"'

$(BUILD)/fuzz/replay_%: $(BUILD)/tests/fuzz/fuzz_%.o $(BUILD)/tests/fuzz/fuzz_util.o \
                        $(BUILD)/tests/fuzz/replay.o $(LIB)
	@mkdir -p $(@D)
	$(E) '  LD  $@'
	$(Q)$(CC) $(LDFLAGS_BASE) $^ $(LIBS) -o $@

# libFuzzer's main; only in the fuzz build (BUILD=build-fuzz CC=clang, see fuzz: below)
$(BUILD)/fuzz/fuzz_%: $(BUILD)/tests/fuzz/fuzz_%.o $(BUILD)/tests/fuzz/fuzz_util.o $(LIB)
	@mkdir -p $(@D)
	$(E) '  LD  $@'
	$(Q)$(CC) $(LDFLAGS_BASE) -fsanitize=fuzzer $^ $(LIBS) -o $@

test: deps
	@$(MAKE) --no-print-directory $(TVCERT) $(TEST_BIN) $(FUZZ_REPLAY)
	@TVCERT=$(abspath $(TVCERT)) SAN=$(SAN) sh tests/run.sh $(BUILD) $(TEST_SCRIPTS) $(TEST_BIN)

# Rewrite the pinned smoke results (tests/golden/smoke.json) from a fresh run, after a deliberate
# change of the physics or of the smoke matrix; review and commit the diff it shows.
golden: deps
	@$(MAKE) --no-print-directory $(TVCERT) $(BUILD)/tests/test_golden
	@TVCERT=$(abspath $(TVCERT)) TVCERT_GOLDEN_UPDATE=1 $(BUILD)/tests/test_golden
	@git --no-pager diff --stat -- tests/golden; git --no-pager diff -- tests/golden | head -60

bench: deps
	@$(MAKE) --no-print-directory $(TVCERT) $(BENCH_BIN)
	@for b in $(BENCH_BIN); do echo "== $$b"; TVCERT=$(abspath $(TVCERT)) $$b || exit 1; done

# tvcert run exits 1 when the survey does not show compliance (the reference survey does not: its
# maximum continuous and take-off ratings lie in a restricted range); the dossier documents that,
# so only 2, 3 and 130 (bad input, an incomplete survey, interrupted) stop make.
dossier: deps
	@$(MAKE) --no-print-directory $(TVCERT)
	@$(TVCERT) run cases/matrices/saito450-survey.yaml --out out/saito450-survey; rc=$$?; \
	  [ $$rc = 0 ] || [ $$rc = 1 ] || exit $$rc
	$(TVCERT) report out/saito450-survey --template templates/regulator.yaml -o out/saito450-survey/dossier.pdf
	@echo "dossier: out/saito450-survey/dossier.pdf"

# Both revisions' surveys (cached: only changed cases rerun), the text diff on the terminal, then
# diff.json and diff.pdf.  tvcert diff exits 1 or 3 when the results changed (expected here: the
# revision is a design change); only 2 (bad input, incomparable stores) stops make.
DIFF_DEMO := out/diff-saito450-revA-revB
diff-demo: deps
	@$(MAKE) --no-print-directory $(TVCERT)
	@$(TVCERT) run cases/matrices/saito450-survey.yaml --out out/saito450-survey; rc=$$?; \
	  [ $$rc = 0 ] || [ $$rc = 1 ] || exit $$rc
	@$(TVCERT) run cases/matrices/saito450-revB-survey.yaml --out out/saito450-revB-survey; rc=$$?; \
	  [ $$rc = 0 ] || [ $$rc = 1 ] || exit $$rc
	@mkdir -p $(DIFF_DEMO)
	@$(TVCERT) diff out/saito450-survey out/saito450-revB-survey; rc=$$?; [ $$rc != 2 ] || exit 2
	@$(TVCERT) diff out/saito450-survey out/saito450-revB-survey -o $(DIFF_DEMO)/diff.pdf \
	  --json > $(DIFF_DEMO)/diff.json; rc=$$?; [ $$rc != 2 ] || exit 2; \
	  echo "diff: $(DIFF_DEMO)/diff.pdf and $(DIFF_DEMO)/diff.json (tvcert diff exit status $$rc)"

# The in-line six's frequency-domain response (engine/2, issue 14): every shaft element's vibratory
# torque over the README's speed range, committed as cases/engines/inline6-diesel.harmonic.json
# (tests/test_engine2.c checks that it is what the current tvcert computes), and its analysis
# document (tvcert report of the result file, reports/harm2pdf.h; out/ is not committed)
inline6-harmonic: deps
	@$(MAKE) --no-print-directory $(TVCERT)
	$(TVCERT) harmonic cases/engines/inline6-diesel.yaml --rpm 1000:2550:25 --orders 12 --json \
	  > cases/engines/inline6-diesel.harmonic.json.tmp
	@mv cases/engines/inline6-diesel.harmonic.json.tmp cases/engines/inline6-diesel.harmonic.json
	@mkdir -p out/inline6-diesel
	$(TVCERT) report cases/engines/inline6-diesel.harmonic.json -o out/inline6-diesel/harmonic.pdf
	@echo "inline6-harmonic: cases/engines/inline6-diesel.harmonic.json, out/inline6-diesel/harmonic.pdf"

# the time-domain survey of the in-line six (engine/2 line, pipeline/linesurvey.h); cached cases
# are not rerun.  Exit 1 of the run (a section fails its allowable somewhere) is a result, not an
# error of the target: the document says where.
inline6-dossier: deps
	@$(MAKE) --no-print-directory $(TVCERT)
	$(TVCERT) run cases/matrices/inline6-survey.yaml --out out/inline6-survey || [ $$? -eq 1 ]
	$(TVCERT) report out/inline6-survey -o out/inline6-survey/dossier.pdf
	@echo "inline6-dossier: out/inline6-survey/dossier.pdf"

# revision A against revision B of the in-line six (a lighter flywheel): both surveys (cached cases
# are not rerun, so a second make is cheap), then the diff document.  The exit status of the runs
# (1: a section fails somewhere) and of the diff (1: changes, 3: a PASS turned FAIL) are results,
# not errors of the target.
inline6-diff-demo: deps
	@$(MAKE) --no-print-directory $(TVCERT)
	$(TVCERT) run cases/matrices/inline6-survey.yaml --out out/inline6-survey || [ $$? -eq 1 ]
	$(TVCERT) run cases/matrices/inline6-revB-survey.yaml --out out/inline6-revB-survey || [ $$? -eq 1 ]
	@mkdir -p out/inline6-diff
	$(TVCERT) diff out/inline6-survey out/inline6-revB-survey -o out/inline6-diff/diff.pdf \
	  > out/inline6-diff/diff.txt; rc=$$?; [ $$rc -le 1 ] || [ $$rc -eq 3 ]
	@echo "inline6-diff-demo: out/inline6-diff/diff.pdf (the text: out/inline6-diff/diff.txt)"

# ---- fuzzing (tests/fuzz/) ----
# The library again, compiled by clang with ASan+UBSan and libFuzzer's coverage instrumentation
# (fuzzer-no-link) into build-fuzz/, so that the normal build is untouched; the targets link
# libFuzzer's main.  -Werror is left out there: the project's warnings are gcc's (make test), and a
# clang-only warning in code under test must not stop a fuzzing run (clang 14's
# -Wmissing-field-initializers flags the {NULL} list ends that gcc accepts: off).
FUZZ_SECONDS ?= 60
FUZZ_BUILD := build-fuzz
FUZZ_SAN := -fsanitize=address,undefined,fuzzer-no-link -fno-omit-frame-pointer -fno-sanitize-recover=undefined
FUZZ_BIN := $(FUZZ_NAMES:%=$(FUZZ_BUILD)/fuzz/fuzz_%)

# clang and its sanitizer/libFuzzer runtimes (libclang-rt-dev: only a Recommends of clang, which
# --no-install-recommends leaves out) from Debian, only when missing
fuzz-deps: deps
	@missing=""; \
	if ! command -v clang >/dev/null 2>&1; then missing="clang libclang-rt-dev"; \
	elif ! ls "$$(clang -print-runtime-dir 2>/dev/null)"/libclang_rt.fuzzer-*.a >/dev/null 2>&1; then \
	  missing="libclang-rt-dev"; fi; \
	if [ -n "$$missing" ]; then \
	  echo "fuzz: installing $$missing"; \
	  SUDO=""; [ "$$(id -u)" = 0 ] || SUDO="sudo"; \
	  export DEBIAN_FRONTEND=noninteractive; \
	  { $$SUDO apt-get update -qq && $$SUDO apt-get install -y -qq --no-install-recommends $$missing >/dev/null; } \
	    || { echo "fuzz: apt-get install failed for: $$missing" >&2; exit 1; }; \
	fi

fuzz-build: fuzz-deps
	@$(MAKE) --no-print-directory BUILD=$(FUZZ_BUILD) SAN=0 CC=clang OPT=-O1 SANFLAGS='$(FUZZ_SAN)' \
	  WARN='$(filter-out -Werror,$(WARN)) -Wno-missing-field-initializers' $(FUZZ_BIN)

fuzz: fuzz-build
	@sh tests/fuzz/run-fuzz.sh $(FUZZ_BUILD) $(FUZZ_SECONDS) $(FUZZ_NAMES)

fuzz-merge: fuzz-build
	@sh tests/fuzz/run-fuzz.sh --merge $(FUZZ_BUILD) 0 $(FUZZ_NAMES)

valgrind: deps
	@$(MAKE) --no-print-directory $(TVCERT) $(FUZZ_REPLAY)
	@sh tests/valgrind/run.sh $(TVCERT)

# make install PREFIX=DIR: the binary to DIR/bin and the report templates to
# DIR/share/tvcert/templates, where `tvcert report -t NAME` and `tvcert diff -t NAME` find them
# from any directory (tvcert --help and VERB --help are the manual)
PREFIX ?= /usr/local
install: deps
	@$(MAKE) --no-print-directory $(TVCERT)
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/share/tvcert/templates
	install -m 0755 $(TVCERT) $(DESTDIR)$(PREFIX)/bin/tvcert
	install -m 0644 templates/*.yaml $(DESTDIR)$(PREFIX)/share/tvcert/templates/

clean:
	rm -rf build build-san build-fuzz out

-include $(shell find $(BUILD) -name '*.d' 2>/dev/null)
