#!/usr/bin/env bash
# The browser suite: starts the real BUILD/ftmd-server on a free loopback
# port and drives the page at / in Debian's Chromium through playwright-core
# (tests/web/page.mjs).  Screenshots go to BUILD/screenshots/ (the ones in
# docs/ are copied from there).  A missing chromium, node, playwright-core,
# axe-core or poppler (pdftoppm, pdftotext: the printed report's pages) is a
# failure, not a skip: the page is part of the product.
# Usage: tests/web/run.sh BUILD.  Ends with "N passed, N failed".
set -u
BUILD=${1:-build}
# shellcheck source=tests/lib.sh
. "$(dirname "$0")/../lib.sh"
BUILD=$(cd "$BUILD" && pwd) || { echo "0 passed, 1 failed"; exit 1; }

fail() { echo "not ok - $1"; echo; echo "0 passed, 1 failed"; exit 1; }
[ -x /usr/bin/chromium ] || fail "/usr/bin/chromium is absent (scripts/install-deps installs chromium)"
command -v node >/dev/null || fail "node is absent (scripts/install-deps installs nodejs)"
[ -d node_modules/playwright-core ] || fail "node_modules/playwright-core is absent (run npm ci)"
[ -x "$BUILD/ftmd-server" ] || fail "$BUILD/ftmd-server is not built"
command -v pdftoppm >/dev/null || fail "pdftoppm is absent (scripts/install-deps installs poppler-utils)"

start_server --quiet || fail "the server did not start: $(cat "$TMP/log")"

mkdir -p "$BUILD/screenshots"
# The whole browser run is bounded: no test can hang the suite (a bound,
# not a speed target: the run takes a few minutes on a busy 2-core machine).
timeout 900 node tests/web/page.mjs "$URL" "$BUILD/screenshots"
rc=$?
stop_server
[ "$rc" -eq 124 ] && { echo "not ok - the browser suite timed out"; echo "0 passed, 1 failed"; }
exit "$rc"
