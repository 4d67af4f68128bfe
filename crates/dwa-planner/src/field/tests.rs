//! The field against the naive reference, and the builders against each other.

use super::*;
use crate::naive::naive_obstacle_distance_m;
use crate::random::{fill_random, SplitMix64 as Rng};

fn random_grid(rng: &mut Rng, w: usize, h: usize, density: f64) -> Grid {
    let res = [0.05, 0.1, 0.25, 0.5, 1.0, 0.3][rng.below(6)];
    let origin = [rng.unit() * 10.0 - 5.0, rng.unit() * 10.0 - 5.0];
    let mut grid = Grid::new(w, h, res, origin);
    fill_random(&mut grid, rng, density);
    grid
}

/// A point in or slightly around the map; a third of them on cell edges or corners.
fn random_point(rng: &mut Rng, grid: &Grid) -> (f64, f64) {
    let (w, h) = (grid.width() as f64, grid.height() as f64);
    let mut u = rng.unit() * (w + 2.0) - 1.0;
    let mut v = rng.unit() * (h + 2.0) - 1.0;
    match rng.below(6) {
        0 => u = u.round(),
        1 => v = v.round(),
        2 => {
            u = u.round();
            v = v.round();
        }
        _ => {}
    }
    let [x0, y0] = grid.origin_m();
    let res = grid.resolution_m();
    (x0 + u * res, y0 + v * res)
}

fn check_against_naive(field: &DistanceField, grid: &Grid, rng: &mut Rng, points: usize) {
    for _ in 0..points {
        let (x, y) = random_point(rng, grid);
        let want = naive_obstacle_distance_m(grid, x, y);
        let got = field.distance_m(x, y);
        assert!(
            (got - want).abs() <= 1e-9,
            "distance at ({x}, {y}) on {}x{} res {}: got {got}, naive {want}",
            grid.width(),
            grid.height(),
            grid.resolution_m()
        );
        let cap = rng.unit() * 4.0;
        let capped = field.distance_capped_m(x, y, cap);
        assert!(
            (capped - want.min(cap)).abs() <= 1e-9,
            "capped distance at ({x}, {y}) cap {cap}: got {capped}, naive {want}"
        );
    }
}

#[test]
fn matches_naive_on_random_grids() {
    let mut rng = Rng(7);
    for case in 0..60 {
        let w = 1 + rng.below(30);
        let h = 1 + rng.below(30);
        let density = [0.0, 0.02, 0.1, 0.3, 0.6, 1.0][case % 6];
        let grid = random_grid(&mut rng, w, h, density);
        // Small radii force the column-scan path; large ones the lists everywhere.
        let radius_m = [0.1, 0.6, 3.0, 50.0][rng.below(4)];
        let field = DistanceField::with_exact_radius_m(&grid, radius_m);
        check_against_naive(&field, &grid, &mut rng, 400);
    }
}

#[test]
fn radii_beyond_the_offset_range_are_cut_and_stay_exact() {
    // 0.01 m cells: the default 3 m would be 300 cells, more than the lists' offsets hold.
    let mut rng = Rng(12);
    let mut grid = Grid::new(400, 260, 0.01, [0.0, 0.0]);
    for _ in 0..12 {
        grid.set(rng.below(400), rng.below(260), true);
    }
    let field = DistanceField::new(&grid);
    assert_eq!(field.radius_cells, MAX_RADIUS_CELLS);
    assert!((field.exact_radius_m() - 1.2).abs() < 1e-12);
    check_against_naive(&field, &grid, &mut rng, 3000);
    for cap_m in [0.5, 1.2, 2.0, 3.0] {
        for _ in 0..300 {
            let (x, y) = (rng.unit() * 4.0, rng.unit() * 2.6);
            let exact = naive_obstacle_distance_m(&grid, x, y).min(cap_m);
            let capped = field.distance_capped_m(x, y, cap_m);
            assert!((capped - exact).abs() < 1e-9, "({x}, {y}) cap {cap_m}");
        }
    }
}

#[test]
fn matches_naive_on_a_larger_sparse_grid() {
    let mut rng = Rng(11);
    let grid = random_grid(&mut rng, 90, 70, 0.01);
    for radius_m in [0.2, 1.0, DEFAULT_EXACT_RADIUS_M] {
        let field = DistanceField::with_exact_radius_m(&grid, radius_m);
        check_against_naive(&field, &grid, &mut rng, 2000);
    }
}

#[test]
fn empty_and_full_grids() {
    let mut rng = Rng(3);
    let empty = Grid::new(20, 13, 0.5, [1.0, -2.0]);
    let field = DistanceField::new(&empty);
    check_against_naive(&field, &empty, &mut rng, 1000);
    assert!((field.distance_m(6.0, 1.25) - 3.25).abs() < 1e-12);

    let mut full = Grid::new(9, 4, 0.25, [0.0, 0.0]);
    for iy in 0..4 {
        for ix in 0..9 {
            full.set(ix, iy, true);
        }
    }
    let field = DistanceField::new(&full);
    check_against_naive(&field, &full, &mut rng, 500);

    let nothing = Grid::new(0, 0, 0.5, [0.0, 0.0]);
    let field = DistanceField::new(&nothing);
    assert_eq!(field.distance_m(0.0, 0.0), 0.0);
    assert_eq!(field.distance_capped_m(0.0, 0.0, 1.0), 0.0);
}

#[test]
fn outside_inside_and_nan_are_zero() {
    let rows: Vec<Vec<bool>> = ["....", ".#..", "...."]
        .iter()
        .map(|r| r.chars().map(|c| c == '#').collect())
        .collect();
    let grid = Grid::from_rows_top_first(&rows, 1.0, [0.0, 0.0]).expect("equal rows");
    let field = DistanceField::new(&grid);
    assert_eq!(field.distance_m(1.5, 1.5), 0.0, "inside the obstacle");
    assert_eq!(field.distance_m(-0.1, 1.5), 0.0, "left of the map");
    assert_eq!(field.distance_m(4.0, 1.5), 0.0, "on the right border");
    assert_eq!(field.distance_m(f64::NAN, 1.0), 0.0);
    assert_eq!(field.distance_m(f64::INFINITY, 1.0), 0.0);
    // Corner of the obstacle square to (3, 2.5): hypot(1, 0.5); the border is 0.5 away.
    assert!((field.distance_m(3.0, 2.5) - 0.5).abs() < 1e-12);
    assert!((field.distance_m(2.5, 1.0) - 0.5).abs() < 1e-12);
    assert!((field.distance_m(3.0, 2.0) - 1.0).abs() < 1e-12);
}

#[test]
fn update_gives_the_lists_of_a_fresh_build() {
    let mut rng = Rng(21);
    for case in 0..25 {
        let (w, h) = (5 + rng.below(40), 5 + rng.below(40));
        let mut grid = random_grid(&mut rng, w, h, [0.0, 0.05, 0.2, 0.5][case % 4]);
        let radius_m = [0.3, 1.0, 3.0][rng.below(3)];
        let mut field = DistanceField::with_exact_radius_m(&grid, radius_m);
        for _ in 0..8 {
            let (x0, y0) = (rng.below(w), rng.below(h));
            let rect = CellRect {
                min_ix: x0,
                min_iy: y0,
                max_ix: (x0 + 1 + rng.below(6)).min(w),
                max_iy: (y0 + 1 + rng.below(6)).min(h),
            };
            let occupied = rng.below(2) == 0;
            for iy in rect.min_iy..rect.max_iy {
                for ix in rect.min_ix..rect.max_ix {
                    grid.set(ix, iy, occupied);
                }
            }
            field.update(&grid, rect);
            assert_same_as_fresh_build(&field, &grid, radius_m, &format!("painting {rect:?}"));
            check_against_naive(&field, &grid, &mut rng, 100);
        }
    }
}

/// `field`, updated after `what`, has the column arrays and every cell's squares of a fresh
/// build of `grid`.
fn assert_same_as_fresh_build(field: &DistanceField, grid: &Grid, radius_m: f64, what: &str) {
    let fresh = DistanceField::with_exact_radius_m(grid, radius_m);
    assert_eq!(field.below, fresh.below);
    assert_eq!(field.above, fresh.above);
    assert_eq!(field.padded, fresh.padded);
    let (w, h) = (grid.width(), grid.height());
    for cell in 0..w * h {
        assert_eq!(
            field.squares_of(cell),
            fresh.squares_of(cell),
            "cell {cell} of {w}x{h} after {what}"
        );
    }
}

/// A grid with no obstacle gets the lists of the general build, which computes every cell.
#[test]
fn empty_grids_get_the_lists_of_the_general_build() {
    for (w, h) in [(1, 1), (3, 40), (40, 3), (9, 9), (30, 50), (120, 90)] {
        for radius_m in [0.3, 1.0, 3.0] {
            let grid = Grid::new(w, h, 0.1, [0.0, 0.0]);
            let field = DistanceField::with_exact_radius_m(&grid, radius_m);
            let mut general = field.clone();
            general.lists = CellBuffer::with_capacity(w * h);
            general.rebuild_region(grid.full_rect());
            assert_eq!(field.lists, general.lists, "{w}x{h}, radius {radius_m} m");
            assert_eq!(field.overflow, general.overflow);
        }
    }
}

/// Obstacles added a few at a time (scattered, in short walls, some already there or
/// outside the grid, sometimes more than the test takes) give the lists of a fresh build.
#[test]
fn update_added_obstacles_gives_the_lists_of_a_fresh_build() {
    let mut rng = Rng(0xADD);
    for case in 0..40 {
        let (w, h) = (5 + rng.below(60), 5 + rng.below(60));
        let mut grid = random_grid(&mut rng, w, h, [0.0, 0.01, 0.05, 0.2, 0.5][case % 5]);
        let radius_m = [0.3, 1.0, 3.0][rng.below(3)];
        let mut field = DistanceField::with_exact_radius_m(&grid, radius_m);
        for _ in 0..10 {
            let count = [1, 3, 12, 80][rng.below(4)];
            let mut added = Vec::new();
            let (mut x, mut y) = (rng.below(w + 2), rng.below(h + 2));
            for _ in 0..count {
                if rng.below(3) == 0 {
                    (x, y) = (rng.below(w + 2), rng.below(h + 2));
                } else if rng.below(2) == 0 {
                    x += 1;
                } else {
                    y += 1;
                }
                grid.set(x, y, true);
                added.push((x, y));
            }
            field.update_added_obstacles(&grid, &added);
            assert_same_as_fresh_build(&field, &grid, radius_m, &format!("adding {added:?}"));
            check_against_naive(&field, &grid, &mut rng, 100);
        }
    }
}

/// The row sweeps and the row scan give, cell by cell, the same squares as the direct
/// per-cell reference scan.
#[test]
fn row_sweeps_match_the_per_cell_reference() {
    let mut rng = Rng(33);
    for case in 0..40 {
        let (w, h) = (1 + rng.below(35), 1 + rng.below(35));
        let density = [0.0, 0.03, 0.1, 0.3, 0.7][case % 5];
        let grid = random_grid(&mut rng, w, h, density);
        let radius_m = [0.2, 0.7, 3.0][rng.below(3)];
        let field = DistanceField::with_exact_radius_m(&grid, radius_m);
        let builder = ListBuilder {
            padded: &field.padded,
            padded_bytes: field.padded.as_bytes(),
            below: &field.below,
            above: &field.above,
            width: w as i32,
            height: h as i32,
            radius: field.radius_cells,
        };
        let (x0, x1) = (rng.below(w), w - rng.below(w / 2 + 1));
        let mut scratch = RowScratch::default();
        let mut reference = Vec::new();
        let mut list = Vec::new();
        for j in 0..h as i32 {
            builder.row_lists(j, x0 as i32, x1.max(x0) as i32, &mut scratch, |i, list| {
                builder.cell_list(i, j, &mut reference);
                let mut got = list.to_vec();
                got.sort_unstable();
                reference.sort_unstable();
                assert_eq!(got, reference, "cell ({i}, {j}) of {w}x{h}, case {case}");
            });
            let mut visited = x0 as i32;
            builder.row_scan(j, x0 as i32, x1.max(x0) as i32, &mut list, |i, got| {
                assert_eq!(i, visited, "row_scan hands the cells in order");
                visited += 1;
                builder.cell_list(i, j, &mut reference);
                let mut got = got.to_vec();
                got.sort_unstable();
                reference.sort_unstable();
                assert_eq!(
                    got, reference,
                    "scan of cell ({i}, {j}), {w}x{h}, case {case}"
                );
            });
            assert_eq!(visited, x1.max(x0) as i32);
        }
    }
}

/// A full build (the 7 × 7 window where it applies, the per-cell scan elsewhere) holds,
/// cell by cell, the squares of the direct per-cell reference scan.
#[test]
fn built_lists_match_the_per_cell_reference() {
    let mut rng = Rng(45);
    for case in 0..64 {
        // Small grids of every kind, and a few as large and dense as the benchmark's
        // (every path of the window build, many times over).
        let large = case >= 60;
        let (w, h) = if large {
            (150 + rng.below(100), 150 + rng.below(100))
        } else {
            (1 + rng.below(45), 1 + rng.below(45))
        };
        let density = [0.05, 0.1, 0.2, 0.4, 0.7, 0.06][case % 6];
        let grid = random_grid(&mut rng, w, h, density);
        let radius_m = if large {
            3.0
        } else {
            [0.2, 0.7, 3.0, 50.0][rng.below(4)]
        };
        let field = DistanceField::with_exact_radius_m(&grid, radius_m);
        let builder = ListBuilder {
            padded: &field.padded,
            padded_bytes: field.padded.as_bytes(),
            below: &field.below,
            above: &field.above,
            width: w as i32,
            height: h as i32,
            radius: field.radius_cells,
        };
        let mut reference = Vec::new();
        for j in 0..h {
            for i in 0..w {
                builder.cell_list(i as i32, j as i32, &mut reference);
                reference.sort_unstable();
                reference.dedup();
                assert_eq!(
                    field.squares_of(j * w + i),
                    reference,
                    "cell ({i}, {j}) of {w}x{h}, density {density}, case {case}"
                );
            }
        }
    }
}

#[test]
fn update_with_another_size_rebuilds() {
    let grid = Grid::new(10, 10, 0.5, [0.0, 0.0]);
    let mut field = DistanceField::new(&grid);
    let mut bigger = Grid::new(20, 12, 0.5, [0.0, 0.0]);
    bigger.set(15, 6, true);
    field.update(&bigger, CellRect::cell(15, 6));
    let mut rng = Rng(5);
    check_against_naive(&field, &bigger, &mut rng, 500);
}

#[test]
fn lists_stay_short_on_dense_maps() {
    let mut rng = Rng(9);
    let mut grid = Grid::new(240, 240, 0.05, [0.0, 0.0]);
    for iy in 0..240 {
        for ix in 0..240 {
            if rng.unit() < 0.4 {
                grid.set(ix, iy, true);
            }
        }
    }
    let stats = DistanceField::new(&grid).stats();
    let mean = stats.entries as f64 / stats.cells as f64;
    assert!(mean < 3.0, "mean list length {mean}");
    assert!(
        stats.max_list_len <= 12,
        "longest list {}",
        stats.max_list_len
    );
}

#[test]
fn row_queries_give_the_bits_of_single_queries() {
    let mut rng = Rng(31);
    for case in 0..40 {
        let (w, h) = (1 + rng.below(40), 1 + rng.below(40));
        let density = [0.0, 0.02, 0.1, 0.3][case % 4];
        let grid = random_grid(&mut rng, w, h, density);
        let radius_m = [0.1, 0.6, 3.0][rng.below(3)];
        let field = DistanceField::with_exact_radius_m(&grid, radius_m);
        let res = grid.resolution_m();
        for _ in 0..20 {
            // Cell centres along a row, as the global planner asks, and random points.
            let y = (rng.below(h) as f64 + 0.5) * res + grid.origin_m()[1];
            let mut xs: Vec<f64> = (0..w)
                .map(|ix| grid.origin_m()[0] + (ix as f64 + 0.5) * res)
                .collect();
            xs.extend((0..8).map(|_| random_point(&mut rng, &grid).0));
            let cap_m = [0.0, 0.05, 0.3, 0.8, 2.5, 10.0][rng.below(6)] * res / 0.05;
            let mut out = vec![f64::NAN; xs.len()];
            field.distances_capped_m(&xs, y, cap_m, &mut out);
            for (&x, &d) in xs.iter().zip(&out) {
                let single = field.distance_capped_m(x, y, cap_m);
                assert_eq!(d.to_bits(), single.to_bits(), "({x}, {y}) cap {cap_m}");
            }
        }
    }
}
