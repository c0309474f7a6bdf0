# run_suite, shared by the Python suites' run.sh (tests/python/,
# tests/study/); sourced after tests/lib.sh and start_server.
# shellcheck shell=bash

# run_suite LABEL PYTHON FILE [ENV...]: the unittest FILE (printing
# through tests/python/tap.py) under PYTHON against $URL, $CLI and the
# library BUILD/libftmd-api.so, its
# lines prefixed with [LABEL] and its counts added to ours.
# A library built with ASan (make SANITIZE=1) loads in Python only after the
# ASan runtime, which must come first: it is preloaded, and leak checking,
# which would report the interpreter's own, is left off.
sanitizer_env() {
    local asan
    asan=$(ldd "$BUILD/libftmd-api.so" 2>/dev/null | awk '/libasan/ { print $3 }')
    [ -n "$asan" ] && printf '%s\n' "LD_PRELOAD=$asan" "ASAN_OPTIONS=detect_leaks=0"
}

run_suite() {
    local label=$1 python=$2 file=$3
    shift 3
    local -a sanitizer
    mapfile -t sanitizer < <(sanitizer_env)
    env "$@" "${sanitizer[@]}" FTMD_URL="$URL" FTMD="$CLI" FTMD_LIBRARY="$BUILD/libftmd-api.so" \
        FTMD_HEADER="$ROOT/core/include/ftmd.h" \
        PYTHONDONTWRITEBYTECODE=1 "$python" "$file" >"$TMP/py.out" 2>"$TMP/py.err"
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
