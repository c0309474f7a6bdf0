#!/bin/sh
# docs/api.md against api/openapi.json (tests/docs/api-md.mjs says what is
# compared).  Usage: tests/docs/run.sh [BUILD] (unused: only text is read).
# Ends with "N passed, N failed".
exec timeout 60 node "$(dirname "$0")/api-md.mjs"
