#!/usr/bin/env bash
# The server suite: starts the real BUILD/ftmd-server on a free loopback port
# and talks to it over HTTP with curl (bash's /dev/tcp for the keep-alive
# connection of the drain test).  Every expected body comes from the CLI
# (BUILD/ftmd prints the api layer's answer) or from the contract
# (../shared/docs/api-contract.md: statuses, types, headers).
# Usage: tests/server/run.sh BUILD.  Ends with "N passed, N failed".
set -u
BUILD=${1:-build}
# shellcheck source=tests/lib.sh
. "$(dirname "$0")/../lib.sh"

# Every curl has a deadline, so that no test can hang.
c() { curl -s --max-time 30 "$@"; }
# status URL [curl options]: prints the HTTP status only.
status() { local u=$1; shift; c -o /dev/null -w '%{http_code}' "$@" "$u"; }

metric() { c "$URL/metrics" | sed -n "s/^$1 //p"; }
# part NAME MARKER COMMAND...: a part in another language whose "ok - " and
# "not ok - " lines count here, and which must print MARKER (it ran).
part() {
    local name=$1 marker=$2
    shift 2
    "$@" >"$TMP/part" 2>&1
    cat "$TMP/part"
    passed=$((passed + $(grep -c '^ok - ' "$TMP/part")))
    failed=$((failed + $(grep -c '^not ok - ' "$TMP/part")))
    check "the $name checks ran" grep -q "$marker" "$TMP/part"
}
header() { tr -d '\r' <"$1" | sed -n "s/^$2: //Ip" | head -1; }

# endpoint_of FILE: the endpoint an example is for (design-physical.json ->
# design).
endpoint_of() {
    local base
    base=$(basename "$1" .json)
    for e in response limit-friction design inverse-design simulate; do
        case $base in "$e" | "$e"-*) echo "$e"; return ;; esac
    done
}

# ------------------------------------------------------------------ options
"$SERVER" --help >"$TMP/help" 2>&1
check "--help exits 0 and names every option" \
    grep -q -- "--bind.*" "$TMP/help"
for o in --port --threads --cache-mb --quiet; do
    grep -q -- "$o" "$TMP/help" || not_ok "--help names $o"
done
"$SERVER" --port 99999 >/dev/null 2>&1
check "an out-of-range --port is a usage error (exit 2)" test $? -eq 2
FTMD_THREADS=zero "$SERVER" >/dev/null 2>&1
check "a bad FTMD_THREADS is a usage error (exit 2)" test $? -eq 2
# The man pages against the options and endpoints (tests/server/man_pages.py).
part "man page" "renders with no groff warning" python3 tests/server/man_pages.py "$BUILD"

start_server || bail "the server starts and prints its port"
ok "the server starts on a free port ($PORT) and prints it"

# -------------------------------------------------------------- operations
check "GET /healthz is 200" test "$(status "$URL/healthz")" = 200
check "GET /readyz is 200 while serving" test "$(status "$URL/readyz")" = 200
c -D "$TMP/h" -o "$TMP/page" "$URL/"
check "GET / is the HTML page" \
    test "$(header "$TMP/h" Content-Type)" = "text/html; charset=utf-8"
check "GET / is web/index.html as built in" cmp -s "$TMP/page" web/index.html
c -D "$TMP/h" -o "$TMP/doc" "$URL/openapi.json"
check "GET /openapi.json is api/openapi.json byte for byte" \
    cmp -s "$TMP/doc" api/openapi.json
etag=$(header "$TMP/h" ETag)
check "GET /openapi.json has an ETag" test -n "$etag"
check "If-None-Match with that ETag is 304" \
    test "$(status "$URL/openapi.json" -H "If-None-Match: $etag")" = 304
check "If-None-Match with another tag is 200" \
    test "$(status "$URL/openapi.json" -H 'If-None-Match: "other"')" = 200
check "HEAD / is 200" test "$(status "$URL/" -I)" = 200

# ------------------------------------------------- every endpoint = the CLI
shopt -s nullglob
examples=(examples/*.json)
check "examples/ has a request for each endpoint" test "${#examples[@]}" -ge 5
for f in "${examples[@]}"; do
    e=$(endpoint_of "$f")
    [ -n "$e" ] || continue
    "$CLI" "$e" "$f" >"$TMP/cli"
    code=$(c -D "$TMP/h" -o "$TMP/srv" -w '%{http_code}' --data-binary "@$f" "$URL/$e")
    check "POST /$e with $f is 200 application/json" \
        test "$code $(header "$TMP/h" Content-Type)" = "200 application/json"
    check "POST /$e with $f equals the CLI byte for byte" cmp -s "$TMP/cli" "$TMP/srv"
done

# curl -d sends application/x-www-form-urlencoded; chunked is also a body.
d='{"r":0.05,"fe":0.5,"xi1":0.01}'
printf '%s' "$d" | "$CLI" design >"$TMP/cli"
c -o "$TMP/srv" -d "$d" "$URL/design"
check "a form-encoded JSON body is read as JSON" cmp -s "$TMP/cli" "$TMP/srv"
printf '%s' "$d" | c -o "$TMP/srv" -H 'Transfer-Encoding: chunked' \
    -H 'Content-Type: application/json' --data-binary @- "$URL/design"
check "a chunked body is read whole" cmp -s "$TMP/cli" "$TMP/srv"
c -D "$TMP/h" -o /dev/null -d "$d" "$URL/design"
check "a 200 answer has an ETag" test -n "$(header "$TMP/h" ETag)"

# --------------------------------------------------------- every error status
# expect_problem NAME STATUS TYPE [curl args...]: status, problem content
# type and the problem's type member.
expect_problem() {
    local name=$1 want=$2 type=$3
    shift 3
    local code
    code=$(c -D "$TMP/h" -o "$TMP/p" -w '%{http_code}' "$@")
    check "$name: $want $type" test "$code $(header "$TMP/h" Content-Type)" = \
        "$want application/problem+json"
    check "$name: body type is /problems/$type" \
        grep -q "\"type\":\"/problems/$type\"" "$TMP/p"
}
expect_problem "body not JSON" 400 not-json -d '{"r": 0.05,' "$URL/design"
check "400 detail gives line and column" grep -q 'line 1, column' "$TMP/p"
printf '{"r": 0.05,' | "$CLI" design >"$TMP/cli"
check "400 body equals the CLI's" cmp -s "$TMP/cli" "$TMP/p"
expect_problem "unknown path" 404 not-found -d '{}' "$URL/nope"
expect_problem "unknown asset" 404 not-found "$URL/../etc/passwd"
expect_problem "GET on a POST endpoint" 405 method-not-allowed "$URL/design"
check "405 on /design has Allow: POST" test "$(header "$TMP/h" Allow)" = POST
expect_problem "POST on a GET route" 405 method-not-allowed -d '{}' "$URL/healthz"
check "405 on /healthz has Allow: GET, HEAD" \
    test "$(header "$TMP/h" Allow)" = "GET, HEAD"
expect_problem "GET on /batch" 405 method-not-allowed "$URL/batch"
check "405 on /batch has Allow: POST" test "$(header "$TMP/h" Allow)" = POST
head -c 1100000 /dev/zero | tr '\0' ' ' >"$TMP/big"
expect_problem "Content-Length over 1 MiB" 413 body-too-large \
    --data-binary "@$TMP/big" "$URL/design"
expect_problem "chunked body over 1 MiB" 413 body-too-large \
    -H 'Transfer-Encoding: chunked' --data-binary "@$TMP/big" "$URL/design"
expect_problem "unknown member" 422 invalid-field -d '{"r":0.05,"fe":0.5,"xi_1":0}' "$URL/design"
check "422 names the member at fault" grep -q '"field":"/xi_1"' "$TMP/p"
printf '{"r":0.05,"fe":0.5,"xi_1":0}' | "$CLI" design >"$TMP/cli"
check "422 body equals the CLI's" cmp -s "$TMP/cli" "$TMP/p"
expect_problem "no solution" 422 no-solution -d '{"fe":1,"ya":1.5}' "$URL/inverse-design"

# ------------------------------------------------------------------- cache
# The same request spelled differently (key order, spaces, 1 vs 1.0) has
# one canonical key: the second one is a hit.
hits0=$(metric ftmd_cache_hits_total)
c -o "$TMP/a" -d '{"r":0.07,"fe":1,"xi1":0.01}' "$URL/design"
c -o "$TMP/b" -d '{ "xi1" : 0.010, "fe" : 1.0, "r" : 0.07 }' "$URL/design"
hits1=$(metric ftmd_cache_hits_total)
check "a respelled request is a cache hit in /metrics ($hits0 -> $hits1)" \
    test "$hits1" -eq $((hits0 + 1))
check "the cached answer is the computed one" cmp -s "$TMP/a" "$TMP/b"
check "ftmd_cache_bytes counts the entries" test "$(metric ftmd_cache_bytes)" -gt 0

c -D "$TMP/h" -o "$TMP/m" "$URL/metrics"
check "/metrics is Prometheus text 0.0.4" \
    grep -q '^text/plain; version=0.0.4' <(header "$TMP/h" Content-Type)
check "/metrics counts requests by path and status" \
    grep -q '^ftmd_requests_total{path="/design",status="422"} 1$' "$TMP/m"
check "/metrics has the duration histogram of /design" \
    grep -q '^ftmd_request_duration_seconds_bucket{path="/design",le="+Inf"} [1-9]' "$TMP/m"
check "/metrics has the cache misses" grep -q '^ftmd_cache_misses_total [1-9]' "$TMP/m"
check "the access log has method, path, status, bytes, microseconds, request id" \
    grep -Eq '^POST /design 200 [0-9]+ [0-9]+ [0-9a-f]{16}-[0-9a-f]+$' "$TMP/log"
c -o /dev/null -H 'X-Request-Id: plain-1' "$URL/readyz"
for _ in $(seq 100); do grep -q ' plain-1$' "$TMP/log" && break; sleep 0.05; done
check "  the request id it was sent" grep -Eq '^GET /readyz 200 [0-9]+ [0-9]+ plain-1$' "$TMP/log"

# ------------------------------------------------------------ event stream
# Accept: text/event-stream (issue 12 item 6; the format of the WHATWG HTML
# standard's "Server-sent events"): progress events, then one result or
# problem event whose data is the plain answer's body (the CLI's, less its
# last newline, which the format cannot carry).
# events FILE: one line per event, "NAME DATA" (data lines joined by \n).
events() {
    tr -d '\r' <"$1" | awk '
        /^event: / { name = substr($0, 8) }
        /^data: / { data = data (data == "" ? "" : "\n") substr($0, 7) }
        /^$/ { if (data != "") print (name == "" ? "message" : name) " " data; name = ""; data = "" }'
}
# last_data FILE: the final event's data, with the newline the CLI ends with.
last_data() { events "$1" | tail -n 1 | cut -d' ' -f2-; }
sse() { c -N -H 'Accept: text/event-stream, application/json' "$@"; }
x='{"r":0.045,"fe":1,"criterion":"exact-minmax"}' # uncached: it computes
printf '%s' "$x" | "$CLI" design >"$TMP/cli"
sse -D "$TMP/h" -o "$TMP/ev" -d "$x" "$URL/design"
check "an exact design asked as events is 200 text/event-stream" \
    test "$(header "$TMP/h" Content-Type)" = text/event-stream
check "  its last event is the result, the CLI's answer" \
    cmp -s "$TMP/cli" <(last_data "$TMP/ev")
check "  it is the only result or problem event" \
    test "$(events "$TMP/ev" | grep -c -E '^(result|problem) ')" = 1
events "$TMP/ev" | sed -n 's/^progress //p' >"$TMP/progress"
# fraction in [0, 1] and never decreasing (core/include/ftmd.h, ftmd_progress_fn);
# best_peak a number or null.
check "  progress events came first, fractions in [0, 1], never decreasing ($(wc -l <"$TMP/progress"))" \
    awk -F'[:,}]' 'BEGIN { last = 0 } { f = $2 + 0; if (f < last || f > 1 || $4 !~ /^(null|[0-9.e+-]+)$/) bad = 1; last = f; n++ }
                   END { exit !(n > 0 && !bad) }' "$TMP/progress"
check "  and the stream is not stored by caches" test "$(header "$TMP/h" Cache-Control)" = no-store
sse -o "$TMP/ev" -d "$x" "$URL/design"
check "the same request again (a cache hit) is a stream of its result alone" \
    test "$(events "$TMP/ev" | cut -d' ' -f1)" = result
check "  the same answer" cmp -s "$TMP/cli" <(last_data "$TMP/ev")
code=$(sse -D "$TMP/h" -o "$TMP/ev" -w '%{http_code}' -d '{"fe":1}' "$URL/design")
check "a request refused at once keeps its status: 422 application/problem+json" \
    test "$code $(header "$TMP/h" Content-Type)" = "422 application/problem+json"
# Over the step budget, known only once it runs (the queue took it first).
big='{"system":{"r":0.05,"omega_a":0.95,"xi1":0.01,"xi2":0.0,"mu":0.2,"fe":1},"omega":{"from":0.3,"to":2.0,"points":1999},"method":"time-domain"}'
printf '%s' "$big" | "$CLI" response >"$TMP/cli"
sse -o "$TMP/ev" -d "$big" "$URL/response"
check "a refusal that comes after the stream began is a problem event, the CLI's" \
    test "$(events "$TMP/ev" | tail -n 1 | cut -d' ' -f1)" = problem
check "  with the CLI's body" cmp -s "$TMP/cli" <(last_data "$TMP/ev")
c -D "$TMP/h" -o /dev/null -H 'Accept: */*' -d "$x" "$URL/design"
check "Accept: */* is plain JSON, not a stream" \
    test "$(header "$TMP/h" Content-Type)" = application/json

# ------------------------------------------------------------ the OpenAPI
if command -v node >/dev/null; then
    if [ ! -d node_modules/@seriousme/openapi-schema-validator ]; then
        npm ci --no-audit --no-fund >"$TMP/npm" 2>&1 || cat "$TMP/npm"
    fi
    part OpenAPI '^ok - openapi.json is a valid' node tests/server/openapi.mjs "$URL"
else
    echo "skip - node is absent: the OpenAPI document is not validated (scripts/install-deps installs nodejs)"
fi

stop_server
check "SIGTERM on an idle server exits 0" test "$RC" -eq 0

# --------------------------------------------------------------- threading
# /healthz is answered while computations run.  No timing: the test reads
# /metrics before and after the probe, and the probe counts only when no
# computation finished in between (started - running unchanged), so a
# computation was running all along.  Four simulations of 90000 periods
# (distinct, so none is a cache hit) keep both expensive workers busy.
heavy() { # heavy MU OUTPUT: the request, in the background
    c --max-time 120 -o "$2" -w '%{http_code}' -d '{"system":{"r":0.1,"omega_a":1,"xi1":0,"xi2":0,"mu":'"$1"',"fe":1},"omega":0.05,"periods":90000,"record_periods":1,"samples_per_period":4}' \
        "$URL/simulate" >"$2.code" &
}
# done_and_running: "finished running" of the expensive class.
done_and_running() {
    c "$URL/metrics" | awk '
        /^ftmd_queue_started_total\{class="expensive"\}/ { s = $2 }
        /^ftmd_computations_running\{class="expensive"\}/ { r = $2 }
        END { print s - r, r }'
}
# (--queue-wait: the last two wait for the first two, however slow.)
start_server --quiet --threads 2 --queue-wait 600 || not_ok "the server restarts"
jobs_=()
for mu in 1000 1001 1002 1003; do
    heavy "$mu" "$TMP/heavy$mu"
    jobs_+=($!)
done
during=0
for _ in $(seq 400); do
    read -r done0 running0 < <(done_and_running)
    [ "${running0:-0}" -ge 1 ] || { sleep 0.05; continue; }
    probe=$(status "$URL/healthz")
    read -r done1 running1 < <(done_and_running)
    if [ "$done1" = "$done0" ] && [ "$running1" -ge 1 ]; then
        during=1
        break
    fi
done
check "/healthz is 200 while computations run (${probe:-no probe})" \
    test "$during $probe" = "1 200"
wait "${jobs_[@]}"
codes=$(cat "$TMP"/heavy*.code | tr -d '\n')
check "the four heavy requests answered 200 ($codes)" test "$codes" = 200200200200
check "--quiet writes no access log" \
    test -z "$(grep -E '^(GET|POST) ' "$TMP/log")"
stop_server

# ------------------------------------------------------------------- drain
# A request in flight whose length the test sets (its body is sent in two
# halves, the second only after the checks), an idle keep-alive connection;
# SIGTERM; once the server logs that it drains: /readyz is 503 on the open
# connection, a new connection is refused, the request in flight, finished
# now, is answered with the CLI's answer, and the server exits 0.  Every
# step waits for an event, none for a duration.
start_server --drain-seconds 60 || not_ok "the server restarts for the drain"
d='{"r":0.05,"fe":0.5,"xi1":0.01}'
printf '%s' "$d" | "$CLI" design >"$TMP/cli"
exec 3<>"/dev/tcp/127.0.0.1/$PORT"
printf 'GET /healthz HTTP/1.1\r\nHost: t\r\n\r\n' >&3
IFS= read -r -t 30 first <&3
check "the keep-alive connection is served" test "${first%$'\r'}" = "HTTP/1.1 200 OK"
while IFS= read -r -t 30 line <&3 && [ "${line%$'\r'}" != "" ]; do :; done
head -c 16 <&3 >/dev/null # {"status":"ok"}\n
exec 4<>"/dev/tcp/127.0.0.1/$PORT"
printf 'POST /design HTTP/1.1\r\nHost: t\r\nContent-Length: %d\r\nConnection: close\r\n\r\n%s' \
    "${#d}" "${d:0:10}" >&4
# In flight: this request and the /metrics request asking.
for _ in $(seq 600); do
    [ "$(metric ftmd_requests_in_flight)" -ge 2 ] 2>/dev/null && break
    sleep 0.05
done
check "the half-sent request is in flight when SIGTERM comes" \
    test "$(metric ftmd_requests_in_flight)" -ge 2
kill -TERM "$PID"
for _ in $(seq 600); do
    grep -q 'draining' "$TMP/log" && break
    sleep 0.05
done
check "it logs that it drains" grep -q 'draining' "$TMP/log"
printf 'GET /readyz HTTP/1.1\r\nHost: t\r\n\r\n' >&3
IFS= read -r -t 30 line <&3
check "/readyz is 503 while draining" \
    test "${line%$'\r'}" = "HTTP/1.1 503 Service Unavailable"
exec 3<&-
check "a new connection is refused while draining" \
    test "$(status "$URL/healthz" --max-time 5)" = 000
printf '%s' "${d:10}" >&4
tr -d '\r' <&4 >"$TMP/inflight"
exec 4<&-
check "the request in flight is answered 200" \
    test "$(head -n 1 "$TMP/inflight")" = "HTTP/1.1 200 OK"
check "with the CLI's answer" cmp -s "$TMP/cli" <(sed '1,/^$/d' "$TMP/inflight")
wait_exit
check "the drained server exits 0" test "$RC" -eq 0

# shellcheck source=tests/server/ops.sh
. tests/server/ops.sh

echo
summary
