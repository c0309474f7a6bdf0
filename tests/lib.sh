# The shared harness of the bash suites (tests/*/run.sh, bench/load/run.sh),
# sourced after BUILD is set (or left unset by a suite that builds afresh).
# It moves to the tree's root, makes BUILD absolute, names SERVER and CLI,
# makes a scratch TMP that an EXIT trap removes along with the server PID,
# and keeps the counters that summary prints as "N passed, N failed".
# shellcheck shell=bash
# shellcheck disable=SC2034 # ROOT, CLI, MAIN, URL and RC are the suites'
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$ROOT" || exit 1
if [ -n "${BUILD:-}" ]; then
    case $BUILD in /*) ;; *) BUILD=$ROOT/$BUILD ;; esac
    SERVER=$BUILD/ftmd-server
    CLI=$BUILD/ftmd
fi
TMP=$(mktemp -d)
PID=""
MAIN=$BASHPID
passed=0
failed=0

# Background subshells inherit the trap: only the main shell cleans up.
cleanup() {
    [ "$BASHPID" = "$MAIN" ] || return
    [ -n "$PID" ] && kill -KILL "$PID" 2>/dev/null
    rm -rf "$TMP"
}
trap cleanup EXIT

ok() { passed=$((passed + 1)); echo "ok - $1"; }
not_ok() { failed=$((failed + 1)); echo "not ok - $1"; }
# check NAME COMMAND...: passes when the command succeeds.
check() {
    local name=$1
    shift
    if "$@"; then ok "$name"; else not_ok "$name"; fi
}
# summary: the closing line; fails when a check failed.
summary() {
    echo "$passed passed, $failed failed"
    [ "$failed" -eq 0 ]
}
# bail NAME: a failed check the rest cannot go on without.
bail() {
    not_ok "$1"
    summary
    exit 1
}

# start_server [options]: runs $SERVER on a port it picks and sets PID,
# PORT and URL; its stdout goes to $TMP/out, its stderr to $TMP/log.
start_server() {
    : >"$TMP/out" # before the server writes it: wait_port reads it
    "$SERVER" --port 0 "$@" >"$TMP/out" 2>"$TMP/log" &
    PID=$!
    wait_port 127.0.0.1 "$TMP/out"
}
# wait_port ADDRESS_RE FILE: waits at most 5 s for the server PID to print
# in FILE that it listens on ADDRESS_RE; sets PORT and URL, fails if not.
wait_port() {
    PORT=""
    for _ in $(seq 100); do
        PORT=$(sed -n "s|^ftmd-server: listening on http://$1:\([0-9]*\)/\$|\1|p" "$2")
        [ -n "$PORT" ] && break
        kill -0 "$PID" 2>/dev/null || break
        sleep 0.05
    done
    URL=http://127.0.0.1:$PORT
    [ -n "$PORT" ]
}

# stop_server: SIGTERM, then waits at most 10 s; sets RC to the exit status
# (137 when it had to be killed).
stop_server() {
    kill -TERM "$PID" 2>/dev/null
    wait_exit
}
# wait_exit: waits at most 10 s for the server to exit on its own.
wait_exit() {
    (trap - EXIT; sleep 10; kill -KILL "$PID" 2>/dev/null) &
    local watchdog=$!
    wait "$PID"
    RC=$?
    kill "$watchdog" 2>/dev/null
    wait "$watchdog" 2>/dev/null
    PID=""
}
