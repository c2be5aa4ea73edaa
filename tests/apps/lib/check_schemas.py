#!/usr/bin/env python3
"""track.geojson against tests/apps/lib/track_geojson.schema.json with python3-jsonschema (Debian's package), for
tests/apps/track_formats.cmake; and the same schema's verdict on spoiled copies, so that a schema that admits
anything fails the test.

  check_schemas.py SCHEMA GEOJSON
      exits 0 and prints "valid" when the file is valid and every spoiled copy is refused; else prints why, exits 1.
"""
import copy
import json
import sys

try:
    import jsonschema
except ImportError:
    print("python3-jsonschema is not installed (scripts/install-deps.sh installs it)")
    sys.exit(1)


def errors(schema, doc):
    return [e.message for e in jsonschema.Draft7Validator(schema).iter_errors(doc)]


def main(schema_path, geojson_path):
    with open(schema_path) as f:
        schema = json.load(f)
    jsonschema.Draft7Validator.check_schema(schema)
    with open(geojson_path) as f:
        doc = json.load(f)
    found = errors(schema, doc)
    if found:
        print("track.geojson is not valid: " + "; ".join(found[:5]))
        return 1
    spoilers = {
        "a longitude of 200 degrees": lambda d: d["features"][0]["geometry"]["coordinates"][0].__setitem__(0, 200.0),
        "a 'crs' member (not in RFC 7946)": lambda d: d.update({"crs": {"type": "name"}}),
        "a LineString of one position": lambda d: d["features"][0]["geometry"].update(
            {"coordinates": d["features"][0]["geometry"]["coordinates"][:1]}),
        "a fix with another status": lambda d: d["features"][-1]["properties"].update({"status": "maybe"}),
        "a time with an offset": lambda d: d["features"][0]["properties"]["times"].__setitem__(0, "2023-11-14T23:13:20+01:00"),
        "an ellipse azimuth of 180 degrees (axes are in [0, 180))":
            lambda d: d["features"][0]["properties"]["ellipse_azimuth_deg"].__setitem__(0, 180.0),
        "a track without its ellipse": lambda d: d["features"][0]["properties"].pop("sigma_minor_m"),
    }
    for what, spoil in spoilers.items():
        bad = copy.deepcopy(doc)
        spoil(bad)
        if not errors(schema, bad):
            print("the schema admits " + what)
            return 1
    print("valid")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))
