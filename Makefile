# ftmd -- build, test, benchmark.  `make` builds into build/; `make test` runs
# every test.  Missing Debian packages are installed by scripts/install-deps.

CC      ?= cc
BUILD   ?= build
VERSION := $(shell sed -n 's/^\#define FTMD_VERSION_STRING "\(.*\)"/\1/p' core/include/ftmd.h)

# ---- Debian packages (the lists are in scripts/install-deps) ----------------
# `make deps` installs what building and running the server needs; `make
# test-deps` adds the test toolchain and the npm packages of package-lock.json.
# The README's two commands, `make run` and `make test`, do it by themselves,
# once per build directory: the stamp is an included makefile, and after make
# has remade one it reads this file again from the top, so the pkg-config
# calls below see the packages just installed.  `make test` needs the test
# toolchain, `make run` only the runtime list.  make remakes included
# makefiles even under -n, -q and -t: there the stamp is left out.
# Every other goal installs nothing: a library it needs that is missing stops
# it before compiling, in one line that names the target installing it.
DEPS_FREE    := clean help deps test-deps fresh-check uninstall
DEPS_INSTALL := run test
DEPS_TEST    := all test fuzz fuzz-build $(BUILD)/tests/%
DEPS_GOALS   := $(filter-out $(DEPS_FREE),$(or $(MAKECMDGOALS),all))
DEPS_DRY     := $(foreach f,n q t,$(findstring $f,$(firstword -$(MAKEFLAGS))))
DEPS_KIND    := $(if $(filter $(DEPS_TEST),$(DEPS_GOALS)),test,run)
DEPS_STAMP   := $(BUILD)/.deps-$(DEPS_KIND).mk
ifneq ($(filter $(DEPS_INSTALL),$(DEPS_GOALS)),)
ifeq ($(strip $(DEPS_DRY)),)
ifeq ($(wildcard $(DEPS_STAMP)),)
$(info ftmd: checking the Debian packages first; until then pkg-config may be missing)
endif
include $(DEPS_STAMP)
endif
else ifneq ($(DEPS_GOALS),)
# The pkg-config names of the libraries (scripts/install-deps lists the
# Debian packages that bring them).
DEPS_PC      := libmicrohttpd jansson nlopt zlib $(if $(filter test,$(DEPS_KIND)),cmocka)
DEPS_MISSING := $(strip $(if $(shell command -v pkg-config),$(foreach p,$(DEPS_PC),$(if $(shell pkg-config --exists $p && echo y),,$p)),pkg-config))
ifneq ($(DEPS_MISSING),)
$(error ftmd: missing $(DEPS_MISSING): run `make $(if $(filter cmocka,$(DEPS_MISSING)),test-deps,deps)` first (root or sudo))
endif
endif
$(BUILD)/.deps-%.mk: scripts/install-deps
	scripts/install-deps $*
	@mkdir -p $(@D) && echo '# scripts/install-deps $* had nothing left to install' >$@
NPM_CI := npm ci --no-audit --no-fund
node_modules/.package-lock.json: package-lock.json
	$(NPM_CI)
test: node_modules/.package-lock.json
.PHONY: deps test-deps fresh-check help
deps:
	scripts/install-deps run
test-deps:
	scripts/install-deps test
	$(NPM_CI)
# A bare Debian 12 root (debootstrap) runs the README's two commands on a
# clone of HEAD (scripts/fresh-debian-check; as root, takes many minutes).
fresh-check:
	scripts/fresh-debian-check
help:
	@echo 'make run          build and serve http://127.0.0.1:8080/ (installs what is missing)'
	@echo 'make test         every test suite (installs the test toolchain if missing)'
	@echo 'make              the library, the programs and the unit tests, in $(BUILD)/'
	@echo 'make deps         the Debian packages that make run needs'
	@echo 'make test-deps    the Debian packages and npm packages that make test needs'
	@echo 'make fresh-check  the README commands on a bare Debian 12 (debootstrap; root)'
	@echo 'make generated    the OpenAPI document, hostile cases and api.md ranges, from the code'
	@echo 'make battery      the designs of every optimiser against dense exact sweeps (minutes)'
	@echo 'make bench        the core benchmarks (build/ftmd-bench); make bench-peers: beside numpy, scipy, nginx'
	@echo 'make figures      docs/validation/: the validation report'"'"'s data and pictures'
	@echo 'make openapi      refresh the committed api/openapi.json'
	@echo 'make fuzz         the libFuzzer targets, FUZZ_SECONDS each (fuzz-build: build them only)'
	@echo 'make install      programs, library, header, pkg-config file, man pages, Python client (PREFIX, DESTDIR)'
	@echo 'make python-wheel the Python client as a wheel in $(BUILD)/python (python3-build)'
	@echo 'make uninstall | install-python | uninstall-python | clean'
.DEFAULT_GOAL := all
# -----------------------------------------------------------------------------

CFLAGS  ?= -O2
CFLAGS  += -std=c11 -D_POSIX_C_SOURCE=200809L -Wall -Wextra -g
ifeq ($(WERROR),1)
CFLAGS  += -Werror
endif
ifeq ($(SANITIZE),1)
# UBSan aborts on its first report, so that a test run fails on it.
CFLAGS  += -fsanitize=address,undefined -fno-sanitize-recover=undefined \
           -fno-omit-frame-pointer
LDFLAGS += -fsanitize=address,undefined
endif
# Header dependencies, written next to each object; those of a program
# (compiled and linked in one step) under deps/, away from the programs.
DEPFLAGS := -MMD -MP
LINK_DEPFLAGS = -MMD -MP -MF $(BUILD)/deps/$(notdir $@).d

# The layers, each seeing only what it may use (docs/architecture.md):
# core/ its own headers and NLopt; the layers above only the core's public
# header (core/include/); api/ adds its headers and jansson; only server/
# sees libmicrohttpd.  tests/layers/run.sh proves it.
NLOPT_CFLAGS   := $(shell pkg-config --cflags nlopt 2>/dev/null)
NLOPT_LIBS     := $(shell pkg-config --libs nlopt 2>/dev/null)
JANSSON_CFLAGS := $(shell pkg-config --cflags jansson 2>/dev/null)
JANSSON_LIBS   := $(shell pkg-config --libs jansson 2>/dev/null)
MHD_CFLAGS     := $(shell pkg-config --cflags libmicrohttpd 2>/dev/null)
MHD_LIBS       := $(shell pkg-config --libs libmicrohttpd 2>/dev/null)
TEST_LIBS      := $(shell pkg-config --libs cmocka 2>/dev/null)
PUBLIC_CFLAGS  := -Icore/include
CORE_CFLAGS    := $(PUBLIC_CFLAGS) -Icore $(NLOPT_CFLAGS)
API_CFLAGS     := $(PUBLIC_CFLAGS) -Iapi $(JANSSON_CFLAGS)
SRV_CFLAGS     := $(API_CFLAGS) -Iserver $(MHD_CFLAGS)
CORE_LIBS      := $(NLOPT_LIBS) -lm -pthread
API_LIBS       := $(JANSSON_LIBS) $(CORE_LIBS)

# libftmd, the core: static, and shared as libftmd.so.MAJOR (soname) with
# only ftmd.h's ftmd_ symbols exported (core/libftmd.map).  Its objects are
# position-independent so that both come from one build.  The ABI rule is in
# docs/architecture.md ("Versions").
MAJOR     := $(firstword $(subst ., ,$(VERSION)))
# core/ and its modules (core/numeric/, core/sim/, ...: docs/architecture.md).
CORE_SRC  := $(wildcard core/*.c core/*/*.c)
CORE_HDR  := $(wildcard core/*.h core/*/*.h)
CORE_OBJ  := $(CORE_SRC:%.c=$(BUILD)/obj/%.o)
LIB       := $(BUILD)/libftmd.a
SONAME    := libftmd.so.$(MAJOR)
SHLIB     := $(BUILD)/libftmd.so.$(VERSION)
# The api layer (JSON <-> core, jansson): a library of its own, so that a C
# user of ftmd.h links no JSON library.
API_SRC   := $(wildcard api/*.c)
API_OBJ   := $(API_SRC:%.c=$(BUILD)/obj/%.o)
API_LIB   := $(BUILD)/libftmd-api.a
# The api as one C function for other languages (api/call.h; the Python
# client's in-process transport): its objects are position-independent, and
# the archives linked in export nothing, so only call.h's functions are seen.
API_SHLIB := $(BUILD)/libftmd-api.so
LIB_SRC   := $(CORE_SRC) $(API_SRC)
TEST_SRC  := $(wildcard tests/unit/test_*.c)
TEST_BIN  := $(TEST_SRC:tests/unit/%.c=$(BUILD)/tests/%)
# server/main.c is the program; the other server modules, in server/ and its
# folders (http/, handlers/, repr/), form a library the unit tests link too.
SRV_SRC   := $(filter-out server/main.c,$(wildcard server/*.c server/*/*.c))
SRV_OBJ   := $(SRV_SRC:%.c=$(BUILD)/obj/%.o)
SRV_LIB   := $(BUILD)/libftmd-server.a
# Files the server serves, embedded in it as C arrays (server/assets.h); the
# OpenAPI document is the generated one (ftmd-openapi, below).
OPENAPI    := $(BUILD)/gen/openapi.json
SRV_ASSETS := $(OPENAPI) $(wildcard web/*)
SRV_OBJ   += $(BUILD)/obj/gen/assets.o
PROGRAMS  := $(BUILD)/ftmd $(BUILD)/ftmd-bench $(BUILD)/ftmd-battery $(BUILD)/ftmd-openapi $(if $(wildcard server/main.c),$(BUILD)/ftmd-server)

.PHONY: all test bench run clean
all: $(LIB) $(SHLIB) $(API_SHLIB) $(PROGRAMS) $(TEST_BIN) $(OPENAPI)

$(BUILD)/obj/core/%.o: core/%.c
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) $(DEPFLAGS) -fPIC $(CORE_CFLAGS) -c $< -o $@

$(BUILD)/obj/api/%.o: api/%.c
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) $(DEPFLAGS) -fPIC $(API_CFLAGS) -c $< -o $@

$(BUILD)/obj/server/%.o: server/%.c
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) $(DEPFLAGS) $(SRV_CFLAGS) -c $< -o $@

$(LIB): $(CORE_OBJ)
	@mkdir -p $(dir $@)
	rm -f $@ && ar rcs $@ $^

$(SHLIB): $(CORE_OBJ) core/libftmd.map
	@mkdir -p $(dir $@)
	$(CC) -shared -Wl,-soname,$(SONAME) -Wl,--version-script=core/libftmd.map \
	    -Wl,--no-undefined $(LDFLAGS) -o $@ $(CORE_OBJ) $(CORE_LIBS)
	ln -sf $(notdir $@) $(BUILD)/$(SONAME)
	ln -sf $(SONAME) $(BUILD)/libftmd.so

$(API_LIB): $(API_OBJ)
	@mkdir -p $(dir $@)
	rm -f $@ && ar rcs $@ $^

$(API_SHLIB): $(BUILD)/obj/api/call.o $(API_LIB) $(LIB)
	$(CC) -shared -Wl,--exclude-libs,ALL -Wl,--no-undefined $(LDFLAGS) -o $@ \
	    $(BUILD)/obj/api/call.o $(API_LIB) $(LIB) $(API_LIBS)

$(SRV_LIB): $(SRV_OBJ)
	@mkdir -p $(dir $@)
	rm -f $@ && ar rcs $@ $^

$(BUILD)/gen/assets.c: scripts/embed-assets $(SRV_ASSETS)
	@mkdir -p $(dir $@)
	scripts/embed-assets $(SRV_ASSETS) > $@.tmp && mv $@.tmp $@

$(BUILD)/obj/gen/assets.o: $(BUILD)/gen/assets.c
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) $(DEPFLAGS) -Iserver -c $< -o $@

# The programs and tests link the static libraries.  cli/main.c is the
# program; the other cli/ modules (`ftmd batch`) are linked with it.
CLI_OBJ := $(patsubst %.c,$(BUILD)/obj/%.o,$(filter-out cli/main.c,$(wildcard cli/*.c)))
$(BUILD)/obj/cli/%.o: cli/%.c
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) $(DEPFLAGS) $(API_CFLAGS) -c $< -o $@

$(BUILD)/ftmd: cli/main.c $(CLI_OBJ) $(API_LIB) $(LIB)
	@mkdir -p $(BUILD)/deps
	$(CC) $(CFLAGS) $(LINK_DEPFLAGS) $(API_CFLAGS) $< $(CLI_OBJ) $(API_LIB) $(LIB) $(LDFLAGS) $(API_LIBS) -o $@

$(BUILD)/ftmd-server: server/main.c $(SRV_LIB) $(API_LIB) $(LIB)
	@mkdir -p $(BUILD)/deps
	$(CC) $(CFLAGS) $(LINK_DEPFLAGS) $(SRV_CFLAGS) $< $(SRV_LIB) $(API_LIB) $(LIB) $(LDFLAGS) $(MHD_LIBS) $(API_LIBS) -o $@

# The OpenAPI document: the template completed from the code's tables
# (api/gen/openapi.c).  `make openapi` refreshes the committed copy, which
# tests/openapi/run.sh compares with the generated one.
$(BUILD)/ftmd-openapi: api/gen/openapi.c $(API_LIB) $(LIB)
	@mkdir -p $(BUILD)/deps
	$(CC) $(CFLAGS) $(LINK_DEPFLAGS) $(API_CFLAGS) $< $(API_LIB) $(LIB) $(LDFLAGS) $(API_LIBS) -o $@

$(OPENAPI): api/openapi.in.json $(BUILD)/ftmd-openapi
	@mkdir -p $(dir $@)
	$(BUILD)/ftmd-openapi api/openapi.in.json > $@.tmp && mv $@.tmp $@

.PHONY: openapi
openapi: $(OPENAPI)
	cp $(OPENAPI) api/openapi.json

# `make generated`: every committed file derived from the code's tables, after
# a range or member changed there: the OpenAPI document, the hostile cases and
# the ranges of docs/api.md's tables (their tests fail until this is run).
.PHONY: generated
generated: openapi
	node scripts/gen/hostile-fields.mjs > tests/hostile/fields.txt.tmp
	mv tests/hostile/fields.txt.tmp tests/hostile/fields.txt
	node scripts/gen/api-md.mjs --fix

run: $(BUILD)/ftmd-server $(BUILD)/ftmd
	$(BUILD)/ftmd-server

$(BUILD)/ftmd-bench: bench/bench.c $(LIB)
	@mkdir -p $(BUILD)/deps
	$(CC) $(CFLAGS) $(LINK_DEPFLAGS) $(PUBLIC_CFLAGS) $< $(LIB) $(LDFLAGS) $(CORE_LIBS) -o $@

# The adversarial battery of the certified exact peak (tests/battery/):
# ftmd.h only.  `make test` runs its reduced set, `make battery` (CI) all.
$(BUILD)/ftmd-battery: tests/battery/battery.c $(LIB)
	@mkdir -p $(BUILD)/deps
	$(CC) $(CFLAGS) $(LINK_DEPFLAGS) $(PUBLIC_CFLAGS) $< $(LIB) $(LDFLAGS) $(CORE_LIBS) -o $@

.PHONY: battery
battery: $(BUILD)/ftmd-battery
	$(BUILD)/ftmd-battery

# Unit tests see every layer (some test the server's modules) and the
# core's internal headers.
$(BUILD)/tests/%: tests/unit/%.c $(SRV_LIB) $(API_LIB) $(LIB)
	@mkdir -p $(dir $@) $(BUILD)/deps
	$(CC) $(CFLAGS) $(LINK_DEPFLAGS) $(SRV_CFLAGS) -Icore -Itests/unit $< $(SRV_LIB) $(API_LIB) $(LIB) $(LDFLAGS) $(MHD_LIBS) $(API_LIBS) $(TEST_LIBS) -o $@

-include $(shell find $(BUILD) -name '*.d' 2>/dev/null)

test: all
	@scripts/run-tests $(BUILD)

bench: $(BUILD)/ftmd-bench
	$(BUILD)/ftmd-bench

clean:
	rm -rf $(BUILD)

# `make install [PREFIX=/usr/local] [DESTDIR=]`: the programs, the library
# (static and shared) with its header and pkg-config file (from
# scripts/ftmd.pc.in), the man pages.
PREFIX  ?= /usr/local
INSTALL_FILES := bin/ftmd bin/ftmd-server include/ftmd.h lib/libftmd.a \
                 lib/libftmd.so.$(VERSION) lib/$(SONAME) lib/libftmd.so \
                 lib/pkgconfig/ftmd.pc share/man/man1/ftmd.1 \
                 share/man/man8/ftmd-server.8
.PHONY: install uninstall
install: $(LIB) $(SHLIB) $(BUILD)/ftmd $(BUILD)/ftmd-server scripts/ftmd.pc.in
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/include \
	    $(DESTDIR)$(PREFIX)/lib/pkgconfig $(DESTDIR)$(PREFIX)/share/man/man1 \
	    $(DESTDIR)$(PREFIX)/share/man/man8
	install -m 755 $(BUILD)/ftmd $(BUILD)/ftmd-server $(DESTDIR)$(PREFIX)/bin/
	install -m 644 core/include/ftmd.h $(DESTDIR)$(PREFIX)/include/
	install -m 644 $(LIB) $(DESTDIR)$(PREFIX)/lib/
	install -m 755 $(SHLIB) $(DESTDIR)$(PREFIX)/lib/
	ln -sf libftmd.so.$(VERSION) $(DESTDIR)$(PREFIX)/lib/$(SONAME)
	ln -sf $(SONAME) $(DESTDIR)$(PREFIX)/lib/libftmd.so
	sed -e 's|@PREFIX@|$(PREFIX)|' -e 's|@VERSION@|$(VERSION)|' \
	    scripts/ftmd.pc.in > $(DESTDIR)$(PREFIX)/lib/pkgconfig/ftmd.pc
	install -m 644 docs/man/ftmd.1 $(DESTDIR)$(PREFIX)/share/man/man1/
	install -m 644 docs/man/ftmd-server.8 $(DESTDIR)$(PREFIX)/share/man/man8/
	@# The dynamic linker's cache, for a real (not staged) install as root.
	@if [ -z "$(DESTDIR)" ] && [ "$$(id -u)" -eq 0 ] && command -v ldconfig >/dev/null; then \
	    echo ldconfig; ldconfig; fi

uninstall:
	rm -f $(addprefix $(DESTDIR)$(PREFIX)/,$(INSTALL_FILES))

# `make fuzz [FUZZ_SECONDS=60]`: builds the libFuzzer targets fuzz/fuzz_*.c
# with clang (ASan + UBSan, every report fatal) and runs each for
# FUZZ_SECONDS from its seed corpus fuzz/corpus/<target>/ (scripts/run-fuzz);
# fails on any crash, leak, hang or sanitizer report.
FUZZ_CC      ?= clang
FUZZ_SECONDS ?= 60
FUZZ_BUILD   := $(BUILD)/fuzz
FUZZ_CFLAGS  := -std=c11 -D_POSIX_C_SOURCE=200809L -O1 -g -Wall -Wextra \
                -Werror -fno-omit-frame-pointer \
                -fsanitize=fuzzer,address,undefined \
                -fno-sanitize-recover=undefined
FUZZ_BIN     := $(patsubst fuzz/%.c,$(FUZZ_BUILD)/%,$(wildcard fuzz/fuzz_*.c))
.PHONY: fuzz fuzz-build
fuzz-build: $(FUZZ_BIN)

# fuzz_http links the server too; fuzz_api only the library.  The core's
# sources are compiled in the same command, so it sees the core's headers.
$(FUZZ_BUILD)/fuzz_api: fuzz/fuzz_api.c tests/unit/json_finite.h $(LIB_SRC) $(CORE_HDR) $(wildcard api/*.h)
	@mkdir -p $(dir $@)
	$(FUZZ_CC) $(FUZZ_CFLAGS) $(CORE_CFLAGS) $(API_CFLAGS) $< $(LIB_SRC) $(API_LIBS) -o $@

$(FUZZ_BUILD)/fuzz_http: fuzz/fuzz_http.c $(LIB_SRC) $(SRV_SRC) \
        $(BUILD)/gen/assets.c $(CORE_HDR) $(wildcard api/*.h server/*.h server/*/*.h)
	@mkdir -p $(dir $@)
	$(FUZZ_CC) $(FUZZ_CFLAGS) $(CORE_CFLAGS) $(SRV_CFLAGS) $< $(LIB_SRC) \
	    $(SRV_SRC) $(BUILD)/gen/assets.c $(MHD_LIBS) $(API_LIBS) -o $@

fuzz: $(FUZZ_BIN)
	scripts/run-fuzz $(FUZZ_BUILD) $(FUZZ_SECONDS)

# `make bench-peers`: ftmd-bench, numpy, scipy, and ftmd-server vs nginx with
# wrk, side by side in one run, then the ratios (docs/BENCHMARKS.md).  Not in
# .ci/run; installs its peers itself (bench/install-peers).
.PHONY: bench-peers
bench-peers: $(BUILD)/ftmd $(BUILD)/ftmd-bench $(BUILD)/ftmd-server
	bench/install-peers
	bench/peers.sh $(BUILD)

# `make figures`: the validation report's figures and their data
# (docs/validation/, docs/validation.md) from the CLI's own answers, with
# Debian's matplotlib (scripts/install-deps).  tests/validation/run.sh checks
# that the committed data is what the code computes.
.PHONY: figures
figures: $(BUILD)/ftmd
	scripts/figures --build $(BUILD) --out docs/validation
# --- Python client (issue 14; a self-contained block) ----------------------
# `make install` also puts clients/python/ftmd_client under PYTHON_SITE:
# PREFIX=/usr lands in Debian's /usr/lib/python3/dist-packages, on
# python3's path; for another PREFIX set PYTHONPATH (or PYTHON_SITE).
PYTHON_SITE ?= $(PREFIX)/lib/python3/dist-packages
PY_CLIENT   := $(wildcard clients/python/ftmd_client/*.py)
.PHONY: install-python uninstall-python
install: install-python
uninstall: uninstall-python
install-python:
	install -d $(DESTDIR)$(PYTHON_SITE)/ftmd_client
	install -m 644 $(PY_CLIENT) $(DESTDIR)$(PYTHON_SITE)/ftmd_client/

uninstall-python:
	rm -rf $(DESTDIR)$(PYTHON_SITE)/ftmd_client

# `make python-wheel`: the package (clients/python/pyproject.toml) as a wheel
# in BUILD/python, built offline by Debian's python3-build from a copy, so
# that setuptools' leftovers stay out of the tree.  The wheel's name carries
# ftmd.h's version: a client __version__ that differs fails the build.
PY_WHEEL := $(BUILD)/python/ftmd_client-$(VERSION)-py3-none-any.whl
.PHONY: python-wheel
python-wheel: $(PY_WHEEL)
$(PY_WHEEL): $(PY_CLIENT) clients/python/pyproject.toml clients/python/README.md
	rm -rf $(BUILD)/python && mkdir -p $(BUILD)/python/src
	cp -r clients/python/pyproject.toml clients/python/README.md \
	    clients/python/ftmd_client $(BUILD)/python/src/
	/usr/bin/python3 -m build --no-isolation --wheel --outdir $(BUILD)/python \
	    $(BUILD)/python/src >$(BUILD)/python/build.log 2>&1 || \
	    { cat $(BUILD)/python/build.log; exit 1; }
	test -f $@ || { echo "no $@: is ftmd_client.__version__ $(VERSION)?"; exit 1; }

# --- Compression (issue 14; a self-contained block) ------------------------
# server/repr/gzip.c compresses answers with zlib: the server, the server's tests
# and fuzz_http link it.
ZLIB_LIBS := $(shell pkg-config --libs zlib 2>/dev/null)
MHD_LIBS  += $(ZLIB_LIBS)
