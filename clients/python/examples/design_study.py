#!/usr/bin/python3
"""A design study with the ftmd Python client: the peak amplitude of the
primary against the absorber's mass ratio, for the paper's equal-resonance
design and for the min-max design, and the amplitude the undamped paper
design is built for (physics.md section 5), written as a PNG.

    PYTHONPATH=clients/python clients/python/examples/design_study.py \
        [--url http://127.0.0.1:8080] [--points 30] [--out docs/design-study.png]

Without --url it runs the local ftmd program (build/ftmd from a checkout).
Needs Debian's python3-matplotlib.
"""
import argparse
import math

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt  # noqa: E402

from ftmd_client import Client  # noqa: E402


def study(client, ratios, fe, xi1):
    """Peak y1 of each criterion's design at each mass ratio."""
    peaks = {"equal-resonance": [], "minmax": []}
    for r in ratios:
        for criterion, found in peaks.items():
            design = client.design(r=r, fe=fe, xi1=xi1, criterion=criterion)
            found.append(design.peak.y1)
    return peaks


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--url", help="an ftmd server; default: the local CLI")
    parser.add_argument("--points", type=int, default=30, help="mass ratios")
    parser.add_argument("--fe", type=float, default=1.0, help="force ratio F0/N")
    parser.add_argument("--xi1", type=float, default=0.0, help="primary damping")
    parser.add_argument("--out", default="design-study.png", help="PNG file")
    args = parser.parse_args()

    # Log-spaced mass ratios from 1 % to 50 %.
    lo, hi = math.log(0.01), math.log(0.5)
    ratios = [math.exp(lo + (hi - lo) * i / (args.points - 1))
              for i in range(args.points)]
    with Client(args.url, arrays="list") as client:
        peaks = study(client, ratios, args.fe, args.xi1)

    fig, ax = plt.subplots(figsize=(7, 4.5), dpi=110)
    for criterion, values in peaks.items():
        ax.plot(ratios, values, marker="o", markersize=3, label=f"{criterion} design")
    if args.xi1 == 0:
        # Inverting Eq 24, r = fe^2/(Ya (Ya - 2 fe)): the stuck amplitude
        # Ya = fe (1 + sqrt(1 + 1/r)) the paper's undamped design aims at.
        aimed = [args.fe * (1 + math.sqrt(1 + 1 / r)) for r in ratios]
        ax.plot(ratios, aimed, "k--", linewidth=1,
                label="amplitude the paper designs for (Eq 24)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("mass ratio r = m2/m1")
    ax.set_ylabel("peak of |Y1| (units of N/k1)")
    ax.set_title(f"Friction TMD: peak vs mass ratio (fe = {args.fe:g}, ξ1 = {args.xi1:g})")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(args.out)
    print(f"wrote {args.out}: {len(ratios)} mass ratios x {len(peaks)} criteria")


if __name__ == "__main__":
    main()
