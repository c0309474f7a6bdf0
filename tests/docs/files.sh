#!/bin/sh
# docs/architecture.md's table "Every source file" against the tree: every
# source file of core/, api/, server/, cli/ and web/ is named in it, and
# every path it names exists.  Usage: tests/docs/files.sh (from anywhere).
# Prints "ok - " / "not ok - " lines and "N passed, N failed".
cd "$(dirname "$0")/../.." || exit 2
doc=docs/architecture.md
table=$(sed -n '/^## Every source file/,/^## /p' "$doc")
passed=0 failed=0
result() {
    if [ "$1" -eq 0 ]; then passed=$((passed + 1)); echo "ok - $2"
    else failed=$((failed + 1)); echo "not ok - $2"; fi
}
named=$(printf '%s\n' "$table" | grep -o '`[a-z][A-Za-z0-9_./-]*`' | tr -d '`' | grep '/')
[ -n "$named" ]; result $? "the table names files"
for f in $(find core api server cli web -type f \( -name '*.c' -o -name '*.h' -o -name '*.js' \
    -o -name '*.html' -o -name '*.css' -o -name '*.map' -o -name '*.json' \) | sort); do
    printf '%s\n' "$named" | grep -qx "$f"; result $? "$f is in the table"
done
for f in $named; do
    [ -e "$f" ]; result $? "$f (named in the table) exists"
done
# The check must be able to fail: a file the table omits is caught.
printf '%s\n' "$named" | grep -qx core/no_such_file.c; [ $? -ne 0 ]; result $? "a file absent from the table is not found in it"
echo
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
