#!/usr/bin/env bash
# 1000 mixed designs three ways (docs/BENCHMARKS.md, "Batch studies"):
#   1. one `ftmd batch` process (every core),
#   2. 1000 separate `ftmd design` processes, one after the other,
#   3. 1000 sequential POST /design over one keep-alive connection (one curl
#      with a config of 1000 transfers) to an ftmd-server started here,
#   4. one POST /batch of the 1000 lines to that server (a fresh one, so
#      that its cache is empty), when the server has /batch.
# The designs are all different (r from 0.01 to 0.5, xi1 0 to 0.05, half
# equal-resonance, half minmax), so the server's cache never answers.  The
# three sets of answers are checked to be the same bytes before timing is
# reported.  Usage: bench/batch.sh [BUILD] [N].  Not run by the tests.
set -eu
BUILD=${1:-build}
N=${2:-1000}
CLI=$BUILD/ftmd
SERVER=$BUILD/ftmd-server
TMP=$(mktemp -d)
SPID=""
trap '[ -n "$SPID" ] && kill "$SPID" 2>/dev/null; rm -rf "$TMP"' EXIT

now() { date +%s.%N; }
elapsed() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.2f", b - a }'; }

for i in $(seq "$N"); do
    r=$(awk -v i="$i" -v n="$N" 'BEGIN { printf "%.6f", 0.01 + 0.49 * i / n }')
    xi1=$(awk -v i="$i" 'BEGIN { printf "%.3f", (i % 6) * 0.01 }')
    criterion=equal-resonance
    [ $((i % 2)) -eq 0 ] && criterion=minmax
    req="{\"r\":$r,\"fe\":1,\"xi1\":$xi1,\"criterion\":\"$criterion\"}"
    echo "$req" >>"$TMP/requests"
    echo "{\"endpoint\":\"design\",\"request\":$req}" >>"$TMP/batch.ndjson"
done

# 1. ftmd batch
t0=$(now)
"$CLI" batch "$TMP/batch.ndjson" >"$TMP/batch.out"
t1=$(now)
sed -e 's/^{"status":200,"body"://' -e 's/}$//' "$TMP/batch.out" >"$TMP/batch.bodies"

# 2. one process per design
t2=$(now)
while read -r req; do
    printf '%s' "$req" | "$CLI" design
done <"$TMP/requests" >"$TMP/process.bodies"
t3=$(now)

# 3. sequential HTTP requests on one connection
"$SERVER" --port 0 --quiet >"$TMP/server.out" 2>"$TMP/server.log" &
SPID=$!
for _ in $(seq 100); do
    port=$(sed -n 's|^ftmd-server: listening on http://127.0.0.1:\([0-9]*\)/$|\1|p' "$TMP/server.out")
    [ -n "$port" ] && break
    sleep 0.05
done
# One transfer per request, "next" between them (not after the last).
sed -e 's/"/\\"/g' -e "s|.*|url = \"http://127.0.0.1:$port/design\"\ndata = \"&\"\nnext|" \
    "$TMP/requests" | sed '$d' >"$TMP/curl.conf"
t4=$(now)
curl -s --config "$TMP/curl.conf" >"$TMP/http.bodies"
t5=$(now)
kill "$SPID"
wait "$SPID" || true
SPID=""

# 4. POST /batch, on a fresh server
"$SERVER" --port 0 --quiet >"$TMP/server.out" 2>"$TMP/server.log" &
SPID=$!
port=""
for _ in $(seq 100); do
    port=$(sed -n 's|^ftmd-server: listening on http://127.0.0.1:\([0-9]*\)/$|\1|p' "$TMP/server.out")
    [ -n "$port" ] && break
    sleep 0.05
done
t6=$(now)
code=$(curl -s -o "$TMP/post-batch.out" -w '%{http_code}' --data-binary @"$TMP/batch.ndjson" \
    "http://127.0.0.1:$port/batch")
t7=$(now)
kill "$SPID"
wait "$SPID" || true
SPID=""
if [ "$code" = 200 ]; then
    cmp -s "$TMP/post-batch.out" "$TMP/batch.out" || { echo "POST /batch != ftmd batch" >&2; exit 1; }
fi

cmp -s "$TMP/batch.bodies" "$TMP/process.bodies" || { echo "batch != processes" >&2; exit 1; }
cmp -s "$TMP/batch.bodies" "$TMP/http.bodies" || { echo "batch != http" >&2; exit 1; }

echo "$N mixed designs on $(nproc) cores, the same bytes every way:"
echo "| way | seconds | designs/s |"
echo "|---|---|---|"
rows=("ftmd batch (all cores):$t0:$t1" "$N ftmd processes:$t2:$t3"
    "$N sequential HTTP requests, keep-alive:$t4:$t5")
[ "$code" = 200 ] && rows+=("one POST /batch:$t6:$t7")
for row in "${rows[@]}"; do
    IFS=: read -r name a b <<<"$row"
    s=$(elapsed "$a" "$b")
    echo "| $name | $s | $(awk -v n="$N" -v s="$s" 'BEGIN { printf "%.0f", n / s }') |"
done
