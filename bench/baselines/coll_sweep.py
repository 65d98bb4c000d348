#!/usr/bin/env python3
"""numpy baseline of the fig:Coll1 sweep (paper Sec. II-B, eq:coupl121 + eq:couplingTermRandom).

For every m in [m_from, m_to] and every attempt a: g^j = e - U[0, spread) (j = 1..m),
x_0^i ~ U[x0_lo, x0_hi), then `steps` synchronous steps of
    x^i_{n+1} = x^i_n (2 - alpha x^i_n - alpha) + sum_j g^j x^j_n      (sum includes j = i)
and the period-2 ratio R = high/low of device 0 from its last two states (the definition of
oscillators/ratio.h: x_{n-1}/x_n at the step where x_n is the low value), for attempts whose
last 4 states are period 2 (same test and tolerance as the shoal benchmark).

Vectorised over ALL (m, attempt) items at once: one (items, m_to) array, devices beyond an
item's m get gain 0 (they never influence the others) and are ignored.

Prints one JSON object: {"seconds": wall time of the iteration, "mean_ratio": {m: mean R}, ...}.
Usage: coll_sweep.py [--steps 10000] [--attempts 100] [--seed 1]
"""
import argparse
import json
import time

import numpy as np


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--m-from", type=int, default=2)
    p.add_argument("--m-to", type=int, default=30)
    p.add_argument("--attempts", type=int, default=100)
    p.add_argument("--steps", type=int, default=10000)
    p.add_argument("--alpha", type=float, default=3.1)
    p.add_argument("--e", type=float, default=-0.01)
    p.add_argument("--spread", type=float, default=3e-3)
    p.add_argument("--x0-lo", type=float, default=0.0)
    p.add_argument("--x0-hi", type=float, default=0.1)
    p.add_argument("--seed", type=int, default=1)
    a = p.parse_args()
    if a.m_from < 1 or a.m_to < a.m_from or a.attempts < 1 or a.steps < 2:
        p.error("need 1 <= m-from <= m-to, attempts >= 1, steps >= 2")

    rng = np.random.default_rng(a.seed)
    ms = np.arange(a.m_from, a.m_to + 1)
    m_of_item = np.repeat(ms, a.attempts)                       # (items,)
    width = a.m_to
    active = np.arange(width)[None, :] < m_of_item[:, None]      # (items, width)
    g = np.where(active, a.e - rng.uniform(0.0, a.spread, active.shape), 0.0)
    x = np.where(active, rng.uniform(a.x0_lo, a.x0_hi, active.shape), 0.0)
    alpha = a.alpha

    t0, c0 = time.perf_counter(), time.process_time()
    last = []  # device 0 over the last 4 steps
    with np.errstate(over="ignore", invalid="ignore"):
        for n in range(a.steps):
            s = np.einsum("ij,ij->i", g, x)[:, None]
            x = x * (2.0 - alpha * x - alpha) + s
            if n >= a.steps - 4:
                last.append(x[:, 0].copy())
    seconds = time.perf_counter() - t0
    cpu_seconds = time.process_time() - c0

    w = np.array(last)  # (4, items)
    finite = np.all(np.isfinite(w) & (np.abs(w) < 1e3), axis=0)
    # Period 2 as in oscillators/period.h: not period 1, and |x_{n+2} - x_n| <= 1e-6 + 1e-9 max|x|.
    tol = 1e-6 + 1e-9 * np.max(np.abs(w), axis=0)
    with np.errstate(invalid="ignore"):
        p1 = np.max(np.abs(w[1:] - w[:-1]), axis=0) <= tol
        p2 = np.max(np.abs(w[2:] - w[:-2]), axis=0) <= tol
    hi, lo = np.maximum(w[3], w[2]), np.minimum(w[3], w[2])
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(finite & p2 & ~p1 & (lo != 0), hi / lo, np.nan)
    out = {"seconds": seconds, "cpu_seconds": cpu_seconds, "items": int(len(m_of_item)), "steps": a.steps,
           "mean_ratio": {}, "diverged": {}}
    for m in ms:
        sel = m_of_item == m
        r = ratio[sel]
        out["mean_ratio"][int(m)] = float(np.nanmean(r)) if np.any(np.isfinite(r)) else None
        out["diverged"][int(m)] = int(np.sum(~finite[sel]))
    print(json.dumps(out))


if __name__ == "__main__":
    main()
