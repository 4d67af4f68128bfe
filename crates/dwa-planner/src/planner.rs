//! One DWA planning cycle, fast: window → candidates → rollouts → terms → best command.
//!
//! # Performance
//! The cycle allocates nothing once its buffers have grown to the window's size: every
//! per-candidate quantity lives in a reused structure-of-arrays workspace.
//!
//! - **Shared path shapes.** With constant (v, ω), pose k is `p0 + v·dt·S_k` where
//!   `S_k = Σ_{j<k} (cos θ_j, sin θ_j)` depends on ω only. So the shapes are computed once per
//!   ω sample (a rotation recurrence: the heading vector is turned by the precomputed
//!   `cos/sin(ω·dt)`, no trigonometry per pose) and every v reuses them. Endpoint headings
//!   are summed exactly as [`crate::robot::step_pose`] does.
//! - **Clearance brackets instead of queries.** The distance is 1-Lipschitz, and pose k of a
//!   candidate is close to pose k of its lattice neighbours (previous v: at most
//!   `|Δv|·dt·k` apart; previous ω: at most `v·dt·|Δω|·dt·k(k−1)/2`). Every pose carries a
//!   bracket `[lo, hi]` of its clearance, widened from the neighbours' brackets; only poses
//!   whose `lo` reaches below the candidate's bound (the smallest `hi`, or the clearance
//!   beyond which nothing changes, [`crate::cost::clearance_that_matters_m`]) are queried,
//!   the most promising one first. The minimum below that clearance is therefore exact, the
//!   same as querying every pose; typically two or three of the 30 poses are queried.
//! - Queries use [`DistanceField::distance_capped_m`], which stops early far from obstacles.
//!
//! The naive reference ([`crate::naive::naive_plan`]) computes every pose with trigonometry
//! and every distance by scanning the grid; tests check that both pick the same command and
//! that every candidate's clearance agrees.
//!
//! # Determinism
//! No clocks, no hashing, no threads, a fixed evaluation order: the same inputs give the same
//! bits.

use serde::{Deserialize, Serialize};

use crate::cost::{self, Scale, Weights};
use crate::field::DistanceField;
use crate::footprint::{self, FootprintShape};
use crate::fuzzy::{FuzzyController, FuzzySystem};
use crate::grid::Grid;
use crate::params::{Normalization, ParamError, Params};
use crate::robot::{Pose, Twist};
use crate::window::{push_samples, Window};

/// The fixed SPEC range of the fuzzy input d_o (used when no fuzzy system says otherwise).
pub const D_O_RANGE_M: (f64, f64) = (0.0, 2.0);
/// The fixed SPEC range of the fuzzy input d_g.
pub const D_G_RANGE_M: (f64, f64) = (0.0, 15.0);

/// One evaluated candidate command, for drawing and teaching (captured on request).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Candidate {
    pub twist: Twist,
    /// Raw heading term (SPEC section 4).
    pub head: f64,
    /// Raw dist term: min(clearance, dist_cap).
    pub dist: f64,
    /// Raw velocity term: vel' with the smooth-velocity improvement, else vel.
    pub vel: f64,
    /// Raw goal term (Eq. 8), computed even when the goal term is off.
    pub goal: f64,
    /// Weighted normalised score; `-inf` for candidates that are not admissible.
    pub score: f64,
    /// Minimum clearance along the rollout (exact when captured); for a colliding candidate,
    /// that of the first colliding pose.
    pub clearance_m: f64,
    /// Not colliding and within Va.
    pub admissible: bool,
    /// Some predicted pose has clearance ≤ 0.
    pub colliding: bool,
    /// The last predicted pose.
    pub endpoint: Pose,
}

/// Everything a cycle decided, without the per-candidate data.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Decision {
    /// The command to apply.
    pub twist: Twist,
    /// Clearance of the current pose (distance to the nearest obstacle boundary − radius).
    pub clearance_m: f64,
    /// The fuzzy input d_o (clearance clamped to its range).
    pub d_o_m: f64,
    /// The fuzzy input d_g (distance to the goal clamped to its range).
    pub d_g_m: f64,
    /// The weights used.
    pub weights: Weights,
    pub window: Window,
    pub candidate_count: usize,
    pub admissible_count: usize,
    /// No candidate was admissible: the command is the hardest brake Vd allows.
    pub braked: bool,
    /// Index of the chosen candidate in lattice order, `None` when braking.
    pub chosen_index: Option<usize>,
}

/// The per-cycle trace of a run (SPEC section 6).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CycleRecord {
    /// Time at the start of the cycle.
    pub time_s: f64,
    /// Pose at the start of the cycle.
    pub pose: Pose,
    /// The chosen command.
    pub twist: Twist,
    pub clearance_m: f64,
    pub d_o_m: f64,
    pub d_g_m: f64,
    pub weights: Weights,
    /// Firing strength of each fuzzy rule (empty when the fuzzy weights are off).
    pub rule_strengths: Vec<f64>,
    pub window: Window,
    pub candidate_count: usize,
    pub admissible_count: usize,
    pub braked: bool,
    pub chosen_index: Option<usize>,
    /// Every candidate, when capture is on.
    pub candidates: Option<Vec<Candidate>>,
    /// The guidance of this cycle (guided runs only).
    #[serde(default)]
    pub guide: Option<crate::guide::GuideRecord>,
}

/// What one cycle needs to know about the world.
#[derive(Clone, Copy, Debug)]
pub struct PlanRequest<'a> {
    /// The robot's pose now.
    pub pose: Pose,
    /// The robot's velocity now (the last command).
    pub twist: Twist,
    pub goal: [f64; 2],
    /// Distance from the run's start to the goal (d of Eq. 8).
    pub start_goal_m: f64,
    /// Distances of what the planner knows.
    pub field: &'a DistanceField,
}

/// What guidance changes in a cycle (see [`crate::guide`]).
#[derive(Clone, Copy, Debug)]
pub struct Guidance<'a> {
    /// The fuzzy input d_g: the path length still to go.
    pub d_g_m: f64,
    /// The part of the path ahead that the path term measures against (a polyline).
    pub path: &'a [[f64; 2]],
    /// The weight of the path term (0: none).
    pub path_weight: f64,
    /// An endpoint this far from the path, or farther, scores 0 in the path term (positive).
    pub path_scale_m: f64,
}

/// Distance from `p` to the polyline through `points`.
fn distance_to_polyline(p: [f64; 2], points: &[[f64; 2]]) -> f64 {
    match points {
        [] => f64::INFINITY,
        [only] => (p[0] - only[0]).hypot(p[1] - only[1]),
        _ => points
            .windows(2)
            .map(|w| crate::guide::path::segment_projection(p, w[0], w[1]).1)
            .fold(f64::INFINITY, f64::min),
    }
}

/// Reused per-cycle buffers, structure-of-arrays.
#[derive(Clone, Debug, Default)]
struct Workspace {
    v: Vec<f64>,
    omega: Vec<f64>,
    /// Per step k and ω sample (`k * nw + iw`): the path shape S_k.
    shape_x: Vec<f64>,
    shape_y: Vec<f64>,
    /// Per step: the spread factors of neighbouring candidates (see `plan`).
    spread_v: Vec<f64>,
    spread_omega: Vec<f64>,
    /// Clearance brackets of every pose of the current and the previous v row.
    row_lo: Vec<f64>,
    row_hi: Vec<f64>,
    prev_lo: Vec<f64>,
    prev_hi: Vec<f64>,
    /// Per ω sample: the endpoint heading and its cos and sin.
    end_heading: Vec<f64>,
    end_cos: Vec<f64>,
    end_sin: Vec<f64>,
    /// Per candidate.
    clearance: Vec<f64>,
    end_x: Vec<f64>,
    end_y: Vec<f64>,
    colliding: Vec<bool>,
    admissible: Vec<bool>,
    head: Vec<f64>,
    dist: Vec<f64>,
    vel: Vec<f64>,
    goal: Vec<f64>,
    score: Vec<f64>,
    /// Per candidate: the raw path term (guided cycles with a path weight only).
    path: Vec<f64>,
    rule_strengths: Vec<f64>,
    /// Distance queries of the last cycle.
    queries: usize,
}

/// The fast planner: parameters, the compiled fuzzy controller and a reused workspace.
#[derive(Clone, Debug)]
pub struct Planner {
    params: Params,
    steps: usize,
    fuzzy: FuzzyController,
    exact_clearance: bool,
    ws: Workspace,
    /// The polygon of a non-disc footprint (`None`: the disc, which never uses it).
    footprint: Option<FootprintShape>,
    /// Placed footprint vertices, reused.
    footprint_scratch: footprint::Scratch,
}

impl Planner {
    /// Validates the parameters and compiles the fuzzy system.
    pub fn new(params: Params, fuzzy: &FuzzySystem) -> Result<Self, ParamError> {
        params.validate()?;
        let fuzzy = FuzzyController::new(fuzzy).map_err(|e| ParamError {
            parameter: "fuzzy",
            message: e.to_string(),
        })?;
        let steps = params.predict_steps();
        // Valid: `validate` checked it.
        let footprint = params.footprint.shape().ok().flatten();
        let ws = Workspace {
            rule_strengths: vec![0.0; fuzzy.rule_count()],
            ..Workspace::default()
        };
        Ok(Self {
            params,
            steps,
            fuzzy,
            exact_clearance: false,
            ws,
            footprint,
            footprint_scratch: footprint::Scratch::default(),
        })
    }

    pub fn params(&self) -> &Params {
        &self.params
    }

    /// The compiled fuzzy controller.
    pub fn fuzzy(&self) -> &FuzzyController {
        &self.fuzzy
    }

    /// When on, every candidate's clearance is the exact minimum along its rollout (for
    /// capture); when off (the default), refinement stops once the clearance is large enough
    /// that it cannot change dist or admissibility. Decisions are the same either way.
    pub fn set_exact_clearance(&mut self, on: bool) {
        self.exact_clearance = on;
    }

    /// Firing strengths of the rules in the last cycle (empty when fuzzy weights are off).
    pub fn rule_strengths(&self) -> &[f64] {
        if self.params.improvements.fuzzy_weights {
            &self.ws.rule_strengths
        } else {
            &[]
        }
    }

    /// Number of distance-field queries the last cycle's rollouts made (a diagnostic: the
    /// naive cycle makes one per predicted pose).
    pub fn last_query_count(&self) -> usize {
        self.ws.queries
    }

    /// Number of candidates of the last cycle.
    pub fn candidate_count(&self) -> usize {
        self.ws.clearance.len()
    }

    /// The candidates of the last cycle in lattice order (allocates; for capture only).
    pub fn candidates(&self) -> Vec<Candidate> {
        let mut out = Vec::with_capacity(self.candidate_count());
        self.write_candidates(&mut out);
        out
    }

    /// Writes the candidates of the last cycle into `out` (cleared first).
    pub fn write_candidates(&self, out: &mut Vec<Candidate>) {
        out.clear();
        let ws = &self.ws;
        let nw = ws.omega.len();
        for i in 0..ws.clearance.len() {
            let (iv, iw) = (i / nw, i % nw);
            out.push(Candidate {
                twist: Twist::new(ws.v[iv], ws.omega[iw]),
                head: ws.head[i],
                dist: ws.dist[i],
                vel: ws.vel[i],
                goal: ws.goal[i],
                score: ws.score[i],
                clearance_m: ws.clearance[i],
                admissible: ws.admissible[i],
                colliding: ws.colliding[i],
                endpoint: Pose::new(ws.end_x[i], ws.end_y[i], ws.end_heading[iw]),
            });
        }
    }

    /// The fuzzy inputs and the weights for the current pose.
    fn weights(&mut self, clearance_m: f64, goal_distance_m: f64) -> (f64, f64, Weights) {
        let p = &self.params;
        let fuzzy_on = p.improvements.fuzzy_weights;
        let (d_o_m, d_g_m) = if fuzzy_on {
            let system = self.fuzzy.system();
            (
                system.d_o.clamp(clearance_m),
                system.d_g.clamp(goal_distance_m),
            )
        } else {
            (
                clamp_nan_low(clearance_m, D_O_RANGE_M),
                clamp_nan_low(goal_distance_m, D_G_RANGE_M),
            )
        };
        let (beta, gamma, theta) = if fuzzy_on {
            self.fuzzy
                .infer_into(d_o_m, d_g_m, &mut self.ws.rule_strengths)
        } else {
            (p.beta, p.gamma, p.theta)
        };
        let weights = Weights {
            alpha: p.alpha,
            beta,
            gamma,
            theta: if p.improvements.goal_term { theta } else { 0.0 },
        };
        (d_o_m, d_g_m, weights)
    }

    /// One planning cycle. A non-disc footprint needs the grid for its exact clearance
    /// ([`plan_with_grid`](Self::plan_with_grid)); without it, this plans for the disc that
    /// circumscribes the footprint (safe, more cautious).
    #[inline]
    pub fn plan(&mut self, req: &PlanRequest<'_>) -> Decision {
        self.plan_with_grid(req, None)
    }

    /// One planning cycle; `grid` (the grid of `req.field`) gives a non-disc footprint its
    /// exact polygon clearance (see [`crate::footprint`]). The disc ignores it.
    pub fn plan_with_grid(&mut self, req: &PlanRequest<'_>, grid: Option<&Grid>) -> Decision {
        self.plan_cycle(req, grid, None)
    }

    /// One guided planning cycle: as [`plan_with_grid`](Self::plan_with_grid) with the
    /// request's goal the local goal, the fuzzy input d_g the path length still to go, and
    /// the path term added when its weight is positive.
    pub fn plan_guided(
        &mut self,
        req: &PlanRequest<'_>,
        grid: Option<&Grid>,
        guidance: &Guidance<'_>,
    ) -> Decision {
        self.plan_cycle(req, grid, Some(guidance))
    }

    fn plan_cycle(
        &mut self,
        req: &PlanRequest<'_>,
        grid: Option<&Grid>,
        guidance: Option<&Guidance<'_>>,
    ) -> Decision {
        let pose = req.pose;
        let radius = match &self.footprint {
            None => self.params.robot_radius_m,
            Some(shape) => shape.circumradius_m(),
        };
        let clearance_m = match (&self.footprint, grid) {
            (Some(shape), Some(grid)) => shape.clearance_capped_m(
                grid,
                req.field,
                pose,
                f64::INFINITY,
                &mut self.footprint_scratch.vertices,
            ),
            _ => req.field.distance_m(pose.x, pose.y) - radius,
        };
        let goal_distance_m = match guidance {
            Some(g) => g.d_g_m,
            None => pose.distance_to_point(req.goal),
        };
        let (d_o_m, d_g_m, weights) = self.weights(clearance_m, goal_distance_m);
        let polygon = match (&self.footprint, grid) {
            (Some(shape), Some(grid)) => Some((shape, grid)),
            _ => None,
        };

        let p = &self.params;
        let ws = &mut self.ws;
        let window = Window::new(req.twist, p);
        ws.v.clear();
        ws.omega.clear();
        push_samples(window.v_lo, window.v_hi, p.v_resolution_mps, &mut ws.v);
        push_samples(
            window.omega_lo,
            window.omega_hi,
            p.omega_resolution_radps,
            &mut ws.omega,
        );
        let (nv, nw) = (ws.v.len(), ws.omega.len());
        let n = nv * nw;
        let dt = p.dt_s;

        // Per ω: the path shape S_k = Σ_{j<k} (cos θ_j, sin θ_j), shared by every v (pose k
        // of (v, ω) is p0 + v·dt·S_k), with the heading vector turned by a rotation
        // recurrence, and the endpoint heading, summed exactly as step_pose does. The loops
        // run over ω innermost (independent lanes, k-major storage `k * nw + iw`).
        let steps = self.steps;
        let m = nw * steps;
        resize(&mut ws.shape_x, m);
        resize(&mut ws.shape_y, m);
        resize(&mut ws.end_heading, nw);
        resize(&mut ws.end_cos, nw);
        resize(&mut ws.end_sin, nw);
        // The endpoint heading vector is the recurrence's (within ~1e-15 of the cosine and
        // sine of the summed heading, without two more trigonometric calls per ω).
        path_shapes(
            &mut ws.shape_x[..m],
            &mut ws.shape_y[..m],
            &ws.omega[..nw],
            pose.heading_rad,
            dt,
            ShapeEnds {
                heading: &mut ws.end_heading[..nw],
                cos: &mut ws.end_cos[..nw],
                sin: &mut ws.end_sin[..nw],
            },
        );
        // How far apart pose k of two neighbouring candidates can be, per unit of scale:
        // k for a change of v (the path is at most k steps long), k(k−1)/2 for a change of ω
        // (heading j differs by j·Δω·dt, and a chord is shorter than its arc).
        resize(&mut ws.spread_v, steps);
        resize(&mut ws.spread_omega, steps);
        for k in 0..steps {
            let kf = (k + 1) as f64;
            ws.spread_v[k] = kf;
            ws.spread_omega[k] = kf * (kf - 1.0) * 0.5;
        }

        resize(&mut ws.clearance, n);
        resize(&mut ws.end_x, n);
        resize(&mut ws.end_y, n);
        resize(&mut ws.head, n);
        resize(&mut ws.dist, n);
        resize(&mut ws.vel, n);
        resize(&mut ws.goal, n);
        resize(&mut ws.score, n);
        ws.colliding.clear();
        ws.colliding.resize(n, false);
        ws.admissible.clear();
        ws.admissible.resize(n, false);
        resize(&mut ws.row_lo, m);
        resize(&mut ws.row_hi, m);
        resize(&mut ws.prev_lo, m);
        resize(&mut ws.prev_hi, m);

        // Rollouts. Each pose's clearance is bracketed [lo, hi] before it is queried, from the
        // same pose of the lattice neighbours (previous v, previous ω; the seed candidate has
        // none and uses its own last query), widened by how far apart the poses can be (the
        // distance is 1-Lipschitz). The pose with the lowest upper bracket is queried first,
        // then every pose whose lower bracket still reaches below the bound (the smallest
        // clearance found, or the clearance beyond which nothing changes). So the minimum
        // below that clearance is exact, the same as querying every pose. A candidate whose
        // clearance is certainly too small for Va stops early: it is inadmissible either way.
        let capture = self.exact_clearance;
        let mut clearance_cap = f64::INFINITY;
        if !capture {
            for v in [window.v_lo, window.v_hi] {
                for omega in [window.omega_lo, window.omega_hi] {
                    let need = cost::clearance_that_matters_m(v, omega, p);
                    clearance_cap = clearance_cap.max(need);
                }
            }
            // Headroom above every candidate's bound, so that a capped pose's bracket
            // (widened a little for its neighbours) still clears the bound.
            clearance_cap += CAP_HEADROOM_M;
        }
        let distance_cap = clearance_cap + radius;
        let mut admissible_count = 0usize;
        let mut queries = 0usize;
        let mut vdt_prev = 0.0f64;
        let query = |x: f64, y: f64| {
            if capture {
                req.field.distance_m(x, y)
            } else {
                req.field.distance_capped_m(x, y, distance_cap)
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
        // A polygon footprint takes its own (slower) rollouts below; the disc runs these.
        let disc_rows = if polygon.is_some() { 0 } else { nv };
        for iv in 0..disc_rows {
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
                        widen_brackets(
                            lo,
                            hi,
                            &row_before[base - steps..],
                            &hi_before[base - steps..],
                            &ws.spread_omega[..],
                            omega_scale,
                        )
                    } else if iw == 0 {
                        widen_brackets(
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
                        widen_two(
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
                        field: req.field,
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
        if let Some((shape, grid)) = polygon {
            let rollouts = footprint::Rollouts {
                shape,
                grid,
                field: req.field,
                pose,
                v: &ws.v,
                omega: &ws.omega,
                shape_x: &ws.shape_x,
                shape_y: &ws.shape_y,
                steps,
                params: p,
                capture,
            };
            let out = footprint::RolloutOut {
                clearance: &mut ws.clearance,
                end_x: &mut ws.end_x,
                end_y: &mut ws.end_y,
                colliding: &mut ws.colliding,
                admissible: &mut ws.admissible,
            };
            (admissible_count, queries) = rollouts.evaluate(out, &mut self.footprint_scratch);
        }
        ws.queries = queries;

        // Raw terms and their sums over the admissible candidates.
        let mut sums = [0.0f64; 4];
        for iv in 0..nv {
            let v = ws.v[iv];
            let vel = cost::velocity_term(v, req.twist.v_mps, p);
            for iw in 0..nw {
                let i = iv * nw + iw;
                let ok = ws.admissible[i];
                if !ok && !capture {
                    continue;
                }
                let dx = req.goal[0] - ws.end_x[i];
                let dy = req.goal[1] - ws.end_y[i];
                let head = cost::head_term(dx, dy, ws.end_cos[iw], ws.end_sin[iw]);
                let dist = cost::dist_term(ws.clearance[i], p.dist_cap_m);
                let goal = cost::goal_term((dx * dx + dy * dy).sqrt(), req.start_goal_m, p.k_goal);
                ws.head[i] = head;
                ws.dist[i] = dist;
                ws.vel[i] = vel;
                ws.goal[i] = goal;
                if ok {
                    sums[0] += head.abs();
                    sums[1] += dist.abs();
                    sums[2] += vel.abs();
                    sums[3] += goal.abs();
                }
            }
        }
        let scale = Scale::new(p.normalization, sums, p.dist_cap_m);
        // The path term: how close each endpoint ends to the path ahead.
        let path_term = guidance.filter(|g| g.path_weight > 0.0 && !g.path.is_empty());
        let mut path_divisor = 0.0;
        if let Some(g) = path_term {
            resize(&mut ws.path, n);
            let mut sum = 0.0;
            for i in 0..n {
                if !ws.admissible[i] && !capture {
                    continue;
                }
                let d = distance_to_polyline([ws.end_x[i], ws.end_y[i]], g.path);
                let term = 1.0 - d.min(g.path_scale_m) / g.path_scale_m;
                ws.path[i] = term;
                if ws.admissible[i] {
                    sum += term;
                }
            }
            path_divisor = match p.normalization {
                Normalization::Sum => sum,
                Normalization::Bounds => 1.0,
            };
        }

        // Scores; the first maximum in lattice order wins.
        let mut best: Option<(usize, f64)> = None;
        for i in 0..n {
            if !ws.admissible[i] {
                ws.score[i] = f64::NEG_INFINITY;
                continue;
            }
            let mut g = cost::score(
                &weights, &scale, ws.head[i], ws.dist[i], ws.vel[i], ws.goal[i],
            );
            if let Some(guide) = path_term {
                if path_divisor != 0.0 {
                    g += guide.path_weight * ws.path[i] / path_divisor;
                }
            }
            ws.score[i] = g;
            match best {
                _ if g.is_nan() => {}
                Some((_, b)) if g <= b => {}
                _ => best = Some((i, g)),
            }
        }

        let (twist, chosen_index, braked) = match best {
            Some((i, _)) => (Twist::new(ws.v[i / nw], ws.omega[i % nw]), Some(i), false),
            None => (window.brake(), None, true),
        };
        Decision {
            twist,
            clearance_m,
            d_o_m,
            d_g_m,
            weights,
            window,
            candidate_count: n,
            admissible_count,
            braked,
            chosen_index,
        }
    }
}

/// ω samples whose path shapes are computed together, in registers.
const SHAPE_LANES: usize = 8;

/// Where [`path_shapes`] leaves the endpoint heading of each ω and its heading vector.
struct ShapeEnds<'a> {
    heading: &'a mut [f64],
    cos: &'a mut [f64],
    sin: &'a mut [f64],
}

/// The path shapes `S_k = Σ_{j<k} (cos θ_j, sin θ_j)` of every ω sample (k-major: `S_k` of
/// sample `iw` at `k * nw + iw`) by a rotation recurrence: the heading vector, starting at
/// `heading_rad`, is turned by `cos/sin(ω·dt)` each step. The endpoint heading is summed
/// exactly as [`crate::robot::step_pose`] does. The samples go in blocks of
/// [`SHAPE_LANES`] independent lanes kept in registers (then 4, 2, 1 for the rest), so
/// that every store is a whole block of constant size.
fn path_shapes(
    shape_x: &mut [f64],
    shape_y: &mut [f64],
    omega: &[f64],
    heading_rad: f64,
    dt: f64,
    mut ends: ShapeEnds<'_>,
) {
    let mut b = 0;
    let nw = omega.len();
    while b < nw {
        // Whole blocks of 8, then 4, 2, 1 for the rest: no lane computed twice.
        let lanes = match nw - b {
            r if r >= SHAPE_LANES => SHAPE_LANES,
            r if r >= 4 => 4,
            r if r >= 2 => 2,
            _ => 1,
        };
        match lanes {
            SHAPE_LANES => {
                shape_block::<SHAPE_LANES>(shape_x, shape_y, omega, b, heading_rad, dt, &mut ends)
            }
            4 => shape_block::<4>(shape_x, shape_y, omega, b, heading_rad, dt, &mut ends),
            2 => shape_block::<2>(shape_x, shape_y, omega, b, heading_rad, dt, &mut ends),
            _ => shape_block::<1>(shape_x, shape_y, omega, b, heading_rad, dt, &mut ends),
        }
        b += lanes;
    }
}

/// [`path_shapes`] for the `L` samples from `b`.
#[inline(always)]
fn shape_block<const L: usize>(
    shape_x: &mut [f64],
    shape_y: &mut [f64],
    omega: &[f64],
    b: usize,
    heading_rad: f64,
    dt: f64,
    ends: &mut ShapeEnds<'_>,
) {
    let nw = omega.len();
    let steps = shape_x.len() / nw;
    let om: [f64; L] = std::array::from_fn(|l| omega[b + l]);
    let mut rc = [0.0f64; L];
    let mut rs = [0.0f64; L];
    for l in 0..L {
        let (sw, cw) = (om[l] * dt).sin_cos();
        rc[l] = cw;
        rs[l] = sw;
    }
    let mut c = [heading_rad.cos(); L];
    let mut s = [heading_rad.sin(); L];
    let mut heading = [heading_rad; L];
    let mut ax = [0.0f64; L];
    let mut ay = [0.0f64; L];
    for k in 0..steps {
        for l in 0..L {
            let (cl, sl) = (c[l], s[l]);
            ax[l] += cl;
            ay[l] += sl;
            c[l] = cl * rc[l] - sl * rs[l];
            s[l] = sl * rc[l] + cl * rs[l];
            heading[l] += om[l] * dt;
        }
        let row = k * nw + b;
        shape_x[row..row + L].copy_from_slice(&ax);
        shape_y[row..row + L].copy_from_slice(&ay);
    }
    ends.heading[b..b + L].copy_from_slice(&heading);
    ends.cos[b..b + L].copy_from_slice(&c);
    ends.sin[b..b + L].copy_from_slice(&s);
}

/// Relative widening of step lengths and pose distances, so that rounding can only make the
/// brackets looser.
const WIDEN: f64 = 1.0 + 1e-12;
/// A pose is skipped only if its lower bracket is above the bound by this much (metres), far
/// more than the rounding of any bracket.
const BRACKET_MARGIN_M: f64 = 1e-9;
/// How far above the largest clearance that matters the capped distance queries reach.
const CAP_HEADROOM_M: f64 = 0.25;

/// Writes the brackets `[src_lo − scale·spread, src_hi + scale·spread]` into `lo`, `hi`
/// (all of one length) and returns the smallest upper bracket.
#[inline]
fn widen_brackets(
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

/// Like [`widen_brackets`] for two neighbours at once: the intersection of both widened
/// brackets.
#[inline]
fn widen_two(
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
fn min_of(values: &[f64]) -> f64 {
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
fn select_min(a: f64, b: f64) -> f64 {
    if b < a {
        b
    } else {
        a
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

/// Clamps into `range`, NaN to the low end.
fn clamp_nan_low(x: f64, range: (f64, f64)) -> f64 {
    if x.is_nan() {
        range.0
    } else {
        x.clamp(range.0, range.1)
    }
}

/// Sets the length to `n`, keeping old values (every value read in a cycle is written in it
/// first). Only grows the allocation.
fn resize(buffer: &mut Vec<f64>, n: usize) {
    buffer.resize(n, 0.0);
}
