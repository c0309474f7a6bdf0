#!/usr/bin/env bash
# The scale-out suite: deploy/nginx/ftmd.conf run by Debian's nginx (its own
# prefix and config in TMP, a free unprivileged port, in the foreground of
# a background job: no system service) in front of two BUILD/ftmd-server
# instances on loopback ports.  Shows the same bytes as a direct request, a
# cache hit for an answer another instance computed, every request answered
# after one instance is killed, a retry past an upstream answering 503;
# then checks deploy/k8s/*.yaml offline (python3-yaml; tests/deploy/check_k8s.py
# says what: required keys, Pod Security "restricted", the study Job's shard
# script run here) and against the README's probes and limits.
# Usage: tests/deploy/run.sh BUILD.  Ends with "N passed, N failed".
set -u
BUILD=${1:-build}
# shellcheck source=tests/lib.sh
. "$(dirname "$0")/../lib.sh"
NGINX=${NGINX:-/usr/sbin/nginx}
PY=/usr/bin/python3
[ -x "$NGINX" ] || bail "Debian's nginx is installed (scripts/install-deps)"

c() { curl -s --max-time 30 "$@"; }
header() { tr -d '\r' <"$1" | sed -n "s/^$2: //Ip" | head -1; }

# ------------------------------------------------------- two instances
# start_instance NAME: an ftmd-server on a free port; sets NAME_PID and
# NAME_URL.  lib.sh's PID/URL are reused, then saved under NAME.
start_instance() {
    start_server --quiet || bail "instance $1 starts"
    cp "$TMP/out" "$TMP/out.$1"
    printf -v "$1_PID" %s "$PID"
    printf -v "$1_URL" %s "$URL"
    printf -v "$1_PORT" %s "$PORT"
    PID=""
}
start_instance A
start_instance B
NGINX_PID=""
trap 'kill -KILL $A_PID $B_PID $NGINX_PID 2>/dev/null; cleanup' EXIT
ok "two instances listen on $A_PORT and $B_PORT"

# ----------------------------------------------------------------- nginx
# The shipped file with its two sample upstream ports, its cache directory
# and its listening port replaced; a minimal main config around it.
ng=$TMP/nginx
mkdir -p "$ng/cache"
# configure PORT1 PORT2: $ng/ftmd.conf with those upstreams.
configure() {
    sed -e "s|127.0.0.1:8081|127.0.0.1:$1|" -e "s|127.0.0.1:8082|127.0.0.1:$2|" \
        -e "s|/var/cache/nginx/ftmd|$ng/cache|" deploy/nginx/ftmd.conf >"$ng/ftmd.conf"
}
configure "$A_PORT" "$B_PORT"
check "the upstream sends each request to the instance with the fewest (least_conn)" \
    grep -Eq '^    least_conn;' <(sed -n '/^upstream ftmd {/,/^}/p' deploy/nginx/ftmd.conf)
check "the test's copy differs from deploy/nginx/ftmd.conf only in ports and paths" \
    test "$(diff deploy/nginx/ftmd.conf "$ng/ftmd.conf" | grep -c '^>')" -eq 3

# start_nginx PORT: nginx on PORT with the config above; 0 when it serves.
start_nginx() {
    sed "s|listen 8080;|listen 127.0.0.1:$1;|" "$ng/ftmd.conf" >"$ng/site.conf"
    cat >"$ng/nginx.conf" <<EOF
$([ "$(id -u)" -eq 0 ] && echo "user $(id -un);") # workers may write TMP
worker_processes 1;
pid $ng/nginx.pid;
error_log $ng/error.log;
events { worker_connections 256; }
http {
    access_log $ng/access.log;
    client_body_temp_path $ng/body;
    proxy_temp_path $ng/proxy;
    fastcgi_temp_path $ng/fastcgi;
    uwsgi_temp_path $ng/uwsgi;
    scgi_temp_path $ng/scgi;
    include $ng/site.conf;
}
EOF
    "$NGINX" -p "$ng" -e "$ng/error.log" -c "$ng/nginx.conf" -g "daemon off;" &
    NGINX_PID=$!
    for _ in $(seq 100); do
        [ "$(c -o /dev/null -w '%{http_code}' "http://127.0.0.1:$1/healthz")" = 200 ] && return 0
        kill -0 "$NGINX_PID" 2>/dev/null || return 1
        sleep 0.05
    done
    return 1
}
# run_nginx: start_nginx on a free port; sets NPORT and LB.
run_nginx() {
    local _
    for _ in 1 2 3 4 5; do
    # A free port, asked of the kernel; if another process takes it before
    # nginx binds it, nginx exits and the next round picks another.
        NPORT=$("$PY" -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
        LB=http://127.0.0.1:$NPORT
        start_nginx "$NPORT" && return 0
        wait "$NGINX_PID" 2>/dev/null
    done
    cat "$ng/error.log"
    return 1
}
stop_nginx() {
    kill -TERM "$NGINX_PID"
    wait "$NGINX_PID" 2>/dev/null
    NGINX_PID=""
}
run_nginx || bail "nginx starts with deploy/nginx/ftmd.conf"
ok "nginx runs deploy/nginx/ftmd.conf on port $NPORT"

# requests_at URL: POST /design requests that instance has answered (its
# own /metrics, never cached by nginx).
requests_at() {
    c "$1/metrics" | sed -n 's/^ftmd_requests_total{path="\/design",status="200"} //p' |
        awk '{ s += $1 } END { print s + 0 }'
}

# --------------------------------------------------------- same bytes
c -D "$TMP/h1" -o "$TMP/via-lb" -d @examples/design.json "$LB/design"
c -o "$TMP/direct" -d @examples/design.json "$A_URL/design"
check "an answer through nginx is byte for byte the direct answer" \
    cmp -s "$TMP/via-lb" "$TMP/direct"
check "the first time it is a cache MISS" test "$(header "$TMP/h1" X-Cache-Status)" = MISS
check "its content type is the server's" \
    test "$(header "$TMP/h1" Content-Type)" = application/json
c -D "$TMP/h" -o "$TMP/problem" -d '{"r":-1,"fe":1}' "$LB/design"
check "a refusal passes through: 422 problem naming /r" \
    test "$(jq -r '"\(.status) \(.field)"' "$TMP/problem")" = "422 /r"

# ------------------------------------------- a hit for another's answer
# Round robin alternates instances, so a request sent twice would reach
# both; a hit is the second one answered without reaching either.
request='{"r":0.07,"fe":1.5,"xi1":0.02,"criterion":"minmax"}'
before=$(( $(requests_at "$A_URL") + $(requests_at "$B_URL") ))
a_before=$(requests_at "$A_URL")
c -D "$TMP/h1" -o "$TMP/first" -d "$request" "$LB/design"
after_first=$(( $(requests_at "$A_URL") + $(requests_at "$B_URL") ))
check "the first request reaches one instance (MISS)" \
    test "$(header "$TMP/h1" X-Cache-Status):$((after_first - before))" = "MISS:1"
if [ "$(requests_at "$A_URL")" -gt "$a_before" ]; then
    computed=A other=B
else
    computed=B other=A
fi
c -D "$TMP/h2" -o "$TMP/second" -d "$request" "$LB/design"
after_second=$(( $(requests_at "$A_URL") + $(requests_at "$B_URL") ))
check "the same request again is a HIT that reaches no instance" \
    test "$(header "$TMP/h2" X-Cache-Status):$((after_second - after_first))" = "HIT:0"
check "the hit is the bytes instance $computed computed" cmp -s "$TMP/first" "$TMP/second"
c -o "$TMP/reordered" -d '{"fe":1.5,"r":0.07,"xi1":0.02,"criterion":"minmax"}' "$LB/design"
check "another body (same request, other order) is its own key, same answer" \
    cmp -s "$TMP/first" "$TMP/reordered"

# Kill the instance that computed it: the shared cache still has it.
computed_pid=${computed}_PID
kill -KILL "${!computed_pid}"
wait "${!computed_pid}" 2>/dev/null
c -D "$TMP/h3" -o "$TMP/third" -d "$request" "$LB/design"
check "with instance $computed dead its answer is still a HIT" \
    test "$(header "$TMP/h3" X-Cache-Status)" = HIT
check "and the same bytes" cmp -s "$TMP/first" "$TMP/third"

# ---------------------------------------------- after an instance dies
# Twelve new requests (all misses): round robin sends some to the dead
# instance; nginx must retry them on instance $other.
other_url=${other}_URL
all=1
for i in $(seq 12); do
    body="{\"r\":0.0$i,\"fe\":1}"
    code=$(c -o "$TMP/lb.$i" -w '%{http_code}' -d "$body" "$LB/design")
    c -o "$TMP/ok.$i" -d "$body" "${!other_url}/design"
    if [ "$code" != 200 ] || ! cmp -s "$TMP/lb.$i" "$TMP/ok.$i"; then
        all=0
        echo "# request $i: status $code"
    fi
done
check "after instance $computed is killed every request is answered (12 of 12, right bytes)" \
    test "$all" = 1

stop_nginx

# ------------------------------------------------------ retry on a 503
# An upstream that answers every request 503, as a busy or draining ftmd
# does, beside the live instance: every POST must still be answered 200,
# and the stub's log shows that nginx did try it (so the 200 is a retry).
"$PY" -u -c '
import http.server, json
class Busy(http.server.BaseHTTPRequestHandler):
    def do_POST(self):
        self.rfile.read(int(self.headers["Content-Length"]))
        body = json.dumps({"type": "/problems/over-budget", "status": 503}).encode()
        self.send_response(503)
        self.send_header("Content-Type", "application/problem+json")
        self.send_header("Content-Length", str(len(body)))
        self.end_headers()
        self.wfile.write(body)
        print("503", self.path, flush=True)
    def log_message(self, *args):
        pass
server = http.server.HTTPServer(("127.0.0.1", 0), Busy)
print("port", server.server_port, flush=True)
server.serve_forever()' >"$TMP/stub.out" 2>"$TMP/stub.err" &
STUB_PID=$!
trap 'kill -KILL $A_PID $B_PID $NGINX_PID $STUB_PID 2>/dev/null; cleanup' EXIT
for _ in $(seq 100); do
    STUB_PORT=$(sed -n 's/^port //p' "$TMP/stub.out")
    [ -n "$STUB_PORT" ] && break
    sleep 0.05
done
[ -n "$STUB_PORT" ] || bail "the 503 stub starts"
other_port=${other}_PORT
configure "$STUB_PORT" "${!other_port}"
run_nginx || bail "nginx restarts with a 503 upstream"
all=1
for i in 1 2 3 4; do
    code=$(c -o /dev/null -w '%{http_code}' -d "{\"r\":0.1$i,\"fe\":1}" "$LB/design")
    [ "$code" = 200 ] || all=0
done
check "beside an upstream answering 503, every POST is answered 200 (4 of 4)" test "$all" = 1
check "nginx did send one to the 503 upstream, then retried it (non_idempotent)" \
    test "$(grep -c '^503 /design$' "$TMP/stub.out")" -ge 1
stop_nginx
kill "$STUB_PID"
wait "$STUB_PID" 2>/dev/null

# ------------------------------------------------------------ kubernetes
"$PY" tests/deploy/check_k8s.py deploy/k8s README.md --url "${!other_url}" --cli "$CLI" \
    >"$TMP/k8s.out" 2>&1
k8s_rc=$?
cat "$TMP/k8s.out"
counts=$(tail -1 "$TMP/k8s.out")
if [[ $counts =~ ^([0-9]+)\ passed,\ ([0-9]+)\ failed$ ]]; then
    passed=$((passed + BASH_REMATCH[1]))
    failed=$((failed + BASH_REMATCH[2]))
fi
[ "$k8s_rc" -eq 0 ] || not_ok "the k8s checks exit 0"

other_pid=${other}_PID
kill -TERM "${!other_pid}"
wait "${!other_pid}"
check "instance $other drains and exits 0" test $? -eq 0

summary
