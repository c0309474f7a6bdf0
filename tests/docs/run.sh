#!/bin/sh
# docs/api.md against api/openapi.json (scripts/gen/api-md.mjs says what is
# compared), and docs/architecture.md's file table against the tree
# (tests/docs/files.sh).  Usage: tests/docs/run.sh [BUILD] (unused: only
# text is read).  Each part ends with "N passed, N failed".
here=$(dirname "$0")
timeout 60 node "$here/../../scripts/gen/api-md.mjs"
a=$?
"$here/files.sh"
b=$?
[ "$a" -eq 0 ] && [ "$b" -eq 0 ]
