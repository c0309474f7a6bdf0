#!/usr/bin/env bash
# The negotiation suite: CSV (Accept), gzip (Accept-Encoding), Vary,
# Cache-Control and the versioned ETag over real HTTP (server/repr/, as
# hooked into server/http/respond.c).  Expected
# bodies come from the CLI (`ftmd ENDPOINT`, `ftmd ENDPOINT --csv`: the
# same api), compressed ones are checked by gzip(1) decompressing them, the
# headers against the policy in the README ("Compression and caching").
# Usage: tests/negotiation/run.sh BUILD.  Ends with "N passed, N failed".
set -u
BUILD=${1:-build}
# shellcheck source=tests/lib.sh
. "$(dirname "$0")/../lib.sh"
PY=/usr/bin/python3

c() { curl -s --max-time 30 "$@"; }
header() { tr -d '\r' <"$1" | sed -n "s/^$2: //Ip" | head -1; }
# post NAME ENDPOINT FILE [curl options]: headers in TMP/NAME.h, body in
# TMP/NAME.
post() {
    local name=$1 endpoint=$2 file=$3
    shift 3
    c -D "$TMP/$name.h" -o "$TMP/$name" "$@" --data-binary @"$file" "$URL/$endpoint"
}

start_server --quiet || bail "the server starts"
"$CLI" response examples/response.json >"$TMP/want.json"
"$CLI" response --csv examples/response.json >"$TMP/want.csv"

# ------------------------------------------------------------- gzip
post plain response examples/response.json
check "no Accept-Encoding: the answer as the CLI prints it, not encoded" \
    test -z "$(header "$TMP/plain.h" Content-Encoding)" -a \
    "$(cmp -s "$TMP/plain" "$TMP/want.json" && echo same)" = same
post packed response examples/response.json -H 'Accept-Encoding: gzip, br'
check "Accept-Encoding: gzip: Content-Encoding gzip" \
    test "$(header "$TMP/packed.h" Content-Encoding)" = gzip
check "gzip -d gives the CLI's answer, byte for byte" \
    cmp -s <(gzip -dc <"$TMP/packed") "$TMP/want.json"
check "the compressed body is under half the answer" \
    test $(($(wc -c <"$TMP/packed") * 2)) -lt "$(wc -c <"$TMP/want.json")"
check "Vary: Accept-Encoding, Accept" \
    test "$(header "$TMP/packed.h" Vary)" = "Accept-Encoding, Accept"
check "its ETag differs from the identity answer's (another representation)" \
    test "$(header "$TMP/packed.h" ETag)" != "$(header "$TMP/plain.h" ETag)"
post again response examples/response.json -H 'Accept-Encoding: gzip'
check "asked again (a cache hit): the same compressed bytes" cmp -s "$TMP/again" "$TMP/packed"
post refused response examples/response.json -H 'Accept-Encoding: gzip;q=0, br'
check "gzip;q=0: not encoded" test -z "$(header "$TMP/refused.h" Content-Encoding)"
post small design examples/design.json -H 'Accept-Encoding: gzip'
check "a short answer (a design) is not worth compressing" \
    test -z "$(header "$TMP/small.h" Content-Encoding)" -a \
    "$("$CLI" design examples/design.json | cmp -s - "$TMP/small" && echo same)" = same
# If-None-Match is compared with the tag of the representation chosen
# (RFC 9110 §13.1.2): the identity's for a client without gzip, the gzip
# variant's for one with it; a 304's Content-Length, when sent, is what
# its 200 would have had (§8.6), and it has no body.
c -D "$TMP/js.h" -o "$TMP/js" "$URL/app.js"
c -D "$TMP/jsgz.h" -o "$TMP/jsgz" -H 'Accept-Encoding: gzip' "$URL/app.js"
plain_tag=$(header "$TMP/js.h" ETag) gzip_tag=$(header "$TMP/jsgz.h" ETag)
revalidate() { # NAME TAG [curl options]: headers in TMP/NAME.h; prints the status
    local name=$1 tag=$2
    shift 2
    c -D "$TMP/$name.h" -o "$TMP/$name" -w '%{http_code}' -H "If-None-Match: $tag" "$@" "$URL/app.js"
}
check "the identity tag without gzip: 304" test "$(revalidate id "$plain_tag")" = 304
check "the gzip tag with Accept-Encoding gzip: 304" \
    test "$(revalidate gz "$gzip_tag" -H 'Accept-Encoding: gzip')" = 304
check "  with the gzip tag" test "$(header "$TMP/gz.h" ETag)" = "$gzip_tag"
check "the identity tag with Accept-Encoding gzip: 200, the gzip answer" \
    test "$(revalidate idgz "$plain_tag" -H 'Accept-Encoding: gzip')" = 200 -a \
    "$(header "$TMP/idgz.h" Content-Encoding)" = gzip
check "the gzip tag without gzip: 200" test "$(revalidate gzid "$gzip_tag")" = 200
for n in id gz; do
    want=$(wc -c <"$TMP/$([ $n = id ] && echo js || echo jsgz)")
    got=$(header "$TMP/$n.h" Content-Length)
    check "a 304 ($n) has no body, and no Content-Length or its 200's ($want): ${got:-none}" \
        test ! -s "$TMP/$n" -a "${got:-$want}" = "$want"
done
check "/healthz is never 304, even for If-None-Match: *" \
    test "$(c -o /dev/null -w '%{http_code}' -H 'If-None-Match: *' "$URL/healthz")" = 200

# -------------------------------------------------------------- CSV
post csv response examples/response.json -H 'Accept: text/csv'
check "Accept: text/csv: text/csv; charset=utf-8" \
    test "$(header "$TMP/csv.h" Content-Type)" = "text/csv; charset=utf-8"
check "the CSV is ftmd --csv's, byte for byte" cmp -s "$TMP/csv" "$TMP/want.csv"
post csvgz response examples/response.json -H 'Accept: text/csv' -H 'Accept-Encoding: gzip'
check "CSV and gzip: gzip -d gives the CSV" \
    cmp -s <(gzip -dc <"$TMP/csvgz") "$TMP/want.csv"
for f in limit-friction simulate; do
    post "csv-$f" "$f" "examples/$f.json" -H 'Accept: text/csv'
    check "$f in CSV is ftmd $f --csv's" \
        cmp -s "$TMP/csv-$f" <("$CLI" "$f" --csv "examples/$f.json")
done
post prefer response examples/response.json -H 'Accept: text/csv;q=0.5, application/json'
check "JSON preferred to CSV by q: JSON" cmp -s "$TMP/prefer" "$TMP/want.json"
post csvnotstream response examples/response.json -H 'Accept: text/csv, text/event-stream;q=0.9'
check "CSV preferred by q to the event stream: the CSV, not a stream" \
    cmp -s "$TMP/csvnotstream" "$TMP/want.csv"
post designcsv design examples/design.json -H 'Accept: text/csv'
check "a design has no CSV form: JSON" \
    test "$(header "$TMP/designcsv.h" Content-Type)" = application/json

# ----------------------------------------------------- Cache-Control
check "a computation's answer: public, max-age=86400" \
    test "$(header "$TMP/plain.h" Cache-Control)" = "public, max-age=86400"
post bad design <(echo '{"r":0.1') 
check "a body that is not JSON (400): no-cache" \
    test "$(header "$TMP/bad.h" Cache-Control)" = no-cache
c -D "$TMP/asset.h" -o "$TMP/asset" -H 'Accept-Encoding: gzip' "$URL/app.js"
check "an asset: no-cache (revalidated: no module of an older build), gzip'ed, gzip -d gives web/app.js" \
    test "$(header "$TMP/asset.h" Cache-Control)" = "no-cache" -a \
    "$(gzip -dc <"$TMP/asset" | cmp -s - web/app.js && echo same)" = same
c -D "$TMP/page.h" -o /dev/null "$URL/"
check "the page: no-cache (revalidated: a new build shows at once)" \
    test "$(header "$TMP/page.h" Cache-Control)" = no-cache
for p in healthz readyz metrics; do
    c -D "$TMP/state.h" -o /dev/null "$URL/$p"
    check "/$p: no-store, no Vary" \
        test "$(header "$TMP/state.h" Cache-Control):$(header "$TMP/state.h" Vary)" = "no-store:"
done

# ------------------------------------------------- the versioned ETag
# server/body.h: FNV-1a 64 of the body's 8-byte little-endian words and
# then its last bytes, XOR FNV-1a 64 of the version, so
# that a new build's answers get new tags even where the bytes are equal.
version=$("$CLI" --version | sed 's/^ftmd //')
etag=$(header "$TMP/plain.h" ETag)
want_tag=$("$PY" -c '
import sys
def fnv(units, h=14695981039346656037):
    for x in units:
        h = ((h ^ x) * 1099511628211) % 2**64
    return h
def fnv_words(b):
    n = len(b) - len(b) % 8
    words = [int.from_bytes(b[i:i + 8], "little") for i in range(0, n, 8)]
    return fnv(b[n:], fnv(words))
body = open(sys.argv[1], "rb").read()
print("\"%016x\"" % (fnv_words(body) ^ fnv(sys.argv[2].encode())))' "$TMP/want.json" "$version")
check "the ETag hashes the body and the version ($want_tag)" test "$etag" = "$want_tag"

stop_server
summary
