# ftmd -- build, test, benchmark.  `make` builds into build/; `make test` runs
# every test.  Missing Debian packages are installed by scripts/install-deps.

CC      ?= cc
BUILD   ?= build
PKGS    := libmicrohttpd jansson nlopt cmocka
VERSION := $(shell sed -n 's/^\#define FTMD_VERSION_STRING "\(.*\)"/\1/p' core/ftmd.h)

ifneq ($(filter clean,$(MAKECMDGOALS)),clean)
ifneq ($(shell pkg-config --exists $(PKGS) 2>/dev/null && echo ok),ok)
$(info ftmd: dependencies missing, running scripts/install-deps)
DEPS_LOG := $(shell scripts/install-deps 1>&2; echo $$?)
ifneq ($(DEPS_LOG),0)
$(error scripts/install-deps failed)
endif
endif
endif

CFLAGS  ?= -O2
CFLAGS  += -std=c11 -D_POSIX_C_SOURCE=200809L -Wall -Wextra -g -Icore -Iapi
ifeq ($(WERROR),1)
CFLAGS  += -Werror
endif
ifeq ($(SANITIZE),1)
CFLAGS  += -fsanitize=address,undefined -fno-omit-frame-pointer
LDFLAGS += -fsanitize=address,undefined
endif

LIB_CFLAGS := $(shell pkg-config --cflags jansson nlopt)
LIB_LIBS   := $(shell pkg-config --libs jansson nlopt) -lm
MHD_CFLAGS := $(shell pkg-config --cflags libmicrohttpd)
MHD_LIBS   := $(shell pkg-config --libs libmicrohttpd)
TEST_LIBS  := $(shell pkg-config --libs cmocka)

LIB_SRC   := $(wildcard core/*.c api/*.c)
LIB_OBJ   := $(LIB_SRC:%.c=$(BUILD)/obj/%.o)
TEST_SRC  := $(wildcard tests/unit/test_*.c)
TEST_BIN  := $(TEST_SRC:tests/unit/%.c=$(BUILD)/tests/%)
LIB       := $(BUILD)/libftmd.a
PROGRAMS  := $(BUILD)/ftmd $(BUILD)/ftmd-bench

.PHONY: all test test-unit test-cli bench clean
all: $(LIB) $(PROGRAMS) $(TEST_BIN)

$(BUILD)/obj/%.o: %.c $(wildcard core/*.h api/*.h)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) $(LIB_CFLAGS) -c $< -o $@

$(LIB): $(LIB_OBJ)
	@mkdir -p $(dir $@)
	rm -f $@ && ar rcs $@ $^

$(BUILD)/ftmd: cli/ftmd.c $(LIB)
	$(CC) $(CFLAGS) $(LIB_CFLAGS) $< $(LIB) $(LDFLAGS) $(LIB_LIBS) -o $@

$(BUILD)/ftmd-bench: bench/bench.c $(LIB)
	$(CC) $(CFLAGS) $(LIB_CFLAGS) $< $(LIB) $(LDFLAGS) $(LIB_LIBS) -o $@

$(BUILD)/tests/%: tests/unit/%.c tests/unit/support.h $(LIB)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) $(LIB_CFLAGS) -Itests/unit $< $(LIB) $(LDFLAGS) $(LIB_LIBS) $(TEST_LIBS) -o $@

test: all
	@scripts/run-tests $(BUILD)

bench: $(BUILD)/ftmd-bench
	$(BUILD)/ftmd-bench

clean:
	rm -rf $(BUILD)
