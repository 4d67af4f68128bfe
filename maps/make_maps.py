#!/usr/bin/env python3
"""Writes the shipped maps (maps/*.ron) deterministically: `python3 maps/make_maps.py`.

All maps are 12 x 12 m at 0.5 m per cell (24 x 24 cells), origin (0, 0). Obstacles are given
as rectangles in metres, [x0, x1) x [y0, y1), on the 0.5 m lattice. Map 1's blocks come from
a fixed pseudo-random sequence (an LCG, so the output does not depend on Python's `random`).
Map 3 is Map 2 plus the three obstacles listed in MAP3_EXTRA (see the comment there).
"""

from pathlib import Path

RES = 0.5
SIDE_M = 12.0
N = int(SIDE_M / RES)
HERE = Path(__file__).resolve().parent
# Map 1: free cells kept between blocks (3 cells = 1.5 m: room for a 0.4 m robot to pass
# with 0.55 m on each side).
GAP = 3


def empty_grid():
    return [[False] * N for _ in range(N)]  # grid[iy][ix], iy = 0 at the bottom


def fill(grid, x0, y0, x1, y1):
    """Marks the cells of [x0, x1) x [y0, y1) (metres) as obstacles."""
    for iy in range(round(y0 / RES), round(y1 / RES)):
        for ix in range(round(x0 / RES), round(x1 / RES)):
            grid[iy][ix] = True


def write(name, title, grid, start, goal, comment):
    rows = []
    for iy in reversed(range(N)):
        rows.append("".join("#" if grid[iy][ix] else "." for ix in range(N)))
    lines = [f"// {line}" if line else "//" for line in comment.strip().splitlines()]
    lines += [
        "(",
        f'    name: "{title}",',
        "    resolution: 0.5, // metres per cell",
        "    origin: (0.0, 0.0), // world position of the lower-left corner of the grid",
        f"    start: (x: {start[0]:.1f}, y: {start[1]:.1f}, heading_deg: {start[2]:.1f}),",
        f"    goal: (x: {goal[0]:.1f}, y: {goal[1]:.1f}),",
        "    // one string per row, the first row is the TOP of the map; '#' obstacle, '.' free",
        "    cells: [",
    ]
    lines += [f'        "{row}",' for row in rows]
    lines += ["    ],", ")", ""]
    (HERE / name).write_text("\n".join(lines))


def point_square_distance(px, py, ix, iy):
    x0, y0 = ix * RES, iy * RES
    dx = max(x0 - px, 0.0, px - (x0 + RES))
    dy = max(y0 - py, 0.0, py - (y0 + RES))
    return (dx * dx + dy * dy) ** 0.5


class Lcg:
    """Numerical Recipes' 32-bit LCG: a fixed sequence on every machine."""

    def __init__(self, seed):
        self.state = seed & 0xFFFFFFFF

    def below(self, n):
        self.state = (1664525 * self.state + 1013904223) & 0xFFFFFFFF
        return (self.state >> 8) % n


def map1():
    """Dense small blocks (1 x 1, 1 x 2, 2 x 1 and 2 x 2 cells), at least GAP free cells
    from each other and from the border, none within 1 m of start or goal."""
    grid = empty_grid()
    start, goal = (1.0, 1.0), (11.0, 10.0)
    rng = Lcg(20240601)
    blocks = []
    tries = 0
    while len(blocks) < 30 and tries < 20000:
        tries += 1
        w, h = 1 + rng.below(2), 1 + rng.below(2)
        ix, iy = GAP + rng.below(N - 2 * GAP - w + 1), GAP + rng.below(N - 2 * GAP - h + 1)
        cells = [(ix + a, iy + b) for a in range(w) for b in range(h)]
        # GAP free cells between any two blocks and between a block and the border.
        if ix < GAP or iy < GAP or ix + w > N - GAP or iy + h > N - GAP:
            continue
        if any(
            not (
                ix + w + GAP <= bx
                or bx + bw + GAP <= ix
                or iy + h + GAP <= by
                or by + bh + GAP <= iy
            )
            for bx, by, bw, bh in blocks
        ):
            continue
        if any(
            point_square_distance(px, py, cx, cy) < 1.0
            for cx, cy in cells
            for px, py in (start, goal)
        ):
            continue
        blocks.append((ix, iy, w, h))
        for cx, cy in cells:
            grid[cy][cx] = True
    return grid, len(blocks)


def map2():
    """Obstacles of different shapes and sizes, and a U around the goal (11, 11) whose open
    side faces away from the start."""
    grid = empty_grid()
    fill(grid, 3.0, 3.0, 6.0, 3.5)  # horizontal bar
    fill(grid, 7.5, 1.0, 8.0, 4.0)  # vertical bar
    fill(grid, 2.5, 6.0, 3.0, 8.5)  # L: vertical part
    fill(grid, 2.5, 6.0, 5.0, 6.5)  # L: horizontal part
    fill(grid, 5.5, 8.0, 7.5, 9.5)  # larger block (2 x 1.5 m)
    fill(grid, 10.0, 3.0, 10.5, 6.5)  # L: vertical part
    fill(grid, 9.0, 6.0, 10.5, 6.5)  # L: horizontal part
    fill(grid, 5.0, 5.0, 6.0, 6.0)  # small square block
    fill(grid, 1.0, 10.0, 3.5, 10.5)  # bar in the upper left
    # The U: its bottom (y 9..9.5, x 9..11) and left arm (x 9..9.5, up to y = 11) hold the
    # goal, 1 m or more from every wall; the right border is its third side, 1 m past the
    # bottom's end. The ways in are over the top of the arm and through the 1 m gap at the
    # right border: from the start (lower left) the U shows its closed back, and heading
    # straight for the goal ends against it.
    fill(grid, 9.0, 9.0, 11.0, 9.5)  # bottom of the U
    fill(grid, 9.0, 9.0, 9.5, 11.0)  # left arm
    return grid


# Map 3 = Map 2 plus three obstacles on the improved planner's Map 2 path (paper, Section
# 4.3). The path was taken from `cargo run --release -p dwa-planner --example map_paths`
# (improved planner, default parameters) on this Map 2; its points at 20 %, 50 % and 70 % of
# the run were (4.73, 1.84), (7.51, 5.94) and (10.60, 8.16), and each obstacle covers one of
# them, leaving at least 1 m to every other obstacle and the border. Re-check them against
# the improved path whenever Map 2 or the planner changes.
MAP3_EXTRA = [
    (4.5, 1.5, 5.0, 2.5),
    (7.0, 5.5, 8.0, 6.0),
    (10.5, 7.5, 11.0, 8.0),
]


def map3():
    grid = map2()
    for rect in MAP3_EXTRA:
        fill(grid, *rect)
    return grid


def corridor():
    """A 2 m wide, 6 m long corridor between two solid blocks: the way from start to goal."""
    grid = empty_grid()
    fill(grid, 3.0, 0.0, 9.0, 5.0)
    fill(grid, 3.0, 7.0, 9.0, 12.0)
    return grid


def u_trap():
    """The classic local minimum: a U open toward the robot, the goal behind its bottom."""
    grid = empty_grid()
    fill(grid, 7.0, 3.5, 7.5, 8.5)  # bottom of the U, across the straight line to the goal
    fill(grid, 4.5, 3.5, 7.5, 4.0)  # lower arm
    fill(grid, 4.5, 8.0, 7.5, 8.5)  # upper arm
    return grid


def slalom():
    """Three 3 m posts that end on the straight line from start to goal, alternately from
    above and from below: the robot weaves around their ends."""
    grid = empty_grid()
    fill(grid, 3.0, 6.0, 3.5, 9.0)
    fill(grid, 6.0, 3.0, 6.5, 6.0)
    fill(grid, 9.0, 6.0, 9.5, 9.0)
    return grid


def main():
    grid, blocks = map1()
    write(
        "map1-dense.ron",
        "Map 1: dense obstacles",
        grid,
        (1.0, 1.0, 18.0),
        (11.0, 10.0),
        f"""
Map 1 of the paper (Figure 5, described in words only): dense small obstacles.
{blocks} blocks of 1 x 1 to 2 x 2 cells (0.5 to 1 m), placed by maps/make_maps.py with a fixed
pseudo-random sequence; at least 1 m between blocks and from the border, none within 1 m of
the start or the goal. Regenerate with `python3 maps/make_maps.py`.
""",
    )
    write(
        "map2-complex.ron",
        "Map 2: complex obstacles",
        map2(),
        (1.0, 1.0, 18.0),
        (11.0, 11.0),
        """
Map 2 of the paper (Figure 7): obstacles of different shapes and sizes (bars, L shapes, a
larger block) and a U-shaped obstacle around the goal (11, 11) whose open side faces away
from the start, so a planner that heads straight for the goal meets its closed back.
Written by maps/make_maps.py.
""",
    )
    write(
        "map3-random.ron",
        "Map 3: Map 2 with three random obstacles",
        map3(),
        (1.0, 1.0, 18.0),
        (11.0, 11.0),
        """
Map 3 of the paper (Figure 9, Section 4.3): Map 2 plus three obstacles placed on the path
that the improved planner drives on Map 2 (MAP3_EXTRA in maps/make_maps.py).
""",
    )
    write(
        "empty.ron",
        "Empty",
        empty_grid(),
        (1.0, 1.0, 18.0),
        (11.0, 10.0),
        "Teaching map: no obstacles, only the border. Paper start (1, 1) at 18 deg, Map 1's goal.",
    )
    write(
        "corridor.ron",
        "Corridor",
        corridor(),
        (1.0, 6.0, 0.0),
        (11.0, 6.0),
        "Teaching map: a 2 m wide, 6 m long corridor between two solid blocks.",
    )
    write(
        "u-trap.ron",
        "U trap",
        u_trap(),
        (1.0, 6.0, 0.0),
        (11.0, 6.0),
        "Teaching map: a U open toward the robot with the goal behind it (a local minimum).",
    )
    write(
        "slalom.ron",
        "Slalom",
        slalom(),
        (1.0, 6.0, 0.0),
        (11.0, 6.0),
        "Teaching map: three 3 m posts ending on the straight line to the goal, from alternate sides.",
    )


if __name__ == "__main__":
    main()
