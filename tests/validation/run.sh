#!/usr/bin/env bash
# The validation report is current: regenerates the data behind every figure
# of docs/validation.md (scripts/figures --data-only, from the CLI in BUILD)
# and compares it with the committed docs/validation/data/.  A change in what
# the code computes that the report does not show fails here; run
# `make figures` and commit the new data and pictures.
# Usage: tests/validation/run.sh BUILD_DIR
set -u
BUILD=${1:-build}
# shellcheck source=tests/lib.sh
. "$(dirname "$0")/../lib.sh"
[ -x "$CLI" ] || bail "no $CLI (run make)"

check "scripts/figures regenerates the data" \
    scripts/figures --build "$BUILD" --out "$TMP/validation" --data-only
check "the committed data is what the code computes" \
    scripts/figures --compare docs/validation/data "$TMP/validation/data"
# The comparison itself must be able to fail: a changed number is caught.
cp -r "$TMP/validation/data" "$TMP/altered"
sed -i '4s/,[^,]*$/,12345/' "$TMP/altered/fig02.csv"
differs() { ! scripts/figures --compare "$1" "$2" >/dev/null; }
check "a changed number is reported" differs "$TMP/validation/data" "$TMP/altered"
summary
