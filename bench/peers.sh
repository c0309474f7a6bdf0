#!/bin/sh
# `make bench-peers`: ftmd beside its peers in one run, then the ratios
# (docs/BENCHMARKS.md):
#   equivalent response  ftmd-bench equivalent_response vs numpy (bench/peer_numpy.py)
#   time-domain steady   ftmd-bench time_domain_steady vs scipy solve_ivp with
#                        events (bench/peer_scipy.py) at two tolerances
#   sweep on 2 cores     ftmd-bench time_domain_sweep_1thread / _2threads
#   HTTP                 ftmd-server vs nginx with wrk (bench/http.sh)
# usage: bench/peers.sh BUILD_DIR
set -eu
BUILD=${1:-build}
HERE=$(cd "$(dirname "$0")" && pwd)
OUT=$(mktemp)
trap 'rm -f "$OUT"' EXIT INT TERM
# numpy and scipy from Debian, with the OpenBLAS settings of this machine
# lifted for these commands only (/work/.library/env/README.md).
py() { env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE /usr/bin/python3 "$@"; }

echo "# $(date -u '+%Y-%m-%d %H:%M UTC'), $(nproc) cores, $(uname -m), load $(cut -d' ' -f1-3 /proc/loadavg)"
"$BUILD/ftmd-bench" | tee "$OUT"
py "$HERE/peer_numpy.py" "$BUILD/ftmd" | tee -a "$OUT"
Y1=$(jq -r 'select(.bench == "time_domain_steady") | .result' "$OUT")
py "$HERE/peer_scipy.py" "$BUILD/ftmd" "$Y1" 1e-8 1e-10 | tee -a "$OUT"
py "$HERE/peer_scipy.py" "$BUILD/ftmd" "$Y1" 1e-10 1e-12 | tee -a "$OUT"
"$HERE/http.sh" "$BUILD" | tee -a "$OUT"

# The ratios, each against its target.
jq -s -r '
  . as $all
  | def ns(n): $all | map(select(.bench == n)) | .[0].median_ns;
    def row(name; ratio; target): "\(name): \(ratio * 100 | round / 100)x (target >= \(target)x)";
  ["# ratios",
   row("equivalent response, faster per point than numpy";
       ns("numpy_equivalent_response") / ns("equivalent_response"); 30)]
  + ($all | map(select(.bench == "scipy_time_domain_steady"))
     | map(row("time-domain steady, faster than scipy at rtol \(.rtol) (amplitudes differ by \(.rel_diff))";
               .median_ns / ns("time_domain_steady"); 300)))
  + [row("time-domain sweep, 2 threads vs 1";
         ns("time_domain_sweep_1thread") / ns("time_domain_sweep_2threads"); 1.8)]
  + ($all | map(select(.ratio))
     | map(row("HTTP \(.bench), rate / nginx"; .ratio;
               {"response_cached": 1.0, "response_uncached": 0.3,
                "healthz": 1.2}[.bench]))))
  + ($all | map(select(.bench == "server_memory"))
     | map("server idle RSS \(.idle_rss_kib / 1024 * 10 | round / 10) MiB (target <= 10), peak under load \(.peak_rss_kib / 1024 | round) MiB (cache 64 MiB)"))
  | .[]' "$OUT"
