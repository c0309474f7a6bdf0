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
summary
