#!/usr/bin/env bash
# The Python client suite: tests/python/test_client.py under Debian's
# /usr/bin/python3 against the real BUILD/ftmd-server (on a free loopback
# port) and the real BUILD/ftmd, once with numpy (answers as arrays) and
# once with numpy made unimportable (plain lists); then `make install` of
# the client into a DESTDIR and an import from there.
# Usage: tests/python/run.sh BUILD.  Ends with "N passed, N failed".
set -u
BUILD=${1:-build}
# shellcheck source=tests/lib.sh
. "$(dirname "$0")/../lib.sh"
PY=/usr/bin/python3
[ -x "$PY" ] || bail "Debian's python3 is installed (scripts/install-deps)"

start_server --quiet || bail "the server starts"

# run_suite LABEL [ENV...]: the unittest file, its counts added to ours.
run_suite() {
    local label=$1
    shift
    env "$@" FTMD_URL="$URL" FTMD="$CLI" PYTHONPATH="$ROOT/clients/python" \
        "$PY" tests/python/test_client.py >"$TMP/py.out" 2>"$TMP/py.err"
    local rc=$?
    sed "s/^/[$label] /" "$TMP/py.out" | grep -v ' passed, .* failed$'
    local counts
    counts=$(tail -1 "$TMP/py.out")
    if [[ $counts =~ ^([0-9]+)\ passed,\ ([0-9]+)\ failed$ ]]; then
        passed=$((passed + BASH_REMATCH[1]))
        failed=$((failed + BASH_REMATCH[2]))
    fi
    [ "$rc" -eq 0 ] || { not_ok "$label: the python suite exits 0"; cat "$TMP/py.err"; }
}
run_suite numpy
run_suite lists FTMD_TEST_NO_NUMPY=1

# --------------------------------------------------------------- example
PYTHONPATH=$ROOT/clients/python "$PY" clients/python/examples/design_study.py \
    --url "$URL" --points 3 --out "$TMP/study.png" >"$TMP/example.out" 2>&1
check "the design-study example runs (python3-matplotlib)" test $? -eq 0
check "it writes a PNG" test "$(head -c 8 "$TMP/study.png" | od -An -tx1 | tr -d ' ')" = 89504e470d0a1a0a

# --------------------------------------------------------------- install
dest=$TMP/dest
make -s install-python DESTDIR="$dest" PREFIX=/usr >"$TMP/make.log" 2>&1 ||
    { cat "$TMP/make.log"; bail "make install-python succeeds"; }
site=$dest/usr/lib/python3/dist-packages
check "make install puts the package under PREFIX/lib/python3/dist-packages" \
    test -f "$site/ftmd_client/__init__.py"
where=$(cd "$TMP" && PYTHONPATH=$site "$PY" -c \
    'import ftmd_client; print(ftmd_client.__file__)')
check "the installed package is the one imported" \
    test "$where" = "$site/ftmd_client/__init__.py"
omega_a=$(cd "$TMP" && PYTHONPATH=$site FTMD=$CLI "$PY" -c \
    'from ftmd_client import Client; print(Client().design(r=0.25, fe=1)["omega_a"])')
# physics.md Eq 21: 1/sqrt(1 + 0.25) = 0.894427191
check "the installed client answers (omega_a = 1/sqrt(1.25))" \
    "$PY" -c "import sys; sys.exit(abs($omega_a - 1.25 ** -0.5) > 1e-11)"
make -s uninstall-python DESTDIR="$dest" PREFIX=/usr >"$TMP/make.log" 2>&1
check "make uninstall removes it" test ! -e "$site/ftmd_client"

stop_server
summary
