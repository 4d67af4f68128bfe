#!/usr/bin/env python3
"""Writes the fuzz corpus seeds (fuzz/corpus/<target>/) from maps/*.ron.

map_ron: each shipped map, plus a few small maps that use the optional fields and comments.
map_formats: one byte picking the reader (0 MovingAI, 1 ROS YAML, 2 PNG, 3 PGM), then a small
sample in that format made from the shipped maps.
planner_run: byte strings that fuzz_targets/planner_run.rs decodes into a grid, a start and
goal, and parameters (an open map, a dense one, a zero-size window).
Deterministic; rerun after maps change.
"""
import pathlib
import re
import struct
import zlib

HERE = pathlib.Path(__file__).resolve().parent
MAPS = HERE.parent / "maps"
RON = HERE / "corpus" / "map_ron"
FORMATS = HERE / "corpus" / "map_formats"
PLANNER = HERE / "corpus" / "planner_run"


def rows_of(text):
    """The `cells` rows of a RON map, top first."""
    cells = text[text.index("cells:"):]
    return re.findall(r'"([#.]*)"', cells)


def png(rows):
    """An 8-bit greyscale PNG, dark = obstacle."""
    height, width = len(rows), len(rows[0])
    raw = b"".join(b"\0" + bytes(0 if c == "#" else 255 for c in row) for row in rows)

    def chunk(kind, body):
        return (struct.pack(">I", len(body)) + kind + body
                + struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF))

    header = struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header)
            + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


def main():
    RON.mkdir(parents=True, exist_ok=True)
    FORMATS.mkdir(parents=True, exist_ok=True)
    maps = sorted(MAPS.glob("*.ron"))
    for path in maps:
        (RON / path.name).write_bytes(path.read_bytes())
    (RON / "minimal.ron").write_text(
        '(resolution: 1.0, start: (x: 0.5, y: 0.5), goal: (x: 1.5, y: 0.5), cells: ["..", ".#"])\n')
    (RON / "comments.ron").write_text(
        "/* block /* nested */ comment */\n(\n    // line comment\n    name: \"a \\\"quoted\\\" name\",\n"
        "    resolution: 0.25, origin: (-1.0, 2.0),\n    start: (x: -0.5, y: 2.5, heading_deg: -90.0),\n"
        "    goal: (x: -0.25, y: 2.75),\n    cells: [\"....\", \"..#.\", \"....\"],\n)\n")

    for path in maps:
        rows = rows_of(path.read_text())
        stem = path.stem
        height, width = len(rows), len(rows[0])
        movingai = f"type octile\nheight {height}\nwidth {width}\nmap\n" + "".join(
            row.replace("#", "@") + "\n" for row in rows)
        (FORMATS / f"movingai-{stem}").write_bytes(b"\x00" + movingai.encode())
        (FORMATS / f"png-{stem}").write_bytes(b"\x02" + png(rows))
        p5 = f"P5\n# CREATOR: dwa-studio 0.5 m/pix\n{width} {height}\n255\n".encode() + bytes(
            0 if c == "#" else 254 for row in rows for c in row)
        (FORMATS / f"pgm-p5-{stem}").write_bytes(b"\x03" + p5)
    tiny = ["..@.", "T..W", "G.SO"]
    (FORMATS / "movingai-letters").write_bytes(
        b"\x00" + ("type octile\r\nwidth 4\r\nheight 3\r\nmap\r\n" + "\r\n".join(tiny) + "\r\n").encode())
    (FORMATS / "yaml-written").write_bytes(
        b"\x01image: map.pgm\nresolution: 0.5\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
        b"occupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n"
        b"dwa_name: \"Map 1: dense obstacles\"\ndwa_start: [1.0, 1.0, 18.0]\ndwa_goal: [11.0, 10.0]\n")
    (FORMATS / "yaml-nav2").write_bytes(
        b"\x01image: 'maps/my map.png'\nmode: scale\nresolution: 0.050000\n"
        b"origin: [-10.0, -10.0, 0.0]\nnegate: 1\noccupied_thresh: 0.65\nfree_thresh: 0.25\n"
        b"# a comment\n")
    (FORMATS / "pgm-p2-tiny").write_bytes(b"\x03P2\n# tiny\n3 2\n15\n0 15 7\n15 15 15\n")
    (FORMATS / "pgm-p5-16bit").write_bytes(b"\x03P5 2 1 65535\n\xff\xff\x00\x00")

    # planner_run: width, height, resolution, origin and density choices, the cells (when
    # density > 0), then start, goal and the parameter choices (see planner_run.rs).
    PLANNER.mkdir(parents=True, exist_ok=True)
    tail = [0] * 17
    (PLANNER / "open").write_bytes(bytes([20, 20, 4, 0, 0, 128, 128, 0, 200, 200, 0, 100] + tail))
    dense_cells = [i * 37 % 256 for i in range(16 * 12)]
    (PLANNER / "dense").write_bytes(bytes(
        [16, 12, 4, 0, 3] + dense_cells
        + [40, 40, 10, 220, 220, 1, 2, 1, 60, 0, 0, 1, 0, 0, 1, 0, 1, 0, 0, 0, 0, 0]))
    (PLANNER / "zero-window").write_bytes(bytes(
        [10, 10, 5, 0, 1] + [0] * 100
        + [60, 60, 0, 200, 60, 0, 80, 1, 1, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0]))


if __name__ == "__main__":
    main()
