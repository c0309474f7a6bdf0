#!/usr/bin/env bash
# The study suite: tests/study/test_study.py (ftmd_client.study) under
# Debian's /usr/bin/python3 with python3-distributed and python3-pandas: a
# study (FTMD_STUDY_DESIGNS designs, 400 unless set) serially and on a Dask LocalCluster of 2 worker
# processes (one killed mid-study), resumed studies, workers against the
# real BUILD/ftmd-server and through the real BUILD/ftmd.
# Usage: tests/study/run.sh BUILD.  Ends with "N passed, N failed".
set -u
BUILD=${1:-build}
# shellcheck source=tests/lib.sh
. "$(dirname "$0")/../lib.sh"
PY=/usr/bin/python3
"$PY" -c 'import distributed, pandas' 2>/dev/null ||
    bail "python3-distributed and python3-pandas are installed (scripts/install-deps)"

start_server --quiet || bail "the server starts"
# shellcheck source=tests/python/suite.sh
. tests/python/suite.sh
run_suite study "$PY" tests/study/test_study.py PYTHONPATH="$ROOT/clients/python"
stop_server
summary
