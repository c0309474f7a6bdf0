#!/bin/sh
# `make install` / `make uninstall` into a scratch DESTDIR, and a third program
# built against the installed library through pkg-config --static.
# Usage: tests/install/run.sh BUILD_DIR (already built: make BUILD=BUILD_DIR all)
# Prints "N passed, N failed"; exits non-zero if any check failed.

here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=${1:?usage: $0 BUILD_DIR}
case $build in /*) ;; *) build=$PWD/$build ;; esac

passed=0
failed=0
pass() { passed=$((passed + 1)); }
fail() { failed=$((failed + 1)); echo "FAIL: $*"; }
check() { # check DESCRIPTION COMMAND...
    what=$1
    shift
    if "$@"; then pass; else fail "$what"; fi
}

dest=$(mktemp -d) || exit 1
log=$dest.log
trap 'rm -rf "$dest" "$log"' EXIT
files="bin/ftmd bin/ftmd-server include/ftmd.h lib/libftmd.a
lib/pkgconfig/ftmd.pc share/man/man1/ftmd.1 share/man/man8/ftmd-server.8"

if make -C "$root" BUILD="$build" DESTDIR="$dest" PREFIX=/usr install >"$log" 2>&1
then pass; else fail "make install"; cat "$log"; fi
for f in $files; do
    check "installed $f" test -s "$dest/usr/$f"
done
check "bin/ftmd is executable" test -x "$dest/usr/bin/ftmd"
check "bin/ftmd-server is executable" test -x "$dest/usr/bin/ftmd-server"

# Version in ftmd.pc is the one defined in the header.
hdr_version=$(sed -n 's/^#define FTMD_VERSION_STRING "\(.*\)"/\1/p' "$root/core/ftmd.h")
pc() {
    PKG_CONFIG_PATH=$dest/usr/lib/pkgconfig PKG_CONFIG_SYSROOT_DIR=$dest \
        pkg-config "$@" ftmd
}
check "ftmd.pc version is $hdr_version" test "$(pc --modversion)" = "$hdr_version"

# The flags must point into DESTDIR and carry the private dependencies.
flags=$(pc --cflags --libs --static) || fail "pkg-config --static ftmd"
echo "pkg-config --cflags --libs --static ftmd: $flags"
for want in "-I$dest/usr/include" "-L$dest/usr/lib" -lftmd -ljansson -lnlopt -lm; do
    case " $flags " in
    *" $want "*) pass ;;
    *) fail "flag $want missing from: $flags" ;;
    esac
done

# A third program: ftmd_version() and the equal-resonance design of an
# undamped primary, r = 0.1, fe = 1.  Expected ωa = 1/√(1+r) = 1/√1.1
# = 0.953462589 (Eq 21 of the paper, physics.md §4: μ_lim equal at both
# resonances).
cat >"$dest/prog.c" <<'PROG'
#include <stdio.h>
#include <string.h>
#include <ftmd.h>

int main(void)
{
    ftmd_design_request req = {.r = 0.1, .fe = 1, .xi1 = 0, .xi2 = 0,
                               .criterion = FTMD_EQUAL_RESONANCE};
    ftmd_design_result res;
    ftmd_error err;
    if (strcmp(ftmd_version(), FTMD_VERSION_STRING) != 0) {
        fprintf(stderr, "version %s, header %s\n", ftmd_version(),
                FTMD_VERSION_STRING);
        return 1;
    }
    if (ftmd_design_optimum(&req, &res, &err) != FTMD_OK || res.n < 1) {
        fprintf(stderr, "design failed: %s\n", err.text);
        return 1;
    }
    printf("%.9f\n", res.design[0].omega_a);
    return 0;
}
PROG
# A library built with SANITIZE=1 needs the sanitizers' runtime in the program.
san=""
nm "$dest/usr/lib/libftmd.a" 2>/dev/null | grep -q __asan_init &&
    san="-fsanitize=address,undefined"
# shellcheck disable=SC2086 # $flags and $san are lists of words
if ${CC:-cc} -std=c11 -Wall -Wextra -Werror $san -o "$dest/prog" "$dest/prog.c" $flags
then pass; else fail "compile against the installed library"; fi
got=$("$dest/prog") || fail "run the program"
if awk -v g="$got" 'BEGIN { e = 1 / sqrt(1.1); d = g - e; if (d < 0) d = -d;
                            exit !(g != "" && d <= 1e-6 * e) }'
then pass; else fail "omega_a = $got, expected 1/sqrt(1.1) = 0.953463"; fi
echo "omega_a = $got (expected 0.953462589)"

if make -C "$root" BUILD="$build" DESTDIR="$dest" PREFIX=/usr uninstall >"$log" 2>&1
then pass; else fail "make uninstall"; cat "$log"; fi
for f in $files; do
    check "uninstalled $f" test ! -e "$dest/usr/$f"
done

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
