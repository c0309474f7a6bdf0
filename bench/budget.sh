#!/bin/sh
# Budget-limit requests (docs/BENCHMARKS.md "Budget-limit requests"): for
# each endpoint and kind of computation, the most expensive request the limits
# of docs/api.md "Limits" still accept, timed with `ftmd` (one computation,
# /usr/bin/time: wall, CPU = user + sys, peak RSS) RUNS times, min-max; and
# the next step past the limit, which must be refused 422 before computing.
# Then the worst time-domain requests once more through `ftmd-server --port 0`.
# Prints one JSON line per case.
#
# The shapes come from a search over systems and frequencies: the step
# budgets count grid steps, but a step costs 20-400 ns depending on the
# motion (a step near a stick/slip switch is redone piecewise through its
# events), and a time-domain `response` point may settle after 5 periods
# while the budget counts 400.  The dearest per budgeted step found:
#   response  the edge of sticking (mu a hair below mu_lim: the contact
#             micro-slips and never repeats, 400 periods) at 64 steps a period,
#             one frequency repeated 1953 times (400*64*1953 <= 5e7 < ...*1954);
#   simulate  a nearly frictionless (mu 1.5e-12), undamped absorber at low
#             frequency: it never settles and every step is checked for an
#             event; 98420 periods of 508 steps.
#   design    the exact criteria at the largest r the up-front estimate
#             accepts (a stiffer system needs more steps a period);
#   inverse   exact-minmax over a force range: it spends the whole 5e8-step
#             budget of FTMD_DESIGN_STEP_BUDGET and then answers too-large.
# usage: bench/budget.sh BUILD_DIR [RUNS]    (BUDGET_CASES="name ..." to pick)
set -eu
BUILD=${1:-build}
RUNS=${2:-3}
TMP=$(mktemp -d)
SRV_PID=
cleanup() {
    [ -n "$SRV_PID" ] && kill "$SRV_PID" 2>/dev/null && wait "$SRV_PID" 2>/dev/null
    rm -rf "$TMP"
}
trap cleanup EXIT INT TERM

# A JSON array of N copies of X.
repeat() { awk -v x="$1" -v n="$2" 'BEGIN { s = x; for (i = 1; i < n; i++) s = s "," x; print "[" s "]" }'; }

# ---------------------------------------------------------------- requests
# Each case: NAME ENDPOINT, its request in $TMP/NAME.json and the next step
# past its limit in $TMP/NAME.over.json (none: the limit is checked while
# computing).
PHYS='"physical":{"m1":2,"k1":800,"c1":0.8,"m2":0.2,"k2":76,"c2":0.08,"mu":0.3,"normal_force":10,"force":10}'
SWEEP='"system":{"r":0.1,"omega_a":1,"xi1":0.01,"xi2":0.01,"mu":0.1,"fe":1}'
LOWW='"system":{"r":10,"omega_a":2,"xi1":0,"xi2":0,"mu":0.001,"fe":1}'
EDGE='"system":{"r":0.01,"omega_a":1,"xi1":0.01,"xi2":0.01,"mu":0.022664921014605065,"fe":1}'
FREE='"system":{"r":5.2592962888485919e-05,"omega_a":0.49712357288990772,"xi1":0,"xi2":0,"mu":1.5286030074439008e-12,"fe":1}'
TD='"method":"time-domain"'
put() { printf '%s\n' "$2" > "$TMP/$1.json"; }
over() { printf '%s\n' "$2" > "$TMP/$1.over.json"; }

CASES=
add() { CASES="$CASES $1:$2"; }
# equivalent damping, 100000 SI frequencies (over: 100001)
add response-equivalent response
put response-equivalent "{$PHYS,\"frequency_hz\":{\"from\":0.5,\"to\":10,\"points\":100000}}"
over response-equivalent "{$PHYS,\"frequency_hz\":{\"from\":0.5,\"to\":10,\"points\":100001}}"
add limit-friction limit-friction
put limit-friction "{$PHYS,\"frequency_hz\":{\"from\":0.5,\"to\":10,\"points\":100000}}"
over limit-friction "{$PHYS,\"frequency_hz\":{\"from\":0.5,\"to\":10,\"points\":100001}}"
# time-domain: 64 steps a period over 0.5-1.5, so 1953 points fit 5e7
add response-td-sweep response
put response-td-sweep "{$SWEEP,\"omega\":{\"from\":0.5,\"to\":1.5,\"points\":1953},$TD}"
over response-td-sweep "{$SWEEP,\"omega\":{\"from\":0.5,\"to\":1.5,\"points\":1954},$TD}"
# time-domain at a low frequency where shooting fails: 7450 steps a period,
# 400 periods, 16 points (17 is over)
add response-td-low response
put response-td-low "{$LOWW,\"omega\":$(repeat 0.136645 16),$TD}"
over response-td-low "{$LOWW,\"omega\":$(repeat 0.136645 17),$TD}"
add response-td-edge response
put response-td-edge "{$EDGE,\"omega\":$(repeat 1.32559 1953),$TD}"
over response-td-edge "{$EDGE,\"omega\":$(repeat 1.32559 1954),$TD}"
# simulate: every period and sample limit at once, at 64 steps a period, the
# absorber of simulate-steps below (never settles; over: 1000 samples more)
add simulate-samples simulate
put simulate-samples "{$FREE,\"omega\":0.2,\"periods\":100000,\"record_periods\":1000,\"samples_per_period\":100}"
over simulate-samples "{$FREE,\"omega\":0.2,\"periods\":100000,\"record_periods\":1000,\"samples_per_period\":101}"
# simulate at the step budget: (98420 + 5) * 508 <= 5e7 < (98421 + 5) * 508
add simulate-steps simulate
put simulate-steps "{$FREE,\"omega\":0.024766827699396653,\"periods\":98420}"
over simulate-steps "{$FREE,\"omega\":0.024766827699396653,\"periods\":98421}"
add design-minmax design
put design-minmax '{"r":0.1,"fe":1,"xi1":0.01,"criterion":"minmax"}'
# exact criteria at the largest r accepted up front (found by bisection on
# the refusal), over: the next r
add design-exact design
put design-exact '{"r":377,"fe":1,"xi1":0.01,"criterion":"exact-minmax"}'
over design-exact '{"r":377.3,"fe":1,"xi1":0.01,"criterion":"exact-minmax"}'
add design-hybrid design
put design-hybrid '{"r":94.5,"fe":1,"xi1":0.01,"criterion":"exact-minmax","xi2":"optimize"}'
over design-hybrid '{"r":94.7,"fe":1,"xi1":0.01,"criterion":"exact-minmax","xi2":"optimize"}'
add design-robust design
put design-robust '{"r":5.09,"fe":1,"xi1":0.01,"criterion":"exact-minmax","fe_range":{"from":0.5,"to":2}}'
over design-robust '{"r":5.093,"fe":1,"xi1":0.01,"criterion":"exact-minmax","fe_range":{"from":0.5,"to":2}}'
add design-hybrid-robust design
put design-hybrid-robust '{"r":1.443,"fe":1,"xi1":0.01,"criterion":"exact-minmax","xi2":"optimize","fe_range":{"from":0.5,"to":2}}'
over design-hybrid-robust '{"r":1.445,"fe":1,"xi1":0.01,"criterion":"exact-minmax","xi2":"optimize","fe_range":{"from":0.5,"to":2}}'
add inverse-exact inverse-design
put inverse-exact '{"fe":1,"ya":5,"xi1":0.01,"criterion":"exact-minmax"}'
add inverse-robust inverse-design
put inverse-robust '{"fe":1,"ya":5,"xi1":0.01,"criterion":"exact-minmax","fe_range":{"from":0.5,"to":2}}'

# ------------------------------------------------------------------ timing
status_of() { # answer file, exit code: the HTTP status the CLI stands for
    if [ "$2" -eq 0 ]; then echo 200; else sed -n 's/.*"status":\([0-9]*\).*/\1/p' "$1" | head -1; fi
}
type_of() { sed -n 's/^{"type":"\([^"]*\)".*/\1/p' "$1"; }
load() { cut -d' ' -f1 /proc/loadavg; }
range() { sort -n | awk 'NR == 1 { lo = $1 } { hi = $1 } END { printf "%s-%s", lo, hi }'; }

one_case() { # name endpoint
    name=$1 endpoint=$2 req=$TMP/$1.json
    : > "$TMP/wall" && : > "$TMP/cpu" && : > "$TMP/rss" && : > "$TMP/loads"
    for _ in $(seq "$RUNS"); do
        load >> "$TMP/loads"
        rc=0
        nice /usr/bin/time -f '%e %U %S %M' -o "$TMP/time" "$BUILD/ftmd" "$endpoint" "$req" \
            > "$TMP/answer" || rc=$?
        # the last line: a refusal's comes after "Command exited with ..."
        tail -n 1 "$TMP/time" > "$TMP/times"
        read -r wall user sys rss < "$TMP/times"
        echo "$wall" >> "$TMP/wall"
        awk -v u="$user" -v s="$sys" 'BEGIN { printf "%.2f\n", u + s }' >> "$TMP/cpu"
        echo "$rss" >> "$TMP/rss"
    done
    status=$(status_of "$TMP/answer" "$rc")
    over_status=null over_type=
    if [ -f "$TMP/$name.over.json" ]; then
        rc=0
        "$BUILD/ftmd" "$endpoint" "$TMP/$name.over.json" > "$TMP/over" || rc=$?
        over_status=$(status_of "$TMP/over" "$rc") over_type=$(type_of "$TMP/over")
    fi
    printf '{"case": "%s", "endpoint": "%s", "status": %s, "type": "%s", "answer_bytes": %s, "wall_s": "%s", "cpu_s": "%s", "max_rss_kib": "%s", "load1": "%s", "over_status": %s, "over_type": "%s"}\n' \
        "$name" "$endpoint" "$status" "$(type_of "$TMP/answer")" "$(wc -c < "$TMP/answer")" \
        "$(range < "$TMP/wall")" "$(range < "$TMP/cpu")" "$(range < "$TMP/rss")" \
        "$(range < "$TMP/loads")" "$over_status" "$over_type"
}

picked() { [ -z "${BUDGET_CASES:-}" ] || case " $BUDGET_CASES " in *" $1 "*) return 0 ;; *) return 1 ;; esac; }
for c in $CASES; do
    name=${c%%:*}
    picked "$name" && one_case "$name" "${c#*:}"
done

# ----------------------------------------------------- through the server
# The dearest time-domain requests once each through HTTP: the server's
# sweep threads are the cores not busy with other computations.
picked server || exit 0
nice "$BUILD/ftmd-server" --port 0 --quiet > "$TMP/srv.out" 2> "$TMP/srv.err" &
SRV_PID=$!
for _ in $(seq 100); do grep -q listening "$TMP/srv.out" 2>/dev/null && break; sleep 0.05; done
PORT=$(sed -n 's|.*:\([0-9]*\)/$|\1|p' "$TMP/srv.out")
[ -n "$PORT" ] || { echo "budget.sh: ftmd-server did not start" >&2; cat "$TMP/srv.err" >&2; exit 1; }
ticks() { awk '{ print $14 + $15 }' /proc/"$SRV_PID"/stat; }
for c in response-td-edge:response simulate-steps:simulate; do
    name=${c%%:*}
    before=$(ticks) l=$(load)
    out=$(curl -s -o "$TMP/answer" -w '%{http_code} %{time_total}' \
        -H 'Content-Type: application/json' --data-binary @"$TMP/$name.json" \
        "http://127.0.0.1:$PORT/${c#*:}")
    cpu=$(awk -v a="$before" -v b="$(ticks)" -v hz="$(getconf CLK_TCK)" \
        'BEGIN { printf "%.2f", (b - a) / hz }')
    printf '{"case": "%s via http", "status": %s, "wall_s": "%s", "cpu_s": "%s", "load1": "%s"}\n' \
        "$name" "${out% *}" "${out#* }" "$cpu" "$l"
done
