#!/usr/bin/python3
"""A design study on Dask: equal-resonance (or --criterion) designs over a
range of mass ratios, on a LocalCluster of --workers processes (or the
cluster at --scheduler), each worker running `ftmd batch --threads 1`, or
with --library computing in process through libftmd-api.so;
prints the designs per second and writes the answers to --out (NDJSON; run
again with the same file, it resumes).

    PYTHONPATH=clients/python clients/python/examples/dask_study.py \
        --workers 2 --designs 400 [--binary build/ftmd | --library] [--out study.ndjson]

Needs Debian's python3-distributed (and python3-pandas for --csv).
"""
import argparse
import functools
import time

from distributed import Client as Dask
from distributed import LocalCluster

from ftmd_client import Client, study


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--workers", type=int, default=2, help="local worker processes")
    parser.add_argument("--scheduler", help="a running cluster's scheduler address instead")
    parser.add_argument("--designs", type=int, default=400)
    parser.add_argument("--criterion", default="equal-resonance")
    parser.add_argument("--binary", default=None, help="ftmd on the workers (default: PATH)")
    parser.add_argument("--library", nargs="?", const=True, default=None,
                        help="compute in process (libftmd-api.so: PATH, else found)")
    parser.add_argument("--out", default=None, help="the results file (NDJSON)")
    parser.add_argument("--csv", default=None, help="also the answers as a CSV table")
    args = parser.parse_args()

    n = args.designs
    items = study.grid("design", {"fe": 1, "criterion": args.criterion},
                       r=[0.01 + 0.49 * k / max(1, n - 1) for k in range(n)])
    cluster = None if args.scheduler else LocalCluster(
        n_workers=args.workers, threads_per_worker=1, processes=True, dashboard_address=None)
    with Dask(args.scheduler or cluster) as dask:
        dask.wait_for_workers(args.workers if cluster else 1)
        start = time.perf_counter()
        transport = (dict(library=args.library) if args.library
                     else dict(binary=args.binary))
        answers = study.run_dask(items, dask, functools.partial(
            Client, threads=1, **transport), out=args.out)
        seconds = time.perf_counter() - start
    if cluster:
        cluster.close()
    refused = sum(a["status"] != 200 for a in answers)
    workers = args.workers if cluster else "the cluster's"
    where = "in process" if args.library else "through the CLI"
    print(f"{n} designs ({args.criterion}) on {workers} workers {where}: {seconds:.1f} s, "
          f"{n / seconds:.1f} designs/s, {refused} refused")
    if args.csv:
        study.frame(answers).to_csv(args.csv, index=False)


if __name__ == "__main__":
    main()
