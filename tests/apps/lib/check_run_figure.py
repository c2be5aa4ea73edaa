#!/usr/bin/env python3
"""Checks the map `reckon run` draws (eval/run_figure.h) against the run's own track.csv.

Usage: check_run_figure.py OUT_DIR EXPECT_DR (1 or 0)

- figure/track.png is a PNG and figure/track.gp draws it;
- the 2-sigma series (absent for a method without one) holds every track point with a finite sigma, at its
  position and with radius 2 sigma (track.csv rounds to the millimetre, so to 2 mm);
- the line of the track holds every track point, the fixes' series is there, and a DR series is there exactly when
  expected.
"""
import csv
import math
import os
import sys

TOLERANCE_M = 2e-3  # track.csv and the figure's data both round to 1 mm.


def series(figure_dir):
    """The data files by their header's label: {label: rows of floats}."""
    out = {}
    for name in sorted(os.listdir(figure_dir)):
        if not name.endswith(".dat"):
            continue
        with open(os.path.join(figure_dir, name)) as f:
            header = f.readline().lstrip("# ").split(":")[0]
            out[header] = [[float(x) for x in line.split()] for line in f if line.strip()]
    return out


def main():
    out_dir, expect_dr = sys.argv[1], sys.argv[2] == "1"
    figure_dir = os.path.join(out_dir, "figure")
    with open(os.path.join(figure_dir, "track.png"), "rb") as f:
        if f.read(8) != b"\x89PNG\r\n\x1a\n":
            sys.exit("figure/track.png is not a PNG")
    with open(os.path.join(figure_dir, "track.gp")) as f:
        if "track.png" not in f.read():
            sys.exit("figure/track.gp does not draw track.png")
    with open(os.path.join(out_dir, "track.csv")) as f:
        track = [(float(r["east_m"]), float(r["north_m"]), float(r["sigma_m"]) if r["sigma_m"] else math.nan)
                 for r in csv.DictReader(f)]
    found = series(figure_dir)
    with_sigma = [t for t in track if math.isfinite(t[2])]
    bands = [k for k in found if k.endswith("2-sigma region")]
    lines = [k for k in found if k.endswith(" fixes)")]
    if len(bands) != (1 if with_sigma else 0) or len(lines) != 1 or "Fixes used" not in found:
        sys.exit(f"expected a 2-sigma region ({len(with_sigma)} points with a sigma), one track line and the fixes; "
                 f"found {sorted(found)}")
    if ("DR" in found) != expect_dr:
        sys.exit(f"DR series present: {'DR' in found}, expected {expect_dr}")
    band = found[bands[0]] if bands else []
    if len(band) != len(with_sigma):
        sys.exit(f"2-sigma region has {len(band)} points, the track {len(with_sigma)} with a sigma")
    for (e, n, s), row in zip(with_sigma, band):
        if abs(row[0] - e) > TOLERANCE_M or abs(row[1] - n) > TOLERANCE_M or abs(row[2] - 2 * s) > TOLERANCE_M:
            sys.exit(f"2-sigma region point {row} is not track point ({e}, {n}) with radius 2 x {s}")
    line = found[lines[0]]
    if len(line) != len(track) or any(abs(r[0] - t[0]) > TOLERANCE_M or abs(r[1] - t[1]) > TOLERANCE_M
                                      for t, r in zip(track, line)):
        sys.exit("the track's line in the figure is not track.csv")
    print(f"figure: {len(band)} points in the 2-sigma region, {len(found['Fixes used'])} fixes, DR {'DR' in found}")


if __name__ == "__main__":
    main()
