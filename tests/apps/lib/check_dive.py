#!/usr/bin/env python3
"""The fur seal's DR with and without its depth gauge (tests/apps/dive_furseal.cmake), against sums computed here
from the epochs reckon wrote. Standard library only.

  check_dive.py EPOCHS_CSV TRACK_WITH_DEPTH TRACK_LEVEL M C
      EPOCHS_CSV: `reckon epochs` of the depth deployment (t_s, vedba_g, dt_s, depth_rate_mps). A DR track
      integrates every epoch after its first point (its start fix; part of the epoch that holds it), so its path
      length must be, to the track's millimetres, sum |v| dt taken level and sum |sign(v) sqrt(max(0, v^2 -
      rate^2))| dt with the depth over that time, v = M vedba + C.
      Prints "level L m, with depth D m" and exits 1 if a length is off or the depth does not shorten the path.
"""
import csv
import math
import sys


def path_length_m(track_csv):
    with open(track_csv) as f:
        rows = [(float(r["east_m"]), float(r["north_m"])) for r in csv.DictReader(f)]
    return sum(math.hypot(b[0] - a[0], b[1] - a[1]) for a, b in zip(rows, rows[1:]))


def start_s(track_csv):
    with open(track_csv) as f:
        return float(next(csv.DictReader(f))["t_s"])


def expected_m(epochs_csv, m, c, t0_s):
    level = with_depth = 0.0
    with open(epochs_csv) as f:
        for r in csv.DictReader(f):
            v = m * float(r["vedba_g"]) + c
            begin_s = float(r["t_s"])
            dt = max(0.0, begin_s + float(r["dt_s"]) - max(begin_s, t0_s))
            level += abs(v) * dt
            rate = r["depth_rate_mps"]
            horizontal = abs(v) if rate == "" else math.sqrt(max(0.0, v * v - float(rate) ** 2))
            with_depth += horizontal * dt
    return level, with_depth


def main(epochs_csv, track_depth, track_level, m, c):
    if start_s(track_depth) != start_s(track_level):
        print("the two DR tracks start at different times")
        return 1
    want_level, want_depth = expected_m(epochs_csv, float(m), float(c), start_s(track_level))
    got_level, got_depth = path_length_m(track_level), path_length_m(track_depth)
    print("level %.1f m, with depth %.1f m (expected %.1f and %.1f)" % (got_level, got_depth, want_level, want_depth))
    # What the files' rounding allows: VeDBA written to 1e-5 g (1.5e-5 m/s x 2 s x 4000 epochs = 0.06 m at most)
    # and coordinates to the millimetre (random rounding, a few centimetres over 4000 steps).
    tolerance_m = 0.5
    ok = abs(got_level - want_level) < tolerance_m and abs(got_depth - want_depth) < tolerance_m
    # The direction that could fail: the projection shortens the path by what the depth rates say, not by nothing.
    ok = ok and got_depth < got_level - 10.0 * tolerance_m
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:6]))
