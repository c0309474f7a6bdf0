#!/usr/bin/python3
"""Peer of ftmd-bench time_domain_steady: the stick-slip motion (docs/physics.md
§1) from rest over 300 forcing periods with scipy's solve_ivp, every regime
change located by an event, and the amplitude of the last period (half
peak-to-peak of y1, its extremes located by events too).

argv: CLI Y1_BENCH [RTOL ATOL], where Y1_BENCH is the amplitude ftmd-bench
time_domain_steady computed (its "result": exactly 300 periods, as here).  It
prints one line like ftmd-bench, with scipy's amplitude, its relative
difference from Y1_BENCH, and the amplitude `ftmd simulate` (the CLI) answers
with its default tolerance (it stops once steady, before 300 periods):
{"bench": "scipy_time_domain_steady", "median_ns": X, "n": N, "y1": ..., "rel_diff": ...}
"""
import json
import math
import subprocess
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

SYSTEM = dict(r=0.1, omega_a=1.0, xi1=0.01, xi2=0.01, mu=0.2, fe=1.0)  # bench.c fig2
OMEGA = 0.9
PERIODS = 300
REPS = 3
METHOD = "DOP853"  # scipy's best explicit method at tight tolerances


def simulate(s, omega, periods, rtol, atol):
    """Amplitude of y1 over the last of `periods` periods, and the events."""
    r, wa, x1, x2, mu, fe = (s[k] for k in ("r", "omega_a", "xi1", "xi2", "mu", "fe"))
    t_end = periods * 2 * math.pi / omega
    t_last = t_end - 2 * math.pi / omega

    def slip(t, y, sgn):
        y1, v1, y2, v2 = y
        z, dz = y1 - y2, v1 - v2
        a2 = 2 * x2 * wa * dz + wa * wa * z + mu / r * sgn
        a1 = fe * math.cos(omega * t) - 2 * x1 * v1 - y1 - r * a2
        return [v1, a1, v2, a2]

    def stick_force(t, y):
        """Friction force the stuck contact must transmit, r(y1'' − ωa² z)."""
        y1, v1, y2, _ = y
        a = (fe * math.cos(omega * t) - 2 * x1 * v1 - y1) / (1 + r)
        return r * (a - wa * wa * (y1 - y2))

    def stick(t, y):
        y1, v1, y2, _ = y
        a = (fe * math.cos(omega * t) - 2 * x1 * v1 - y1) / (1 + r)
        return [v1, a, v1, a]

    def rel_velocity(t, y, *args):
        return y[1] - y[3]

    def over_plus(t, y):
        return stick_force(t, y) - mu

    def over_minus(t, y):
        return stick_force(t, y) + mu

    def v1_zero(t, y, *args):
        return y[1]

    rel_velocity.terminal = True
    over_plus.terminal = over_minus.terminal = True
    over_plus.direction, over_minus.direction = 1, -1

    t, y = 0.0, np.zeros(4)
    mode = 0  # 0 stuck, +-1 slipping in that direction
    extremes = []
    events = 0
    if abs(stick_force(t, y)) > mu:
        mode = 1 if stick_force(t, y) > 0 else -1
    while t < t_end:
        if mode:
            rel_velocity.direction = -mode
            evs = [rel_velocity, v1_zero]
            sol = solve_ivp(slip, (t, t_end), y, method=METHOD, args=(mode,), events=evs,
                            rtol=rtol, atol=atol)
        else:
            sol = solve_ivp(stick, (t, t_end), y, method=METHOD,
                            events=[over_plus, over_minus, v1_zero], rtol=rtol, atol=atol)
        ext_t, ext_y = sol.t_events[-1], sol.y_events[-1]
        extremes += [yy[0] for tt, yy in zip(ext_t, ext_y) if tt >= t_last]
        t, y = sol.t[-1], sol.y[:, -1].copy()
        if sol.status != 1:  # reached t_end
            break
        events += 1
        if mode:  # z' reached zero: stick if the contact can hold, else reverse
            y[3] = y[1]
            f = stick_force(t, y)
            mode = 0 if abs(f) <= mu else (1 if f > 0 else -1)
        else:     # the stuck contact force reached ±μ: slip in its direction
            mode = 1 if stick_force(t, y) > 0 else -1
    return 0.5 * (max(extremes) - min(extremes)), events


def ftmd_amplitude(cli):
    req = {"system": SYSTEM, "omega": OMEGA, "periods": PERIODS, "record_periods": 1,
           "samples_per_period": 4}
    out = subprocess.run([cli, "simulate"], input=json.dumps(req).encode(),
                         capture_output=True, check=True)
    return json.loads(out.stdout)["steady"]


def main():
    cli, y1_bench = sys.argv[1], float(sys.argv[2])
    rtol = float(sys.argv[3]) if len(sys.argv) > 3 else 1e-10
    atol = float(sys.argv[4]) if len(sys.argv) > 4 else 1e-12
    ref = ftmd_amplitude(cli)
    t = []
    for _ in range(REPS):
        t0 = time.perf_counter_ns()
        amp, events = simulate(SYSTEM, OMEGA, PERIODS, rtol, atol)
        t.append(time.perf_counter_ns() - t0)
    import scipy
    print(json.dumps({"bench": "scipy_time_domain_steady", "median_ns": float(np.median(t)),
                      "n": REPS, "rtol": rtol, "atol": atol, "y1": amp, "y1_ftmd_bench": y1_bench,
                      "rel_diff": float(f"{abs(amp - y1_bench) / y1_bench:.3g}"),
                      "y1_ftmd_simulate": ref["y1"], "ftmd_simulate_periods": ref["periods"],
                      "events": events, "scipy": scipy.__version__}))


if __name__ == "__main__":
    main()
