#!/usr/bin/env bash
# The load targets of the server (docs/RELIABILITY.md, "Targets"), one run
# each against the real BUILD/ftmd-server on 127.0.0.1; benchmarks, not
# tests: they print figures and assert nothing.
#
#   bench/load/targets.sh BUILD idle    10000 trickling connections from 50
#                                       source addresses; /healthz p50/p99
#                                       from another one; the server's RSS
#   bench/load/targets.sh BUILD flood   64 clients flooding expensive work;
#                                       an uncached cheap /design every
#                                       100 ms: p50/p99/max and refusals
#   bench/load/targets.sh BUILD memory  1000 clients asking for the largest
#                                       answer and not reading, plus 100
#                                       concurrent 1 MiB hostile bodies;
#                                       peak RSS and /healthz meanwhile
set -u
BUILD=${1:-build}
WHAT=${2:-idle}
HERE=$(cd "$(dirname "$0")" && pwd)
# shellcheck source=tests/lib.sh
. "$HERE/../../tests/lib.sh"
cc -std=c11 -O2 -o "$TMP/tcpc" "$ROOT/tests/abuse/tcpc.c" || exit 2
TCPC=$TMP/tcpc
hwm() { awk '/^VmHWM:/ { print $2 }' "/proc/$PID/status"; }
rss() { awk '/^VmRSS:/ { print $2 }' "/proc/$PID/status"; }
# percentiles FILE: p50 p99 max of the seconds in FILE, in ms.
percentiles() {
    sort -g "$1" | awk '{ v[NR] = $1 } END {
        printf "n %d p50_ms %.1f p99_ms %.1f max_ms %.1f\n", NR,
            1000 * v[int(NR * 0.5 + 0.5)], 1000 * v[int(NR * 0.99 + 0.5)], 1000 * v[NR] }'
}
probe() { # URL [curl args]: seconds, or 999 when not answered 200
    local u=$1
    shift
    curl -s -o /dev/null --max-time 10 -w '%{http_code} %{time_total}\n' "$@" "$u" |
        awk '{ print ($1 == 200) ? $2 : 999 }'
}

case $WHAT in
idle)
    # 50 × 200 connections, a header line a second each, held 20 s; the
    # header deadline is raised so that they stay (the default 10 s would
    # close them, which is the point of it, but not of this benchmark).
    start_server --quiet --header-timeout 60 --max-connections 10240 || exit 1
    holders=()
    for a in $(seq 10 59); do
        "$TCPC" hold "$PORT" 200 20 -s "127.0.0.$a" >"$TMP/hold$a" &
        holders+=($!)
    done
    for _ in $(seq 400); do
        [ "$(cat "$TMP"/hold* 2>/dev/null | grep -c '^open')" -eq 50 ] && break
        sleep 0.05
    done
    opened=$(cat "$TMP"/hold* | sed -n 's/^open //p' | paste -sd+ | bc)
    open_now=$(curl -s "$URL/metrics" | sed -n 's/^ftmd_connections_open //p')
    : >"$TMP/lat"
    for _ in $(seq 200); do
        probe "$URL/healthz" --interface 127.0.0.2 >>"$TMP/lat"
        sleep 0.05
    done
    echo "idle: client connections made $opened, server sees $open_now open, RSS $(rss) kB"
    echo "idle: /healthz from 127.0.0.2: $(percentiles "$TMP/lat")"
    wait "${holders[@]}"
    echo "idle: connections still alive after 20 s: $(cat "$TMP"/hold* | sed -n 's/^alive //p' | paste -sd+ | bc)"
    ;;
flood)
    start_server --quiet || exit 1
    # Distinct expensive requests (time-domain sweeps, inverse min-max
    # designs), so that the cache never answers them.
    flood() { # N: one client's endless loop
        local i=0
        while [ ! -e "$TMP/stop" ]; do
            i=$((i + 1))
            if [ $((i % 2)) = 0 ]; then
                curl -s -o /dev/null --max-time 60 -d "{\"system\":{\"r\":0.1,\"omega_a\":1,\"xi1\":0.01,\"xi2\":0.01,\"mu\":0.$1$i,\"fe\":1},\"omega\":{\"from\":0.5,\"to\":1.5,\"points\":1800},\"method\":\"time-domain\"}" "$URL/response"
            else
                curl -s -o /dev/null --max-time 60 -d "{\"fe\":1,\"ya\":$1.$i,\"xi1\":0.01,\"criterion\":\"minmax\"}" "$URL/inverse-design"
            fi
        done
    }
    flooders=()
    for n in $(seq 10 73); do
        flood "$n" &
        flooders+=($!)
    done
    sleep 2
    : >"$TMP/lat"
    for i in $(seq 100); do
        probe "$URL/design" -d "{\"r\":0.0$((i + 100)),\"fe\":0.7,\"xi1\":0.01}" >>"$TMP/lat"
        sleep 0.1
    done
    touch "$TMP/stop"
    refused=$(grep -c '^999' "$TMP/lat")
    echo "flood: 64 clients of expensive work; cheap uncached /design every 100 ms: $(percentiles "$TMP/lat") refused_or_failed $refused"
    curl -s "$URL/metrics" | grep -E '^ftmd_(queue|computations|refusals)'
    wait "${flooders[@]}"
    ;;
memory)
    # One address for the 1000 readers that do not read: --per-ip 2000.
    start_server --quiet --per-ip 2000 || exit 1
    big='{"physical":{"m1":2,"k1":800,"c1":0.8,"m2":0.2,"k2":76,"c2":0.08,"mu":0.3,"normal_force":10,"force":10},"frequency_hz":{"from":2,"to":4,"points":100000}}'
    curl -s -o "$TMP/big" --max-time 60 -d "$big" "$URL/response"
    echo "memory: the largest answer is $(stat -c %s "$TMP/big") bytes, RSS $(rss) kB"
    req=$(printf 'POST /response HTTP/1.1\r\nHost: t\r\nContent-Length: %d\r\n\r\n%s' "${#big}" "$big")
    # 1000 clients that send the request and never read: descriptors of
    # this shell, closed when it exits.
    for _ in $(seq 1000); do
        exec {fd}<>"/dev/tcp/127.0.0.1/$PORT"
        printf '%s' "$req" >&"$fd"
    done
    echo "memory: 1000 non-readers connected, $(curl -s "$URL/metrics" | sed -n 's/^ftmd_connections_open //p') connections open"
    { printf '['; for _ in $(seq 1000); do printf '[],'; done; } >"$TMP/k"
    : >"$TMP/arrays"
    while [ "$(stat -c %s "$TMP/arrays")" -lt 1040000 ]; do cat "$TMP/k" >>"$TMP/arrays"; done
    printf '[]]' >>"$TMP/arrays"
    for _ in $(seq 100); do
        curl -s -o /dev/null --max-time 60 --data-binary "@$TMP/arrays" "$URL/design" &
    done
    : >"$TMP/lat"
    for _ in $(seq 100); do
        probe "$URL/healthz" >>"$TMP/lat"
        sleep 0.1
    done
    echo "memory: /healthz meanwhile: $(percentiles "$TMP/lat"); peak RSS $(hwm) kB, RSS now $(rss) kB"
    curl -s "$URL/metrics" | grep -E '^ftmd_(memory|connections_open|refusals)'
    ;;
esac
stop_server
