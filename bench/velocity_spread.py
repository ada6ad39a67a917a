#!/usr/bin/python3
"""Why the neighbour list's rebuild test measures displacements from the centre of their
bounding box (docs/benchmarks.md, "The rebuild test's frame"): per snapshot of a run file, the
particles' largest distance from their mean velocity and from the centre of the velocities'
bounding box (m/s), and the range of each velocity component. Over a list's life displacements
are velocities times time, so the ratio of the two distances is how much longer a list lasts.

usage: /usr/bin/python3 bench/velocity_spread.py RUN.h5"""

import sys

import h5py
import numpy as np


def main() -> None:
    with h5py.File(sys.argv[1]) as f:
        snaps = f["snapshots"]
        print("snapshot | mean v (m/s) | max |v - mean| | max |v - centre| | ranges x, y, z (m/s)")
        for k in sorted(snaps, key=int):
            v = snaps[k]["velocity"][:]
            mean, centre = v.mean(0), 0.5 * (v.max(0) + v.min(0))
            far_mean = np.sqrt(((v - mean) ** 2).sum(1)).max()
            far_centre = np.sqrt(((v - centre) ** 2).sum(1)).max()
            ranges = v.max(0) - v.min(0)
            print(f"{k} | {np.array2string(mean, precision=2)} | {far_mean:.2f} | {far_centre:.2f} | "
                  + ", ".join(f"{x:.2f}" for x in ranges))


if __name__ == "__main__":
    main()
