//! Clearance brackets: a pose's clearance bounded `[lo, hi]` from the same pose of a
//! lattice neighbour, widened by how far apart the two poses can be (the clearance is
//! 1-Lipschitz in the footprint's motion). Shared by the disc and the polygon rollouts.
//!
//! Two forms, for the two ways the rollouts know their spreads: the disc rollouts scale one
//! per-step spread table by a per-candidate factor ([`widen_scaled`], [`widen_two_scaled`]);
//! the polygon rollouts table each pose's spread already scaled ([`widen_spread`]), because
//! their spreads also carry the footprint's turn. The operations, and so the bits, are those
//! each rollout needs; no form is written twice.

use crate::geometry::{fmax, fmin};

/// Relative widening of step lengths and pose distances, so that rounding can only make the
/// brackets looser.
pub(super) const WIDEN: f64 = 1.0 + 1e-12;
/// A pose is skipped only if its lower bracket is above the bound by this much (metres), far
/// more than the rounding of any bracket.
pub(super) const BRACKET_MARGIN_M: f64 = 1e-9;

/// Writes the brackets `[src_lo − scale·spread, src_hi + scale·spread]` into `lo`, `hi`
/// (all of one length) and returns the smallest upper bracket.
#[inline]
pub(super) fn widen_scaled(
    lo: &mut [f64],
    hi: &mut [f64],
    src_lo: &[f64],
    src_hi: &[f64],
    spread: &[f64],
    scale: f64,
) -> f64 {
    let n = lo.len();
    let (hi, src_lo, src_hi, spread) = (&mut hi[..n], &src_lo[..n], &src_hi[..n], &spread[..n]);
    for k in 0..n {
        let widen = scale * spread[k];
        lo[k] = src_lo[k] - widen;
        hi[k] = src_hi[k] + widen;
    }
    min_of(hi)
}

/// Like [`widen_scaled`] for two neighbours at once: the intersection of both widened
/// brackets.
#[inline]
pub(super) fn widen_two_scaled(
    lo: &mut [f64],
    hi: &mut [f64],
    src_lo: [&[f64]; 2],
    src_hi: [&[f64]; 2],
    spread: [&[f64]; 2],
    scale: [f64; 2],
) -> f64 {
    let n = lo.len();
    let hi = &mut hi[..n];
    let (a_lo, a_hi, a_spread) = (&src_lo[0][..n], &src_hi[0][..n], &spread[0][..n]);
    let (b_lo, b_hi, b_spread) = (&src_lo[1][..n], &src_hi[1][..n], &spread[1][..n]);
    for k in 0..n {
        let wa = scale[0] * a_spread[k];
        let wb = scale[1] * b_spread[k];
        let (la, lb) = (a_lo[k] - wa, b_lo[k] - wb);
        let (ha, hb) = (a_hi[k] + wa, b_hi[k] + wb);
        lo[k] = if la > lb { la } else { lb };
        hi[k] = if ha < hb { ha } else { hb };
    }
    min_of(hi)
}

/// The minimum of a slice (infinity when empty), as four independent running minima so that
/// the reduction is not one long dependency chain.
#[inline]
pub(super) fn min_of(values: &[f64]) -> f64 {
    let mut best = [f64::INFINITY; 4];
    let mut chunks = values.chunks_exact(4);
    for c in &mut chunks {
        for lane in 0..4 {
            best[lane] = if c[lane] < best[lane] {
                c[lane]
            } else {
                best[lane]
            };
        }
    }
    for &h in chunks.remainder() {
        best[0] = if h < best[0] { h } else { best[0] };
    }
    select_min(select_min(best[0], best[1]), select_min(best[2], best[3]))
}

/// The smaller of two numbers that are not NaN: one `minsd`, a shorter dependency than
/// [`f64::min`] (which also handles NaN) on the path from one candidate to the next.
#[inline(always)]
pub(super) fn select_min(a: f64, b: f64) -> f64 {
    if b < a {
        b
    } else {
        a
    }
}

/// Writes a candidate's brackets from its neighbours' (`a`, and `b` when both exist), each
/// widened by how far their poses can be (`spread_*`): `lo = max(a_lo − sa, b_lo − sb)`,
/// `hi = min(a_hi + sa, b_hi + sb)`, and returns the smallest `hi`. Branch-free (brackets are
/// never NaN), in blocks of four poses as arrays (packed operations, no bounds checks),
/// whose lanes keep four independent minima, not one chain of dependent compares; the same
/// operations in any order give the same values.
#[inline(always)]
#[allow(clippy::type_complexity)]
pub(super) fn widen_spread(
    out: (&mut [f64], &mut [f64]),
    a: (&[f64], &[f64]),
    spread_a: &[f64],
    b: Option<((&[f64], &[f64]), &[f64])>,
) -> f64 {
    const L: usize = 4;
    let n = out.0.len();
    let (lo, hi) = (out.0, &mut out.1[..n]);
    let (a_lo, a_hi, sa) = (&a.0[..n], &a.1[..n], &spread_a[..n]);
    // With no second neighbour, one that changes nothing: fmax(x, −∞) = x, fmin(x, +∞) = x.
    let (b_lo, b_hi, sb): (&[f64], &[f64], &[f64]) = match b {
        Some(((b_lo, b_hi), sb)) => (&b_lo[..n], &b_hi[..n], &sb[..n]),
        None => (&[], &[], &[]),
    };
    let two = !b_lo.is_empty();
    let mut lanes = [f64::INFINITY; L];
    let blocks = n / L * L;
    let mut k = 0;
    while k < blocks {
        let (mut l, mut h) = ([0.0; L], [0.0; L]);
        for j in 0..L {
            l[j] = a_lo[k + j] - sa[k + j];
            h[j] = a_hi[k + j] + sa[k + j];
        }
        if two {
            for j in 0..L {
                l[j] = fmax(l[j], b_lo[k + j] - sb[k + j]);
                h[j] = fmin(h[j], b_hi[k + j] + sb[k + j]);
            }
        }
        lo[k..k + L].copy_from_slice(&l);
        hi[k..k + L].copy_from_slice(&h);
        for j in 0..L {
            lanes[j] = fmin(lanes[j], h[j]);
        }
        k += L;
    }
    for k in blocks..n {
        let (mut l, mut h) = (a_lo[k] - sa[k], a_hi[k] + sa[k]);
        if two {
            l = fmax(l, b_lo[k] - sb[k]);
            h = fmin(h, b_hi[k] + sb[k]);
        }
        lo[k] = l;
        hi[k] = h;
        lanes[k - blocks] = fmin(lanes[k - blocks], h);
    }
    fmin(fmin(lanes[0], lanes[1]), fmin(lanes[2], lanes[3]))
}
