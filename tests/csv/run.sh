#!/usr/bin/env bash
# The CSV suite: `BUILD/ftmd ENDPOINT --csv` (api/csv.c) against the JSON
# answer of the same request, by tests/csv/check_csv.py (Debian's python3):
# every example of the three endpoints with a CSV form, a time-domain
# response and a limit friction with mu; then the refusals.
# Usage: tests/csv/run.sh BUILD.  Ends with "N passed, N failed".
set -u
BUILD=${1:-build}
# shellcheck source=tests/lib.sh
. "$(dirname "$0")/../lib.sh"
PY=/usr/bin/python3
[ -x "$PY" ] || bail "Debian's python3 is installed (scripts/install-deps)"
version=$("$CLI" --version | sed 's/^ftmd //')

# compare ENDPOINT FILE: the CSV and the JSON answers of FILE.
compare() {
    local name
    name=$(basename "$2" .json)
    "$CLI" "$1" "$2" >"$TMP/answer.$name.json"
    "$CLI" "$1" --csv "$2" >"$TMP/answer.$name.csv"
    check "$name: --csv exits 0" test $? -eq 0
    "$PY" tests/csv/check_csv.py "$1" "$version" "$TMP/answer.$name.json" "$TMP/answer.$name.csv" \
        >"$TMP/check.out"
    while read -r line; do
        case $line in
        "ok - "*) ok "${line#ok - }" ;;
        *) not_ok "${line#not ok - }" ;;
        esac
    done <"$TMP/check.out"
}
for e in response limit-friction simulate; do
    for f in examples/$e.json examples/$e-physical.json; do
        compare "$e" "$f"
    done
done
echo '{"system":{"r":0.1,"omega_a":0.95,"mu":0.3,"fe":1,"xi1":0.01},"omega":[0.8,0.9,1.0],"method":"time-domain"}' \
    >"$TMP/time-domain.json"
compare response "$TMP/time-domain.json"
# r = 3, omega_a = 1, xi1 = 0: the stuck resonance is at 0.5, where
# mu_limit is unbounded (docs/api.md): null in JSON, inf in CSV.
echo '{"system":{"r":3,"omega_a":1,"mu":0.2,"fe":1},"omega":[0.25,0.5,0.75]}' \
    >"$TMP/limit-unbounded.json"
compare limit-friction "$TMP/limit-unbounded.json"
check "the unbounded mu_limit is written inf" \
    grep -q '^0.5,inf,' "$TMP/answer.limit-unbounded.csv"

# ------------------------------------------------------------ refusals
"$CLI" design --csv examples/design.json >/dev/null 2>"$TMP/err"
check "--csv on design is a usage error (exit 2) saying where CSV exists" \
    test $? -eq 2 -a -n "$(grep -l 'response, limit-friction and simulate' "$TMP/err")"
echo '{"system":{"r":-1,"omega_a":1,"mu":0.2,"fe":1},"omega":[1]}' |
    "$CLI" response --csv >"$TMP/problem"
check "a refused request: the JSON problem (field /system/r), exit 1" \
    test $? -eq 1 -a "$(jq -r .field "$TMP/problem")" = /system/r

summary
