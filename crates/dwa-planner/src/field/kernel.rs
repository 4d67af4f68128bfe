//! The query's inner kernel: the smallest squared distance from a point to a cell's four
//! inline slots, portable and with SSE2. The only `unsafe` of the field (the SSE2
//! intrinsics); both versions give the same bits.

use super::SLOTS;
#[cfg(not(all(target_arch = "x86_64", target_feature = "sse2")))]
use super::{max, min};

/// Minimum squared distance (cell units²) from (u, v) to the four interleaved slots `s`
/// (offsets from the cell, with (u, v) relative to it too).
#[cfg(not(all(target_arch = "x86_64", target_feature = "sse2")))]
#[inline(always)]
pub(super) fn slots_min2(s: [i8; 2 * SLOTS], u: f64, v: f64) -> f64 {
    let (u1, v1) = (u - 1.0, v - 1.0);
    let mut d2 = [0.0; SLOTS];
    for (k, d) in d2.iter_mut().enumerate() {
        let (a, b) = (f64::from(s[2 * k]), f64::from(s[2 * k + 1]));
        // Gap to the interval [a, a + 1]: max(a − u, u − a − 1, 0).
        let gx = max(max(a - u, u1 - a), 0.0);
        let gy = max(max(b - v, v1 - b), 0.0);
        *d = gx * gx + gy * gy;
    }
    min(min(d2[0], d2[1]), min(d2[2], d2[3]))
}

/// The same as the portable version above, written with SSE2 (the x86-64 baseline): the
/// bytes are widened with four shuffles and shifts for all eight, where the compiler would
/// widen them with a scalar shift and insert per slot. Each lane does the portable version's
/// operations in its order (`max`/`min` with the same operand order, `gx² + gy²`), so the
/// bits are the same.
#[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
#[inline(always)]
pub(super) fn slots_min2(s: [i8; 2 * SLOTS], u: f64, v: f64) -> f64 {
    use std::arch::x86_64::*;
    // SAFETY: these intrinsics need SSE2 only, which this build enables (the `cfg` above);
    // none of them touches memory.
    unsafe {
        let bytes = _mm_cvtsi64_si128(i64::from_le_bytes(s.map(|b| b as u8)));
        // Bytes to i16 (each byte doubled, then shifted down with its sign), then to i32.
        let halves = _mm_srai_epi16::<8>(_mm_unpacklo_epi8(bytes, bytes));
        let low = _mm_srai_epi32::<16>(_mm_unpacklo_epi16(halves, halves));
        let high = _mm_srai_epi32::<16>(_mm_unpackhi_epi16(halves, halves));
        // (a, b) of each slot as an f64 pair.
        let slots = [
            _mm_cvtepi32_pd(low),
            _mm_cvtepi32_pd(_mm_shuffle_epi32::<0b1110>(low)),
            _mm_cvtepi32_pd(high),
            _mm_cvtepi32_pd(_mm_shuffle_epi32::<0b1110>(high)),
        ];
        let point = _mm_set_pd(v, u);
        let point1 = _mm_sub_pd(point, _mm_set1_pd(1.0));
        let zero = _mm_setzero_pd();
        // `_mm_max_pd(x, y)` is `if x > y { x } else { y }` per lane, as `max` below.
        let d2 = slots.map(|ab| {
            let g = _mm_max_pd(
                _mm_max_pd(_mm_sub_pd(ab, point), _mm_sub_pd(point1, ab)),
                zero,
            );
            let g2 = _mm_mul_pd(g, g);
            _mm_add_sd(g2, _mm_unpackhi_pd(g2, g2))
        });
        // `_mm_min_sd(x, y)` is `if x < y { x } else { y }`, as `min` below.
        _mm_cvtsd_f64(_mm_min_sd(
            _mm_min_sd(d2[0], d2[1]),
            _mm_min_sd(d2[2], d2[3]),
        ))
    }
}
