#!/usr/bin/env bash
# The hostile-input suite: every request of cases.txt and fields.txt is sent
# to the real BUILD/ftmd-server (POST /ENDPOINT) and to the CLI (BUILD/ftmd
# ENDPOINT FILE).  Each must be refused with the case's status, problem type
# and field (the JSON Pointer of the member at fault, or none), by both, with
# the same body byte for byte, and the server must keep serving: /healthz
# after every batch, and no 5xx in its access log.
# Usage: tests/hostile/run.sh BUILD.  Ends with "N passed, N failed".
#
# A case is one line: NAME ENDPOINT STATUS TYPE FIELD BODY; FIELD "-" means
# the problem names no field; BODY "$ CMD" means the output of sh -c CMD.
set -u
BUILD=${1:-build}
HERE=$(cd "$(dirname "$0")" && pwd)
# shellcheck source=tests/lib.sh
. "$HERE/../lib.sh"
BATCH=25 # cases between two /healthz probes
for p in "$SERVER" "$CLI"; do
    [ -x "$p" ] || { echo "run.sh: no $p" >&2; exit 2; }
done
command -v jq >/dev/null || { echo "run.sh: jq is required" >&2; exit 2; }
# Quiet: a line for each of hundreds of cases would bury the failures.
ok() { passed=$((passed + 1)); }

# shellcheck disable=SC2119 # the server takes no options here
start_server || bail "the server starts"

# ------------------------------------------------------------ the cases
# Each case i: its body in $TMP/b.i, the CLI's answer in $TMP/c.i, the
# server's in $TMP/s.i.  The HTTP requests of a batch go through one curl
# (one keep-alive connection), followed by a /healthz probe; one jq reads
# every answer.  Answers are one line each (compact JSON and a newline).
names=() endpoints=() wants=()
load() { # FILE: appends its cases
    local name endpoint status type field body
    while IFS=' ' read -r name endpoint status type field body; do
        case $name in '' | '#'*) continue ;; esac
        local i=${#names[@]}
        names+=("$name") endpoints+=("$endpoint")
        wants+=("$status /problems/$type $field")
        if [ "${body:0:2}" = '$ ' ]; then
            (cd "$HERE" && sh -c "${body:2}") >"$TMP/b.$i"
        else
            printf '%s' "$body" >"$TMP/b.$i"
        fi
    done <"$1"
}

# fields.txt is generated: it must be what its generator writes now.
if node "$HERE/../../scripts/gen/hostile-fields.mjs" >"$TMP/fields" 2>"$TMP/gen.err" &&
    cmp -s "$TMP/fields" "$HERE/fields.txt"; then
    ok
else
    not_ok "fields.txt is what scripts/gen/hostile-fields.mjs writes (make generated)"
fi
load "$HERE/cases.txt"
load "$HERE/fields.txt"
n=${#names[@]}

rcs=()
for ((i = 0; i < n; i++)); do
    "$CLI" "${endpoints[i]}" "$TMP/b.$i" >"$TMP/c.$i" 2>/dev/null
    rcs+=($?)
done

# curl's config syntax: one request per block, "next" between them.
for ((first = 0; first < n; first += BATCH)); do
    cfg=$TMP/batch.cfg
    : >"$cfg"
    for ((i = first; i < n && i < first + BATCH; i++)); do
        cat >>"$cfg" <<CFG
url = "$URL/${endpoints[i]}"
header = "Content-Type: application/json"
data-binary = "@$TMP/b.$i"
output = "$TMP/s.$i"
write-out = "%{http_code} %{content_type}\\n"
next
CFG
    done
    printf 'url = "%s"\noutput = "/dev/null"\nwrite-out = "health %%{http_code}\\n"\n' \
        "$URL/healthz" >>"$cfg"
    curl -s --max-time 60 -K "$cfg" >"$TMP/w.$first"
    if kill -0 "$PID" 2>/dev/null && [ "$(tail -n 1 "$TMP/w.$first")" = "health 200" ]; then
        ok
    else
        not_ok "the server serves /healthz after case $((i - 1)) (${names[i - 1]})"
    fi
    head -n -1 "$TMP/w.$first" >>"$TMP/http"
done
mapfile -t http <"$TMP/http"

for ((i = 0; i < n; i++)); do cat "$TMP/c.$i"; done |
    jq -R -r '(fromjson? // {}) | "\(.status) \(.type) \(.field // "-")"' >"$TMP/got"
mapfile -t got <"$TMP/got"

for ((i = 0; i < n; i++)); do
    why=""
    mapfile -t cli <"$TMP/c.$i"
    srv=()
    [ -f "$TMP/s.$i" ] && mapfile -t srv <"$TMP/s.$i"
    [ "${rcs[i]}" = 1 ] || why="$why; CLI exit ${rcs[i]}, expected 1"
    [ "${#cli[@]}" = 1 ] || why="$why; the CLI answer is not one line"
    [ "${got[i]-}" = "${wants[i]}" ] ||
        why="$why; CLI answered '${got[i]-}', expected '${wants[i]}'"
    [ "${http[i]-}" = "${wants[i]%% *} application/problem+json" ] ||
        why="$why; HTTP answered '${http[i]-}'"
    [ "${srv[*]-}" = "${cli[*]-}" ] || why="$why; the HTTP body differs from the CLI's"
    if [ -z "$why" ]; then ok; else not_ok "${names[i]}$why"; fi
done

# Every refusal is a 4xx: the access log has no 5xx line.
stop_server
if grep -Eq '^[A-Z]+ [^ ]* 5[0-9][0-9] ' "$TMP/log"; then
    not_ok "no request was answered with a 5xx: $(grep -E '^[A-Z]+ [^ ]* 5' "$TMP/log" | head -3)"
else
    ok
fi
summary
