#!/usr/bin/env bash
# The layers the build enforces (docs/architecture.md, "Layers"): core/ sees
# only its own headers and NLopt, api/ adds its own headers, core's public
# ftmd.h (core/include/) and jansson, and neither sees libmicrohttpd; server/
# and cli/ see the api and ftmd.h but never the core's internal headers.
# Each file is compiled
# here with exactly those flags (not the Makefile's), its includes are
# checked against its layer, a control proves the flags do exclude the
# layers above, and the built artefacts link only what their layer may.
# Usage: tests/layers/run.sh BUILD.  Ends with "N passed, N failed".
set -u
BUILD=${1:-build}
HERE=$(cd "$(dirname "$0")" && pwd)
# shellcheck source=tests/lib.sh
. "$HERE/../lib.sh"
CC=${CC:-cc}
STD="-std=c11 -D_POSIX_C_SOURCE=200809L -Wall -Wextra -Werror -fsyntax-only"
# shellcheck disable=SC2207 # pkg-config prints words
NLOPT=($(pkg-config --cflags nlopt)) JANSSON=($(pkg-config --cflags jansson))

compiles() { # compiles WHAT FILE FLAGS...
    local what=$1 file=$2
    shift 2
    # shellcheck disable=SC2086 # STD is a list of words
    if "$CC" $STD "$@" -c "$file" 2>"$TMP/err"; then ok "$what"; else
        not_ok "$what"; cat "$TMP/err"; fi
}

# Quoted includes must name a header of the layer (or of those it may see);
# system includes must not be another layer's library.
includes_ok() { # includes_ok FILE FORBIDDEN-SYSTEM-REGEX ALLOWED-DIR...
    local file=$1 forbidden=$2 h d found bad=""
    shift 2
    while read -r h; do
        found=""
        for d in "$@"; do [ -e "$d/$h" ] && found=1; done
        [ -n "$found" ] || bad="$bad \"$h\""
    done < <(sed -n 's/^#include "\([^"]*\)".*/\1/p' "$file")
    if grep -Eq "^#include <($forbidden)" "$file"; then
        bad="$bad $(grep -Eo "^#include <($forbidden)[^>]*>" "$file")"
    fi
    if [ -z "$bad" ]; then ok "$file includes only its layer"; else
        not_ok "$file includes outside its layer:$bad"; fi
}

# A core file includes its module's header, the core's shared ones and
# those of other modules as "sim/sim.h".
for f in core/*.c core/*.h core/*/*.c core/*/*.h; do
    case $f in *.c) compiles "$f compiles with the core's headers and NLopt only" \
        "$f" -Icore/include -Icore "${NLOPT[@]}" ;; esac
    includes_ok "$f" 'jansson|microhttpd' "$(dirname "$f")" core core/include
done
# The layers above see core/include/, so it holds the public header alone;
# each module has one private header (docs/architecture.md).
pub=$(cd core/include && echo *)
if [ "$pub" = ftmd.h ]; then ok "core/include/ holds ftmd.h alone"
else not_ok "core/include/ holds $pub"; fi
for d in core/*/; do
    [ "$d" = core/include/ ] && continue
    h=$(cd "$d" && echo *.h)
    case $h in *' '*|'*.h') not_ok "$d has private headers: $h" ;;
    *) ok "$d has one private header, $h" ;; esac
done

for f in api/*.c api/*.h; do
    # api/ may use core's public header only, not its internals.
    case $f in *.c) compiles "$f compiles with api, ftmd.h and jansson only" \
        "$f" -Iapi -Icore/include "${NLOPT[@]}" "${JANSSON[@]}" ;; esac
    includes_ok "$f" 'microhttpd' api core/include
done

# server/ and cli/ see their own headers, the api's and core's public
# ftmd.h (server/ libmicrohttpd too), never the core's internals: adding
# #include "internal.h" to one of them fails here.  Within server/, only
# the transport (server/http/) includes libmicrohttpd: the service, the
# handlers and the representations know nothing of the HTTP library.
# shellcheck disable=SC2207 # pkg-config prints words
MHD=($(pkg-config --cflags libmicrohttpd))
for f in server/*.c server/*.h server/*/*.c server/*/*.h; do
    case $f in *.c) compiles "$f compiles with server, api, ftmd.h, jansson and libmicrohttpd only" \
        "$f" -Iserver -Iapi -Icore/include "${JANSSON[@]}" "${MHD[@]}" ;; esac
    case $f in server/http/*) forbidden='nlopt' ;; *) forbidden='nlopt|microhttpd' ;; esac
    includes_ok "$f" "$forbidden" server api core/include
done
for f in cli/*.c cli/*.h; do
    case $f in *.c) compiles "$f compiles with cli, api, ftmd.h and jansson only" \
        "$f" -Icli -Iapi -Icore/include "${JANSSON[@]}" ;; esac
    includes_ok "$f" 'microhttpd|nlopt' cli api core/include
done
printf '#include "internal.h"\n' >"$TMP/server_reaching_in.c"
# shellcheck disable=SC2086
if "$CC" $STD -Iserver -Iapi -Icore/include "${JANSSON[@]}" "${MHD[@]}" \
    -c "$TMP/server_reaching_in.c" 2>/dev/null
then not_ok "server flags let a server file include the core's internal.h"
else ok "server flags refuse the core's internal.h"; fi
printf '#include "sim/sim.h"\n' >"$TMP/api_reaching_in.c"
# shellcheck disable=SC2086
if "$CC" $STD -Iapi -Icore/include "${JANSSON[@]}" -c "$TMP/api_reaching_in.c" 2>/dev/null
then not_ok "api flags let an api file include the core's sim/sim.h"
else ok "api flags refuse the core's sim/sim.h"; fi
# The build itself (its flags are the Makefile's): the headers each api,
# server and cli object was compiled from (-MMD) include no core header but
# ftmd.h.
inside=$(cat "$BUILD"/obj/api/*.d "$BUILD"/obj/server/*.d "$BUILD"/obj/cli/*.d 2>/dev/null |
    tr ' \\:' '\n\n\n' | grep -E '^core/' | grep -vx core/include/ftmd.h | sort -u | tr '\n' ' ')
if [ -z "$inside" ]; then ok "the built api, server and cli include no core internal"
else not_ok "the built api, server or cli include $inside"; fi

# Control: the same flags refuse a core file that reaches for the api, and
# an api file that reaches for the server.
printf '#include "api.h"\n' >"$TMP/core_reaching_up.c"
printf '#include "service.h"\n' >"$TMP/api_reaching_up.c"
# shellcheck disable=SC2086
if "$CC" $STD -Icore "${NLOPT[@]}" -c "$TMP/core_reaching_up.c" 2>/dev/null
then not_ok "core flags let core include api.h"; else ok "core flags refuse api.h"; fi
# shellcheck disable=SC2086
if "$CC" $STD -Iapi -Icore/include "${JANSSON[@]}" -c "$TMP/api_reaching_up.c" 2>/dev/null
then not_ok "api flags let api include service.h"; else ok "api flags refuse service.h"; fi

# What each artefact links: the core library neither JSON nor HTTP, the CLI
# no HTTP.
needs() { readelf -d "$1" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p' | tr '\n' ' '; }
so=$(ls "$BUILD"/libftmd.so.*.*.* 2>/dev/null | head -n 1)
if [ -n "$so" ]; then
    n=$(needs "$so")
    case $n in *jansson*|*microhttpd*) not_ok "libftmd.so needs $n" ;;
    *) ok "libftmd.so needs only: $n" ;; esac
else
    not_ok "no shared library in $BUILD"
fi
n=$(needs "$CLI")
case $n in *microhttpd*) not_ok "the CLI needs libmicrohttpd: $n" ;;
*) ok "the CLI needs no libmicrohttpd" ;; esac
# The objects of the core's sources (not whatever else lies in obj/core/).
core_obj=$(for f in core/*.c core/*/*.c; do echo "$BUILD/obj/${f%.c}.o"; done)
# shellcheck disable=SC2086 # one object a word
calls=$(for o in $core_obj; do nm -u "$o"; done |
    grep -Eo ' (json_|MHD_)[A-Za-z_]*' | sort -u | tr '\n' ' ')
if [ -z "$calls" ]; then ok "no core object calls jansson or libmicrohttpd"
else not_ok "core objects call $calls"; fi

# No two core files and no two core modules call each other in a cycle
# (drivers above searches above objectives, docs/architecture.md); the check
# finds the cycles of two controls.
# shellcheck disable=SC2086
groups=$(python3 "$HERE/cycles.py" --root "$BUILD"/obj/core $core_obj)
if [ -z "$groups" ]; then ok "no call cycle between core files or modules"
else not_ok "core files or modules calling each other in a cycle: $groups"; fi
printf 'int b(void);\nint a(void) { return b(); }\n' >"$TMP/ring_a.c"
printf 'int a(void);\nint b(void) { return a(); }\n' >"$TMP/ring_b.c"
"$CC" -c "$TMP/ring_a.c" -o "$TMP/ring_a.o" && "$CC" -c "$TMP/ring_b.c" -o "$TMP/ring_b.o"
if [ -n "$(python3 "$HERE/cycles.py" "$TMP/ring_a.o" "$TMP/ring_b.o")" ]
then ok "the cycle check sees a control's cycle"; else not_ok "the cycle check misses a control's cycle"; fi
# Two modules, x/ and y/, in a cycle through four files none of which calls
# back the file that calls it.
mkdir -p "$TMP/mod/x" "$TMP/mod/y"
printf 'int b(void);\nint a(void) { return b(); }\n' >"$TMP/mod/x/a.c"
printf 'int b(void) { return 0; }\n' >"$TMP/mod/y/b.c"
printf 'int d(void);\nint c(void) { return d(); }\n' >"$TMP/mod/y/c.c"
printf 'int d(void) { return 0; }\n' >"$TMP/mod/x/d.c"
for f in x/a y/b y/c x/d; do "$CC" -c "$TMP/mod/$f.c" -o "$TMP/mod/$f.o"; done
case $(python3 "$HERE/cycles.py" --root "$TMP/mod" "$TMP"/mod/*/*.o) in
"modules: x/ y/") ok "the cycle check sees a control's cycle between modules" ;;
*) not_ok "the cycle check misses a control's cycle between modules" ;; esac

summary
