#!/usr/bin/env bash
# The Python client suite: tests/python/test_client.py under Debian's
# /usr/bin/python3 against the real BUILD/ftmd-server (on a free loopback
# port) and the real BUILD/ftmd, once with numpy (answers as arrays) and
# once with numpy made unimportable (plain lists); then the package
# installed offline by pip into a fresh venv and the suite run from there
# (against the CLI, the library in process and the server),
# the wheel of `make python-wheel`, and `make install` of the client into a
# DESTDIR and an import from there.
# Usage: tests/python/run.sh BUILD.  Ends with "N passed, N failed".
set -u
BUILD=${1:-build}
# shellcheck source=tests/lib.sh
. "$(dirname "$0")/../lib.sh"
PY=/usr/bin/python3
[ -x "$PY" ] || bail "Debian's python3 is installed (scripts/install-deps)"

start_server --quiet || bail "the server starts"

# shellcheck source=tests/python/suite.sh
. tests/python/suite.sh
run_suite numpy "$PY" tests/python/test_client.py PYTHONPATH="$ROOT/clients/python"
run_suite lists "$PY" tests/python/test_client.py PYTHONPATH="$ROOT/clients/python" FTMD_TEST_NO_NUMPY=1

# ------------------------------------------------------ the library
# libftmd-api.so exports exactly the functions api/call.h declares (the
# Makefile links the archives with --exclude-libs): nothing of the api's or
# the core's insides becomes a foreign caller's ABI.
declared=$(sed -n 's/^[a-z].* \**\(fapi_[a-z_]*\)(.*/\1/p' api/call.h | sort -u)
exported=$(nm -D --defined-only "$BUILD/libftmd-api.so" | awk '$2 == "T" { print $3 }' | sort -u)
check "libftmd-api.so exports exactly api/call.h's functions ($(echo $declared | wc -w))" \
    test "$declared" = "$exported" || diff <(echo "$declared") <(echo "$exported")

# ------------------------------------------------------ pip, venv, wheel
# No network: pip takes nothing from an index, and builds with Debian's
# setuptools (the venv sees the system's packages).  A copy is installed,
# so that setuptools' build files stay out of the tree.
cp -r clients/python "$TMP/src"
"$PY" -m venv --system-site-packages "$TMP/venv" &&
    "$TMP/venv/bin/pip" install --no-build-isolation --no-index "$TMP/src" \
        >"$TMP/pip.log" 2>&1
check "pip installs clients/python into a fresh venv, offline" test $? -eq 0 ||
    cat "$TMP/pip.log"
where=$(cd "$TMP" && "$TMP/venv/bin/python" -c \
    'import ftmd_client, importlib.metadata as m; print(ftmd_client.__file__, m.version("ftmd-client"))')
version=$(sed -n 's/^#define FTMD_VERSION_STRING "\(.*\)"/\1/p' core/include/ftmd.h)
check "the venv imports its own copy, whose metadata has ftmd.h's version" \
    test "$where" = "$TMP/venv/lib/python3.11/site-packages/ftmd_client/__init__.py $version"
run_suite venv "$TMP/venv/bin/python" tests/python/test_client.py
make -s python-wheel BUILD="$BUILD" >"$TMP/wheel.log" 2>&1
wheel=$BUILD/python/ftmd_client-$version-py3-none-any.whl
check "make python-wheel builds ftmd_client-$version-py3-none-any.whl" test -f "$wheel" ||
    cat "$TMP/wheel.log"
"$PY" -m venv --system-site-packages "$TMP/venv2" &&
    "$TMP/venv2/bin/pip" install --no-index "$wheel" >"$TMP/pip2.log" 2>&1
check "the wheel installs and answers (omega_a = 1/sqrt(1.25), physics.md Eq 21)" \
    "$TMP/venv2/bin/python" -c "import sys; from ftmd_client import Client
sys.exit(abs(Client('$URL').design(r=0.25, fe=1).omega_a - 1.25 ** -0.5) > 1e-11)"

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
    'from ftmd_client import Client; print(Client().design(r=0.25, fe=1).omega_a)')
# physics.md Eq 21: 1/sqrt(1 + 0.25) = 0.894427191
check "the installed client answers (omega_a = 1/sqrt(1.25))" \
    "$PY" -c "import sys; sys.exit(abs($omega_a - 1.25 ** -0.5) > 1e-11)"
make -s uninstall-python DESTDIR="$dest" PREFIX=/usr >"$TMP/make.log" 2>&1
check "make uninstall removes it" test ! -e "$site/ftmd_client"

stop_server
summary
