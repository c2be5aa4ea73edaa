#!/usr/bin/env python3
"""Reads a run's track in every exchange format with Python's own parsers (json, xml.etree, csv), independently of
reckon, and checks each against track.csv: the same vertices to 1e-7 degrees, in order, with the label (animal,
deployment, method) present. The 1-σ ellipse (sigma_major_m, sigma_minor_m, ellipse_azimuth_deg) must be the same
in track.csv, the GeoJSON and the Movebank CSV, hold major² + minor² = sigma_m² to the rounding of the files, and be
present at every vertex for the smoother and nowhere for the other methods (empty, null). Usage:
check_track_formats.py OUT_DIR INDIVIDUAL DEPLOYMENT METHOD. Exits 1 with a message on the first difference."""
import csv
import json
import sys
import xml.etree.ElementTree as ET

TOLERANCE_DEG = 1e-7
# The files print metres and degrees to 1e-3: a value rounded twice differs by at most that.
ROUNDING = 1e-3
ELLIPSE = ("sigma_major_m", "sigma_minor_m", "ellipse_azimuth_deg")
MOVEBANK_ELLIPSE = ("reckon:sigma-major-m", "reckon:sigma-minor-m", "reckon:ellipse-azimuth-deg")


def fail(message):
    print("check_track_formats: " + message)
    sys.exit(1)


def close(a, b, what):
    if len(a) != len(b):
        fail(f"{what}: {len(a)} vertices, track.csv has {len(b)}")
    for i, ((lon_a, lat_a), (lon_b, lat_b)) in enumerate(zip(a, b)):
        if abs(lon_a - lon_b) > TOLERANCE_DEG or abs(lat_a - lat_b) > TOLERANCE_DEG:
            fail(f"{what}: vertex {i} is ({lon_a}, {lat_a}), track.csv has ({lon_b}, {lat_b})")


def number(text):
    return None if text in ("", None) else float(text)


def check_ellipses(rows, geojson_props, movebank_rows, method):
    """The ellipse columns against each other and against sigma_m."""
    for i, r in enumerate(rows):
        csv_values = [number(r[k]) for k in ELLIPSE]
        json_values = [geojson_props[k][i] for k in ELLIPSE]
        mb_values = [number(movebank_rows[i][k]) for k in MOVEBANK_ELLIPSE]
        if method != "smoother":
            if any(v is not None for v in csv_values + json_values + mb_values):
                fail(f"vertex {i}: {method} has no ellipse, but the files give {csv_values} {json_values} {mb_values}")
            continue
        if any(v is None for v in csv_values + json_values + mb_values):
            fail(f"vertex {i}: the smoother's ellipse is missing: {csv_values} {json_values} {mb_values}")
        for a, b, c in zip(csv_values, json_values, mb_values):
            if abs(a - b) > ROUNDING or abs(a - c) > ROUNDING:
                fail(f"vertex {i}: ellipse {csv_values} in track.csv, {json_values} in GeoJSON, {mb_values} in Movebank")
        major, minor, azimuth = csv_values
        sigma = float(r["sigma_m"])
        if not (0 <= minor <= major + ROUNDING and 0 <= azimuth < 180):
            fail(f"vertex {i}: ellipse {csv_values} is not major >= minor >= 0 with azimuth in [0, 180)")
        if abs(major * major + minor * minor - sigma * sigma) > 2 * ROUNDING * (major + minor + sigma) + 1e-6:
            fail(f"vertex {i}: major^2 + minor^2 = {major * major + minor * minor}, sigma_m^2 = {sigma * sigma}")


def main():
    out, individual, deployment, method = sys.argv[1:5]
    with open(f"{out}/track.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    reference = [(float(r["lon_deg"]), float(r["lat_deg"])) for r in rows]
    if len(reference) < 10:
        fail(f"track.csv has only {len(reference)} points")

    with open(f"{out}/track.geojson") as f:
        gj = json.load(f)
    if gj.get("type") != "FeatureCollection":
        fail("track.geojson is not a FeatureCollection")
    line = gj["features"][0]
    if line["geometry"]["type"] != "LineString":
        fail("track.geojson: the first feature is not the LineString")
    props = line["properties"]
    for key, want in (("individual", individual), ("deployment", deployment), ("method", method)):
        if props.get(key) != want:
            fail(f"track.geojson: {key} is {props.get(key)!r}, expected {want!r}")
    close([tuple(c) for c in line["geometry"]["coordinates"]], reference, "track.geojson")
    if len(props["times"]) != len(reference) or props["times"][0] != rows[0]["time"]:
        fail("track.geojson: times do not match track.csv")
    fixes = [f for f in gj["features"][1:] if f["properties"].get("kind") == "fix"]
    if not fixes:
        fail("track.geojson holds no fix")

    ns = {"g": "http://www.topografix.com/GPX/1/1"}
    gpx = ET.parse(f"{out}/track.gpx").getroot()
    points = [(float(p.get("lon")), float(p.get("lat"))) for p in gpx.findall(".//g:trkpt", ns)]
    close(points, reference, "track.gpx")
    name = gpx.find("g:trk/g:name", ns).text
    if individual not in name or method not in name:
        fail(f"track.gpx: track name {name!r} does not name {individual} and {method}")
    if len(gpx.findall("g:wpt", ns)) != len(fixes):
        fail("track.gpx: waypoints and GeoJSON fixes differ in number")

    ns = {"k": "http://www.opengis.net/kml/2.2"}
    kml = ET.parse(f"{out}/track.kml").getroot()
    text = kml.find(".//k:LineString/k:coordinates", ns).text.split()
    close([tuple(float(v) for v in t.split(",")[:2]) for t in text], reference, "track.kml")
    data = {d.get("name"): d.find("k:value", ns).text for d in kml.findall(".//k:ExtendedData/k:Data", ns)}
    if data.get("individual") != individual or data.get("method") != method:
        fail(f"track.kml: ExtendedData {data}")

    with open(f"{out}/track_movebank.csv", newline="") as f:
        mb = list(csv.DictReader(f))
    close([(float(r["location-long"]), float(r["location-lat"])) for r in mb], reference, "track_movebank.csv")
    if any(r["individual-local-identifier"] != individual for r in mb):
        fail("track_movebank.csv: a row names another animal")
    if mb[0]["timestamp"] != rows[0]["time"].replace("T", " ").rstrip("Z"):
        fail(f"track_movebank.csv: timestamp {mb[0]['timestamp']!r} against track.csv's {rows[0]['time']!r}")
    check_ellipses(rows, props, mb, method)
    print(f"check_track_formats: {len(reference)} vertices and {len(fixes)} fixes agree in all formats")


main()
