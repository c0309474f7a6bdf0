#!/bin/sh
# HTTP benchmarks with wrk, side by side with nginx in one run (docs/BENCHMARKS.md):
#   response_cached    POST /response, 501 points, the same body every time
#   response_uncached  the same with a different mu in every request (cache misses)
#   healthz            GET /healthz
# against nginx serving, from a static file, the identical bytes of the
# response (for both response lines) and of /healthz.  Prints one JSON line
# per bench with both rates, the ratio and each server's CPU time per request,
# then the server's memory.
# Each ftmd rate is measured right after nginx's rate for the same bytes, so
# that both see the same load of a shared machine.
# usage: bench/http.sh BUILD_DIR    (every server on 127.0.0.1 only)
#   HTTP_BENCH_CONNECTIONS  wrk's connections (64, as in issue 12's targets)
#   HTTP_BENCH_SECONDS      each measurement's length (5)
#   HTTP_BENCH_SERVER_ARGS  more ftmd-server options (e.g. --io-threads 1)
set -eu
BUILD=${1:-build}
DURATION=${HTTP_BENCH_SECONDS:-5}
CONNS=${HTTP_BENCH_CONNECTIONS:-64}
HERE=$(cd "$(dirname "$0")" && pwd)
TMP=$(mktemp -d)
SRV_PID='' NGX_PID=''
cleanup() {
    [ -n "$SRV_PID" ] && kill "$SRV_PID" 2>/dev/null && wait "$SRV_PID" 2>/dev/null
    [ -n "$NGX_PID" ] && kill "$NGX_PID" 2>/dev/null
    sleep 0.2
    rm -rf "$TMP"
}
trap cleanup EXIT INT TERM

# Waits until the server prints its address; sets PORT.
# shellcheck disable=SC2086 # the options are words
"$BUILD/ftmd-server" --port 0 --quiet ${HTTP_BENCH_SERVER_ARGS:-} > "$TMP/srv.out" 2> "$TMP/srv.err" &
SRV_PID=$!
for _ in $(seq 100); do grep -q listening "$TMP/srv.out" 2>/dev/null && break; sleep 0.05; done
PORT=$(sed -n 's|.*:\([0-9]*\)/$|\1|p' "$TMP/srv.out")
[ -n "$PORT" ] || { echo "http.sh: ftmd-server did not start" >&2; cat "$TMP/srv.err" >&2; exit 1; }
URL=http://127.0.0.1:$PORT
kib() { sed -n "s/^$1:[[:space:]]*\([0-9]*\) kB/\1/p" /proc/"$SRV_PID"/status; }
IDLE=$(kib VmRSS)

REQ='{"system":{"r":0.1,"omega_a":0.95,"xi1":0.01,"xi2":0.01,"mu":0.3,"fe":1},"omega":{"from":0.5,"to":1.5,"points":501}}'
mkdir -p "$TMP/www"
curl -sf -X POST -H 'Content-Type: application/json' --data "$REQ" "$URL/response" > "$TMP/www/response.json"
curl -sf "$URL/healthz" > "$TMP/www/healthz"

# nginx from Debian at its fastest for static files: as many workers as cores,
# sendfile, open files cached, no access log; on a free port.
NGX_PORT=$(/usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
mkdir -p "$TMP/nginx"
cat > "$TMP/nginx.conf" <<CONF
daemon off;
worker_processes $(nproc);
pid $TMP/nginx/nginx.pid;
error_log $TMP/nginx/error.log;
user $(id -un);
events { worker_connections 1024; }
http {
    access_log off;
    sendfile on;
    tcp_nopush on;
    open_file_cache max=16;
    default_type application/json;
    client_body_temp_path $TMP/nginx; proxy_temp_path $TMP/nginx;
    fastcgi_temp_path $TMP/nginx; uwsgi_temp_path $TMP/nginx; scgi_temp_path $TMP/nginx;
    server { listen 127.0.0.1:$NGX_PORT; root $TMP/www; }
}
CONF
/usr/sbin/nginx -c "$TMP/nginx.conf" -p "$TMP/nginx" &
NGX_PID=$!
for _ in $(seq 100); do curl -sf "http://127.0.0.1:$NGX_PORT/healthz" >/dev/null 2>&1 && break; sleep 0.05; done
curl -sf "http://127.0.0.1:$NGX_PORT/response.json" | cmp -s - "$TMP/www/response.json" \
    || { echo "http.sh: nginx does not serve the response" >&2; exit 1; }

# wrk's rate and the CPU time the server's processes took per request
# (microseconds: a figure the load of a shared machine moves much less than
# the rate); its lua scripts get the body in the environment.
NGX_PIDS="$NGX_PID $(ps -o pid= --ppid "$NGX_PID" | tr '\n' ' ')"
ticks() { for p in "$@"; do cut -d' ' -f14,15 "/proc/$p/stat"; done | awk '{ t += $1 + $2 } END { print t }'; }
rate() { # "pids" wrk-options-and-url...: prints rate and cpu-us/request
    pids=$1
    shift
    # shellcheck disable=SC2086 # a list of pids
    t0=$(ticks $pids)
    out=$(wrk -t1 -c"$CONNS" -d"${DURATION}s" "$@")
    # shellcheck disable=SC2086
    t1=$(ticks $pids)
    echo "$out" | awk -v dt=$((t1 - t0)) -v hz="$(getconf CLK_TCK)" '
        / requests in / { n = $1 } /^Requests\/sec:/ { r = $2 }
        END { printf "%s %.1f\n", r, n ? dt * 1e6 / hz / n : 0 }'
}
export FTMD_BENCH_BODY="$REQ"
line() { # name "ftmd-rate ftmd-cpu" "nginx-rate nginx-cpu"
    # shellcheck disable=SC2086 # two words each
    set -- "$1" $2 $3
    printf '{"bench": "%s", "ftmd_rps": %s, "nginx_rps": %s, "ratio": %s, "ftmd_cpu_us_per_request": %s, "nginx_cpu_us_per_request": %s}\n' \
        "$1" "$2" "$4" "$(awk "BEGIN { printf \"%.3f\", $2 / $4 }")" "$3" "$5"
}
pair() { # name nginx-path wrk-options-and-ftmd-url...
    name=$1 ngx=$(rate "$NGX_PIDS" "http://127.0.0.1:$NGX_PORT/$2")
    shift 2
    line "$name" "$(rate "$SRV_PID" "$@")" "$ngx"
}
pair response_cached response.json -s "$HERE/wrk-post.lua" "$URL/response"
pair response_uncached response.json -s "$HERE/wrk-post-uncached.lua" "$URL/response"
pair healthz healthz "$URL/healthz"
printf '{"bench": "server_memory", "idle_rss_kib": %s, "rss_after_load_kib": %s, "peak_rss_kib": %s, "response_bytes": %s}\n' \
    "$IDLE" "$(kib VmRSS)" "$(kib VmHWM)" "$(wc -c < "$TMP/www/response.json")"
