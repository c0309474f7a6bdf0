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
# The generator refuses a template whose POST paths are not the api's.
jq '.paths["/no-such-endpoint"] = {"post": {}}' api/openapi.in.json \
    >"$TMP/extra.json" 2>/dev/null &&
    if "$gen" "$TMP/extra.json" >/dev/null 2>&1; then
        not_ok "a POST path the api does not serve is accepted"
    else
        ok "a POST path the api does not serve is refused"
    fi
jq 'del(.paths["/simulate"])' api/openapi.in.json >"$TMP/missing.json" \
    2>/dev/null &&
    if "$gen" "$TMP/missing.json" >/dev/null 2>&1; then
        not_ok "an endpoint without a POST path is accepted"
    else
        ok "an endpoint without a POST path is refused"
    fi
summary
