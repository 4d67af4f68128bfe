//! Seeded pseudo-random numbers and random grids, for tests, benchmarks and generated maps.
//!
//! [`SplitMix64`] (Steele, Lea and Flood, 2014) is tiny, fast and fully determined by its
//! seed, so the same seed gives the same numbers and the same grids on every machine.

use crate::grid::Grid;

/// The SplitMix64 generator; the field is its state (the seed at the start).
#[derive(Clone, Debug)]
pub struct SplitMix64(pub u64);

impl SplitMix64 {
    /// A generator started at `seed`.
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `[0, 1)`: the top 53 bits fill an `f64` mantissa exactly.
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in `[lo, hi)`, as `lo + (hi − lo) · bits / 2⁵³` (for `lo = 0, hi = 1` the same
    /// number as [`unit`](Self::unit)).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform integer in `0..n` (`n > 0`), by remainder.
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }

    /// Uniform integer in `[lo, hi]` (`lo <= hi`), by remainder.
    pub fn range(&mut self, lo: usize, hi: usize) -> usize {
        let span = (hi - lo + 1) as u64;
        lo + (self.next_u64() % span) as usize
    }
}

/// Makes each cell of `grid` an obstacle with probability `density`, drawing one
/// [`SplitMix64::unit`] per cell, row by row from the bottom, left to right. Cells that are
/// obstacles already stay obstacles.
pub fn fill_random(grid: &mut Grid, rng: &mut SplitMix64, density: f64) {
    for iy in 0..grid.height() {
        for ix in 0..grid.width() {
            if rng.unit() < density {
                grid.set(ix, iy, true);
            }
        }
    }
}

/// A `side × side` grid at `resolution_m` (origin 0, 0) with each cell an obstacle with
/// probability `density`, from `seed` (see [`fill_random`]).
pub fn random_grid(side: usize, resolution_m: f64, density: f64, seed: u64) -> Grid {
    let mut rng = SplitMix64(seed);
    let mut grid = Grid::new(side, side, resolution_m, [0.0, 0.0]);
    fill_random(&mut grid, &mut rng, density);
    grid
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_first_numbers_of_seed_zero_are_splitmix64s() {
        let mut rng = SplitMix64::new(0);
        assert_eq!(rng.next_u64(), 0xE220_A839_7B1D_CDAF);
        assert_eq!(rng.next_u64(), 0x6E78_9E6A_A1B9_65F4);
    }

    #[test]
    fn unit_and_uniform_zero_one_agree_and_stay_below_one() {
        let (mut a, mut b) = (SplitMix64::new(9), SplitMix64::new(9));
        for _ in 0..1000 {
            let (u, v) = (a.unit(), b.uniform(0.0, 1.0));
            assert_eq!(u.to_bits(), v.to_bits());
            assert!((0.0..1.0).contains(&u));
        }
    }

    #[test]
    fn random_grid_is_determined_by_its_seed() {
        let a = random_grid(20, 0.5, 0.3, 4);
        assert_eq!(a, random_grid(20, 0.5, 0.3, 4));
        assert_ne!(a, random_grid(20, 0.5, 0.3, 5));
        let occupied = a.cells().iter().filter(|&&c| c).count();
        assert!((60..180).contains(&occupied), "{occupied} of 400");
    }
}
