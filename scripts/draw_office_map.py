#!/usr/bin/env python3
"""Draws config/worlds/office.pgm: a 24 x 16 m office floor at 0.05 m/pixel in map_saver form.

Black (0) walls and furniture, white (254) free floor, grey (205) unknown space in a 1 m margin
around the building, image row 0 at the top (max y). The world origin of the lower-left pixel
is (-1, -1), so the building spans [0, 24] x [0, 16] in the map frame (see office.yaml).

    python3 scripts/draw_office_map.py [OUT.pgm]
"""
import os
import sys

RES = 0.05
MARGIN = 1.0
BUILDING_W, BUILDING_H = 24.0, 16.0
ORIGIN = (-MARGIN, -MARGIN)
WIDTH = int(round((BUILDING_W + 2 * MARGIN) / RES))
HEIGHT = int(round((BUILDING_H + 2 * MARGIN) / RES))

WALL, FREE, UNKNOWN = 0, 254, 205
OUTER_WALL = 0.2
INNER_WALL = 0.15
DOOR = 1.4

pixels = bytearray([UNKNOWN]) * (WIDTH * HEIGHT)


def fill(x0, y0, x1, y1, value):
    """Sets every pixel whose centre lies in [x0, x1] x [y0, y1] (map metres)."""
    for row in range(HEIGHT):
        y = ORIGIN[1] + (HEIGHT - row - 0.5) * RES
        if y < y0 or y > y1:
            continue
        base = row * WIDTH
        for col in range(WIDTH):
            x = ORIGIN[0] + (col + 0.5) * RES
            if x0 <= x <= x1:
                pixels[base + col] = value


def hwall(y, x0, x1, doors=(), t=INNER_WALL):
    """Horizontal wall centred on y from x0 to x1 with door openings centred at `doors`."""
    edges = [x0]
    for c in sorted(doors):
        edges += [c - DOOR / 2, c + DOOR / 2]
    edges.append(x1)
    for a, b in zip(edges[::2], edges[1::2]):
        fill(a, y - t / 2, b, y + t / 2, WALL)


def vwall(x, y0, y1, doors=(), t=INNER_WALL):
    edges = [y0]
    for c in sorted(doors):
        edges += [c - DOOR / 2, c + DOOR / 2]
    edges.append(y1)
    for a, b in zip(edges[::2], edges[1::2]):
        fill(x - t / 2, a, x + t / 2, b, WALL)


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(
        os.path.dirname(os.path.abspath(__file__)), "..", "config", "worlds", "office.pgm")
    fill(0.0, 0.0, BUILDING_W, BUILDING_H, FREE)
    # Outer walls.
    fill(0.0, 0.0, BUILDING_W, OUTER_WALL, WALL)
    fill(0.0, BUILDING_H - OUTER_WALL, BUILDING_W, BUILDING_H, WALL)
    fill(0.0, 0.0, OUTER_WALL, BUILDING_H, WALL)
    fill(BUILDING_W - OUTER_WALL, 0.0, BUILDING_W, BUILDING_H, WALL)
    # A corridor y in [6.5, 9.0]; four offices below it, three rooms above.
    hwall(6.5, 0.0, BUILDING_W, doors=(3.0, 9.0, 15.0, 21.0))
    hwall(9.0, 0.0, BUILDING_W, doors=(4.0, 12.0, 20.5))
    for x in (6.0, 12.0, 18.0):
        vwall(x, 0.0, 6.5, doors=(3.5,) if x == 12.0 else ())
    vwall(8.0, 9.0, BUILDING_H, doors=(12.5,))
    vwall(16.0, 9.0, BUILDING_H)
    # Desks (1.6 x 0.8 m) along the outer walls of the offices.
    for x0 in (1.0, 7.0, 13.0, 19.0):
        fill(x0, 0.8, x0 + 1.6, 1.6, WALL)
        fill(x0 + 2.4, 3.5, x0 + 3.2, 5.1, WALL)
    for x0 in (1.2, 4.8):
        fill(x0, 14.4, x0 + 1.6, 15.2, WALL)
    fill(10.0, 14.4, 11.6, 15.2, WALL)
    fill(13.0, 11.2, 13.8, 12.8, WALL)
    # Meeting room table and a cabinet.
    fill(18.5, 11.8, 21.5, 13.0, WALL)
    fill(22.9, 15.0, 23.8, 15.8, WALL)
    # A plant pot in the top-left office.
    fill(6.8, 9.6, 7.3, 10.1, WALL)
    with open(out, "wb") as f:
        f.write(b"P5\n# entropy_explorer office floor, 0.05 m/pixel, origin (-1, -1)\n")
        f.write(b"%d %d\n255\n" % (WIDTH, HEIGHT))
        f.write(bytes(pixels))


if __name__ == "__main__":
    main()
