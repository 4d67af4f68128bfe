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


def write(name, title, grid, start, goal, comment, movers=None, out_dir=None):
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
    ]
    if movers:
        lines += ["    movers: ["] + [f"        {m}," for m in movers] + ["    ],"]
    lines += [
        "    // one string per row, the first row is the TOP of the map; '#' obstacle, '.' free",
        "    cells: [",
    ]
    lines += [f'        "{row}",' for row in rows]
    lines += ["    ],", ")", ""]
    (Path(out_dir) if out_dir else HERE).joinpath(name).write_text("\n".join(lines))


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


# --- Building-scale maps for guided navigation ------------------------------------------------
# These are written at their own resolutions, as lists of rows (row 0 at the bottom), by
# write_grid. Their layouts come from the LCG, so every run writes the same bytes.


def write_grid(path, title, rows, res, start, goal, comment):
    """Writes a RON map of `rows` (rows[iy][ix], iy = 0 at the bottom) at resolution `res`."""
    lines = [f"// {line}" if line else "//" for line in comment.strip().splitlines()]
    lines += [
        "(",
        f'    name: "{title}",',
        f"    resolution: {res}, // metres per cell",
        "    origin: (0.0, 0.0), // world position of the lower-left corner of the grid",
        f"    start: (x: {start[0]:.2f}, y: {start[1]:.2f}, heading_deg: {start[2]:.1f}),",
        f"    goal: (x: {goal[0]:.2f}, y: {goal[1]:.2f}),",
        "    // one string per row, the first row is the TOP of the map; '#' obstacle, '.' free",
        "    cells: [",
    ]
    for row in reversed(rows):
        lines.append('        "' + "".join("#" if c else "." for c in row) + '",')
    lines += ["    ],", ")", ""]
    Path(path).write_text("\n".join(lines))


def write_ros(stem, rows, res):
    """Writes `stem`.yaml and `stem`.pgm as ROS map_server reads them (free 254, wall 0)."""
    height, width = len(rows), len(rows[0])
    pixels = bytearray()
    for row in reversed(rows):  # image row 0 is the top
        pixels.extend(0 if c else 254 for c in row)
    Path(f"{stem}.pgm").write_bytes(b"P5\n%d %d\n255\n" % (width, height) + bytes(pixels))
    name = Path(stem).name
    Path(f"{stem}.yaml").write_text(
        f"image: {name}.pgm\nresolution: {res}\norigin: [0.0, 0.0, 0.0]\n"
        "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"
    )


def blank(width, height):
    return [[False] * width for _ in range(height)]


def box(rows, res, x0, y0, x1, y1, value=True):
    """Sets the cells whose centres lie in [x0, x1) x [y0, y1) (metres)."""
    height, width = len(rows), len(rows[0])
    for iy in range(max(0, round(y0 / res)), min(height, round(y1 / res))):
        for ix in range(max(0, round(x0 / res)), min(width, round(x1 / res))):
            rows[iy][ix] = value


def office(seed=7, side_m=30.0, res=0.05):
    """An office floor: an outer wall, a corridor loop, rooms on both sides of each corridor
    with a 0.9 m door each, and desks and cabinets in the rooms."""
    rng = Lcg(seed)
    n = round(side_m / res)
    rows = blank(n, n)
    wall = 0.15
    # Outer walls.
    box(rows, res, 0, 0, side_m, wall)
    box(rows, res, 0, side_m - wall, side_m, side_m)
    box(rows, res, 0, 0, wall, side_m)
    box(rows, res, side_m - wall, 0, side_m, side_m)
    # Two horizontal corridors (2 m wide) at y = 9..11 and 19..21, joined by a vertical one
    # at x = 14..16; everything else is rooms, split by walls every 5 to 7 m.
    bands = [(wall, 9.0), (11.0, 19.0), (21.0, side_m - wall)]
    for b, (y0, y1) in enumerate(bands):
        # Walls along the corridors.
        if b > 0:
            box(rows, res, 0, y0 - wall, side_m, y0)
        if b < 2:
            box(rows, res, 0, y1, side_m, y1 + wall)
        x = wall
        while x < side_m - wall - 1.0:
            width = 5.0 + rng.below(3)
            x_end = min(side_m - wall, x + width)
            if side_m - wall - x_end < 3.0:
                x_end = side_m - wall
            # Skip the vertical corridor.
            if x < 16.0 and x_end > 14.0 and b == 1:
                if x < 14.0:
                    box(rows, res, 14.0 - wall, y0, 14.0, y1)
                box(rows, res, 16.0, y0, 16.0 + wall, y1)
                x = 16.0 + wall
                continue
            # The room's side wall and its door(s) to the corridor(s).
            if x_end < side_m - wall:
                box(rows, res, x_end, y0, x_end + wall, y1)
            for door_y in ([y1] if b == 0 else [y0 - wall] if b == 2 else [y0 - wall, y1]):
                dx = x + 0.6 + rng.below(max(1, int((x_end - x - 2.0) * 10))) / 10.0
                box(rows, res, dx, door_y, dx + 0.9, door_y + wall, False)
            # Furniture: a desk and a cabinet against the walls, away from the doors.
            for _ in range(2):
                fw = 0.6 + rng.below(8) / 10.0
                fh = 0.5 + rng.below(5) / 10.0
                fx = x + 0.3 + rng.below(max(1, int((x_end - x - fw - 0.6) * 10))) / 10.0
                at_top = rng.below(2) == 0
                fy = (y1 - 0.1 - fh) if (at_top and b == 0) or b == 2 and not at_top else y0 + 1.4
                if b == 1:
                    fy = y0 + 2.0 + rng.below(30) / 10.0
                box(rows, res, fx, fy, fx + fw, fy + fh)
            x = x_end + wall
    # The vertical corridor opens onto both horizontal ones.
    box(rows, res, 14.0, 11.0 - wall, 16.0, 11.0, False)
    box(rows, res, 14.0, 19.0, 16.0, 19.0 + wall, False)
    start = (2.0, 5.0, 0.0)
    goal = (side_m - 2.5, side_m - 2.5)
    return rows, res, start, goal


def maze(seed=11, cells=10, cell_m=1.2, res=0.05):
    """A perfect maze of `cells` x `cells` cells of `cell_m` (walls 0.1 m), by depth-first
    search with the LCG; start in one corner cell, goal in the opposite one."""
    rng = Lcg(seed)
    side_m = cells * cell_m
    n = round(side_m / res)
    rows = blank(n, n)
    wall = 0.1
    # Every wall first, then carve.
    for i in range(cells + 1):
        box(rows, res, 0, i * cell_m - wall / 2, side_m, i * cell_m + wall / 2)
        box(rows, res, i * cell_m - wall / 2, 0, i * cell_m + wall / 2, side_m)
    seen = {(0, 0)}
    stack = [(0, 0)]
    while stack:
        cx, cy = stack[-1]
        options = [
            (cx + dx, cy + dy)
            for dx, dy in ((1, 0), (-1, 0), (0, 1), (0, -1))
            if 0 <= cx + dx < cells and 0 <= cy + dy < cells and (cx + dx, cy + dy) not in seen
        ]
        if not options:
            stack.pop()
            continue
        nx, ny = options[rng.below(len(options))]
        # Remove the wall between (cx, cy) and (nx, ny), keeping its ends.
        if nx != cx:
            x = max(cx, nx) * cell_m
            box(rows, res, x - wall, cy * cell_m + wall, x + wall, (cy + 1) * cell_m - wall, False)
        else:
            y = max(cy, ny) * cell_m
            box(rows, res, cx * cell_m + wall, y - wall, (cx + 1) * cell_m - wall, y + wall, False)
        seen.add((nx, ny))
        stack.append((nx, ny))
    start = (cell_m / 2, cell_m / 2, 0.0)
    goal = (side_m - cell_m / 2, side_m - cell_m / 2)
    return rows, res, start, goal


def passable(rows, res, radius, start_cell, goal_cell):
    """Whether a disc of `radius` can go from start_cell to goal_cell through cell centres
    (4-connected), each at least `radius` from every obstacle square and the border."""
    height, width = len(rows), len(rows[0])
    reach = int(radius / res) + 2

    def clear(ix, iy):
        px, py = (ix + 0.5) * res, (iy + 0.5) * res
        if min(px, py, width * res - px, height * res - py) <= radius:
            return False
        for oy in range(max(0, iy - reach), min(height, iy + reach + 1)):
            for ox in range(max(0, ix - reach), min(width, ix + reach + 1)):
                if not rows[oy][ox]:
                    continue
                dx = max(ox * res - px, 0.0, px - (ox + 1) * res)
                dy = max(oy * res - py, 0.0, py - (oy + 1) * res)
                if dx * dx + dy * dy <= radius * radius:
                    return False
        return True

    if not (clear(*start_cell) and clear(*goal_cell)):
        return False
    seen = {start_cell}
    todo = [start_cell]
    while todo:
        ix, iy = todo.pop()
        if (ix, iy) == goal_cell:
            return True
        for nx, ny in ((ix + 1, iy), (ix - 1, iy), (ix, iy + 1), (ix, iy - 1)):
            if 0 <= nx < width and 0 <= ny < height and (nx, ny) not in seen and clear(nx, ny):
                seen.add((nx, ny))
                todo.append((nx, ny))
    return False


def cluttered_corridor(seed, width=30, length=60, res=0.15, fill=0.2, smooth=4, radius=0.25):
    """A cluttered corridor the way published navigation benchmarks make theirs: a strip of
    `width` x `length` cells filled at random, smoothed by a cellular automaton (a cell
    becomes an obstacle with 5 or more obstacle cells among its 9, free with 3 or fewer),
    with free pockets at both ends, and kept only if a disc of `radius` can pass from
    start to goal. Returns None when it cannot."""
    rng = Lcg(seed)
    rows = [[rng.below(1000) < fill * 1000 for _ in range(width)] for _ in range(length)]
    for _ in range(smooth):
        nxt = blank(width, length)
        for iy in range(length):
            for ix in range(width):
                count = 0
                for dy in (-1, 0, 1):
                    for dx in (-1, 0, 1):
                        x, y = ix + dx, iy + dy
                        if not (0 <= x < width and 0 <= y < length) or rows[y][x]:
                            count += 1
                nxt[iy][ix] = count >= 5 if count not in (4,) else rows[iy][ix]
        rows = nxt
    # Free pockets of 1.5 m at both ends for the start and the goal.
    pocket = round(1.5 / res)
    for iy in list(range(pocket)) + list(range(length - pocket, length)):
        rows[iy] = [False] * width
    start = (width * res / 2, 0.75, 90.0)
    goal = (width * res / 2, length * res - 0.75)
    cell = lambda p: (int(p[0] / res), int(p[1] / res))
    if not passable(rows, res, radius, cell(start), cell(goal)):
        return None
    return rows, res, start, goal


def corridor_set(out_dir, count, seed):
    """Writes `count` passable cluttered corridors into `out_dir` (corridor-NNN.ron)."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    made, s = 0, seed
    while made < count:
        rng = Lcg(s)
        fill = 0.22 + rng.below(11) / 100.0
        smooth = 2 + rng.below(2)
        world = cluttered_corridor(s * 7919 + 1, fill=fill, smooth=smooth)
        s += 1
        if world is None:
            continue
        rows, res, start, goal = world
        write_grid(
            out / f"corridor-{made:03d}.ron",
            f"Cluttered corridor {made}",
            rows,
            res,
            start,
            goal,
            f"Generated by maps/make_maps.py corridor_set (seed {s - 1}, fill {fill:.2f}, smoothing {smooth}).",
        )
        made += 1


def guided_maps():
    rows, res, start, goal = office()
    comment = """
Guided navigation: an office floor of 30 x 30 m at 0.05 m (600 x 600 cells): an outer wall,
two corridors joined by a third, rooms with one 0.9 m door each, desks and cabinets. The
start is in the lower left room, the goal in the upper right one. Also written as the ROS
map_server pair office.yaml + office.pgm. Written by maps/make_maps.py.
"""
    write_grid(HERE / "office.ron", "Office floor", rows, res, start, goal, comment)
    write_ros(HERE / "office", rows, res)
    rows, res, start, goal = maze()
    write_grid(
        HERE / "maze.ron",
        "Maze",
        rows,
        res,
        start,
        goal,
        """
Guided navigation: a perfect maze of 10 x 10 cells of 1.2 m (12 x 12 m at 0.05 m), carved by
depth-first search; start and goal in opposite corners. Written by maps/make_maps.py.
""",
    )
    s = 3
    while s < 1000:
        world = cluttered_corridor(s, fill=0.3, smooth=2)
        if world is not None:
            break
        s += 1
    rows, res, start, goal = world
    write_grid(
        HERE / "cluttered-corridor.ron",
        "Cluttered corridor",
        rows,
        res,
        start,
        goal,
        f"""
Guided navigation: a 4.5 x 9 m strip at 0.15 m filled at random and smoothed by a cellular
automaton, kept because a disc of 0.25 m radius can pass (seed {s}). Written by
maps/make_maps.py.
""",
    )


# --- Maps with movers (moving obstacles) ----------------------------------------------------
# A mover is written as RON: a shape, a polyline of waypoints, a speed, a mode and a phase.


def disc_mover(radius, path, speed, mode, phase):
    points = ", ".join(f"({x:.2f}, {y:.2f})" for x, y in path)
    return (
        f"(shape: Disc(radius_m: {radius:.2f}), path: [{points}], speed_mps: {speed:.2f}, "
        f"mode: {mode}, phase_s: {phase:.2f})"
    )


def rect_mover(length, width, path, speed, mode, phase):
    points = ", ".join(f"({x:.2f}, {y:.2f})" for x, y in path)
    return (
        f"(shape: Rect(length_m: {length:.2f}, width_m: {width:.2f}), path: [{points}], "
        f"speed_mps: {speed:.2f}, mode: {mode}, phase_s: {phase:.2f})"
    )


def crossing_movers():
    """Three people walking back and forth across the straight line from (1, 6) to (11, 6),
    timed so that each is near that line about when a robot at full speed would be."""
    return [
        disc_mover(0.3, [(4.0, 1.5), (4.0, 10.5)], 0.5, "PingPong", 3.5),
        disc_mover(0.3, [(6.5, 10.5), (6.5, 1.5)], 0.6, "PingPong", 0.5),
        disc_mover(0.3, [(9.0, 1.5), (9.0, 10.5)], 0.4, "PingPong", 0.0),
    ]


def oncoming_movers():
    """One person walking the corridor the other way, a little above its centre line."""
    return [disc_mover(0.3, [(10.5, 6.4), (1.5, 6.4)], 0.4, "PingPong", 0.0)]


def cluttered_movers_grid():
    """A 4 m wide corridor (y from 4 to 8) along the map, with three posts."""
    grid = empty_grid()
    fill(grid, 0.0, 0.0, 12.0, 4.0)
    fill(grid, 0.0, 8.0, 12.0, 12.0)
    fill(grid, 3.0, 4.0, 3.5, 5.5)
    fill(grid, 5.5, 6.5, 6.0, 8.0)
    fill(grid, 8.5, 4.0, 9.0, 5.0)
    return grid


def cluttered_movers():
    """A trolley (a rectangle) coming the other way, two people crossing the corridor, and
    one walking a loop round the middle post."""
    return [
        rect_mover(0.8, 0.5, [(11.0, 6.0), (1.5, 6.0)], 0.3, "PingPong", 0.0),
        disc_mover(0.25, [(4.5, 4.4), (4.5, 7.6)], 0.5, "PingPong", 1.0),
        disc_mover(0.25, [(7.5, 7.6), (7.5, 4.4)], 0.4, "PingPong", 0.0),
        disc_mover(0.25, [(5.0, 5.0), (6.5, 5.0), (6.5, 6.0), (5.0, 6.0)], 0.3, "Loop", 0.0),
    ]


def crossing_set(out_dir, count, seed=2024):
    """Writes `count` crossing scenarios into `out_dir` (crossing-NNN.ron): the empty 12 x 12 m
    map, start (1, 6) heading +x, goal (11, 6), and one to three disc movers walking across
    that line (perpendicular to it, back and forth between y = 1 and y = 11) at random
    positions, sizes, speeds and phases."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    rng = Lcg(seed)
    for k in range(count):
        movers = []
        for _ in range(1 + rng.below(3)):
            x = 3.0 + rng.below(601) / 100.0  # 3.0 .. 9.0 m
            radius = 0.2 + rng.below(21) / 100.0  # 0.20 .. 0.40 m
            speed = 0.3 + rng.below(51) / 100.0  # 0.30 .. 0.80 m/s
            phase = rng.below(2001) / 100.0  # 0 .. 20 s
            path = [(x, 1.0), (x, 11.0)] if rng.below(2) == 0 else [(x, 11.0), (x, 1.0)]
            movers.append(disc_mover(radius, path, speed, "PingPong", phase))
        write(
            f"crossing-{k:03d}.ron",
            f"Crossing {k}",
            empty_grid(),
            (1.0, 6.0, 0.0),
            (11.0, 6.0),
            f"Generated by maps/make_maps.py crossings (seed {seed}, scenario {k}).",
            movers=movers,
            out_dir=out,
        )


def mover_maps():
    write(
        "crossing.ron",
        "Crossing",
        empty_grid(),
        (1.0, 6.0, 0.0),
        (11.0, 6.0),
        "Movers: three people walking back and forth across the straight path to the goal.",
        movers=crossing_movers(),
    )
    write(
        "oncoming.ron",
        "Oncoming",
        corridor(),
        (1.0, 6.0, 0.0),
        (11.0, 6.0),
        "Movers: the 2 m corridor with a person coming the other way, a little off its centre.",
        movers=oncoming_movers(),
    )
    write(
        "cluttered-movers.ron",
        "Cluttered corridor with movers",
        cluttered_movers_grid(),
        (1.0, 6.0, 0.0),
        (11.0, 6.0),
        "Movers: a 4 m corridor with three posts, a trolley coming the other way, two people\n"
        "crossing and one walking round the middle post.",
        movers=cluttered_movers(),
    )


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

    guided_maps()
    mover_maps()


if __name__ == "__main__":
    import sys

    if len(sys.argv) == 4 and sys.argv[1] == "corridors":
        # python3 maps/make_maps.py corridors OUT_DIR COUNT: a set for benchmarks.
        corridor_set(sys.argv[2], int(sys.argv[3]), 1000)
    elif len(sys.argv) == 4 and sys.argv[1] == "crossings":
        # python3 maps/make_maps.py crossings OUT_DIR COUNT: crossing scenarios with movers.
        crossing_set(sys.argv[2], int(sys.argv[3]))
    else:
        main()
