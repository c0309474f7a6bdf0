#!/usr/bin/env bash
# HTTP abuse of the real BUILD/ftmd-server on 127.0.0.1: oversized request
# lines and headers, header floods, pipelining, chunked bodies, clients that
# vanish, hundreds of half-open connections (slowloris), many concurrent
# clients, and a full compute queue.  Raw TCP goes through tcpc.c, compiled
# here; the rest through curl.  Expected bodies come from the CLI (BUILD/ftmd,
# the same api layer); statuses from RFC 9110/9112 and docs/api.md.  Every
# client has a deadline; the whole suite takes under a minute.
# Usage: tests/abuse/run.sh BUILD.  Ends with "N passed, N failed".
set -u
BUILD=${1:-build}
HERE=$(cd "$(dirname "$0")" && pwd)
# shellcheck source=tests/lib.sh
. "$HERE/../lib.sh"

if ! ${CC:-cc} -std=c11 -O2 -Wall -Wextra -Werror -o "$TMP/tcpc" "$HERE/tcpc.c"; then
    bail "tcpc.c compiles"
fi
TCPC=$TMP/tcpc

c() { curl -s --max-time 20 "$@"; }
code() { c -o /dev/null -w '%{http_code}' "$@"; }
healthy() { # WHEN
    check "the server still serves /healthz $1" \
        test "$(kill -0 "$PID" 2>/dev/null && code "$URL/healthz")" = 200
}
# first_status: the status code of the first line tcpc printed ("" if none).
first_status() { head -n 1 "$1" | tr -d '\r' | sed -n 's|^HTTP/1\.[01] \([0-9]*\) .*|\1|p'; }
# answer_of DESIGN: what the CLI answers to a design request.
answer_of() { printf '%s' "$1" | "$CLI" design; }
repeat() { head -c "$2" /dev/zero | tr '\0' "$1"; } # repeat CHAR N

# --queue-wait 600: the concurrent clients below check answers, not the
# queue's patience, which a loaded machine would otherwise exhaust (the
# queue itself is tested on a server of its own further down).
start_server --quiet --queue-wait 600 || bail "the server starts"
ok "the server starts on port $PORT"
D='{"r":0.05,"fe":0.5,"xi1":0.01}'
answer_of "$D" >"$TMP/want"

# ------------------------------------------- oversized request line, headers
# The connection's memory pool (64 KiB, server/http/daemon.h) holds the request
# line and headers; past it the answer is 414 or 431 (RFC 9110 §15.5.15,
# RFC 6585 §5), or at worst a close.
long=$(repeat a 100000)
got=$(code "$URL/$long")
check "a 100 kB request line is 414 or a close (got $got)" \
    grep -qxE '414|000' <<<"$got"
got=$(code -H "X-Big: $long" "$URL/healthz")
check "a 100 kB header is 431 or a close (got $got)" grep -qxE '431|000' <<<"$got"
{
    printf 'GET /healthz HTTP/1.1\r\nHost: t\r\n'
    for i in $(seq 20000); do printf 'X-%d: y\r\n' "$i"; done
    printf '\r\n'
} >"$TMP/flood"
"$TCPC" send "$PORT" -t 5 <"$TMP/flood" >"$TMP/r"
got=$(first_status "$TMP/r")
check "a flood of 20000 headers is 431 or a close (got ${got:-close})" \
    grep -qxE '431|' <<<"$got"
healthy "after oversized requests"

# ------------------------------------------------------ compute budget
# Requests over a compute limit are refused before any integration: 422
# too-large at once, whatever they would have cost (simulate: 100000
# periods at the lowest frequency; response: 1999 undamped time-domain
# frequencies; a stiff system needing too many steps a period).
S='"system":{"r":0.1,"omega_a":1,"mu":0.3,"fe":1}'
for req in "simulate {$S,\"omega\":0.001,\"periods\":100000}" \
    "response {$S,\"omega\":{\"from\":0.5,\"to\":1.5,\"points\":1999},\"method\":\"time-domain\"}" \
    "simulate {\"system\":{\"r\":1e6,\"omega_a\":1e6,\"mu\":0.3,\"fe\":1},\"omega\":0.9,\"periods\":100000}"; do
    e=${req%% *}
    read -r got t < <(c -o "$TMP/r" -w '%{http_code} %{time_total}' -d "${req#* }" "$URL/$e")
    check "an over-budget /$e is refused at once: $got in $t s" \
        awk -v c="$got" -v t="$t" 'BEGIN { exit !(c == 422 && t < 1) }'
    check "  with /problems/too-large saying the limit" \
        grep -Eq '"type":"/problems/too-large".*(limit|at most|more than)' "$TMP/r"
done

# ---------------------------------------------------------- pipelining
# Three requests in one write: three answers, in order (RFC 9112 §9.3.2).
n=${#D}
printf 'POST /design HTTP/1.1\r\nHost: t\r\nContent-Length: %d\r\n\r\n%sGET /healthz HTTP/1.1\r\nHost: t\r\n\r\nPOST /design HTTP/1.1\r\nHost: t\r\nContent-Length: %d\r\nConnection: close\r\n\r\n%s' \
    "$n" "$D" "$n" "$D" | "$TCPC" send "$PORT" -t 5 >"$TMP/r"
tr -d '\r' <"$TMP/r" | grep -E '^HTTP/' | cut -d' ' -f2 | paste -sd' ' >"$TMP/codes"
check "three pipelined requests get three 200s ($(cat "$TMP/codes"))" \
    test "$(cat "$TMP/codes")" = "200 200 200"
grep -c -xF "$(cat "$TMP/want")" <(tr -d '\r' <"$TMP/r") >"$TMP/count"
check "both pipelined designs are the CLI's answer" test "$(cat "$TMP/count")" = 2

# ------------------------------------------------- framing and hygiene
# Each is refused before any body is read, and the connection is closed
# after the answer (RFC 9112 §6.3, §11.2: a framing error leaves the rest of
# the stream meaningless), so a smuggled second request is never run:
# every case ends with a pipelined GET /healthz that must get no answer.
# Statuses: 400 (RFC 9112 §6.3, §5.1, §3.2, §3.2), 501 for an unknown
# transfer coding (RFC 9112 §6.1).  ask NAME WANT RAW: RAW is a printf
# format, sent with the smuggled request after it.
SMUGGLED='GET /healthz HTTP/1.1\r\nHost: t\r\n\r\n'
ask() {
    printf "$3$SMUGGLED" | "$TCPC" send "$PORT" -t 3 >"$TMP/r"
    local got answers
    got=$(first_status "$TMP/r")
    answers=$(tr -d '\r' <"$TMP/r" | grep -c '^HTTP/1\.1 ')
    check "$1: $2 and the connection closed (got ${got:-close}, $answers answer(s))" \
        test "$got $answers" = "$2 1"
}
P='POST /design HTTP/1.1\r\nHost: t\r\n'
ask "two different Content-Length" 400 "${P}Content-Length: 2\r\nContent-Length: 30\r\n\r\n{}"
ask "two equal Content-Length" 400 "${P}Content-Length: 2\r\nContent-Length: 2\r\n\r\n{}"
ask "Content-Length with Transfer-Encoding" 400 "${P}Content-Length: 5\r\nTransfer-Encoding: chunked\r\n\r\n0\r\n\r\n"
ask "whitespace before a colon" 400 "${P}Content-Length : 2\r\n\r\n{}"
ask "an unknown transfer coding" 501 "${P}Transfer-Encoding: gzip\r\n\r\n{}"
ask "chunked, then gzip" 501 "${P}Transfer-Encoding: chunked, gzip\r\n\r\n{}"
ask "two Transfer-Encoding" 400 "${P}Transfer-Encoding: chunked\r\nTransfer-Encoding: chunked\r\n\r\n0\r\n\r\n"
ask "%%00 in the path" 400 'GET /healthz%%00.php HTTP/1.1\r\nHost: t\r\n\r\n'
ask "a raw NUL in the path" 400 'GET /healthz\0.php HTTP/1.1\r\nHost: t\r\n\r\n'
ask "a raw NUL in a header value" 400 'GET /healthz HTTP/1.1\r\nHost: t\r\nX-A: a\0b\r\n\r\n'
ask "a raw NUL in a middle header" 400 'GET /healthz HTTP/1.1\r\nX-A: a\0b\r\nHost: t\r\n\r\n'
ask "a control byte in a header value" 400 'GET /healthz HTTP/1.1\r\nHost: t\r\nX-A: a\001b\r\n\r\n'
ask "a control byte in the method" 400 'G\001T /healthz HTTP/1.1\r\nHost: t\r\n\r\n'
ask "a blank in the target" 400 'GET /heal thz HTTP/1.1\r\nHost: t\r\n\r\n'
ask "a folded header line" 400 'GET /healthz HTTP/1.1\r\nHost: t\r\nX-A: a\r\n b\r\n\r\n'
ask "HTTP/1.1 without Host" 400 'GET /healthz HTTP/1.1\r\n\r\n'
ask "HTTP/1.1 with two Host" 400 'GET /healthz HTTP/1.1\r\nHost: a\r\nHost: b\r\n\r\n'
# The absolute form is served (RFC 9112 §3.2.2), as the origin form.
printf 'GET http://t/healthz HTTP/1.1\r\nHost: t\r\nConnection: close\r\n\r\n' |
    "$TCPC" send "$PORT" -t 3 >"$TMP/r"
check "an absolute-form target is served (got $(first_status "$TMP/r"))" \
    test "$(first_status "$TMP/r")" = 200
# The server reads no query: 6000 parameters are 414 (MHD's pool holds
# them all), never a close without an answer.
q=$(for i in $(seq 6000); do printf 'a%d=1&' "$i"; done)
printf 'GET /healthz?%s HTTP/1.1\r\nHost: t\r\n\r\n' "$q" | "$TCPC" send "$PORT" -t 3 >"$TMP/r"
got=$(first_status "$TMP/r")
check "6000 query parameters get an answer, 414 (got ${got:-close})" test "$got" = 414
# The access log escapes what a client sends (server/log.h): one request
# is one line, a control byte or blank is \xHH.
stop_server
start_server || bail "the server restarts with its access log"
printf 'G\033T /a\033[2Jb HTTP/1.1\r\nHost: t\r\n\r\n' | "$TCPC" send "$PORT" -t 2 >/dev/null
printf 'GET /x%%0aPOST HTTP/1.1\r\nHost: t\r\n\r\n' | "$TCPC" send "$PORT" -t 2 >/dev/null
stop_server # the log is written out before the exit
check "a control byte in the method and target is logged escaped" \
    grep -qF 'G\x1bT /a\x1b[2Jb 400' "$TMP/log"
check "no raw control byte reaches the log" \
    test "$(tr -d '\n' <"$TMP/log" | LC_ALL=C grep -c '[[:cntrl:]]')" = 0
start_server --quiet --queue-wait 600 || bail "the server restarts quiet"
healthy "after the framing errors"

# ------------------------------------------------------------- chunked
chunk() { printf '%x%s\r\n%s\r\n' "${#1}" "${2-}" "$1"; } # DATA [EXTENSION]
post_chunked() { printf 'POST /design HTTP/1.1\r\nHost: t\r\nTransfer-Encoding: chunked\r\nConnection: close\r\n\r\n'; }
{ post_chunked; chunk '{"r":'; chunk '0.0' ';ext=1'; chunk '5,"fe":0.5,"xi1":0.01}'; printf '0\r\nX-Trailer: 1\r\n\r\n'; } |
    "$TCPC" send "$PORT" -t 5 >"$TMP/r"
check "a chunked body with an extension and a trailer is read whole" \
    grep -qxF "$(cat "$TMP/want")" <(tr -d '\r' <"$TMP/r")
{ post_chunked; for ((i = 0; i < n; i++)); do chunk "${D:i:1}"; done; printf '0\r\n\r\n'; } |
    "$TCPC" send "$PORT" -t 5 >"$TMP/r"
check "a body in one-byte chunks is read whole" \
    grep -qxF "$(cat "$TMP/want")" <(tr -d '\r' <"$TMP/r")
{ post_chunked; printf 'zz\r\n{"r":\r\n0\r\n\r\n'; } | "$TCPC" send "$PORT" -t 5 >"$TMP/r"
got=$(first_status "$TMP/r")
check "a bad chunk size is 400 or a close (got ${got:-close})" grep -qxE '400|' <<<"$got"
# A chunk that announces 2^48 bytes and streams 40 MB: thrown away past
# the 1 MiB limit, then the connection is cut (16 MiB discarded).
{ post_chunked; printf 'ffffffffffff\r\n'; head -c 40000000 /dev/zero; } |
    "$TCPC" send "$PORT" -t 10 >"$TMP/r"
got=$(first_status "$TMP/r")
check "an endless chunk is cut off: 413 or a close (got ${got:-close})" \
    grep -qxE '413|' <<<"$got"
healthy "after chunked bodies"

# ---------------------------------------------- clients that vanish
for i in $(seq 50); do
    printf 'POST /design HTTP/1.1\r\nHost: t\r\nContent-Length: 1000\r\n\r\n{"r":0.0%d' "$i" |
        "$TCPC" send "$PORT" -x
    { post_chunked; chunk '{"r":'; } | "$TCPC" send "$PORT" -x
done
# One that leaves while its computation runs: the answer goes nowhere.
H='{"system":{"r":0.1,"omega_a":1,"xi1":0.01,"xi2":0.01,"mu":0.31,"fe":1},"omega":{"from":0.5,"to":1.5,"points":600},"method":"time-domain"}'
printf 'POST /response HTTP/1.1\r\nHost: t\r\nContent-Length: %d\r\n\r\n%s' "${#H}" "$H" |
    "$TCPC" send "$PORT" -x
healthy "after 101 clients vanished mid-request"
got=$(c -d "$D" "$URL/design")
check "a design after them is answered right" test "$got" = "$(cat "$TMP/want")"

# ------------------------------------------------------------ slowloris
# 300 half-open connections from 127.0.0.2 (each sending a header line a
# second) and 200 from 127.0.0.1: one address may hold at most 256
# (server/http/daemon.h), so a normal request still gets a connection and is
# answered.
# The connections of the sections before are closed first (a client that
# vanished mid-computation is seen only when its answer is sent): the
# counts below are then the holders' own.
for _ in $(seq 200); do
    [ "$(c "$URL/metrics" | sed -n 's/^ftmd_connections_open //p')" -le 1 ] && break
    sleep 0.05
done
"$TCPC" hold "$PORT" 300 4 -s 127.0.0.2 >"$TMP/hold2" &
h2=$!
"$TCPC" hold "$PORT" 200 4 >"$TMP/hold1" &
h1=$!
for _ in $(seq 100); do
    [ -s "$TMP/hold1" ] && [ -s "$TMP/hold2" ] && break
    sleep 0.05
done
got=$(c -o "$TMP/slow" -w '%{http_code} %{time_total}' -d "$D" "$URL/design")
check "with 500 half-open connections a design is answered 200 (${got} s)" \
    test "${got%% *}" = 200
check "and it is the right answer" cmp -s "$TMP/slow" "$TMP/want"
wait "$h1" "$h2"
open2=$(sed -n 's/^open //p' "$TMP/hold2")
alive2=$(sed -n 's/^alive //p' "$TMP/hold2")
check "127.0.0.2 opened more connections than it may keep (${open2:-0} of 300)" \
    test "${open2:-0}" -gt 256
alive1=$(sed -n 's/^alive //p' "$TMP/hold1")
check "127.0.0.2 kept at most 256 connections ($alive2 of 300)" \
    test "${alive2:-999}" -le 256
check "127.0.0.1 kept its 200 ($alive1)" test "${alive1:-0}" -eq 200
healthy "after slowloris"

# ------------------------------------------------- concurrent clients
# 256 requests over 64 connections at once, of every endpoint, none the
# same (so each is computed, not a cache hit): every body is the CLI's.
: >"$TMP/par.cfg"
for i in $(seq 0 255); do
    case $((i % 5)) in
    0) e=design b="{\"r\":0.0$((i + 100)),\"fe\":1,\"xi1\":0.01}" ;;
    1) e=inverse-design b="{\"fe\":1,\"ya\":$((i + 5)),\"xi1\":0.01}" ;;
    2) e=response b="{\"system\":{\"r\":0.1,\"omega_a\":0.95,\"xi1\":0.01,\"xi2\":0.01,\"mu\":0.$((i + 100)),\"fe\":1},\"omega\":{\"from\":0.5,\"to\":1.5,\"points\":201}}" ;;
    3) e=limit-friction b="{\"system\":{\"r\":0.$((i + 100)),\"omega_a\":1,\"fe\":1},\"omega\":[0.8,0.9,1.0]}" ;;
    4) e=simulate b="{\"system\":{\"r\":0.1,\"omega_a\":0.95,\"xi1\":0.01,\"xi2\":0.01,\"mu\":0.$((i + 100)),\"fe\":1},\"omega\":0.9,\"periods\":50,\"record_periods\":1,\"samples_per_period\":16}" ;;
    esac
    printf '%s' "$b" >"$TMP/p$i.json"
    "$CLI" "$e" "$TMP/p$i.json" >"$TMP/p$i.want"
    [ "$i" -gt 0 ] && echo next >>"$TMP/par.cfg" # between blocks only
    printf 'url = "%s/%s"\ndata-binary = "@%s"\noutput = "%s"\n' \
        "$URL" "$e" "$TMP/p$i.json" "$TMP/p$i.got" >>"$TMP/par.cfg"
done
c --no-progress-meter --parallel --parallel-immediate --parallel-max 64 --max-time 60 -K "$TMP/par.cfg"
wrong=0
for i in $(seq 0 255); do cmp -s "$TMP/p$i.want" "$TMP/p$i.got" || wrong=$((wrong + 1)); done
check "256 requests on 64 concurrent connections: every answer right ($wrong wrong)" \
    test "$wrong" -eq 0
healthy "after the concurrent clients"

stop_server
check "after all that, SIGTERM exits 0 (no thread held)" test "$RC" -eq 0

# ------------------------------------------------ a full compute queue
# One expensive worker and room for one request in its queue: of twenty
# distinct time-domain sweeps sent at once, each is answered 200 or 503
# over-budget with Retry-After, never anything else or nothing, and some
# are refused (decoding one takes a small fraction of computing one, on any
# machine, so the queue overflows).
start_server --quiet --threads 1 --queue-max 1 --queue-wait 600 || not_ok "the server restarts"
sweep() { # MU: a distinct time-domain sweep
    printf '{"system":{"r":0.1,"omega_a":1,"xi1":0.01,"xi2":0.01,"mu":0.%s,"fe":1},"omega":{"from":0.5,"to":1.5,"points":1800},"method":"time-domain"}' "$1"
}
jobs_=()
for mu in $(seq 21 40); do
    c --max-time 120 -D "$TMP/q$mu.h" -o "$TMP/q$mu" -w '%{http_code}' \
        -d "$(sweep "$mu")" "$URL/response" >"$TMP/q$mu.code" &
    jobs_+=($!)
done
wait "${jobs_[@]}"
ok200=0 busy=0 bad=0
for mu in $(seq 21 40); do
    case $(cat "$TMP/q$mu.code") in
    200) ok200=$((ok200 + 1)) ;;
    503) if grep -qi '^Retry-After: [1-9]' "$TMP/q$mu.h" &&
        grep -q '"type":"/problems/over-budget"' "$TMP/q$mu"; then
            busy=$((busy + 1))
        else bad=$((bad + 1)); fi ;;
    *) bad=$((bad + 1)) ;;
    esac
done
check "twenty sweeps on one worker, one queue slot: some 200 ($ok200), some 503 + Retry-After ($busy), nothing else ($bad)" \
    test "$ok200" -ge 1 -a "$busy" -ge 1 -a "$bad" -eq 0
check "the refusals are counted by reason" \
    grep -q '^ftmd_refusals_total{reason="queue-full"} [1-9]' <(c "$URL/metrics")
healthy "after the full queue"
stop_server
check "and it exits 0 on SIGTERM" test "$RC" -eq 0

# ------------------------------------------- SIGTERM with a full queue
# Six long simulations on one worker; once all six are received (in flight:
# the six and the /metrics request that reads it) and one waits in the queue
# (read from /metrics), SIGTERM with a 1 s drain: every request is answered 200 or
# 503 shutting-down (queued ones at the deadline, and the one whose
# computation outlives the drain too), none is reset, and the exit is 0.
# (A request still connecting when the listener closes is refused, rightly:
# the test must not signal before all six are in.)
start_server --threads 1 --queue-wait 600 --drain-seconds 1 || not_ok "the server restarts"
jobs_=()
long_sim() { # MU: a distinct simulation of 90000 periods (seconds of work)
    printf '{"system":{"r":0.1,"omega_a":1,"xi1":0,"xi2":0,"mu":%s,"fe":1},"omega":0.05,"periods":90000,"record_periods":1,"samples_per_period":4}' "$1"
}
for mu in $(seq 41 46); do
    c --max-time 120 -o "$TMP/t$mu" -w '%{http_code}' -d "$(long_sim "$mu")" \
        "$URL/simulate" >"$TMP/t$mu.code" &
    jobs_+=($!)
done
all_in() {
    c "$URL/metrics" >"$TMP/m"
    grep -q '^ftmd_queue_length{class="expensive"} [1-9]' "$TMP/m" &&
        [ "$(sed -n 's/^ftmd_requests_in_flight //p' "$TMP/m")" -ge 7 ]
}
for _ in $(seq 1200); do
    all_in && break
    sleep 0.05
done
check "all six simulations are in and one waits in the queue when SIGTERM comes" all_in
kill -TERM "$PID"
wait "${jobs_[@]}"
wait_exit
answered=0 lost=0 other=0
for mu in $(seq 41 46); do
    case $(cat "$TMP/t$mu.code") in
    200 | 503) answered=$((answered + 1)) ;;
    000) lost=$((lost + 1)) ;;
    *) other=$((other + 1)) ;;
    esac
done
check "SIGTERM with a full queue: every request answered 200/503 ($answered of 6, $lost reset, $other else)" \
    test "$answered" -eq 6
check "and the drained server exits 0 ($RC)" test "$RC" -eq 0

# ------------------------------------------- cancellation
# A computation nobody will hear is stopped at its next progress report
# (core/include/ftmd.h, ftmd_progress_fn): a client gone from its event stream, a
# client that vanished while waiting, and the drain's deadline.  The robust
# exact inverse design below runs for about 50 s here when left alone, so a
# cancellation seen within the 30 s bound is the cancellation, not its end.
robust() { # FROM: a distinct robust exact inverse design
    printf '{"fe":1,"ya":5,"criterion":"exact-minmax","fe_range":{"from":%s,"to":1.1}}' "$1"
}
post_raw() { # ENDPOINT BODY [HEADER]
    printf 'POST /%s HTTP/1.1\r\nHost: t\r\nContent-Type: application/json\r\n%sContent-Length: %d\r\n\r\n%s' \
        "$1" "${3:+$3$'\r\n'}" "${#2}" "$2"
}
log_has() { # PATTERN: waits at most 30 s for a log line (written after the
    # metrics of the same event)
    for _ in $(seq 600); do
        grep -q "$1" "$TMP/log" && return 0
        sleep 0.05
    done
    return 1
}
metric_is() { # SERIES VALUE: waits at most 30 s for the series to reach it
    for _ in $(seq 600); do
        [ "$(c "$URL/metrics" | sed -n "s/^$1 //p")" = "$2" ] && return 0
        sleep 0.05
    done
    return 1
}
# --header-timeout 600: a connection left to the deadline would outlive
# every wait below.
start_server --queue-wait 600 --header-timeout 600 || not_ok "the server restarts"
# A client that half-closes after its requests (printf ... | nc -N) gets
# every answer, and the server closes at once: libmicrohttpd's epoll alone
# missed a close that came with the request.
printf 'GET /healthz HTTP/1.1\r\nHost: t\r\n\r\nGET /readyz HTTP/1.1\r\nHost: t\r\n\r\n' |
    "$TCPC" send "$PORT" -w -t 60 >"$TMP/half" &
half=$!
check "a half-closing client's connection is closed by the server" \
    metric_is ftmd_connections_open 1
wait "$half"
check "  after both its answers" test "$(grep -c '^HTTP/1.1 200' "$TMP/half")" = 2
post_raw inverse-design "$(robust 0.9)" 'Accept: text/event-stream' |
    "$TCPC" send "$PORT" -t 60 -u 'event: progress' >"$TMP/left" 2>&1
check "an event stream of a long design shows progress, then the client leaves" \
    grep -q '^event: progress' "$TMP/left"
check "  its computation is cancelled" \
    metric_is 'ftmd_computations_cancelled_total{endpoint="inverse-design"}' 1
check "  told to stop because the client was gone" \
    metric_is 'ftmd_stop_requests_total{reason="client-gone"}' 1
post_raw inverse-design "$(robust 0.91)" | "$TCPC" send "$PORT" -x
check "a plain client that vanishes while its design computes cancels it too" \
    metric_is 'ftmd_computations_cancelled_total{endpoint="inverse-design"}' 2
check "  and the log says so" log_has 'inverse-design: computation cancelled after'
# A batch of two such designs whose client vanishes: both lines stop
# (tests/batch covers what a batch answers; this is only its leaving).
printf '{"endpoint":"inverse-design","request":%s}\n{"endpoint":"inverse-design","request":%s}\n' \
    "$(robust 0.93)" "$(robust 0.94)" >"$TMP/two"
post_raw batch "$(cat "$TMP/two")" | "$TCPC" send "$PORT" -x
check "a batch whose client vanishes stops its lines" \
    metric_is 'ftmd_computations_cancelled_total{endpoint="inverse-design"}' 4
healthy "after the cancellations"
stop_server
check "  and it exits 0" test "$RC" -eq 0

# SIGTERM with a 1 s drain while the design computes: its client gets 503
# at the deadline, the computation is stopped, the exit is clean (not the
# "computation(s) abandoned" exit of one that would not stop).
start_server --queue-wait 600 --drain-seconds 1 || not_ok "the server restarts"
c --max-time 120 -o "$TMP/dr" -w '%{http_code}' -d "$(robust 0.92)" \
    "$URL/inverse-design" >"$TMP/dr.code" &
client=$!
check "the design is running when SIGTERM comes" \
    metric_is 'ftmd_computations_running{class="expensive"}' 1
kill -TERM "$PID"
wait "$client"
wait_exit
check "  its client gets 503 shutting-down ($(cat "$TMP/dr.code"))" \
    grep -q '"/problems/shutting-down"' "$TMP/dr"
check "  the computation is cancelled, not abandoned" \
    grep -q 'computation cancelled after' "$TMP/log"
check "  the exit is 0 ($RC) after 'stopped'" \
    sh -c "test $RC -eq 0 && grep -q 'ftmd-server: stopped' '$TMP/log' && ! grep -q abandoned '$TMP/log'"

# ------------------------------------------- refusals at decode time
# With the expensive lane full (one robust design running, one queued, a
# third refused queue-full), an invalid design is still refused 422 at
# once, plain whatever the Accept: every member is validated when the
# request is decoded, not when a worker would run it.
start_server --quiet --threads 1 --queue-max 1 --queue-wait 600 --drain-seconds 1 ||
    not_ok "the server restarts with one expensive slot"
c --max-time 120 -o /dev/null -d "$(robust 0.95)" "$URL/inverse-design" &
running=$!
check "a long design runs" metric_is 'ftmd_computations_running{class="expensive"}' 1
c --max-time 120 -o /dev/null -d "$(robust 0.96)" "$URL/inverse-design" &
queued=$!
check "  and another waits for its slot" metric_is 'ftmd_queue_length{class="expensive"}' 1
check "  so that a third valid one is refused queue-full" \
    test "$(code -d "$(robust 0.97)" "$URL/inverse-design")" = 503
# A valid design of seconds (the issue's tiny fe: a subnormal motion) is
# expensive by its cost: refused with the lane full, never run as cheap.
check "a tiny-fe design counts as expensive: 503 with the lane full" \
    test "$(code -d '{"r":1e6,"fe":1e-315}' "$URL/design")" = 503
check "  counted queue-full in the expensive class" \
    metric_is 'ftmd_queue_full_total{class="expensive"}' 2
check "  while a cheap design is answered" \
    test "$(code -d "$D" "$URL/design")" = 200
for accept in application/json text/event-stream; do
    for req in 'inverse-design {"fe":1,"ya":-5}' \
        'design {"r":0.1,"fe":1,"criterion":"exact-minmax","xi2":2}'; do
        got=$(c -o "$TMP/inv" -w '%{http_code} %{content_type}' \
            -H "Accept: $accept" -d "${req#* }" "$URL/${req%% *}")
        check "an invalid /${req%% *} under a full queue, Accept $accept: 422 problem ($got)" \
            test "$got" = "422 application/problem+json"
        check "  the CLI's refusal, byte for byte" \
            cmp -s "$TMP/inv" <(printf '%s' "${req#* }" | "$CLI" "${req%% *}")
    done
done
stop_server
wait "$running" "$queued"

# ---------------------------------------------------------- deadlines
# --header-timeout 1: connections that trickle a header line a second are
# closed by the server (the watchdog), counted in /metrics; a body slower
# than --body-rate after that grace too; and a client that stops reading a
# large answer is cut at --write-timeout.
start_server --quiet --header-timeout 1 --body-rate 100000 --write-timeout 1 ||
    not_ok "the server restarts with short deadlines"
"$TCPC" hold "$PORT" 20 4 -s 127.0.0.3 >"$TMP/hold3"
check "20 trickling connections are closed by the header deadline ($(sed -n 's/^alive //p' "$TMP/hold3") alive)" \
    test "$(sed -n 's/^alive //p' "$TMP/hold3")" = 0
check "the header deadline is counted" \
    grep -Eq '^ftmd_deadlines_total\{kind="header"\} ([2-9][0-9]|[1-9][0-9][0-9])' <(c "$URL/metrics")
exec 5<>"/dev/tcp/127.0.0.1/$PORT"
printf 'POST /design HTTP/1.1\r\nHost: t\r\nContent-Length: 100000\r\n\r\n{"r":' >&5
cat <&5 >/dev/null # returns when the server closes
exec 5<&-
check "a body slower than --body-rate is cut off" \
    grep -q '^ftmd_deadlines_total{kind="body-rate"} 1' <(c "$URL/metrics")
big='{"system":{"r":0.1,"omega_a":1,"xi1":0.01,"xi2":0.01,"mu":0.3,"fe":1},"omega":{"from":0.5,"to":1.5,"points":100000}}'
exec 6<>"/dev/tcp/127.0.0.1/$PORT"
printf 'POST /response HTTP/1.1\r\nHost: t\r\nContent-Length: %d\r\n\r\n%s' "${#big}" "$big" >&6
for _ in $(seq 1200); do
    c "$URL/metrics" | grep -q '^ftmd_deadlines_total{kind="write"} 1' && break
    sleep 0.05
done
exec 6<&-
check "a client that does not read a 12 MB answer is cut at the write deadline" \
    grep -q '^ftmd_deadlines_total{kind="write"} 1' <(c "$URL/metrics")
healthy "after the deadlines"
stop_server

# ------------------------------------------- hostile bodies and memory
# Twenty concurrent 1 MiB bodies of empty arrays (jansson would build about
# 350000 arrays, 50-80 MB, for each) are refused 413 before decoding
# (server/cost.h: the decode bound is 16 MiB), and the peak RSS stays under
# the 256 MiB of the README's container example.
start_server --quiet || not_ok "the server restarts"
{ printf '['; for _ in $(seq 1000); do printf '[],'; done; } >"$TMP/k"
: >"$TMP/arrays"
while [ "$(stat -c %s "$TMP/arrays")" -lt 1040000 ]; do cat "$TMP/k" >>"$TMP/arrays"; done
printf '[]]' >>"$TMP/arrays"
jobs_=()
for i in $(seq 20); do
    c -o "$TMP/m$i" -w '%{http_code}\n' --data-binary "@$TMP/arrays" "$URL/design" >"$TMP/m$i.code" &
    jobs_+=($!)
done
wait "${jobs_[@]}"
check "twenty 1 MiB bodies of arrays are 413 ($(cat "$TMP"/m*.code | sort | uniq -c | tr -s ' \n' ' '))" \
    test "$(cat "$TMP"/m*.code | sort -u)" = 413
check "  saying why" grep -q 'decoding this body would take over 16 MiB' "$TMP/m1"
hwm=$(awk '/^VmHWM:/ { print $2 }' "/proc/$PID/status")
check "the peak RSS stayed under 256 MiB (${hwm} kB)" test "${hwm:-999999}" -lt 262144
healthy "after the hostile bodies"
stop_server

# ------------------------------------------- a full memory account
# Eight connections hold 600 kB of a 1 MiB body each: their buffers, grown
# in powers of two, take the whole 8 MiB budget.  A new POST then gets 503
# out-of-memory with Retry-After and a problem body, never a bare close;
# /healthz still passes; once the bodies go, the same POST is answered.
start_server --quiet --memory-mb 8 --header-timeout 600 --idle-timeout 600 \
    --body-rate 1 || not_ok "the server restarts with an 8 MiB budget"
part=$(repeat 1 600000)
held=()
for _ in $(seq 8); do
    exec {fd}<>"/dev/tcp/127.0.0.1/$PORT"
    printf 'POST /design HTTP/1.1\r\nHost: t\r\nContent-Length: 1048576\r\n\r\n%s' "$part" >&"$fd"
    held+=("$fd")
done
check "eight held bodies fill the 8 MiB account" metric_is ftmd_memory_bytes 8388608
got=$(c -D "$TMP/full.h" -o "$TMP/full" -w '%{http_code}' -d "$D" "$URL/design")
check "a POST with the account full is 503, not a bare close ($got)" test "$got" = 503
check "  with Retry-After" test -n "$(tr -d '\r' <"$TMP/full.h" | sed -n 's/^Retry-After: //Ip')"
check "  and an out-of-memory problem" grep -q '"type":"/problems/out-of-memory"' "$TMP/full"
check "  counted as a memory refusal" metric_is 'ftmd_refusals_total{reason="memory"}' 1
healthy "with the account full"
for fd in "${held[@]}"; do exec {fd}<&-; done
check "the held bodies gone, the account is empty" metric_is ftmd_memory_bytes 0
check "  and the same POST is answered" test "$(code -d "$D" "$URL/design")" = 200
# Admission reserves an answer's bound whatever its cost class: a cheap
# simulate of 100000 samples (bound 10 MB) does not fit in 8 MiB.
big='{"system":{"r":0.1,"omega_a":0.95,"mu":0.3,"fe":1},"omega":0.9,"record_periods":1000,"samples_per_period":100}'
got=$(c -o "$TMP/big" -w '%{http_code}' -d "$big" "$URL/simulate")
check "a cheap simulate whose answer cannot fit the account is 503 before it runs ($got)" \
    test "$got" = 503
check "  an out-of-memory problem" grep -q '"type":"/problems/out-of-memory"' "$TMP/big"
check "  that started no computation" \
    metric_is 'ftmd_queue_started_total{class="cheap"}' 1
stop_server

# ------------------------------------------- a log nobody reads
# stderr is a pipe nobody reads: the access log fills it, then the log's
# own buffer, then lines are dropped and counted; the service never stalls.
mkfifo "$TMP/fifo"
exec 7<>"$TMP/fifo" # held open, never read
: >"$TMP/out"
"$SERVER" --port 0 >"$TMP/out" 2>"$TMP/fifo" &
PID=$!
wait_port 127.0.0.1 "$TMP/out" || not_ok "the server starts with a stuck stderr"
long=$(repeat a 200)
for i in $(seq 3000); do echo "url = \"$URL/$long$i\""; echo 'output = "/dev/null"'; done >"$TMP/many.cfg"
c -K "$TMP/many.cfg"
check "with stderr unread, 3000 requests later /healthz is still answered" \
    test "$(code "$URL/healthz")" = 200
check "and the dropped log lines are counted" \
    grep -q '^ftmd_log_dropped_total [1-9]' <(c "$URL/metrics")
stop_server
check "and SIGTERM still stops it, the log unwritten (exit $RC)" test "$RC" -eq 0
exec 7<&-

# ------------------------------------------------------- a short soak
# bench/load/run.sh for 5 s at 64 connections (the 60 s figures are in
# docs/RELIABILITY.md).  It asserts only what cannot flake on a slow
# machine: no non-2xx answer to a valid request, and the RSS bound.
if command -v wrk >/dev/null; then
    bench/load/run.sh "$BUILD" 5 64 >"$TMP/load" 2>&1
    rc=$?
    grep -E '^(ftmd-load|rss_kb|not ok)' "$TMP/load"
    check "5 s of mixed valid requests on 64 connections: no non-2xx, RSS bounded" \
        test "$rc" -eq 0
elif [ "${CI:-}" = true ]; then
    not_ok "wrk is installed (scripts/install-deps installs it)"
else
    echo "skip - wrk is absent: no short soak (scripts/install-deps installs it)"
fi

echo
summary
