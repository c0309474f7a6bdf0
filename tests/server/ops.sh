# shellcheck shell=bash
# Operations conventions (issue 24, item 6), sourced by tests/server/run.sh
# with its harness (c, status, header, metric, part, check): the new options'
# refusals, X-Request-Id on every kind of answer, the JSON access log,
# CORS (curl here; a real browser in tests/server/cors.mjs), promtool on
# /metrics before and after requests and a cancellation, GET /problems/<type>.
# Expected values come from the contract (../shared/docs/api-contract.md),
# the Fetch standard's CORS protocol, and the api's problem table as the
# generated api/openapi.json states it.

# ------------------------------------------------------------- options
refused_naming() { # NAME ARGS...: exit 2 and stderr's first line names NAME
    local name=$1
    shift
    "$@" >/dev/null 2>"$TMP/err"
    test $? -eq 2 && head -n 1 "$TMP/err" | grep -qF -- "$name"
}
for o in --log-format --cors-origin; do
    check "--help names $o" grep -q -- "$o" "$TMP/help"
done
check "--log-format yaml is refused by name" \
    refused_naming --log-format "$SERVER" --log-format yaml
for bad in http://a.example/ ftp://a.example HTTP://A.EXAMPLE http://a.example:0 \
    http://a.example:65536 http://a.example:08 'http://a b' https:// null; do
    check "--cors-origin '$bad' is refused by name" \
        refused_naming --cors-origin "$SERVER" --cors-origin "$bad"
done
check "a bad FTMD_CORS_ORIGIN is refused by name" \
    refused_naming FTMD_CORS_ORIGIN env FTMD_CORS_ORIGIN='http://ok.example http://bad.example/' "$SERVER"
check "FTMD_LOG_FORMAT is read" \
    refused_naming FTMD_LOG_FORMAT env FTMD_LOG_FORMAT=xml "$SERVER"

# --------------------------------------------------------- the server
# Two listed origins; the one that calls below is the second, so the match
# is against the whole list.
ORIGIN=http://app.example:8443
start_server --log-format json --cors-origin https://other.example \
    --cors-origin "$ORIGIN" || bail "the server starts with --log-format json and --cors-origin"
ok "the server starts with --log-format json and two --cors-origin"

# promtool on the exposition: before any other request.
promtool_clean() { # STATE
    if ! command -v promtool >/dev/null; then
        not_ok "promtool is absent (scripts/install-deps installs prometheus): /metrics $1 unchecked"
        return
    fi
    c "$URL/metrics" >"$TMP/m"
    check "promtool check metrics is clean on /metrics $1" \
        sh -c "promtool check metrics <'$TMP/m' >'$TMP/promtool' 2>&1"
    [ -s "$TMP/promtool" ] && cat "$TMP/promtool"
}
promtool_clean "of a fresh server"
version=$(sed -n 's/^#define FTMD_VERSION_STRING "\(.*\)"$/\1/p' core/include/ftmd.h)
check "ftmd_build_info{version=\"$version\"} 1 (core/include/ftmd.h)" \
    grep -qx "ftmd_build_info{version=\"$version\"} 1" "$TMP/m"

# ------------------------------------------------------- X-Request-Id
id_of() { header "$1" X-Request-Id; }
c -D "$TMP/h" -o /dev/null -H 'X-Request-Id: abc-123' "$URL/healthz"
check "a sane X-Request-Id is echoed" test "$(id_of "$TMP/h")" = abc-123
c -D "$TMP/h" -o /dev/null -H 'X-Request-Id: r-422' -d '{"fe":1}' "$URL/design"
check "  on a 422 refusal" test "$(id_of "$TMP/h")" = r-422
c -D "$TMP/h" -o /dev/null -H 'X-Request-Id: r-404' "$URL/nope"
check "  on a 404" test "$(id_of "$TMP/h")" = r-404
etag=$(c -D - -o /dev/null "$URL/openapi.json" | tr -d '\r' | sed -n 's/^ETag: //Ip')
c -D "$TMP/h" -o /dev/null -H "If-None-Match: $etag" -H 'X-Request-Id: r-304' "$URL/openapi.json"
check "  on a 304" test "$(head -n 1 "$TMP/h" | cut -d' ' -f2) $(id_of "$TMP/h")" = "304 r-304"
c -N -D "$TMP/h" -o /dev/null -H 'Accept: text/event-stream, application/json' \
    -H 'X-Request-Id: r-sse' -d '{"r":0.046,"fe":1,"criterion":"exact-minmax"}' "$URL/design"
check "  on an event stream" \
    test "$(header "$TMP/h" Content-Type) $(id_of "$TMP/h")" = "text/event-stream r-sse"
printf '{"endpoint":"design","request":{"r":0.05,"fe":0.5}}\n' |
    c -D "$TMP/h" -o /dev/null -H 'X-Request-Id: r-batch' --data-binary @- "$URL/batch"
check "  on POST /batch" test "$(id_of "$TMP/h")" = r-batch
# A framing refusal, before any body is read (server/http/hygiene.c).
exec 5<>"/dev/tcp/127.0.0.1/$PORT"
printf 'POST /design HTTP/1.1\r\nHost: t\r\nX-Request-Id: r-400\r\nContent-Length: 2\r\nContent-Length: 2\r\n\r\n{}' >&5
timeout 30 cat <&5 | tr -d '\r' >"$TMP/h400"
exec 5<&-
check "  on a 400 framing refusal" \
    test "$(head -n 1 "$TMP/h400" | cut -d' ' -f2) $(id_of "$TMP/h400")" = "400 r-400"
# A target with a quote, a backslash and a byte over 0x7f: its record must
# still be JSON, the target as the log escapes it (server/log.h: "\" and
# bytes outside 0x21..0x7e as \xHH).
exec 5<>"/dev/tcp/127.0.0.1/$PORT"
printf 'GET /q"uote\\back\xe9 HTTP/1.1\r\nHost: t\r\nX-Request-Id: r-esc\r\nConnection: close\r\n\r\n' >&5
timeout 30 cat <&5 | tr -d '\r' >"$TMP/hesc"
exec 5<&-
check "a target with a quote, a backslash and byte 0xe9 is answered ($(head -n 1 "$TMP/hesc"))" \
    test "$(id_of "$TMP/hesc")" = r-esc
generated='^[0-9a-f]{16}-[0-9a-f]+$'
long=$(printf 'x%.0s' $(seq 129))
for given in "$long" 'has space' 'quote"d' ''; do
    c -D "$TMP/h" -o /dev/null -H "X-Request-Id: $given" "$URL/healthz"
    check "an insane X-Request-Id ('${given:0:12}', ${#given} bytes) is replaced by a new one" \
        grep -Eq "$generated" <(id_of "$TMP/h")
done
c -D "$TMP/h" -o /dev/null -H "X-Request-Id: ${long:0:128}" "$URL/healthz"
check "one of 128 bytes, the most, is kept" test "$(id_of "$TMP/h")" = "${long:0:128}"
for _ in $(seq 20); do
    c -D - -o /dev/null "$URL/healthz" | tr -d '\r' | sed -n 's/^X-Request-Id: //Ip'
done >"$TMP/ids"
check "20 requests without one get 20 distinct generated ids" \
    test "$(grep -Ec "$generated" "$TMP/ids") $(sort -u "$TMP/ids" | wc -l)" = "20 20"

# --------------------------------------------------------------- CORS
# A listed Origin: allowed by name, Vary: Origin, the headers a page needs
# exposed.  An unlisted one: no CORS header at all.
cors() { grep -i '^Access-Control-' "$1" | tr -d '\r' | sort; }
c -D "$TMP/h" -o /dev/null -H "Origin: $ORIGIN" -H 'X-Request-Id: cors-listed' \
    -d '{"r":0.052,"fe":0.5}' "$URL/design"
check "a listed Origin gets Access-Control-Allow-Origin: itself" \
    test "$(header "$TMP/h" Access-Control-Allow-Origin)" = "$ORIGIN"
check "  ETag, X-Request-Id and Retry-After exposed" \
    test "$(header "$TMP/h" Access-Control-Expose-Headers)" = "ETag, X-Request-Id, Retry-After"
check "  and Vary names Origin" grep -qi '^Vary: .*Origin' "$TMP/h"
c -D "$TMP/h" -o /dev/null -H 'Origin: http://app.example:8444' \
    -H 'X-Request-Id: cors-unlisted' -d '{"r":0.052,"fe":0.5}' "$URL/design"
check "an unlisted Origin (another port) gets no CORS header" test -z "$(cors "$TMP/h")"
check "  but Vary: Origin still (a cache must not mix them)" grep -qi '^Vary: .*Origin' "$TMP/h"
preflight() { # ORIGIN PATH: the preflight of a JSON POST
    c -D "$TMP/h" -o "$TMP/pf" -w '%{http_code}' -X OPTIONS -H "Origin: $1" \
        -H 'Access-Control-Request-Method: POST' \
        -H 'Access-Control-Request-Headers: content-type, x-request-id' "$URL$2"
}
check "a preflight from a listed origin is 204" test "$(preflight "$ORIGIN" /design)" = 204
check "  allowing that origin, POST, its headers, for 600 s" \
    test "$(cors "$TMP/h" | tr '\n' '|')" = "Access-Control-Allow-Headers: Content-Type, Accept, If-None-Match, X-Request-Id|Access-Control-Allow-Methods: POST|Access-Control-Allow-Origin: $ORIGIN|Access-Control-Max-Age: 600|"
check "  with no body" test ! -s "$TMP/pf"
preflight "$ORIGIN" /healthz >/dev/null
check "a preflight of a GET route offers GET, HEAD" \
    test "$(header "$TMP/h" Access-Control-Allow-Methods)" = "GET, HEAD"
check "a preflight from an unlisted origin is 204 too" \
    test "$(preflight https://evil.example /design)" = 204
check "  without any CORS header, so the browser refuses" test -z "$(cors "$TMP/h")"
check "a preflight of an unknown path is 404" test "$(preflight "$ORIGIN" /nope)" = 404
check "OPTIONS that is no preflight keeps its 405" \
    test "$(status "$URL/design" -X OPTIONS)" = 405
if [ -x /usr/bin/chromium ] && [ -d node_modules/playwright-core ]; then
    part "browser's CORS" 'unlisted origin cannot' timeout 300 node tests/server/cors.mjs "$BUILD"
else
    not_ok "chromium or playwright-core is absent: CORS untested in a browser (scripts/install-deps, npm ci)"
fi

# ------------------------------------------------------------- metrics
promtool_clean "after requests"
healthz=$(grep -c '"path":"/healthz"' "$TMP/log")
check "the /healthz duration histogram counts its $healthz requests" \
    grep -qx "ftmd_request_duration_seconds_count{path=\"/healthz\"} $healthz" "$TMP/m"
check "  and its +Inf bucket equals its count" \
    grep -qx "ftmd_request_duration_seconds_bucket{path=\"/healthz\",le=\"+Inf\"} $healthz" "$TMP/m"
# A cancellation: a long robust design whose event-stream client leaves
# once it runs (the watchdog sees the close and stops it).  curl itself,
# not the function c, so that $! is curl's pid.
curl -s -N -o /dev/null -H 'Accept: text/event-stream' --max-time 120 \
    -d '{"fe":1,"ya":5,"criterion":"exact-minmax","fe_range":{"from":0.931,"to":1.1}}' \
    "$URL/inverse-design" &
client=$!
for _ in $(seq 600); do
    [ "$(metric 'ftmd_computations_running{class="expensive"}')" = 1 ] && break
    sleep 0.05
done
kill "$client" 2>/dev/null
wait "$client" 2>/dev/null
for _ in $(seq 600); do
    [ -n "$(metric 'ftmd_computations_cancelled_total{endpoint="inverse-design"}')" ] && break
    sleep 0.05
done
check "the design whose client left is cancelled" \
    test "$(metric 'ftmd_computations_cancelled_total{endpoint="inverse-design"}')" = 1
promtool_clean "after a cancellation"
check "  whose event families have HELP" \
    grep -qx '# HELP ftmd_stop_requests_total .*' "$TMP/m"

# ------------------------------------------------------------ problems
# Every type of the api's table (as the OpenAPI document states it) has its
# page, titled as the problem is; another /problems/ path is 404.
python3 - "$TMP/kinds" <<'PY'
import json, sys
t = json.load(open("api/openapi.json"))["components"]["schemas"]["Problem"]["properties"]["type"]
assert [k["type"] for k in t["x-problem-types"]] == t["enum"]
with open(sys.argv[1], "w") as f:
    for k in t["x-problem-types"]:
        print(k["type"], k["status"], k["title"], file=f)
PY
check "the OpenAPI document lists 15 problem types" test "$(wc -l <"$TMP/kinds")" -eq 15
while read -r type code title; do
    got=$(c -D "$TMP/h" -o "$TMP/page" -w '%{http_code}' "$URL$type")
    check "GET $type is 200 text/html, its title and status" \
        sh -c "test '$got $(header "$TMP/h" Content-Type)' = '200 text/html; charset=utf-8' &&
               grep -qF '<h1>$title</h1>' '$TMP/page' && grep -qF 'HTTP status $code.' '$TMP/page'"
done <"$TMP/kinds"
expect_problem "an unknown problem type" 404 not-found "$URL/problems/nope"
# Every type the code can emit is in the table: each FAPI_PROBLEM_ name used
# in api/, server/ or cli/ has its row in api/problem.c, and each /problems/
# URI written literally (the out-of-memory answers made without allocating)
# is a type of the document.
used=$(grep -rhoE 'FAPI_PROBLEM_[A-Z_]+' api server cli --include='*.c' --include='*.h' |
    grep -vxE 'FAPI_PROBLEM_(TYPES|H)' | sort -u)
rows=$(grep -oE '^    \[FAPI_PROBLEM_[A-Z_]+\] =' api/problem.c | tr -d '[] =' | sort -u)
check "every problem type the code names ($(echo "$used" | wc -l)) has its row in the table" \
    test -z "$(comm -23 <(echo "$used") <(echo "$rows"))"
literal=$(grep -rhoE '/problems/[a-z-]+' api server cli --include='*.c' | sort -u)
check "every /problems/ URI written in the code ($(echo "$literal" | wc -l)) is a type of the table" \
    test -z "$(comm -23 <(echo "$literal") <(cut -d' ' -f1 "$TMP/kinds" | sort -u))"

# -------------------------------------------------------- the JSON log
stop_server
check "the JSON-logging server exits 0" test "$RC" -eq 0
python3 - "$TMP/log" >"$TMP/logcheck" 2>&1 <<'PY'
# Every line is one JSON object; access records have the nine members with
# their types; the ids and cache outcomes the test caused are there.
import json, re, sys
iso = re.compile(r"^\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\.\d{3}Z$")
records, bad = [], []
for n, line in enumerate(open(sys.argv[1]), 1):
    try:
        o = json.loads(line)
    except ValueError:
        bad.append(f"line {n} is not JSON: {line[:80]!r}")
        continue
    if not isinstance(o, dict) or not iso.match(o.get("time", "")):
        bad.append(f"line {n}: no ISO 8601 UTC time")
    elif "request_id" in o:
        records.append(o)
types = {"request_id": str, "client": str, "method": str, "path": str, "status": int,
         "bytes": int, "duration_s": (int, float), "cache": str}
for o in records:
    for k, t in types.items():
        if not isinstance(o.get(k), t):
            bad.append(f"record {o} lacks {k}")
    if o.get("cache") not in ("hit", "miss", "none") or o.get("client") != "127.0.0.1":
        bad.append(f"record {o}: cache or client")
by_id = {o["request_id"]: o for o in records}
want = {"abc-123": ("GET", "/healthz", 200, "none"), "r-422": ("POST", "/design", 422, "none"),
        "r-404": ("GET", "/nope", 404, "none"), "r-304": ("GET", "/openapi.json", 304, "none"),
        "r-400": ("POST", "/design", 400, "none"),
        "r-esc": ("GET", '/q"uote\\x5cback\\xe9', 404, "none"),
        # one request twice: computed, then from the cache
        "cors-listed": ("POST", "/design", 200, "miss"),
        "cors-unlisted": ("POST", "/design", 200, "hit")}
for i, w in want.items():
    o = by_id.get(i)
    if not o or (o["method"], o["path"], o["status"], o["cache"]) != w:
        bad.append(f"id {i}: {o} is not {w}")
print("\n".join(bad) or f"{len(records)} records")
sys.exit(1 if bad else 0)
PY
rc=$?
cat "$TMP/logcheck"
check "every log line is JSON; each access record has time, request_id, client, method, path, status, bytes, duration_s, cache" \
    test "$rc" -eq 0
