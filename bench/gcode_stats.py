#!/usr/bin/env python3
"""How streamable a G-code file is, read independently of tessera.

    bench/gcode_stats.py NAME FILE.gcode...

Prints one Markdown row per file: bytes, lines, moves (G0-G3), the share of
extrusions shorter than 0.1 mm, moves that last under 2 ms at their own F,
the most moves asked for in any 1 s of print (each move timed as its length
over its F, no acceleration), z hops, travels and travel length, and the
G2/G3 arcs. A z hop is a rise of Z off the print that comes back down to the
same height before the next extrusion; a travel is a run of moves in XY that
push no filament, from one extrusion to the next (so not the printer's start
and end templates' moves to the print and away from it). The travel that runs through a pause for the user (M0, M1,
M25, M226, M600, M601 or PAUSE: the trip to the park position and back) is
also given on its own ("to the pause"), since only tessera pauses.
"""
import math
import re
import sys
from collections import deque

WORD = re.compile(r"([A-Za-z])\s*([-+]?(?:\d+\.?\d*|\.\d+))")


def stats(path):
    data = open(path, "rb").read()
    text = data.decode("utf-8", "replace")
    x = y = z = e = 0.0
    f = 1800.0
    rel_e = rel_xyz = False
    moves = extrusions = short = brief = arcs = 0
    hops = travels = 0
    travel_len = 0.0
    pause_len = 0.0
    run_len = 0.0
    run_paused = False
    print_z = None
    hopped = False
    in_travel = False
    t = 0.0
    window = deque()
    peak = 0
    lines = 0
    for raw in text.splitlines():
        lines += 1
        code = raw.split(";", 1)[0].strip()
        if not code:
            continue
        if code.upper().split()[0] == "PAUSE":
            run_paused = True
            continue
        words = WORD.findall(code)
        if not words:
            continue
        cmd = words[0][0].upper() + str(int(float(words[0][1])))
        if cmd in ("M0", "M1", "M25", "M226", "M600", "M601"):
            run_paused = True
        args = {}
        for k, v in words[1:]:
            args[k.upper()] = float(v)
        if cmd == "G90":
            rel_xyz = False
        elif cmd == "G91":
            rel_xyz = True
        elif cmd == "M82":
            rel_e = False
        elif cmd == "M83":
            rel_e = True
        elif cmd == "G92":
            if "E" in args:
                e = args["E"]
        if cmd not in ("G0", "G1", "G2", "G3"):
            continue
        moves += 1
        if "F" in args:
            f = args["F"]

        def axis(k, was):
            if k not in args:
                return was
            return was + args[k] if rel_xyz else args[k]

        nx, ny, nz = axis("X", x), axis("Y", y), axis("Z", z)
        de = 0.0
        if "E" in args:
            de = args["E"] if rel_e else args["E"] - e
            e = e + args["E"] if rel_e else args["E"]
        d = math.hypot(nx - x, ny - y)
        if cmd in ("G2", "G3"):
            arcs += 1
            i, j = args.get("I", 0.0), args.get("J", 0.0)
            r = math.hypot(i, j)
            cx, cy = x + i, y + j
            a0 = math.atan2(y - cy, x - cx)
            a1 = math.atan2(ny - cy, nx - cx)
            sweep = a1 - a0
            if cmd == "G2" and sweep >= 0:
                sweep -= 2 * math.pi
            if cmd == "G3" and sweep <= 0:
                sweep += 2 * math.pi
            d = abs(sweep) * r if r > 0 else d
        length = math.sqrt(d * d + (nz - z) ** 2)
        if length == 0.0:
            length = abs(de)
        dt = length / (f / 60.0) if f > 0 else 0.0
        if dt < 0.002:
            brief += 1
        t += dt
        window.append(t)
        while window and window[0] < t - 1.0:
            window.popleft()
        peak = max(peak, len(window))
        extruding = de > 0 and d > 0
        if extruding:
            extrusions += 1
            if d < 0.1:
                short += 1
            if hopped and print_z is not None and abs(nz - print_z) < 1e-6:
                hops += 1
            hopped = False
            # a travel counts once it reaches the next extrusion, and
            # only after the first: not the printer's start and end
            # templates (the moves to the print and to the park after it)
            if in_travel and print_z is not None:
                travels += 1
                travel_len += run_len
                if run_paused:
                    pause_len += run_len
            print_z = nz
            in_travel = False
            run_len = 0.0
            run_paused = False
        else:
            if d > 0:
                in_travel = True
                run_len += d
            if print_z is not None and nz > print_z + 1e-6:
                hopped = True
        x, y, z = nx, ny, nz
    return {
        "bytes": len(data),
        "lines": lines,
        "moves": moves,
        "short": 100.0 * short / max(extrusions, 1),
        "brief": brief,
        "peak": peak,
        "hops": hops,
        "travels": travels,
        "travel_m": travel_len / 1000.0,
        "pause_m": pause_len / 1000.0,
        "arcs": arcs,
    }


def main():
    name = sys.argv[1]
    for path in sys.argv[2:]:
        s = stats(path)
        label = path.rsplit("/", 1)[-1].rsplit(".", 1)[0]
        print(
            f"| {name} | {label} | {s['bytes'] / 1e6:.2f} MB | {s['lines']:,} | {s['moves']:,} "
            f"| {s['short']:.1f} % | {s['brief']:,} | {s['peak']:,} | {s['hops']:,} "
            f"| {s['travels']:,} | {s['travel_m']:.2f} m | {s['pause_m']:.2f} m | {s['arcs']:,} |"
        )


if __name__ == "__main__":
    main()
