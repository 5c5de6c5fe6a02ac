#!/usr/bin/env python3
"""Writes the garment-piece fixtures: fixtures/pieces/yoke.dxf,
fixtures/pieces/pocket.svg and fixtures/pieces/skirt.dxf, pieces whose
areas and tile counts the tests work out by hand.

yoke.dxf (drawn in cm, $INSUNITS = 5), the block YOKE inserted at
(2, 1) cm, its entities on layer 0 so they take the insert's layer CUT:
  - the outline, a closed LWPOLYLINE: a 10 x 11 cm rectangle with a
    neckline, a half circle of radius 4.5 cm about (5, 11), cut into its
    top edge (a bulge of -1, clockwise, from (9.5, 11) to (0.5, 11)):
    110 - pi 4.5^2 / 2 = 78.19 cm2;
  - a button hole, a CIRCLE of radius 0.3 cm about (2.5, 2.5);
  - a dart, three LINEs (6, 1)-(8, 1), (7, 4)-(8, 1), (7, 4)-(6, 1), one
    reversed, that close a triangle of 3 cm2;
  - a grain line on layer GRAIN, an open LINE, which is no outline;
and, apart from the block, a 4 x 4 cm square on layer NOTES beside it.

pocket.svg (240 x 80 mm, viewBox 0 0 480 160: a user unit is 0.5 mm):
  - the group "pocket-piece", moved by translate(20, 20): a 100 x 60 mm
    rectangle with a 20 x 20 mm pocket opening (a rect) and a button hole
    (a circle of radius 3 mm, drawn by usvg as four cubic Beziers);
  - an open grain line in it;
  - the group "facing" beside it: a 60 x 40 mm rectangle with rounded
    corners.

skirt.dxf, a two-piece skirt the way garment CAD (Seamly2D's R12 "AAMA"
export) writes one: R12 (AC1009), no $INSUNITS (mm), each piece a BLOCK
placed by an INSERT, its cut line on layer 1, its sew line on layer 8,
notches on layer 4, the grain line on layer 7 and a "Piece Name:" text:
  - SKIRT-FRONT ("Piece Name: Front") at the origin: a 300 x 500 mm
    rectangle, the sew line 10 mm inside it, the grain line upright;
  - SKIRT-BACK ("Piece Name: Back") 13 m to the right (INSERT at
    x = 13000 mm): a 320 x 520 mm rectangle with a dart, a closed
    triangle of 20 mm base and 100 mm height (1000 mm2) inside it on
    layer 1: 166400 - 1000 = 165400 mm2.

mini-skirt.dxf, the same skirt at 0.3 of its size, small enough that
both pieces fit a 235 x 235 mm bed side by side: the front 90 x 150 mm,
the back 96 x 156 mm with a dart of 6 mm base and 30 mm height (90 mm2),
the sew lines 3 mm inside the cut lines; the INSERTs as above.

  scripts/garment-pieces.py [OUT_DIR]   (default fixtures/pieces)
"""

import os
import sys


def dxf(out):
    rows = []

    def g(code, value):
        rows.append(f"{code:>3}")
        rows.append(str(value))

    g(0, "SECTION"), g(2, "HEADER")
    g(9, "$ACADVER"), g(1, "AC1015")
    g(9, "$INSUNITS"), g(70, 5)
    g(0, "ENDSEC")

    g(0, "SECTION"), g(2, "BLOCKS")
    g(0, "BLOCK"), g(8, "0"), g(2, "YOKE"), g(70, 0)
    g(10, 0.0), g(20, 0.0), g(30, 0.0), g(3, "YOKE")
    # the outline, with the neckline from (9.5, 11) to (0.5, 11)
    g(0, "LWPOLYLINE"), g(8, "0"), g(90, 6), g(70, 1)
    for x, y, bulge in [(0, 0, 0), (10, 0, 0), (10, 11, 0), (9.5, 11, -1), (0.5, 11, 0), (0, 11, 0)]:
        g(10, float(x)), g(20, float(y))
        if bulge:
            g(42, float(bulge))
    g(0, "CIRCLE"), g(8, "0"), g(10, 2.5), g(20, 2.5), g(30, 0.0), g(40, 0.3)
    for (x1, y1), (x2, y2) in [((6, 1), (8, 1)), ((7, 4), (8, 1)), ((7, 4), (6, 1))]:
        g(0, "LINE"), g(8, "0")
        g(10, float(x1)), g(20, float(y1)), g(30, 0.0)
        g(11, float(x2)), g(21, float(y2)), g(31, 0.0)
    g(0, "LINE"), g(8, "GRAIN")
    g(10, 5.0), g(20, 0.5), g(30, 0.0), g(11, 5.0), g(21, 5.0), g(31, 0.0)
    g(0, "ENDBLK"), g(8, "0")
    g(0, "ENDSEC")

    g(0, "SECTION"), g(2, "ENTITIES")
    g(0, "INSERT"), g(8, "CUT"), g(2, "YOKE")
    g(10, 2.0), g(20, 1.0), g(30, 0.0)
    g(0, "LWPOLYLINE"), g(8, "NOTES"), g(90, 4), g(70, 1)
    for x, y in [(20, 0), (24, 0), (24, 4), (20, 4)]:
        g(10, float(x)), g(20, float(y))
    g(0, "ENDSEC")
    g(0, "EOF")
    with open(out, "w", newline="\r\n") as f:
        f.write("\n".join(rows) + "\n")


def skirt(out, k=1.0):
    rows = []

    def g(code, value):
        rows.append(f"{code:>3}")
        rows.append(str(value))

    def polyline(layer, pts, closed):
        g(0, "POLYLINE"), g(8, layer), g(66, 1), g(70, 1 if closed else 0)
        g(10, 0.0), g(20, 0.0), g(30, 0.0)
        for x, y in pts:
            g(0, "VERTEX"), g(8, layer), g(10, float(x * k)), g(20, float(y * k)), g(30, 0.0)
        g(0, "SEQEND"), g(8, layer)

    def line(layer, a, b):
        g(0, "LINE"), g(8, layer)
        g(10, float(a[0] * k)), g(20, float(a[1] * k)), g(30, 0.0)
        g(11, float(b[0] * k)), g(21, float(b[1] * k)), g(31, 0.0)

    def text(layer, at, value):
        g(0, "TEXT"), g(8, layer), g(10, float(at[0] * k)), g(20, float(at[1] * k)), g(30, 0.0)
        g(40, 5.0), g(1, value)

    def piece(name, label, w, h, dart):
        g(0, "BLOCK"), g(8, "0"), g(2, name), g(70, 0)
        g(10, 0.0), g(20, 0.0), g(30, 0.0), g(3, name)
        polyline("1", [(0, 0), (w, 0), (w, h), (0, h)], True)
        polyline("8", [(10, 10), (w - 10, 10), (w - 10, h - 10), (10, h - 10)], True)
        for x in (w / 3, 2 * w / 3):
            line("4", (x, 0), (x, 6))
        line("7", (w / 2, 50), (w / 2, h - 50))
        if dart:
            (x, y) = dart
            polyline("1", [(x - 10, y), (x + 10, y), (x, y - 100)], True)
        text("1", (20, h / 2), f"Piece Name: {label}")
        g(0, "ENDBLK"), g(8, "0")

    g(0, "SECTION"), g(2, "HEADER")
    g(9, "$ACADVER"), g(1, "AC1009")
    g(0, "ENDSEC")
    g(0, "SECTION"), g(2, "BLOCKS")
    piece("SKIRT-FRONT", "Front", 300, 500, None)
    piece("SKIRT-BACK", "Back", 320, 520, (160, 500))
    g(0, "ENDSEC")
    g(0, "SECTION"), g(2, "ENTITIES")
    for name, x in [("SKIRT-FRONT", 0.0), ("SKIRT-BACK", 13000.0)]:
        g(0, "INSERT"), g(8, "0"), g(2, name)
        g(10, x), g(20, 0.0), g(30, 0.0)
    g(0, "ENDSEC")
    g(0, "EOF")
    with open(out, "w", newline="\r\n") as f:
        f.write("\n".join(rows) + "\n")


SVG = """<?xml version="1.0" encoding="UTF-8"?>
<!-- a pocket piece and a facing, for tessera's tests (scripts/garment-pieces.py) -->
<svg xmlns="http://www.w3.org/2000/svg" width="240mm" height="80mm" viewBox="0 0 480 160">
  <g id="pocket-piece" transform="translate(20, 20)" fill="none" stroke="black">
    <path id="pocket-outline" d="M 0 0 L 200 0 L 200 120 L 0 120 Z"/>
    <rect id="pocket-opening" x="120" y="40" width="40" height="40"/>
    <circle id="button-hole" cx="50" cy="70" r="6"/>
    <path id="grain-line" d="M 100 10 V 110"/>
  </g>
  <g id="facing" fill="none" stroke="black">
    <rect x="280" y="20" width="120" height="80" rx="10"/>
  </g>
</svg>
"""


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(
        os.path.dirname(__file__), "..", "fixtures", "pieces")
    os.makedirs(out, exist_ok=True)
    dxf(os.path.join(out, "yoke.dxf"))
    skirt(os.path.join(out, "skirt.dxf"))
    skirt(os.path.join(out, "mini-skirt.dxf"), 0.3)
    with open(os.path.join(out, "pocket.svg"), "w") as f:
        f.write(SVG)


if __name__ == "__main__":
    main()
