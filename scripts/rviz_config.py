#!/usr/bin/python3
"""Write a copy of an RViz config whose top-down view frames a world's extent.

rviz_config.py WORLD_YAML IN.rviz OUT.rviz [--width 1024 --height 768 --margin-m 0.5] [--hide-panels]

The extent is the world's `boundary`, or for an image world the image's extent (origin +
pixels x resolution, read from the PGM header). The view centre goes to the extent's centre and
the scale (pixels per metre) is the largest that fits the extent plus the margin in a
width x height render window; the 1 m grid is moved to cover the extent. Exit 1 with the reason
when the world file cannot be read."""
import argparse
import math
import os
import sys

import yaml


def pgm_size(path):
    """(width, height) from a binary or ASCII PGM header."""
    with open(path, "rb") as f:
        data = f.read(4096)
    tokens = []
    for line in data.split(b"\n"):
        line = line.split(b"#")[0]
        tokens.extend(line.split())
        if len(tokens) >= 3:
            break
    if len(tokens) < 3 or tokens[0] not in (b"P2", b"P5"):
        raise ValueError("%s is not a PGM image" % path)
    return int(tokens[1]), int(tokens[2])


def world_extent(world_file):
    with open(world_file) as f:
        world = yaml.safe_load(f)
    if "boundary" in world:
        b = world["boundary"]
        return float(b["min"][0]), float(b["min"][1]), float(b["max"][0]), float(b["max"][1])
    if "image" in world:
        img = world["image"]
        path = os.path.join(os.path.dirname(os.path.abspath(world_file)), img["file"])
        w, h = pgm_size(path)
        res = float(img["resolution"])
        ox, oy = float(img["origin"][0]), float(img["origin"][1])
        return ox, oy, ox + w * res, oy + h * res
    raise ValueError("%s has neither 'boundary' nor 'image'" % world_file)


def fit(config, extent, width, height, margin_m, hide_panels):
    x0, y0, x1, y1 = extent
    cx, cy = 0.5 * (x0 + x1), 0.5 * (y0 + y1)
    scale = min(width / (x1 - x0 + 2 * margin_m), height / (y1 - y0 + 2 * margin_m))
    manager = config["Visualization Manager"]
    view = manager["Views"]["Current"]
    view["X"], view["Y"], view["Scale"] = round(cx, 3), round(cy, 3), round(scale, 3)
    cells = int(math.ceil(max(x1 - x0, y1 - y0))) + 2
    for display in manager["Displays"]:
        if display.get("Class") == "rviz/Grid":
            display["Offset"] = {"X": round(cx, 3), "Y": round(cy, 3), "Z": -0.01}
            display["Plane Cell Count"] = cells
    geometry = config.setdefault("Window Geometry", {})
    geometry["Width"], geometry["Height"] = width, height
    if hide_panels:
        geometry["Hide Left Dock"] = geometry["Hide Right Dock"] = True
    return config


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("world")
    ap.add_argument("rviz_in")
    ap.add_argument("rviz_out")
    ap.add_argument("--width", type=int, default=1024)
    ap.add_argument("--height", type=int, default=768)
    ap.add_argument("--margin-m", type=float, default=0.5)
    ap.add_argument("--hide-panels", action="store_true", help="hide the docks (for captures)")
    args = ap.parse_args()
    try:
        extent = world_extent(args.world)
        with open(args.rviz_in) as f:
            config = yaml.safe_load(f)
        fit(config, extent, args.width, args.height, args.margin_m, args.hide_panels)
    except (OSError, ValueError, KeyError, TypeError, yaml.YAMLError) as e:
        print("rviz_config.py: %s" % e, file=sys.stderr)
        return 1
    with open(args.rviz_out, "w") as f:
        yaml.safe_dump(config, f, default_flow_style=False, sort_keys=False)
    return 0


if __name__ == "__main__":
    sys.exit(main())
