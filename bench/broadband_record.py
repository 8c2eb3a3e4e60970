#!/usr/bin/python3
"""A broadband, non-periodic identification record of N rows, as a rig would log it.

t_s on a 1 kHz grid, command_v a random binary signal held for 1 to 20 samples (seed 23497),
position_m its response through a discrete second-order lag (0.995 and 0.98 poles, unit gain),
plus 0.5 % noise. Used by bench/identify_scaling.sh.

    broadband_record.py ROWS OUT.csv
"""
import sys

import numpy as np


def main():
    rows, path = int(float(sys.argv[1])), sys.argv[2]
    rng = np.random.default_rng(23497)
    holds = rng.integers(1, 21, size=rows // 5 + 2)
    levels = rng.choice([-1.0, 1.0], size=holds.size)
    u = np.repeat(levels, holds)[:rows]
    from scipy.signal import lfilter
    a1, a2 = 0.995, 0.98
    y = lfilter([(1 - a1) * (1 - a2)], np.convolve([1, -a1], [1, -a2]), u)
    y += 0.005 * rng.standard_normal(rows)
    t = np.arange(rows) * 1e-3
    with open(path, "w") as f:
        f.write("t_s,command_v,position_m\n")
        block = 1_000_000
        for i in range(0, rows, block):
            s = slice(i, i + block)
            np.savetxt(f, np.column_stack([t[s], u[s], y[s]]), fmt=["%.15g", "%.17g", "%.17g"],
                       delimiter=",")


if __name__ == "__main__":
    main()
