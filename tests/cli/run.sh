#!/bin/sh
# Data-driven suite for the ftmd CLI.  Usage: tests/cli/run.sh BUILD_DIR
#
# Each directory under tests/cli/cases/ is one case:
#   args        the command-line arguments (one line, split on blanks)
#   input.json  the request; fed on stdin unless args names a FILE
#               (a second word other than "-"), then stdin is empty
#   input.sh    instead of input.json: a script whose output is stdin
#   expect      one check per line (blank lines and # comments ignored):
#     exit N               exit status
#     status N             .status of the problem
#     type SLUG            .type is "/problems/SLUG"
#     field PTR            .field is PTR
#     nofield              the problem has no .field
#     has PATH             member PATH exists (dotted: peak.y1, y1.0)
#     lacks PATH           member PATH does not exist
#     equals PATH JSON     member PATH equals the JSON value
#     approx PATH X TOL    |PATH - X| <= TOL |X|
#     length PATH N        array PATH has N entries
#     stdout-contains TEXT / stderr-contains TEXT
#     stdout-matches ERE   some line of stdout matches
#     stdout-empty
# Every case whose stdout is not empty must print one JSON document ending
# in a newline, except for --help and --version.  Then every
# examples/*.json must be answered (exit 0), and each examples/<endpoint>.json
# must be the example that --help shows.
# Prints "N passed, N failed"; exits non-zero if any check failed.
# FTMD_WRAP, if set, prefixes every ftmd invocation (split on blanks), e.g.
# FTMD_WRAP="valgrind --error-exitcode=99 -q" for a memcheck run: an error
# then shows as a wrong exit status.

here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=${1:-build}
case $build in /*) ;; *) build=$(pwd)/$build ;; esac
ftmd=$build/ftmd
command -v jq >/dev/null || { echo "run.sh: jq is required" >&2; exit 2; }
[ -x "$ftmd" ] || { echo "run.sh: no $ftmd" >&2; exit 2; }

tmp=$(mktemp -d) || exit 2
trap 'rm -rf "$tmp"' EXIT INT TERM
passed=0
failed=0

# jq program: the dotted path $p as a jq path (numbers index arrays).
# shellcheck disable=SC2016 # $p is jq's, not the shell's
JQPATH='($p | split(".") | map(tonumber? // .))'

fail() {
    echo "FAIL $case_name: $*"
    ok=0
}

check() { # check KEYWORD ARGS... against $tmp/out, $tmp/err, $status
    kw=$1
    shift
    case $kw in
    exit) [ "$status" = "$1" ] || fail "exit $status, expected $1" ;;
    status) jq -e --argjson v "$1" '.status == $v' "$tmp/out" >/dev/null ||
        fail "status is $(jq -c .status "$tmp/out"), expected $1" ;;
    type) jq -e --arg v "/problems/$1" '.type == $v' "$tmp/out" >/dev/null ||
        fail "type is $(jq -c .type "$tmp/out"), expected /problems/$1" ;;
    field) jq -e --arg v "$1" '.field == $v' "$tmp/out" >/dev/null ||
        fail "field is $(jq -c .field "$tmp/out"), expected $1" ;;
    nofield) jq -e 'has("field") | not' "$tmp/out" >/dev/null ||
        fail "has a field: $(jq -c .field "$tmp/out")" ;;
    has | lacks)
        jq -e --arg p "$1" "$JQPATH as \$k | try (getpath(\$k[:-1]) |
            if type == \"array\" then \$k[-1] < length
            elif type == \"object\" then has(\$k[-1]) else false end)
            catch false" "$tmp/out" >/dev/null
        found=$?
        if [ "$kw" = has ] && [ $found -ne 0 ]; then fail "no member $1"; fi
        if [ "$kw" = lacks ] && [ $found -eq 0 ]; then fail "has member $1"; fi ;;
    equals)
        p=$1
        shift
        jq -e --arg p "$p" --argjson v "$*" "getpath($JQPATH) == \$v" \
            "$tmp/out" >/dev/null ||
            fail "$p is $(jq -c --arg p "$p" "getpath($JQPATH)" "$tmp/out"), expected $*" ;;
    approx)
        jq -e --arg p "$1" --argjson x "$2" --argjson t "$3" \
            "getpath($JQPATH) as \$v | (\$v | type) == \"number\" and
             ((\$v - \$x) | fabs) <= \$t * (\$x | fabs)" "$tmp/out" >/dev/null ||
            fail "$1 is $(jq -c --arg p "$1" "getpath($JQPATH)" "$tmp/out"), expected $2 within $3" ;;
    length)
        jq -e --arg p "$1" --argjson n "$2" "getpath($JQPATH) | length == \$n" \
            "$tmp/out" >/dev/null ||
            fail "$1 has $(jq --arg p "$1" "getpath($JQPATH) | length" "$tmp/out") entries, expected $2" ;;
    stdout-contains) grep -qF -- "$*" "$tmp/out" || fail "stdout lacks: $*" ;;
    stderr-contains) grep -qF -- "$*" "$tmp/err" || fail "stderr lacks: $*" ;;
    stdout-matches) grep -qE -- "$*" "$tmp/out" || fail "no stdout line matches: $*" ;;
    stdout-empty) [ ! -s "$tmp/out" ] || fail "stdout not empty" ;;
    *) fail "unknown check '$kw'" ;;
    esac
}

# One JSON document ending in a newline.
is_json_answer() {
    [ "$(tail -c 1 "$tmp/out" | od -An -c | tr -d ' ')" = '\n' ] &&
        [ "$(jq -s length "$tmp/out" 2>/dev/null)" = 1 ]
}

run_case() { # run_case DIR
    dir=$1
    case_name=$(basename "$dir")
    ok=1
    args=$(cat "$dir/args" 2>/dev/null)
    set -f
    # shellcheck disable=SC2086
    set -- $args
    set +f
    if [ -f "$dir/input.sh" ]; then
        (cd "$dir" && sh ./input.sh) >"$tmp/in"
    elif { [ $# -lt 2 ] || [ "$2" = - ]; } && [ -f "$dir/input.json" ]; then
        cp "$dir/input.json" "$tmp/in"
    else
        : >"$tmp/in"
    fi
    # shellcheck disable=SC2086 # FTMD_WRAP is a list of words
    (cd "$dir" && $FTMD_WRAP "$ftmd" "$@") <"$tmp/in" >"$tmp/out" 2>"$tmp/err"
    status=$?
    case " $args " in
    *" --help "* | *" -h "* | *" --version "*) ;;
    *) if [ -s "$tmp/out" ] && ! is_json_answer; then
           fail "stdout is not one JSON document ending in a newline"
       fi ;;
    esac
    while IFS= read -r line || [ -n "$line" ]; do
        case $line in '' | '#'*) continue ;; esac
        set -f
        # shellcheck disable=SC2086
        set -- $line
        set +f
        check "$@"
    done <"$dir/expect"
    if [ $ok -eq 1 ]; then passed=$((passed + 1)); else failed=$((failed + 1)); fi
}

for dir in "$here"/cases/*/; do
    run_case "${dir%/}"
done

# The examples: every one answered; the plain ones are --help's.
# shellcheck disable=SC2086
$FTMD_WRAP "$ftmd" --help >"$tmp/help" 2>&1
for ex in "$root"/examples/*.json; do
    [ -f "$ex" ] || continue
    case_name="examples/$(basename "$ex")"
    ok=1
    name=$(basename "$ex" .json)
    endpoint=${name%-physical}
    # shellcheck disable=SC2086
    $FTMD_WRAP "$ftmd" "$endpoint" "$ex" >"$tmp/out" 2>"$tmp/err"
    status=$?
    check exit 0
    is_json_answer || fail "stdout is not one JSON document ending in a newline"
    if [ "$endpoint" = "$name" ]; then
        grep -qF -- "$(cat "$ex")" "$tmp/help" || fail "not the example of --help"
    fi
    if [ $ok -eq 1 ]; then passed=$((passed + 1)); else failed=$((failed + 1)); fi
done

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
