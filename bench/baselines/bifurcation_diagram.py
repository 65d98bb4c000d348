#!/usr/bin/env python3
"""numpy baseline of a bifurcation diagram of the transformed map (paper eq:transformedSystem).

`values` alpha values linear in [from, to], one attempt each from x0 ~ U[x0_lo, x0_hi):
`transient` discarded steps of x_{n+1} = x_n (2 - alpha x_n - alpha), then `keep` kept
states. Vectorised over all alpha values (one array of `values` lanes per step).

Prints one JSON object: {"seconds": ..., "mean_x": {bin: mean kept x}, "diverged": count} where
the statistics are means of the kept states over 10 equal alpha bins (for comparison with
shoal, whose random initial conditions differ but whose attractors are the same).
Usage: bifurcation_diagram.py [--values 2000] [--transient 1000] [--keep 1000]
"""
import argparse
import json
import time

import numpy as np


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--values", type=int, default=2000)
    p.add_argument("--from", dest="lo", type=float, default=2.8)
    p.add_argument("--to", dest="hi", type=float, default=3.6)
    p.add_argument("--transient", type=int, default=1000)
    p.add_argument("--keep", type=int, default=1000)
    p.add_argument("--x0-lo", type=float, default=0.0)
    p.add_argument("--x0-hi", type=float, default=0.1)
    p.add_argument("--bins", type=int, default=10)
    p.add_argument("--seed", type=int, default=1)
    a = p.parse_args()
    if a.values < 1 or a.transient < 0 or a.keep < 1 or a.bins < 1 or a.values % a.bins:
        p.error("need values >= 1 (a multiple of bins), transient >= 0, keep >= 1")

    rng = np.random.default_rng(a.seed)
    alpha = np.linspace(a.lo, a.hi, a.values)
    x = rng.uniform(a.x0_lo, a.x0_hi, a.values)
    kept = np.empty((a.keep, a.values))

    t0, c0 = time.perf_counter(), time.process_time()
    with np.errstate(over="ignore", invalid="ignore"):
        for _ in range(a.transient):
            x = x * (2.0 - alpha * x - alpha)
        for n in range(a.keep):
            x = x * (2.0 - alpha * x - alpha)
            kept[n] = x
    seconds = time.perf_counter() - t0
    cpu_seconds = time.process_time() - c0

    finite = np.all(np.isfinite(kept) & (np.abs(kept) < 1e3), axis=0)
    per_bin = a.values // a.bins
    means = {}
    for b in range(a.bins):
        sl = slice(b * per_bin, (b + 1) * per_bin)
        sel = kept[:, sl][:, finite[sl]]
        means[b] = float(sel.mean()) if sel.size else None
    print(json.dumps({"seconds": seconds, "cpu_seconds": cpu_seconds, "values": a.values, "steps": a.transient + a.keep,
                      "mean_x": means, "diverged": int(np.sum(~finite))}))


if __name__ == "__main__":
    main()
