//! The rollouts of the disc footprint: every candidate's clearance along its path from the
//! distance field, with brackets widened between lattice neighbours so that only the poses
//! that can still be a candidate's minimum are queried (the most promising one first).

use super::bracket::{min_of, select_min, widen_scaled, widen_two_scaled, BRACKET_MARGIN_M, WIDEN};
use super::Workspace;
use crate::cost;
use crate::field::DistanceField;
use crate::params::Params;
use crate::robot::Pose;

/// How far above the largest clearance that matters the capped distance queries reach.
pub(super) const CAP_HEADROOM_M: f64 = 0.25;

/// What the disc rollouts of one cycle need besides the workspace (which holds the lattice,
/// the path shapes and the spreads).
pub(super) struct DiscRollouts<'a> {
    pub field: &'a DistanceField,
    pub params: &'a Params,
    pub pose: Pose,
    pub steps: usize,
    /// Exact clearances for every candidate (capture), else only what can matter.
    pub capture: bool,
    /// The disc's radius.
    pub radius: f64,
    /// Clearances at or above this are not resolved further.
    pub clearance_cap: f64,
    /// `clearance_cap + radius`: the distance queries' cap.
    pub distance_cap: f64,
}

impl DiscRollouts<'_> {
    /// Writes every candidate's clearance, endpoint, collision and admissibility into `ws`
    /// and returns the number of admissible candidates and of distance queries.
    ///
    /// Each pose's clearance is bracketed [lo, hi] before it is queried, from the same pose
    /// of the lattice neighbours (previous v, previous ω; the seed candidate has none and
    /// uses its own last query), widened by how far apart the poses can be (the distance is
    /// 1-Lipschitz). The pose with the lowest upper bracket is queried first, then every pose
    /// whose lower bracket still reaches below the bound (the smallest clearance found, or the
    /// clearance beyond which nothing changes). So the minimum below that clearance is exact,
    /// the same as querying every pose. A candidate whose clearance is certainly too small
    /// for Va stops early: it is inadmissible either way.
    #[inline(always)]
    pub(super) fn evaluate(&self, ws: &mut Workspace) -> (usize, usize) {
        let p = self.params;
        let pose = self.pose;
        let steps = self.steps;
        let capture = self.capture;
        let radius = self.radius;
        let clearance_cap = self.clearance_cap;
        let distance_cap = self.distance_cap;
        let field = self.field;
        let (nv, nw) = (ws.v.len(), ws.omega.len());
        let dt = p.dt_s;
        let mut admissible_count = 0usize;
        let mut queries = 0usize;
        let mut vdt_prev = 0.0f64;
        let query = |x: f64, y: f64| {
            if capture {
                field.distance_m(x, y)
            } else {
                field.distance_capped_m(x, y, distance_cap)
            }
        };
        // Per candidate: the clearance beyond which nothing changes, and the clearance below
        // which it is certainly inadmissible (Va), so that its exact value no longer matters
        // (except when captured).
        let row_limits = |v: f64, omega: f64| {
            if capture {
                (f64::INFINITY, f64::NEG_INFINITY)
            } else {
                (
                    cost::clearance_that_matters_m(v, omega, p),
                    cost::admissible_clearance_m(v, omega, p) * (1.0 - 1e-9) - 1e-9,
                )
            }
        };
        let per_omega = p.angular_admissibility;
        for iv in 0..nv {
            let v = ws.v[iv];
            let vdt = v * dt;
            let own_step = vdt.abs() * WIDEN;
            let dv_scale = (vdt - vdt_prev).abs() * WIDEN;
            // Without the angular part of Va, neither limit depends on ω: once per row.
            let row = row_limits(v, 0.0);
            for iw in 0..nw {
                let i = iv * nw + iw;
                let omega = ws.omega[iw];
                let base = iw * steps;
                let (need, too_fast_below) = if per_omega { row_limits(v, omega) } else { row };
                let mut known_inadmissible = false;
                let shape_x = &ws.shape_x[iw..];
                let shape_y = &ws.shape_y[iw..];
                let (row_before, row_rest) = ws.row_lo.split_at_mut(base);
                let (hi_before, hi_rest) = ws.row_hi.split_at_mut(base);
                let lo = &mut row_rest[..steps];
                let hi = &mut hi_rest[..steps];
                let mut min_c = f64::INFINITY;
                let mut collided = false;
                let mut bound = need;
                if iv == 0 && iw == 0 {
                    // The seed: no neighbour yet, only its own queries bound the poses
                    // that follow them (each step moves at most `own_step`).
                    let mut own_lo = f64::NEG_INFINITY;
                    for k in 0..steps {
                        if own_lo - BRACKET_MARGIN_M > bound {
                            lo[k] = own_lo;
                            hi[k] = f64::INFINITY;
                        } else {
                            queries += 1;
                            let d = query(
                                pose.x + vdt * shape_x[k * nw],
                                pose.y + vdt * shape_y[k * nw],
                            );
                            if d >= distance_cap {
                                own_lo = clearance_cap;
                                lo[k] = clearance_cap;
                                hi[k] = f64::INFINITY;
                            } else {
                                let c = d - radius;
                                own_lo = c;
                                lo[k] = c;
                                hi[k] = c;
                                min_c = min_c.min(c);
                                bound = bound.min(c);
                                collided |= c <= 0.0;
                            }
                        }
                        own_lo -= own_step;
                    }
                } else {
                    let omega_scale = if iw > 0 {
                        own_step * (omega - ws.omega[iw - 1]).abs() * dt * WIDEN
                    } else {
                        0.0
                    };
                    let best_hi = if iv == 0 {
                        widen_scaled(
                            lo,
                            hi,
                            &row_before[base - steps..],
                            &hi_before[base - steps..],
                            &ws.spread_omega[..],
                            omega_scale,
                        )
                    } else if iw == 0 {
                        widen_scaled(
                            lo,
                            hi,
                            &ws.prev_lo[base..base + steps],
                            &ws.prev_hi[base..base + steps],
                            &ws.spread_v[..],
                            dv_scale,
                        )
                    } else {
                        // Both neighbours, previous v and previous ω: the intersection of
                        // their brackets is tighter than either.
                        widen_two_scaled(
                            lo,
                            hi,
                            [&ws.prev_lo[base..base + steps], &row_before[base - steps..]],
                            [&ws.prev_hi[base..base + steps], &hi_before[base - steps..]],
                            [&ws.spread_v[..], &ws.spread_omega[..]],
                            [dv_scale, omega_scale],
                        )
                    };
                    bound = select_min(bound, best_hi);
                    let probe = Probe {
                        field,
                        capture,
                        x0: pose.x,
                        y0: pose.y,
                        vdt,
                        shape_x,
                        shape_y,
                        nw,
                        radius,
                        distance_cap,
                        clearance_cap,
                    };
                    // The pose with the lowest upper bracket first: it is most likely the
                    // minimum, and its value lets most others be skipped.
                    let mut first = None;
                    known_inadmissible = best_hi < too_fast_below;
                    if !known_inadmissible && best_hi < bound + BRACKET_MARGIN_M {
                        if let Some(k) = hi.iter().position(|&h| h == best_hi) {
                            if let Some(c) = probe.resolve(k, lo, hi, &mut queries) {
                                min_c = c;
                                bound = select_min(bound, c);
                                known_inadmissible = c < too_fast_below;
                            }
                            first = Some(k);
                        }
                    }
                    // Then every other pose that can still reach below the bound (a rarely
                    // taken, well predicted branch per pose).
                    let threshold = bound + BRACKET_MARGIN_M;
                    // Most often none is left: one vectorised minimum says so (not needed
                    // once the candidate is known to be inadmissible).
                    let lowest_other = match first {
                        _ if known_inadmissible => f64::INFINITY,
                        Some(k) => {
                            let kept = lo[k];
                            lo[k] = f64::INFINITY;
                            let lowest = min_of(lo);
                            lo[k] = kept;
                            lowest
                        }
                        None => min_of(lo),
                    };
                    let first = first.unwrap_or(usize::MAX);
                    let rest = if lowest_other <= threshold { steps } else { 0 };
                    // A pose found lower lowers the bar for the poses after it.
                    let mut threshold = threshold;
                    for k in 0..rest {
                        if lo[k] <= threshold && k != first {
                            if let Some(c) = probe.resolve(k, lo, hi, &mut queries) {
                                min_c = min_c.min(c);
                                threshold = select_min(threshold, c + BRACKET_MARGIN_M);
                            }
                        }
                    }
                    // An upper bracket at or below 0 is a certain collision.
                    collided = min_c <= 0.0 || best_hi <= 0.0;
                    min_c = min_c.min(best_hi);
                }
                let clearance = min_c.min(need);
                ws.clearance[i] = clearance;
                ws.end_x[i] = pose.x + vdt * shape_x[(steps - 1) * nw];
                ws.end_y[i] = pose.y + vdt * shape_y[(steps - 1) * nw];
                ws.colliding[i] = collided;
                let ok =
                    !known_inadmissible && !collided && cost::admissible(clearance, v, omega, p);
                ws.admissible[i] = ok;
                admissible_count += ok as usize;
            }
            std::mem::swap(&mut ws.prev_lo, &mut ws.row_lo);
            std::mem::swap(&mut ws.prev_hi, &mut ws.row_hi);
            vdt_prev = vdt;
        }
        (admissible_count, queries)
    }
}

/// What a candidate needs to resolve the clearance of one of its poses.
struct Probe<'a> {
    field: &'a DistanceField,
    capture: bool,
    x0: f64,
    y0: f64,
    vdt: f64,
    /// The path shape of the candidate's ω: `shape_x[k * nw]` is S_k.
    shape_x: &'a [f64],
    shape_y: &'a [f64],
    nw: usize,
    radius: f64,
    distance_cap: f64,
    clearance_cap: f64,
}

impl Probe<'_> {
    /// Makes the bracket of pose `k` exact and returns the clearance, or records the cap as
    /// its lower bracket and returns `None` when the distance is beyond the cap.
    #[inline(always)]
    fn resolve(
        &self,
        k: usize,
        lo: &mut [f64],
        hi: &mut [f64],
        queries: &mut usize,
    ) -> Option<f64> {
        if lo[k] == hi[k] {
            // Already exact (a neighbour at the same position).
            return Some(lo[k]);
        }
        *queries += 1;
        let x = self.x0 + self.vdt * self.shape_x[k * self.nw];
        let y = self.y0 + self.vdt * self.shape_y[k * self.nw];
        let d = if self.capture {
            self.field.distance_m(x, y)
        } else {
            self.field.distance_capped_m(x, y, self.distance_cap)
        };
        if d >= self.distance_cap {
            // Capped: only a lower bound, and one that no longer matters.
            lo[k] = self.clearance_cap;
            None
        } else {
            let c = d - self.radius;
            lo[k] = c;
            hi[k] = c;
            Some(c)
        }
    }
}
