#!/usr/bin/python3
"""Peer of ftmd-bench equivalent_response: the same equivalent-damping formulas
(docs/physics.md §2), vectorised with numpy, over the same 100000-point sweep.

Before timing it checks that it agrees with `ftmd response` (the CLI given as
argv[1]) to 1e-9 on every point; then prints one line like ftmd-bench:
{"bench": "numpy_equivalent_response", "median_ns": X (per point), "n": N, ...}.
"""
import json
import subprocess
import sys
import time

import numpy as np

SYSTEM = dict(r=0.1, omega_a=1.0, xi1=0.01, xi2=0.01, mu=0.2, fe=1.0)  # bench.c fig2
POINTS = 100000
REPS = 21
# numpy is timed on blocks of CHUNK points, its fastest way here: a temporary
# of 4096 complex numbers (64 KiB) stays under glibc's mmap threshold and is
# reused, while whole 100000-point temporaries are mapped and faulted in anew
# for every operation (about 13x slower on this machine; printed as
# "median_ns_whole").
CHUNK = 4096


def response(s, w):
    """|Y1|, |Y2| and the slip flag at the frequencies w (physics.md §2)."""
    r, wa, x1, x2, mu, fe = (s[k] for k in ("r", "omega_a", "xi1", "xi2", "mu", "fe"))
    w2 = w * w
    ys = fe / np.abs(1 - (1 + r) * w2 + 2j * x1 * w)          # Eq 14
    mu_lim = r * w2 * ys                                      # Eq 16
    p = 1 - w2 + 2j * x1 * w                                   # P
    d0c = wa * wa + 2j * x2 * wa * w                           # D without friction
    q = 1 - d0c / w2
    d0 = p * q + r * d0c                                       # denominator at ce = 0
    d1 = (r - p / w2) * 1j * w / r                             # its slope in ce
    k = 4 * mu / (np.pi * w)                                   # ce = k/|Z|
    a = np.abs(d0) ** 2
    b = 2 * (d0.real * d1.real + d0.imag * d1.imag) * k
    c = np.abs(d1) ** 2 * k * k - fe * fe
    disc = b * b - 4 * a * c
    sq = np.sqrt(np.maximum(disc, 0))
    with np.errstate(divide="ignore", invalid="ignore"):
        # one positive root when c < 0 (cancellation-free form), else the larger
        # of two positive roots, else none (the contact does not slip)
        one = np.where(b > 0, 2 * c / (-b - sq), (-b + sq) / (2 * a))
        two = np.where((b < 0) & (disc >= 0), (-b + sq) / (2 * a), 0.0)
        z = np.where(c < 0, one, two)
    slip = (mu < mu_lim) & (z > 0)
    zs = np.where(slip, z, 1.0)
    d = d0c + 1j * w * (k / zs) / r                            # D with ce = k/|Z|
    y1 = np.where(slip, zs * np.abs(1 - d / w2), ys)
    y2 = np.where(slip, zs * np.abs(d) / w2, ys)
    return y1, y2, slip


def check(cli, w):
    """Max relative difference from `ftmd response` on the same frequencies."""
    req = json.dumps({"system": SYSTEM, "omega": [float(x) for x in w]})
    out = subprocess.run([cli, "response"], input=req.encode(), capture_output=True, check=True)
    ans = json.loads(out.stdout)
    y1, y2, slip = response(SYSTEM, w)
    ref1, ref2 = np.array(ans["y1"]), np.array(ans["y2"])
    if list(np.where(slip, "slip", "stick")) != ans["regime"]:
        sys.exit("peer_numpy: regimes differ from ftmd")
    return max(np.max(np.abs(y1 - ref1) / ref1), np.max(np.abs(y2 - ref2) / ref2))


def median_ns(run):
    """Median time of run() per point over REPS runs after a warm-up."""
    run()
    t = []
    for _ in range(REPS):
        t0 = time.perf_counter_ns()
        run()
        t.append((time.perf_counter_ns() - t0) / POINTS)
    return float(np.median(t))


def main():
    cli = sys.argv[1] if len(sys.argv) > 1 else "build/ftmd"
    w = 0.5 + 1.0 * np.arange(POINTS) / (POINTS - 1)           # bench.c's sweep
    diff = check(cli, w)
    if not diff <= 1e-9:
        sys.exit(f"peer_numpy: differs from ftmd by {diff:.3g} (> 1e-9)")
    def chunked():
        for i in range(0, POINTS, CHUNK):
            response(SYSTEM, w[i:i + CHUNK])

    def whole():
        response(SYSTEM, w)

    t, t_whole = median_ns(chunked), median_ns(whole)
    try:
        from threadpoolctl import threadpool_info
        blas = ",".join(f'{i.get("internal_api")}:{i.get("architecture")}' for i in threadpool_info())
    except ImportError:
        blas = "?"
    print(json.dumps({"bench": "numpy_equivalent_response", "median_ns": round(t, 1),
                      "median_ns_whole": round(t_whole, 1), "n": REPS, "chunk": CHUNK, "max_rel_diff": float(f"{diff:.3g}"), "numpy": np.__version__,
                      "blas": blas}))


if __name__ == "__main__":
    main()
