#!/usr/bin/env bash
# The batch suite: `BUILD/ftmd batch` (cli/batch.c, api/batch_line.c).
# Every expected answer comes from the single-request CLI (`ftmd ENDPOINT`,
# the contract's reference for a body) or from the contract (statuses,
# problem types, fields); the order of the answers from the input.
# Usage: tests/batch/run.sh BUILD.  Ends with "N passed, N failed".
set -u
BUILD=${1:-build}
# shellcheck source=tests/lib.sh
. "$(dirname "$0")/../lib.sh"
[ -x "$CLI" ] || bail "$CLI is built"

# expected_line ENDPOINT REQUEST: the answer line the single CLI implies.
expected_line() {
    local body status=200
    # exit 1: a problem, whose status member is the answer's status
    body=$(printf '%s' "$2" | "$CLI" "$1") ||
        status=$(printf '%s' "$body" | sed -n 's/.*"status":\([0-9]*\).*/\1/p')
    printf '{"status":%s,"body":%s}\n' "$status" "$body"
}

# ------------------------------------------------- answers, in order
# 120 mixed requests (the five endpoints, both design criteria, refusals
# among them), answered by 8 workers on however many cores there are: the
# answer lines must be the single CLI's, in input order.
: >"$TMP/in" && : >"$TMP/want"
for i in $(seq 120); do
    r=$(awk -v i="$i" 'BEGIN { printf "%.4f", 0.01 + 0.004 * i }')
    case $((i % 6)) in
    0) e=design req="{\"r\":$r,\"fe\":1,\"xi1\":0.01}" ;;
    1) e=design req="{\"r\":$r,\"fe\":1,\"criterion\":\"minmax\"}" ;;
    2) e=inverse-design req="{\"fe\":1,\"ya\":$(awk -v r="$r" 'BEGIN { print 3 + 20 * r }')}" ;;
    3) e=response req="{\"system\":{\"r\":$r,\"omega_a\":0.95,\"mu\":0.3,\"fe\":1},\"omega\":{\"from\":0.5,\"to\":1.5,\"points\":21}}" ;;
    4) e=limit-friction req="{\"system\":{\"r\":$r,\"omega_a\":1,\"fe\":1},\"omega\":[0.8,1.2]}" ;;
    5) e=design req="{\"r\":-$r,\"fe\":1}" ;; # refused at /r
    esac
    printf '{"endpoint":"%s","request":%s}\n' "$e" "$req" >>"$TMP/in"
    expected_line "$e" "$req" >>"$TMP/want"
done
"$CLI" batch --threads 8 "$TMP/in" >"$TMP/got" 2>"$TMP/err"
rc=$?
check "120 mixed lines: every answer line is the single CLI's, in input order" \
    cmp -s "$TMP/got" "$TMP/want"
check "some line refused: exit status 1" test "$rc" -eq 1
check "nothing on stderr when it is not a terminal" test ! -s "$TMP/err"
"$CLI" batch --threads 1 <"$TMP/in" >"$TMP/got1"
check "one worker, from stdin: the same bytes" cmp -s "$TMP/got1" "$TMP/want"
grep -v '"r":-' "$TMP/in" >"$TMP/good"
"$CLI" batch "$TMP/good" >/dev/null
check "every line answered 200: exit status 0" test $? -eq 0
check "the simulate endpoint too (the example request)" \
    test "$(jq -c '{endpoint: "simulate", request: .}' examples/simulate.json |
        "$CLI" batch)" = "$(expected_line simulate "$(cat examples/simulate.json)")"

# ------------------------------------------------------- bad lines
# Each gets its own problem (contract statuses; fields at line level),
# and the lines around it are still answered.
good='{"endpoint":"design","request":{"r":0.1,"fe":1}}'
want_good=$(expected_line design '{"r":0.1,"fe":1}')
# bad_line NAME LINE STATUS TYPE FIELD: LINE between two good lines.
bad_line() {
    printf '%s\n%s\n%s\n' "$good" "$2" "$good" | "$CLI" batch >"$TMP/bad"
    local rc=$? got
    got=$(sed -n 2p "$TMP/bad" | jq -r '"\(.status) \(.body.status) \(.body.type) \(.body.field)"')
    check "$1: its own problem ($3 $4 ${5:-no field}), exit 1" \
        test "$got:$rc" = "$3 $3 /problems/$4 ${5:-null}:1"
    check "$1: the lines around it are answered" \
        test "$(sed -n 1p "$TMP/bad"):$(sed -n 3p "$TMP/bad"):$(wc -l <"$TMP/bad")" \
        = "$want_good:$want_good:3"
}
bad_line "not JSON" 'not json' 400 not-json
bad_line "not an object" '[1,2]' 422 invalid-field
bad_line "no endpoint" '{"request":{}}' 422 invalid-field /endpoint
bad_line "endpoint not a string" '{"endpoint":3,"request":{}}' 422 invalid-field /endpoint
bad_line "unknown endpoint" '{"endpoint":"desing","request":{}}' 404 not-found /endpoint
bad_line "no request" '{"endpoint":"design"}' 422 invalid-field /request
bad_line "unknown member" '{"endpoint":"design","request":{},"tag":7}' 422 invalid-field /tag
bad_line "an id neither string nor integer" '{"id":[7],"endpoint":"design","request":{}}' 422 invalid-field /id
bad_line "a fractional id" '{"id":7.5,"endpoint":"design","request":{}}' 422 invalid-field /id
# 2^53 + 1 reads as the double 2^53: refused rather than echoed as another id.
bad_line "an integer id beyond 2^53" '{"id":9007199254740993,"endpoint":"design","request":{}}' 422 invalid-field /id
long_id=$(head -c 127 /dev/zero | tr '\0' x)
bad_line "an id over 128 bytes as JSON" "{\"id\":\"$long_id\",\"endpoint\":\"design\",\"request\":{}}" 422 invalid-field /id
bad_line "duplicate member" '{"endpoint":"design","endpoint":"design","request":{}}' 400 not-json
# Refusals of the request itself are the single CLI's body, pointers and
# all (relative to the request).
bad_line "request not an object" '{"endpoint":"design","request":7}' 422 invalid-field
bad_line "invalid request member" '{"endpoint":"design","request":{"r":0.1}}' 422 invalid-field /fe
# 1 MiB + 1 byte: refused like an over-large HTTP body (413).
long=$(head -c 1048577 /dev/zero | tr '\0' ' ')
bad_line "a line over 1 MiB" "{$long}" 413 body-too-large

# ------------------------------------------------------------ ids
# The contract (docs/api.md "Batches"): a line's "id" comes back first on
# its answer line, the rest of the line being the id-less answer line.
# id_line ID ANSWER-LINE: that line with ID in front.
id_line() { printf '{"id":%s,%s\n' "$1" "${2#\{}"; }
want_refused=$(expected_line design '{"r":-1,"fe":1}')
want_unknown=$(echo '{"endpoint":"desing","request":{}}' | "$CLI" batch)
cat >"$TMP/ids-in" <<'EOF'
{"id":7,"endpoint":"design","request":{"r":0.1,"fe":1}}
{"id":"r=0.1 \"a\"","endpoint":"design","request":{"r":0.1,"fe":1}}
{"endpoint":"design","request":{"r":0.1,"fe":1}}
{"id":-3.0,"endpoint":"design","request":{"r":-1,"fe":1}}
{"id":"x","endpoint":"desing","request":{}}
{"id":9007199254740991,"endpoint":"design","request":{"r":0.1,"fe":1}}
EOF
"$CLI" batch "$TMP/ids-in" >"$TMP/ids"
{
    id_line 7 "$want_good"
    id_line '"r=0.1 \"a\""' "$want_good"
    echo "$want_good"
    id_line -3 "$want_refused"
    id_line '"x"' "$want_unknown"
    id_line 9007199254740991 "$want_good"
} >"$TMP/ids-want"
check "ids: echoed first (a string as written, -3.0 as -3, 2^53 - 1 exactly), refusals too" \
    cmp -s "$TMP/ids" "$TMP/ids-want"

# -------------------------------------------------- line handling
printf '%s\r\n\n   \n%s' "$good" "$good" | "$CLI" batch >"$TMP/crlf"
check "CRLF endings, blank lines skipped, last line without newline" \
    test "$(cat "$TMP/crlf")" = "$(printf '%s\n%s' "$want_good" "$want_good")"
printf '' | "$CLI" batch >"$TMP/empty"
check "empty input: no answer, exit 0" test $? -eq 0 -a ! -s "$TMP/empty"
number='{"endpoint":"response","request":{"system":{"r":0.1,"omega_a":0.95,"mu":0.3,"fe":1},"omega":[0.9000000000000001]}}'
check "a number reaches the api unchanged (17 digits)" \
    test "$(echo "$number" | "$CLI" batch)" = \
    "$(expected_line response '{"system":{"r":0.1,"omega_a":0.95,"mu":0.3,"fe":1},"omega":[0.9000000000000001]}')"

# ------------------------------------------------------ usage, I/O
"$CLI" batch --threads 0 </dev/null 2>"$TMP/err"
check "--threads 0 is a usage error (exit 2)" test $? -eq 2
"$CLI" batch --frobnicate </dev/null 2>/dev/null
check "an unknown option is a usage error (exit 2)" test $? -eq 2
"$CLI" batch "$TMP/no-such-file" 2>"$TMP/err"
check "a missing file: exit 2 with a message" \
    test $? -eq 2 -a -n "$(grep -l 'cannot open' "$TMP/err")"
if [ -w /dev/full ]; then
    "$CLI" batch "$TMP/in" >/dev/full 2>"$TMP/err"
    check "an unwritable output: exit 2 with a message" \
        test $? -eq 2 -a -n "$(grep -l 'cannot write' "$TMP/err")"
fi
"$CLI" --help >"$TMP/help"
check "--help names batch" grep -q 'ftmd batch' "$TMP/help"

# ------------------------------------------------------- POST /batch
# The same lines over HTTP (server/handlers/batch_stream.c through the service):
# the same answer lines as `ftmd batch`, streamed as NDJSON.
if [ -x "$SERVER" ]; then
    start_server --quiet || bail "the server starts"
    curl -s --max-time 60 -D "$TMP/bh" -o "$TMP/http" -H 'Content-Type: application/x-ndjson' \
        --data-binary @"$TMP/in" "$URL/batch"
    check "POST /batch: the answer lines of ftmd batch, byte for byte" cmp -s "$TMP/http" "$TMP/want"
    check "POST /batch: application/x-ndjson, chunked as it streams" \
        test "$(tr -d '\r' <"$TMP/bh" | sed -n 's/^Content-Type: //Ip;s/^Transfer-Encoding: //Ip' | tr '\n' ' ')" \
        = "application/x-ndjson chunked "
    curl -s --max-time 60 -o "$TMP/http2" --data-binary @"$TMP/in" "$URL/batch"
    check "again (its lines now cached): the same bytes" cmp -s "$TMP/http2" "$TMP/want"
    printf '%s\nnot json\n%s\n' "$good" "$good" >"$TMP/bad-http"
    curl -s --max-time 30 -o "$TMP/bad-out" --data-binary @"$TMP/bad-http" "$URL/batch"
    check "POST /batch: a bad line gets its own problem, the rest go on" \
        test "$(sed -n 2p "$TMP/bad-out" | jq -r '.body.type'):$(sed -n 1p "$TMP/bad-out"):$(sed -n 3p "$TMP/bad-out")" \
        = "/problems/not-json:$want_good:$want_good"
    curl -s --max-time 30 -o "$TMP/ids-out" --data-binary @"$TMP/ids-in" "$URL/batch"
    check "POST /batch echoes each line's id: the bytes of ftmd batch" \
        cmp -s "$TMP/ids-out" "$TMP/ids-want"
    seq 10001 | sed 's/.*/{}/' >"$TMP/many"
    code=$(curl -s --max-time 30 -o "$TMP/many-out" -w '%{http_code}' --data-binary @"$TMP/many" "$URL/batch")
    check "POST /batch over 10000 lines: 422 too-large, nothing run" \
        test "$code:$(jq -r .type "$TMP/many-out")" = "422:/problems/too-large"
    stop_server
fi

# --------------------------------------------------------- progress
# On a terminal (script(1) gives one) stderr gets a progress bar that ends
# at 100 % with the count; stdout still carries only the answers.
if command -v script >/dev/null; then
    script -qec "'$CLI' batch '$TMP/in' >'$TMP/tty-out' 2>/dev/tty" /dev/null \
        >"$TMP/tty" </dev/null
    check "a terminal gets a progress bar ending at 100 % and 120 answered" \
        grep -q '100% 120 answered' "$TMP/tty"
    check "the answers are unchanged" cmp -s "$TMP/tty-out" "$TMP/want"
fi

summary
