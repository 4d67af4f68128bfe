//! One DWA planning cycle, fast: window → candidates → rollouts → terms → best command.
//!
//! # Performance
//! The cycle allocates nothing once its buffers have grown to the window's size: every
//! per-candidate quantity lives in a reused structure-of-arrays workspace. Rollouts use a
//! rotation recurrence (the heading vector is turned by the precomputed `cos/sin(ω·dt)` of
//! each ω sample) instead of two trigonometric calls per pose; headings themselves are summed
//! exactly as [`crate::robot::step_pose`] does, so endpoint headings match the reference
//! bit for bit. A rollout stops at its first colliding pose, and distance queries are skipped
//! where the distance is 1-Lipschitz-bounded above the current minimum (or above the
//! clearance beyond which nothing changes, see [`crate::cost::clearance_that_matters_m`]),
//! so the decisions equal those of the naive reference, which evaluates every pose.
//!
//! # Determinism
//! No clocks, no hashing, no threads, a fixed evaluation order: the same inputs give the same
//! bits.

use serde::{Deserialize, Serialize};

use crate::cost::{self, Scale, Weights};
use crate::field::DistanceField;
use crate::fuzzy::{FuzzyController, FuzzySystem};
use crate::params::{ParamError, Params};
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

/// Reused per-cycle buffers, structure-of-arrays.
#[derive(Clone, Debug, Default)]
struct Workspace {
    v: Vec<f64>,
    omega: Vec<f64>,
    /// Per ω sample: cos and sin of ω·dt (the rotation of one step).
    step_cos: Vec<f64>,
    step_sin: Vec<f64>,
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
    rule_strengths: Vec<f64>,
}

/// The fast planner: parameters, the compiled fuzzy controller and a reused workspace.
#[derive(Clone, Debug)]
pub struct Planner {
    params: Params,
    steps: usize,
    fuzzy: FuzzyController,
    exact_clearance: bool,
    ws: Workspace,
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
        let mut ws = Workspace::default();
        ws.rule_strengths = vec![0.0; fuzzy.rule_count()];
        Ok(Self {
            params,
            steps,
            fuzzy,
            exact_clearance: false,
            ws,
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

    /// One planning cycle.
    pub fn plan(&mut self, req: &PlanRequest<'_>) -> Decision {
        let pose = req.pose;
        let radius = self.params.robot_radius_m;
        let clearance_m = req.field.distance_m(pose.x, pose.y) - radius;
        let goal_distance_m = pose.distance_to_point(req.goal);
        let (d_o_m, d_g_m, weights) = self.weights(clearance_m, goal_distance_m);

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

        // Per ω: one step's rotation and the endpoint heading, summed like step_pose does.
        ws.step_cos.clear();
        ws.step_sin.clear();
        ws.end_heading.clear();
        ws.end_cos.clear();
        ws.end_sin.clear();
        for &omega in &ws.omega {
            let (s, c) = (omega * dt).sin_cos();
            ws.step_cos.push(c);
            ws.step_sin.push(s);
            let mut heading = pose.heading_rad;
            for _ in 0..self.steps {
                heading += omega * dt;
            }
            let (hs, hc) = heading.sin_cos();
            ws.end_heading.push(heading);
            ws.end_cos.push(hc);
            ws.end_sin.push(hs);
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

        // Rollouts.
        let (c0, s0) = (pose.heading_rad.cos(), pose.heading_rad.sin());
        let capture = self.exact_clearance;
        let mut admissible_count = 0usize;
        for iv in 0..nv {
            let v = ws.v[iv];
            let vdt = v * dt;
            // Upper bound of one step's length (the heading vector's norm is 1 to ~1e-15).
            let step_len = vdt.abs() * (1.0 + 1e-12);
            for iw in 0..nw {
                let i = iv * nw + iw;
                let omega = ws.omega[iw];
                let (cw, sw) = (ws.step_cos[iw], ws.step_sin[iw]);
                let need = if capture {
                    f64::INFINITY
                } else {
                    cost::clearance_that_matters_m(v, omega, p)
                };
                let (mut x, mut y, mut c, mut s) = (pose.x, pose.y, c0, s0);
                let mut min_c = f64::INFINITY;
                let mut skip = 0usize;
                let mut collided = false;
                let mut k = 0usize;
                while k < self.steps {
                    k += 1;
                    x += vdt * c;
                    y += vdt * s;
                    let c_next = c * cw - s * sw;
                    s = s * cw + c * sw;
                    c = c_next;
                    if skip > 0 {
                        skip -= 1;
                        continue;
                    }
                    let clr = req.field.distance_m(x, y) - radius;
                    if clr < min_c {
                        min_c = clr;
                        if clr <= 0.0 {
                            collided = true;
                            break;
                        }
                    }
                    // Poses j steps on are at least clr − j·step_len from obstacles: skip
                    // those that cannot lower the minimum or reach below `need`.
                    let slack = clr - min_c.min(need) - 1e-9;
                    if slack > 0.0 {
                        skip = if step_len > 0.0 {
                            (slack / step_len) as usize
                        } else {
                            usize::MAX
                        };
                    }
                }
                if collided && capture {
                    // Finish the path for drawing; its clearance no longer matters.
                    while k < self.steps {
                        k += 1;
                        x += vdt * c;
                        y += vdt * s;
                        let c_next = c * cw - s * sw;
                        s = s * cw + c * sw;
                        c = c_next;
                    }
                }
                ws.clearance[i] = min_c;
                ws.end_x[i] = x;
                ws.end_y[i] = y;
                ws.colliding[i] = collided;
                let ok = !collided && cost::admissible(min_c, v, omega, p);
                ws.admissible[i] = ok;
                admissible_count += ok as usize;
            }
        }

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

        // Scores; the first maximum in lattice order wins.
        let mut best: Option<(usize, f64)> = None;
        for i in 0..n {
            if !ws.admissible[i] {
                ws.score[i] = f64::NEG_INFINITY;
                continue;
            }
            let g = cost::score(
                &weights, &scale, ws.head[i], ws.dist[i], ws.vel[i], ws.goal[i],
            );
            ws.score[i] = g;
            match best {
                _ if g.is_nan() => {}
                Some((_, b)) if !(g > b) => {}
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

/// Clamps into `range`, NaN to the low end.
fn clamp_nan_low(x: f64, range: (f64, f64)) -> f64 {
    if x.is_nan() {
        range.0
    } else {
        x.clamp(range.0, range.1)
    }
}

/// Sets the length to `n` without caring about the old values (they are all overwritten or
/// ignored). Only grows the allocation.
fn resize(buffer: &mut Vec<f64>, n: usize) {
    buffer.clear();
    buffer.resize(n, 0.0);
}
