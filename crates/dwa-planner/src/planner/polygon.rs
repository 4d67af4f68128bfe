//! The rollouts of a polygon footprint: every candidate's clearance along its path, exact
//! where it can matter, from brackets widened between lattice neighbours and exact
//! footprint queries ([`FootprintShape::clearance_near_m`]) for the poses that can still
//! be a candidate's minimum.
//!
//! Each pose's clearance is 1-Lipschitz in how far the footprint's points move. Before
//! querying, a pose also tries a directional lower bound from the neighbours' lists (and
//! from the last queried pose of its own rollout): along each listed square's separating
//! axis the gap changes by the centres' offset along that axis, less R times the turn, so a
//! pose that moves along a wall keeps its gap, which the isotropic spreads cannot see.

use super::bracket::{widen_spread, BRACKET_MARGIN_M, WIDEN};
use crate::cost;
use crate::field::DistanceField;
use crate::footprint::{scratch_masks_start, GridView, Near, RowMasks};
use crate::geometry::{fmax, fmin};
use crate::grid::Grid;
use crate::params::Params;
use crate::robot::{FootprintShape, Pose};

/// What the planner's footprint rollouts of one cycle need: the lattice, the shared path
/// shapes (`shape_x[k * nw + iw]` is S_k of ω sample `iw`, pose k = p0 + v·dt·S_k) and the
/// world.
pub(super) struct Rollouts<'a> {
    pub shape: &'a FootprintShape,
    pub grid: &'a Grid,
    pub field: &'a DistanceField,
    pub pose: Pose,
    pub v: &'a [f64],
    pub omega: &'a [f64],
    pub shape_x: &'a [f64],
    pub shape_y: &'a [f64],
    pub steps: usize,
    pub params: &'a Params,
    /// Exact clearances for every candidate (capture), else only what can matter.
    pub capture: bool,
}

/// Per-candidate results of [`Rollouts::evaluate`], lattice order.
pub(super) struct RolloutOut<'a> {
    pub clearance: &'a mut [f64],
    pub end_x: &'a mut [f64],
    pub end_y: &'a mut [f64],
    pub colliding: &'a mut [bool],
    pub admissible: &'a mut [bool],
}

/// Reused buffers of the footprint rollouts (no allocation once grown).
#[derive(Clone, Debug, Default)]
pub(crate) struct Scratch {
    /// The placed polygon of the pose being queried (packed, see [`Packed`]).
    pub(crate) vertices: Vec<[f64; 2]>,
    /// Clearance brackets of every pose of the current and the previous v row
    /// (`iw * steps + k`).
    lo: Vec<f64>,
    hi: Vec<f64>,
    prev_lo: Vec<f64>,
    prev_hi: Vec<f64>,
    /// `(sin, cos)` of the heading of pose k of ω sample iw (`iw * steps + k`), NaN until
    /// first needed: every v shares the headings, so each is computed once per cycle.
    rot: Vec<[f64; 2]>,
    /// What each pose's query learnt (current and previous v row, like the brackets).
    near: Vec<Near>,
    prev_near: Vec<Near>,
    /// Their thresholds (`−∞`: nothing known), apart so that forgetting is dense stores.
    near_t: Vec<f64>,
    prev_near_t: Vec<f64>,
    /// How far pose k's points can be from pose k of the previous v (this v row) and of
    /// the previous ω (this row and Δω): `spread_v[k]`, `spread_w[k]`.
    spread_v: Vec<f64>,
    spread_w: Vec<f64>,
    /// The angular parts of each ω sample's needed and admissible clearance.
    need_w: Vec<f64>,
    adm_w: Vec<f64>,
    /// The grid's occupancy bits near the robot, for the queries' scans.
    row_masks: RowMasks,
    /// The heading of pose k of ω sample iw (`iw * steps + k`), summed step by step as
    /// `step_pose` does (every v shares them).
    headings: Vec<f64>,
}

/// How far above a candidate's running bound a query still looks for the exact value
/// (metres): a pose proved only "above the limit" gives its neighbours that limit as lower
/// bracket, and their bounds differ a little from this candidate's.
const QUERY_HEADROOM_M: f64 = 0.15;

impl Rollouts<'_> {
    /// The sine and cosine of heading `headings[slot]` (cached per cycle in `rot`).
    #[inline]
    fn rotation(rot: &mut [[f64; 2]], headings: &[f64], slot: usize) -> [f64; 2] {
        let cached = &mut rot[slot];
        if cached[0].is_nan() {
            let (s, c) = headings[slot].sin_cos();
            *cached = [s, c];
        }
        *cached
    }

    /// Clearance, endpoint, collision and admissibility of every candidate; returns the
    /// number of admissible candidates and of clearance queries.
    ///
    /// Every pose carries a bracket `[lo, hi]` of its clearance. The clearance of a set is
    /// 1-Lipschitz in how far its points move, and no point of the footprint moves more than:
    /// - from pose k to pose k + 1 of one rollout: `|v|·dt + R·|ω|·dt` (R the circumradius);
    /// - from pose k of the previous v (same ω, same headings): `|Δv|·dt·(k+1)`;
    /// - from pose k of the previous ω (same v): `|v|·dt·|Δω|·dt·k(k+1)/2` for the centre plus
    ///   `R·(k+1)·|Δω|·dt` for the turn.
    ///
    /// A pose is queried only when its lower bracket reaches below the clearance that can
    /// still matter (the bound), so the minimum below it is exact, as if every pose were
    /// queried. A query asks only for `min(clearance, bound + headroom)`: exact below that
    /// limit, else a proof that the pose is no nearer than the limit (its new lower
    /// bracket).
    pub(crate) fn evaluate(&self, out: RolloutOut<'_>, scratch: &mut Scratch) -> (usize, usize) {
        let p = self.params;
        let dt = p.dt_s;
        let nw = self.omega.len();
        let steps = self.steps;
        let r = self.shape.circumradius_m();
        let m = nw * steps;
        for buffer in [
            &mut scratch.lo,
            &mut scratch.hi,
            &mut scratch.prev_lo,
            &mut scratch.prev_hi,
        ] {
            buffer.resize(m, 0.0);
        }
        scratch.spread_v.resize(steps, 0.0);
        scratch.spread_w.resize(steps, 0.0);
        scratch.rot.clear();
        scratch.rot.resize(m, [f64::NAN; 2]);
        // No reset: every pose of a row writes its slot before anything reads it (the
        // previous row's only from the second row on), and the lists are large.
        for buffer in [&mut scratch.near, &mut scratch.prev_near] {
            buffer.resize(m, Near::NONE);
        }
        for buffer in [&mut scratch.near_t, &mut scratch.prev_near_t] {
            buffer.resize(m, f64::NEG_INFINITY);
        }
        // One cap for every query of the cycle, above what any candidate needs (with
        // headroom).
        let query_cap = match (
            self.v.first(),
            self.v.last(),
            self.omega.first(),
            self.omega.last(),
        ) {
            (Some(&v0), Some(&v1), Some(&w0), Some(&w1)) if !self.capture => {
                let mut cap = 0.0f64;
                for v in [v0, v1] {
                    for w in [w0, w1] {
                        cap = cap.max(cost::clearance_that_matters_m(v, w, p));
                    }
                }
                cap + 0.25
            }
            _ => f64::INFINITY,
        };
        // The buffers as separate borrows, so that the loops keep them in registers.
        let Scratch {
            vertices,
            lo: row_lo,
            hi: row_hi,
            prev_lo,
            prev_hi,
            rot: rot_cache,
            near,
            prev_near,
            near_t,
            prev_near_t: prev_t,
            spread_v: spread_v_table,
            spread_w: spread_w_table,
            need_w,
            adm_w,
            row_masks,
            headings,
        } = scratch;
        // Every pose's heading, once per cycle: pose k carries the heading after k + 1 steps,
        // the same sums in the same order as the rollouts, and no chain of additions waits
        // in front of a query.
        headings.clear();
        for &omega in self.omega {
            let mut heading = self.pose.heading_rad;
            headings.extend((0..steps).map(|_| {
                heading += omega * dt;
                heading
            }));
        }
        let grid_view = GridView::new(self.grid);
        // The occupancy window: 64 columns about the robot (every scan near it).
        let robot_col = (self.pose.x - grid_view.origin[0]) * grid_view.inv_res;
        // A conversion saturates (and maps NaN to 0): any column is correct, a scan outside
        // the window reads the cells.
        scratch_masks_start(row_masks, self.grid, robot_col as usize);
        // What a candidate needs is the larger of a linear part (of v) and an angular part
        // (of ω): `clearance_that_matters_m(v, ω) = max(its value at (v, 0), at (0, ω))`,
        // and the same for `admissible_clearance_m` (each is a max of a floor, a v term and
        // an ω term, and the terms at 0 are at most the others), so the divisions are made
        // once per v and once per ω, not per candidate: the same values.
        need_w.clear();
        need_w.extend(
            self.omega
                .iter()
                .map(|&w| cost::clearance_that_matters_m(0.0, w, p)),
        );
        adm_w.clear();
        adm_w.extend(
            self.omega
                .iter()
                .map(|&w| cost::admissible_clearance_m(0.0, w, p)),
        );
        let mut admissible_count = 0;
        let mut queries = 0;
        let mut vdt_prev = 0.0f64;
        for (iv, &v) in self.v.iter().enumerate() {
            let vdt = v * dt;
            let dv = (vdt - vdt_prev).abs() * WIDEN;
            // The linear parts of what each candidate of this row needs (see `need_w`).
            let (need_v, adm_v) = (
                cost::clearance_that_matters_m(v, 0.0, p),
                cost::admissible_clearance_m(v, 0.0, p),
            );
            // Through i32 (a pose index is small): a packed conversion, where usize to f64
            // takes a sequence of instructions; the same values.
            for (k, out) in spread_v_table[..steps].iter_mut().enumerate() {
                *out = dv * ((k + 1) as i32) as f64;
            }
            // The Δω that the ω-spread table holds (none yet in this row).
            let mut table_dw = f64::NAN;
            for (iw, &omega) in self.omega.iter().enumerate() {
                let i = iv * nw + iw;
                let (need, too_fast_below) = if self.capture {
                    (f64::INFINITY, f64::NEG_INFINITY)
                } else {
                    (
                        need_v.max(need_w[iw]),
                        adm_v.max(adm_w[iw]) * (1.0 - 1e-9) - 1e-9,
                    )
                };
                // The neighbours' brackets, widened by how far their poses can be.
                let dw = if iw > 0 {
                    (omega - self.omega[iw - 1]).abs() * dt * WIDEN
                } else {
                    0.0
                };
                let base = iw * steps;
                // How far pose k's points can be from pose k of each neighbour.
                // Through i32 (a pose index is small): a packed conversion, where usize to
                // f64 takes a sequence of instructions; the same values.
                // `(|v|·dt·Δω·dt·k(k+1)/2 + R·(k+1)·Δω·dt)`, factored as (k+1)·(a·k + b): fewer
                // products, rounding covered by WIDEN. Tabled once per v row and Δω (the ω
                // samples are evenly spaced, so once per row): the same values.
                if iw > 0 && dw.to_bits() != table_dw.to_bits() {
                    let (spread_a, spread_b) = (vdt.abs() * dw * 0.5, r * dw);
                    for (k, out) in spread_w_table[..steps].iter_mut().enumerate() {
                        let kf = ((k + 1) as i32) as f64;
                        *out = kf * (spread_a * (kf - 1.0) + spread_b) * WIDEN;
                    }
                    table_dw = dw;
                }
                let spread_v_table = &spread_v_table[..steps];
                let spread_w_table = &spread_w_table[..steps];
                let spread_v = |k: usize| spread_v_table[k];
                let spread_w = |k: usize| spread_w_table[k];
                // This candidate's brackets, written straight into its row slots (the loop
                // below tightens them in place): the neighbours' brackets widened by how far
                // their poses can be, in one branch-free pass (brackets are never NaN), and the
                // smallest upper bracket in four independent lanes, not one chain of 30
                // dependent compares. The same operations as separate passes (the previous v
                // first, then the previous ω): the same values.
                let best_hi = {
                    let (left_lo, cand_lo) = row_lo.split_at_mut(base);
                    let (left_hi, cand_hi) = row_hi.split_at_mut(base);
                    let cand = (&mut cand_lo[..steps], &mut cand_hi[..steps]);
                    let prev = (&prev_lo[base..base + steps], &prev_hi[base..base + steps]);
                    let left = (
                        &left_lo[base.saturating_sub(steps)..],
                        &left_hi[base.saturating_sub(steps)..],
                    );
                    match (iv > 0, iw > 0) {
                        (true, true) => {
                            widen_spread(cand, prev, spread_v_table, Some((left, spread_w_table)))
                        }
                        (true, false) => widen_spread(cand, prev, spread_v_table, None),
                        // fmax(−∞, x) = x and fmin(+∞, x) = x.
                        (false, true) => widen_spread(cand, left, spread_w_table, None),
                        (false, false) => {
                            cand.0.fill(f64::NEG_INFINITY);
                            cand.1.fill(f64::INFINITY);
                            f64::INFINITY
                        }
                    }
                };
                // What pose k (centre at `centre`) inherits from its neighbours' queries: the
                // list with the higher threshold, and the better directional lower bound.
                // Pose k of the previous v has the same heading; of the previous ω, one
                // turned by (k + 1)·Δω·dt.
                // Which list it inherits is named, not copied: (source, spread, turn), the
                // source 1 for the previous v, 2 for the previous ω, 0 for none.
                // The thresholds are read from their dense arrays first: the lists only when
                // there is one.
                let inherit = |(prev_t, prev_near): (&[f64], &[Near]),
                               (near_t, near): (&[f64], &[Near]),
                               k: usize,
                               centre: [f64; 2]| {
                    let (mut from, mut t, mut lo) =
                        ((0u8, 0.0, 0.0), f64::NEG_INFINITY, f64::NEG_INFINITY);
                    if iv > 0 {
                        let (src_t, spread) = (prev_t[base + k], spread_v(k));
                        if src_t > f64::NEG_INFINITY {
                            let src = &prev_near[base + k];
                            lo = src.lower_bound_m(src_t, spread, 0.0, centre, r);
                            t = src_t - spread;
                            from = (1, spread, 0.0);
                        }
                    }
                    if iw > 0 {
                        let (src_t, spread) = (near_t[base - steps + k], spread_w(k));
                        if src_t > f64::NEG_INFINITY {
                            let src = &near[base - steps + k];
                            let turn = f64::from((k + 1) as u32) * dw;
                            lo = fmax(lo, src.lower_bound_m(src_t, spread, turn, centre, r));
                            if src_t - spread > t {
                                from = (2, spread, turn);
                            }
                        }
                    }
                    (from, lo)
                };
                let step = (vdt.abs() + r * (omega * dt).abs()) * WIDEN;
                let mut bound = need.min(best_hi);
                let mut min_c = f64::INFINITY;
                let mut own_lo = f64::NEG_INFINITY;
                // An upper bracket at or below 0 is a certain collision; one below what Va
                // needs, a certain refusal: nothing to query either way.
                let mut collided = best_hi <= 0.0;
                let mut too_fast = best_hi < too_fast_below;
                let limit = |bound: f64| fmin((bound + QUERY_HEADROOM_M) * WIDEN, query_cap);
                // The pose queried before the pass below (its list is its own).
                let (mut first, mut first_t) = (usize::MAX, f64::NEG_INFINITY);
                // The pose with the lowest upper bracket first: most likely the minimum, its
                // value lets most others be skipped.
                if best_hi.is_finite() && !collided && !too_fast {
                    if let Some(k) = row_hi[base..base + steps]
                        .iter()
                        .position(|&h| h == best_hi)
                    {
                        let centre = [
                            self.pose.x + vdt * self.shape_x[k * nw + iw],
                            self.pose.y + vdt * self.shape_y[k * nw + iw],
                        ];
                        let rot = Self::rotation(rot_cache, headings, base + k);
                        queries += 1;
                        // Its upper bracket is below the limit, so this is exact.
                        let lim = limit(bound);
                        first = k;
                        let (from, _) = inherit((prev_t, prev_near), (near_t, near), k, centre);
                        let (done, row) = near.split_at_mut(base);
                        let known = match from.0 {
                            1 => (&prev_near[base + k], prev_t[base + k]),
                            2 => (&done[base - steps + k], near_t[base - steps + k]),
                            _ => (&Near::NONE, f64::NEG_INFINITY),
                        };
                        let (c, found_t) = self.shape.clearance_near_m(
                            &grid_view,
                            self.field,
                            centre,
                            rot,
                            lim,
                            known,
                            from.1,
                            &mut row[k],
                            vertices,
                            row_masks,
                        );
                        near_t[base + k] = found_t;
                        first_t = found_t;
                        // The pass below finds an exact bracket closed.
                        if c < lim {
                            row_lo[base + k] = c;
                            row_hi[base + k] = c;
                            min_c = fmin(min_c, c);
                            bound = fmin(bound, c);
                            collided = c <= 0.0;
                            too_fast = c < too_fast_below;
                        } else {
                            row_lo[base + k] = fmax(row_lo[base + k], lim);
                        }
                    }
                }
                // The poses before the first that the loop below would query or measure: each
                // keeps its neighbours' brackets (no query yet, so no bound of its own), already
                // in place, so the loop starts past them.
                let k0 = if collided || too_fast {
                    0
                } else {
                    row_lo[base..base + steps]
                        .iter()
                        .zip(&row_hi[base..base + steps])
                        .position(|(&lo, &hi)| !(lo - BRACKET_MARGIN_M > bound || lo == hi))
                        .unwrap_or(steps)
                };
                // Their lists forgotten (but the first pose's, which is its own).
                near_t[base..base + k0].fill(f64::NEG_INFINITY);
                if first < k0 {
                    near_t[base + first] = first_t;
                }
                // The last pose of this rollout that was queried (its slot), and how far the
                // poses since can have moved and turned from it.
                // (`usize::MAX`: none yet; the distances are kept up from any start, and only
                // read from the first query on, which resets them.)
                let (mut own, mut own_spread, mut own_turn) = (usize::MAX, 0.0, 0.0);
                let turn_step = (omega * dt).abs() * WIDEN;
                let mut k = k0;
                while k < steps && !collided && !too_fast {
                    own_spread += step;
                    own_turn += turn_step;
                    let lo = fmax(row_lo[base + k], own_lo);
                    let hi = row_hi[base + k];
                    if lo - BRACKET_MARGIN_M > bound || lo == hi {
                        row_lo[base + k] = lo;
                        if k != first {
                            near_t[base + k] = f64::NEG_INFINITY;
                        }
                        own_lo -= step;
                        k += 1;
                        continue;
                    }
                    let centre = [
                        self.pose.x + vdt * self.shape_x[k * nw + iw],
                        self.pose.y + vdt * self.shape_y[k * nw + iw],
                    ];
                    let (from, mut lo_dir) =
                        inherit((prev_t, prev_near), (near_t, near), k, centre);
                    if own != usize::MAX {
                        let own_bound =
                            near[own].lower_bound_m(near_t[own], own_spread, own_turn, centre, r);
                        lo_dir = fmax(lo_dir, own_bound);
                    }
                    let lo = fmax(lo, lo_dir);
                    if lo - BRACKET_MARGIN_M > bound {
                        // The neighbours' gaps along their axes clear the bound.
                        row_lo[base + k] = lo;
                        // The inherited list, moved to this pose.
                        let (list, t) = match from.0 {
                            1 => (&prev_near[base + k], prev_t[base + k]),
                            2 => (&near[base - steps + k], near_t[base - steps + k]),
                            _ => (&Near::NONE, f64::NEG_INFINITY),
                        };
                        near[base + k] = list.moved(from.1, from.2);
                        near_t[base + k] = t - from.1;
                        own_lo = lo - step;
                        k += 1;
                        continue;
                    }
                    let rot = Self::rotation(rot_cache, headings, base + k);
                    queries += 1;
                    // min(exact, limit): exact wherever it is below what can matter.
                    let lim = limit(bound);
                    // The inherited list, borrowed (not copied) beside this pose's slot.
                    let (done, row) = near.split_at_mut(base);
                    let known = match from.0 {
                        1 => (&prev_near[base + k], prev_t[base + k]),
                        2 => (&done[base - steps + k], near_t[base - steps + k]),
                        _ => (&Near::NONE, f64::NEG_INFINITY),
                    };
                    let (c, found_t) = self.shape.clearance_near_m(
                        &grid_view,
                        self.field,
                        centre,
                        rot,
                        lim,
                        known,
                        from.1,
                        &mut row[k],
                        vertices,
                        row_masks,
                    );
                    near_t[base + k] = found_t;
                    if c < lim {
                        row_lo[base + k] = c;
                        row_hi[base + k] = c;
                        min_c = fmin(min_c, c);
                        bound = fmin(bound, c);
                        collided = c <= 0.0;
                        too_fast = c < too_fast_below;
                        own_lo = c - step;
                    } else {
                        // (The upper bracket stays.)
                        row_lo[base + k] = fmax(lo, lim);
                        own_lo = lim - step;
                    }
                    (own, own_spread, own_turn) = (base + k, 0.0, 0.0);
                    k += 1;
                }
                // Poses not reached keep their neighbours' brackets (already in place).
                near_t[base + k..base + steps].fill(f64::NEG_INFINITY);
                if (k..steps).contains(&first) {
                    near_t[base + first] = first_t;
                }
                let clearance = min_c.min(best_hi).min(need);
                out.clearance[i] = clearance;
                out.end_x[i] = self.pose.x + vdt * self.shape_x[(steps - 1) * nw + iw];
                out.end_y[i] = self.pose.y + vdt * self.shape_y[(steps - 1) * nw + iw];
                out.colliding[i] = collided;
                let ok = !too_fast && !collided && cost::admissible(clearance, v, omega, p);
                out.admissible[i] = ok;
                admissible_count += ok as usize;
            }
            std::mem::swap(row_lo, prev_lo);
            std::mem::swap(row_hi, prev_hi);
            std::mem::swap(near, prev_near);
            std::mem::swap(near_t, prev_t);
            vdt_prev = vdt;
        }
        (admissible_count, queries)
    }
}
