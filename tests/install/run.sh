#!/bin/sh
# `make install` / `make uninstall` into a scratch DESTDIR; a third program
# built against the installed library through pkg-config, once shared (run
# with LD_LIBRARY_PATH into DESTDIR) and once static; the exported symbols of
# both libraries against what ftmd.h declares.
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
version=$(sed -n 's/^#define FTMD_VERSION_STRING "\(.*\)"/\1/p' "$root/core/include/ftmd.h")
major=${version%%.*}
files="bin/ftmd bin/ftmd-server include/ftmd.h lib/libftmd.a
lib/libftmd.so.$version lib/libftmd.so.$major lib/libftmd.so
lib/pkgconfig/ftmd.pc share/man/man1/ftmd.1 share/man/man8/ftmd-server.8"

if make -C "$root" BUILD="$build" DESTDIR="$dest" PREFIX=/usr install >"$log" 2>&1
then pass; else fail "make install"; cat "$log"; fi
for f in $files; do
    check "installed $f" test -s "$dest/usr/$f"
done
check "bin/ftmd is executable" test -x "$dest/usr/bin/ftmd"
check "bin/ftmd-server is executable" test -x "$dest/usr/bin/ftmd-server"

# Version in ftmd.pc is the one defined in the header.
hdr_version=$version
pc() {
    PKG_CONFIG_PATH=$dest/usr/lib/pkgconfig PKG_CONFIG_SYSROOT_DIR=$dest \
        pkg-config "$@" ftmd
}
check "ftmd.pc version is $hdr_version" test "$(pc --modversion)" = "$hdr_version"

# The flags must point into DESTDIR; the static ones carry the private
# dependencies, and no JSON library: a C user of ftmd.h links none.
flags=$(pc --cflags --libs) || fail "pkg-config ftmd"
static_flags=$(pc --cflags --libs --static) || fail "pkg-config --static ftmd"
echo "pkg-config --cflags --libs ftmd: $flags"
echo "pkg-config --cflags --libs --static ftmd: $static_flags"
for want in "-I$dest/usr/include" "-L$dest/usr/lib" -lftmd -lnlopt -lm; do
    case " $static_flags " in
    *" $want "*) pass ;;
    *) fail "flag $want missing from: $static_flags" ;;
    esac
done
case " $static_flags " in
*jansson*) fail "the core library's flags name jansson: $static_flags" ;;
*) pass ;;
esac

# The shared library: its soname, and exactly ftmd.h's functions exported
# (every ftmd_NAME followed by "(" in the header), nothing else with a
# prefix of ours in either library.
so=$dest/usr/lib/libftmd.so.$version
soname=$(readelf -d "$so" | sed -n 's/.*(SONAME).*\[\(.*\)\]/\1/p')
check "soname is libftmd.so.$major (got $soname)" test "$soname" = "libftmd.so.$major"
check "libftmd.so.$major links to libftmd.so.$version" \
    test "$(readlink "$dest/usr/lib/libftmd.so.$major")" = "libftmd.so.$version"
grep -oE '\bftmd_[a-z0-9_]+\(' "$root/core/include/ftmd.h" | tr -d '(' | sort -u \
    >"$dest/declared"
nm -D --defined-only "$so" | awk '$2 == "T" { sub(/@.*/, "", $3); print $3 }' |
    sort -u >"$dest/exported"
if cmp -s "$dest/declared" "$dest/exported"; then pass; else
    fail "libftmd.so exports other than ftmd.h's functions:"
    diff "$dest/declared" "$dest/exported"
fi
echo "libftmd.so exports $(wc -l <"$dest/exported") functions, ftmd.h declares $(wc -l <"$dest/declared")"
others=$(nm -D --defined-only "$so" | awk '$2 != "A" { sub(/@.*/, "", $3); print $3 }' |
    grep -vxF -f "$dest/declared")
check "libftmd.so exports nothing else (got: $others)" test -z "$others"
# The static archive holds the internals too (ftmdi_, hidden from the shared
# library), but no ftmd_ name ftmd.h does not declare.
stray=$(nm -g --defined-only "$dest/usr/lib/libftmd.a" |
    awk 'NF == 3 { print $3 }' | grep '^ftmd_' | sort -u |
    grep -vxF -f "$dest/declared")
check "libftmd.a has no undeclared ftmd_ symbol (got: $stray)" test -z "$stray"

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
# The omega_a the program prints: 1/sqrt(1.1) = 0.953462589.
expect_omega() { # expect_omega HOW OUTPUT
    if awk -v g="$2" 'BEGIN { e = 1 / sqrt(1.1); d = g - e; if (d < 0) d = -d;
                              exit !(g != "" && d <= 1e-6 * e) }'
    then pass; else fail "$1: omega_a = $2, expected 1/sqrt(1.1) = 0.953463"; fi
    echo "$1: omega_a = $2 (expected 0.953462589)"
}
# shellcheck disable=SC2086 # $flags and $san are lists of words
if ${CC:-cc} -std=c11 -Wall -Wextra -Werror $san -o "$dest/prog-shared" "$dest/prog.c" $flags
then pass; else fail "compile against the installed shared library"; fi
needed=$(readelf -d "$dest/prog-shared" | grep NEEDED)
case $needed in
*"[libftmd.so.$major]"*) pass ;;
*) fail "the shared program does not need libftmd.so.$major: $needed" ;;
esac
case $needed in
*jansson*) fail "the shared program needs jansson: $needed" ;;
*) pass ;;
esac
got=$(LD_LIBRARY_PATH=$dest/usr/lib "$dest/prog-shared") || fail "run the shared program"
expect_omega shared "$got"

# Static: the archive by name, the private dependencies from --static.
static_flags=$(echo "$static_flags" | sed 's/-lftmd\b/-l:libftmd.a/')
# shellcheck disable=SC2086
if ${CC:-cc} -std=c11 -Wall -Wextra -Werror $san -o "$dest/prog-static" "$dest/prog.c" $static_flags
then pass; else fail "compile against the installed static library"; fi
case $(readelf -d "$dest/prog-static" | grep NEEDED) in
*libftmd*) fail "the static program needs libftmd.so" ;;
*) pass ;;
esac
got=$(env -u LD_LIBRARY_PATH "$dest/prog-static") || fail "run the static program"
expect_omega static "$got"

if make -C "$root" BUILD="$build" DESTDIR="$dest" PREFIX=/usr uninstall >"$log" 2>&1
then pass; else fail "make uninstall"; cat "$log"; fi
for f in $files; do
    check "uninstalled $f" test ! -e "$dest/usr/$f"
done

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
