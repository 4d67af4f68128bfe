//! The distance field's answers, bit for bit, over many grids, radii and points: a digest of
//! every `distance_m` / `distance_capped_m` result (and of the answers after brush updates).
//!
//! The reference digests pin the exact bits of every answer: the README's tables and the
//! planner's digest tests depend on them, so a change here is a change of behaviour, not of
//! speed.

use dwa_planner::random::{fill_random, SplitMix64 as Rng};
use dwa_planner::{CellRect, DistanceField, Grid};

/// FNV-1a over the bits of the answers.
struct Digest(u64);

impl Digest {
    fn add(&mut self, value: f64) {
        for byte in value.to_bits().to_le_bytes() {
            self.0 ^= u64::from(byte);
            self.0 = self.0.wrapping_mul(0x100_0000_01B3);
        }
    }
}

fn random_grid(rng: &mut Rng, w: usize, h: usize, density: f64, res: f64) -> Grid {
    let origin = [rng.unit() * 10.0 - 5.0, rng.unit() * 10.0 - 5.0];
    let mut grid = Grid::new(w, h, res, origin);
    fill_random(&mut grid, rng, density);
    grid
}

fn block_grid(rng: &mut Rng, side: usize, blocks: usize, res: f64) -> Grid {
    let mut grid = Grid::new(side, side, res, [0.0, 0.0]);
    for _ in 0..blocks {
        let (x, y) = (rng.below(side), rng.below(side));
        let (w, h) = (1 + rng.below(12), 1 + rng.below(12));
        for iy in y..(y + h).min(side) {
            for ix in x..(x + w).min(side) {
                grid.set(ix, iy, true);
            }
        }
    }
    grid
}

/// Points in and around the map: on cell edges and corners, near the origin, anywhere.
fn point(rng: &mut Rng, grid: &Grid) -> (f64, f64) {
    let (w, h) = (grid.width() as f64, grid.height() as f64);
    let mut u = rng.unit() * (w + 2.0) - 1.0;
    let mut v = rng.unit() * (h + 2.0) - 1.0;
    match rng.below(8) {
        0 => u = u.round(),
        1 => v = v.round(),
        2 => {
            u = u.round();
            v = v.round();
        }
        3 => {
            u = rng.unit() * 2.0;
            v = rng.unit() * 2.0;
        }
        4 => u = u.floor() + 0.5,
        _ => {}
    }
    let [x0, y0] = grid.origin_m();
    let res = grid.resolution_m();
    (x0 + u * res, y0 + v * res)
}

fn digest_queries(
    field: &DistanceField,
    grid: &Grid,
    rng: &mut Rng,
    points: usize,
    d: &mut Digest,
) {
    for _ in 0..points {
        let (x, y) = point(rng, grid);
        d.add(field.distance_m(x, y));
        let cap = rng.unit() * 4.0;
        d.add(field.distance_capped_m(x, y, cap));
    }
}

/// Random grids of every density, resolution and radius (narrow and wide lists alike).
#[test]
fn answers_on_random_grids_are_unchanged() {
    let mut rng = Rng(0x1D_E471);
    let mut d = Digest(0xCBF2_9CE4_8422_2325);
    for case in 0..120 {
        let (w, h) = (1 + rng.below(70), 1 + rng.below(70));
        let density = [0.0, 0.005, 0.02, 0.1, 0.3, 0.6, 1.0][case % 7];
        let res = [0.05, 0.1, 0.25, 0.5, 1.0, 0.3, 0.006][rng.below(7)];
        let grid = random_grid(&mut rng, w, h, density, res);
        let radius_m = [0.1, 0.6, 3.0, 50.0, 0.75][rng.below(5)];
        let field = DistanceField::with_exact_radius_m(&grid, radius_m);
        d.add(field.exact_radius_m());
        digest_queries(&field, &grid, &mut rng, 1500, &mut d);
    }
    assert_eq!(d.0, REFERENCE_RANDOM, "digest {:#018x}", d.0);
}

/// Blocky maps (long walls, rooms: the lists near corners are the longest), before and
/// after brush strokes.
#[test]
fn answers_on_block_grids_and_after_updates_are_unchanged() {
    let mut rng = Rng(0xB10C);
    let mut d = Digest(0xCBF2_9CE4_8422_2325);
    for case in 0..16 {
        let side = 40 + rng.below(160);
        let res = [0.05, 0.1, 0.02, 0.5][case % 4];
        let mut grid = block_grid(&mut rng, side, side / 4, res);
        let mut field = DistanceField::new(&grid);
        digest_queries(&field, &grid, &mut rng, 3000, &mut d);
        for stroke in 0..6 {
            let (x0, y0) = (rng.below(side), rng.below(side));
            let rect = CellRect {
                min_ix: x0,
                min_iy: y0,
                max_ix: (x0 + 1 + rng.below(10)).min(side),
                max_iy: (y0 + 1 + rng.below(10)).min(side),
            };
            for iy in rect.min_iy..rect.max_iy {
                for ix in rect.min_ix..rect.max_ix {
                    grid.set(ix, iy, stroke % 2 == 0);
                }
            }
            field.update(&grid, rect);
            digest_queries(&field, &grid, &mut rng, 500, &mut d);
        }
    }
    assert_eq!(d.0, REFERENCE_BLOCKS, "digest {:#018x}", d.0);
}

/// The benchmark's kind of grid (0.05 m, 10 % random) and sparser / denser ones, larger.
#[test]
fn answers_on_large_grids_are_unchanged() {
    let mut rng = Rng(0x2000);
    let mut d = Digest(0xCBF2_9CE4_8422_2325);
    for density in [0.001, 0.05, 0.1, 0.4] {
        let grid = random_grid(&mut rng, 400, 300, density, 0.05);
        let field = DistanceField::new(&grid);
        digest_queries(&field, &grid, &mut rng, 40_000, &mut d);
    }
    let grid = dwa_planner::bench::field_grid(400);
    let field = DistanceField::new(&grid);
    digest_queries(&field, &grid, &mut rng, 40_000, &mut d);
    assert_eq!(d.0, REFERENCE_LARGE, "digest {:#018x}", d.0);
}

const REFERENCE_RANDOM: u64 = 0x4b5d_092e_74ee_e251;
const REFERENCE_LARGE: u64 = 0x8118_5df1_4a52_b51f;
const REFERENCE_BLOCKS: u64 = 0x9253_42ca_7969_d41f;
