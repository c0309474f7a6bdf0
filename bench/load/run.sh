#!/usr/bin/env bash
# Load and soak: wrk against the real BUILD/ftmd-server on 127.0.0.1 with the
# mixed valid requests of mixed.lua, then checks that no answer was a non-2xx
# and that the server's RSS stayed bounded by its answer cache.
#
#   bench/load/run.sh BUILD [SECONDS [CONNECTIONS [CACHE_MB]]]
#
# Defaults: 60 s, 64 connections, 64 MiB of cache (the server's default),
# wrk with 2 threads.  Prints wrk's report, the RSS before, at most and after
# (kB, from /proc), and ends with "N passed, N failed".  The RSS bound is
# the RSS before + 2 × the cache (entries plus the allocator's overhead) +
# 64 MiB for the connection threads and the requests in flight.
set -u
BUILD=${1:-build}
SECONDS_=${2:-60}
CONNS=${3:-64}
CACHE_MB=${4:-64}
HERE=$(cd "$(dirname "$0")" && pwd)
# shellcheck source=tests/lib.sh
. "$HERE/../../tests/lib.sh"
command -v wrk >/dev/null || { echo "load: wrk is missing (scripts/install-deps installs it)" >&2; exit 2; }
[ -x "$SERVER" ] || { echo "load: no $SERVER" >&2; exit 2; }
rss() { sed -n 's/^VmRSS:[[:space:]]*\([0-9]*\) kB/\1/p' "/proc/$PID/status" 2>/dev/null; }

start_server --quiet --cache-mb "$CACHE_MB" ||
    { echo "load: the server did not start" >&2; cat "$TMP/log" >&2; exit 1; }

# Warm up: every endpoint once, so that "before" counts the code and
# libraries in use rather than pages not yet touched.
for ex in "$ROOT"/examples/*.json; do
    e=$(basename "$ex" .json)
    e=${e%-physical}
    curl -s --max-time 30 -o /dev/null --data-binary "@$ex" "$URL/$e"
done
before=$(rss)
peak=$before
( while kill -0 "$PID" 2>/dev/null; do rss; sleep 0.5; done ) >"$TMP/rss" &
sampler=$!

echo "wrk -t2 -c$CONNS -d${SECONDS_}s --timeout 10s --latency -s bench/load/mixed.lua $URL"
wrk -t2 -c"$CONNS" -d"${SECONDS_}s" --timeout 10s --latency -s "$HERE/mixed.lua" "$URL" |
    tee "$TMP/wrk"
after=$(rss)
kill "$sampler" 2>/dev/null
wait "$sampler" 2>/dev/null
for r in $(cat "$TMP/rss") "$after"; do [ "$r" -gt "$peak" ] && peak=$r; done
cached=$(curl -s --max-time 10 "$URL/metrics" | sed -n 's/^ftmd_cache_bytes //p')
bound=$((before + 2 * CACHE_MB * 1024 + 64 * 1024))
echo "rss_kb before $before peak $peak after $after bound $bound; cache_bytes ${cached:-?}"

read -r requests non2xx errors p50 p90 p99 max < <(sed -n \
    's/^ftmd-load: requests \([0-9]*\) non2xx \([0-9]*\) errors \([0-9]*\) p50_ms \([0-9.]*\) p90_ms \([0-9.]*\) p99_ms \([0-9.]*\) max_ms \([0-9.]*\)$/\1 \2 \3 \4 \5 \6 \7/p' \
    "$TMP/wrk")
check "wrk ran and reported (${requests:-0} requests, p50 ${p50:-?} ms, p99 ${p99:-?} ms, socket errors ${errors:-?})" \
    test "${requests:-0}" -gt 0
check "no valid request was answered with a non-2xx (${non2xx:-?})" test "${non2xx:-1}" -eq 0
# AddressSanitizer's shadow memory and quarantine are not the server's.
if grep -q __asan_init "$SERVER"; then
    echo "skip - the RSS bound: $SERVER is built with AddressSanitizer"
else
    check "the RSS stayed under $bound kB (peak $peak kB)" test "$peak" -le "$bound"
fi
check "the server still serves /healthz" \
    test "$(curl -s --max-time 5 -o /dev/null -w '%{http_code}' "$URL/healthz")" = 200
stop_server
check "it drains and exits 0 on SIGTERM (exit $RC)" test "$RC" -eq 0
summary
