#!/usr/bin/env bash
# The layers the build enforces (docs/architecture.md, "Layers"): core/ sees
# only its own headers and NLopt, api/ adds its own headers, core's public
# ftmd.h and jansson, and neither sees libmicrohttpd.  Each file is compiled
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

for f in core/*.c core/*.h; do
    case $f in *.c) compiles "$f compiles with -Icore and NLopt only" "$f" \
        -Icore "${NLOPT[@]}" ;; esac
    includes_ok "$f" 'jansson|microhttpd' core
done

mkdir -p "$TMP/api-public"
cp core/ftmd.h "$TMP/api-public/"
for f in api/*.c api/*.h; do
    # api/ may use core's public header only, not its internals.
    case $f in *.c) compiles "$f compiles with api, ftmd.h and jansson only" \
        "$f" -Iapi -I"$TMP/api-public" "${NLOPT[@]}" "${JANSSON[@]}" ;; esac
    includes_ok "$f" 'microhttpd' api "$TMP/api-public"
done

# Control: the same flags refuse a core file that reaches for the api, and
# an api file that reaches for the server.
printf '#include "api.h"\n' >"$TMP/core_reaching_up.c"
printf '#include "service.h"\n' >"$TMP/api_reaching_up.c"
# shellcheck disable=SC2086
if "$CC" $STD -Icore "${NLOPT[@]}" -c "$TMP/core_reaching_up.c" 2>/dev/null
then not_ok "core flags let core include api.h"; else ok "core flags refuse api.h"; fi
# shellcheck disable=SC2086
if "$CC" $STD -Iapi -I"$TMP/api-public" "${JANSSON[@]}" -c "$TMP/api_reaching_up.c" 2>/dev/null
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
calls=$(for o in "$BUILD"/obj/core/*.o; do nm -u "$o"; done |
    grep -Eo ' (json_|MHD_)[A-Za-z_]*' | sort -u | tr '\n' ' ')
if [ -z "$calls" ]; then ok "no core object calls jansson or libmicrohttpd"
else not_ok "core objects call $calls"; fi

summary
