#!/usr/bin/env bash
# api/openapi.json is generated (api/gen/openapi.c from api/openapi.in.json
# and the code's tables): the committed copy must be what BUILD/ftmd-openapi
# writes now, so that a range changed in the core's table (or an endpoint
# added) cannot leave the served document behind.  Refresh: make openapi.
# Usage: tests/openapi/run.sh BUILD.  Ends with "N passed, N failed".
set -u
BUILD=${1:-build}
HERE=$(cd "$(dirname "$0")" && pwd)
# shellcheck source=tests/lib.sh
. "$HERE/../lib.sh"
gen=$BUILD/ftmd-openapi
if "$gen" api/openapi.in.json >"$TMP/openapi.json"; then
    ok "ftmd-openapi completes the template"
else
    not_ok "ftmd-openapi refused the template"
fi
if cmp -s "$TMP/openapi.json" api/openapi.json; then
    ok "api/openapi.json is up to date"
else
    not_ok "api/openapi.json is stale; run make openapi:"
    diff "$TMP/openapi.json" api/openapi.json | head -20
fi
# refused WHAT JQ-FILTER: the generator refuses the template changed by the
# filter.
refused() {
    jq "$2" api/openapi.in.json >"$TMP/changed.json" || { not_ok "$1: jq"; return; }
    if "$gen" "$TMP/changed.json" >/dev/null 2>&1; then
        not_ok "$1 is accepted"
    else
        ok "$1 is refused"
    fi
}
# The POST paths must be the api's endpoints,
refused "a POST path the api does not serve" '.paths["/no-such-endpoint"] = {"post": {}}'
refused "an endpoint without a POST path" 'del(.paths["/simulate"])'
# each request schema the endpoint's forms in the member table (design has
# two: nondimensional and SI),
refused "a request schema other than the endpoint's forms" \
    '.paths["/design"].post.requestBody.content["application/json"].schema =
        {"$ref": "#/components/schemas/DesignParameters"}'
# and every object of the member table must have its schema.
refused "a request object without a template schema" 'del(.components.schemas.ForceRange)'

# What the transport adds is described (issue 24): has NAME JQ-PREDICATE on
# the generated document.
has() {
    if jq -e "$2" "$TMP/openapi.json" >/dev/null; then ok "$1"; else not_ok "$1"; fi
}
# The CSV endpoints, as the CLI's refusal of --csv elsewhere names them.
csv_list=$("$BUILD/ftmd" design --csv </dev/null 2>&1 |
    sed -n 's/^ftmd: --csv is for //p' | sed 's/ and /, /; s/, / /g')
check "the CLI names the CSV endpoints ($csv_list)" test -n "$csv_list"
for e in $csv_list; do
    has "POST /$e answers text/csv" ".paths[\"/$e\"].post.responses[\"200\"].content[\"text/csv\"]"
done
has "only those answer text/csv" \
    "[.paths | to_entries[] | select(.value.post.responses[\"200\"].content[\"text/csv\"]) | .key] | length == $(echo "$csv_list" | wc -w)"
has "every endpoint answers text/event-stream" \
    '[.paths | to_entries[] | select(.key != "/batch") | .value.post // empty | .responses["200"].content["text/event-stream"]] | all'
has "every endpoint's 200 has ETag, Vary, Cache-Control and Content-Encoding (gzip)" \
    '[.paths[] | .post // empty | select(.operationId != "batch") | .responses["200"].headers | has("ETag") and has("Vary") and has("Cache-Control") and has("Content-Encoding")] | all'
has "POST /batch takes and answers application/x-ndjson" \
    '.paths["/batch"].post | (.requestBody.content["application/x-ndjson"] and .responses["200"].content["application/x-ndjson"])'
has "the GET files (/, /openapi.json, /problems/{type}) take If-None-Match and answer 304" \
    '[.paths["/", "/openapi.json", "/problems/{type}"].get | (.responses["304"] != null) and any(.parameters[]; ."$ref" == "#/components/parameters/IfNoneMatch")] | all'
has "GET /problems/{type} takes every problem type" \
    '(.paths["/problems/{type}"].get.parameters[0].schema.enum | map("/problems/" + .)) == .components.schemas.Problem.properties.type.enum'
has "every operation takes X-Request-Id and every response declares it" \
    '([.paths[][] | any(.parameters[]; ."$ref" == "#/components/parameters/RequestId")] | all) and
     ([.paths[][].responses[] | select(has("$ref") | not) | .headers["X-Request-Id"]] | all) and
     ([.components.responses[] | .headers["X-Request-Id"]] | all)'
summary
