#!/bin/sh
# User-space instructions per request of ftmd-server (valgrind's callgrind):
# a figure that does not move with the load of a shared machine, unlike the
# rates of bench/http.sh (the kernel's share is not counted).  The difference
# of two runs, FEW and MANY requests over one keep-alive connection, divided
# by MANY - FEW, takes the start and the stop out.
#   response_cached    POST /response, 501 points, the same body every time
#   response_uncached  the same with a different mu in every request
# usage: bench/http-instructions.sh BUILD_DIR   (prints one JSON line per bench)
set -eu
BUILD=${1:-build}
FEW=20 MANY=120
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT INT TERM

instructions() { # requests mode: total instructions of one server run
    valgrind --tool=callgrind --callgrind-out-file="$TMP/cg" \
        "$BUILD/ftmd-server" --port 0 --quiet > "$TMP/out" 2> "$TMP/err" &
    pid=$!
    for _ in $(seq 400); do grep -q listening "$TMP/out" 2>/dev/null && break; sleep 0.05; done
    port=$(sed -n 's|.*:\([0-9]*\)/$|\1|p' "$TMP/out")
    /usr/bin/python3 - "$port" "$1" "$2" <<'PY'
import http.client, sys
port, n, mode = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
c = http.client.HTTPConnection("127.0.0.1", port, timeout=120)
for i in range(n):
    mu = 0.3 + (i * 1e-9 if mode == "uncached" else 0)
    body = ('{"system":{"r":0.1,"omega_a":0.95,"xi1":0.01,"xi2":0.01,'
            '"mu":%.12f,"fe":1},"omega":{"from":0.5,"to":1.5,"points":501}}' % mu)
    c.request("POST", "/response", body, {"Content-Type": "application/json"})
    r = c.getresponse()
    r.read()
    if r.status != 200:
        sys.exit("http-instructions.sh: status %d" % r.status)
PY
    kill "$pid"
    wait "$pid" || true
    callgrind_annotate "$TMP/cg" | sed -n 's/^ *\([0-9,]*\) .*PROGRAM TOTALS.*/\1/p' | tr -d ,
}
for mode in cached uncached; do
    few=$(instructions $FEW $mode)
    many=$(instructions $MANY $mode)
    printf '{"bench": "response_%s", "instructions_per_request": %s}\n' \
        "$mode" $(((many - few) / (MANY - FEW)))
done
