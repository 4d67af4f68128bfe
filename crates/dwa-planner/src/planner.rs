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
//! - A polygon footprint takes the same lattice and brackets with exact footprint queries
//!   ([`crate::footprint`]) instead of distance-field lookups.
//!
//! The tests hold the cycle to a naive reference that computes every pose with
//! trigonometry and every distance by scanning the grid: both pick the same command, and
//! every candidate's clearance agrees.
//!
//! # Determinism
//! No clocks, no hashing, no threads, a fixed evaluation order: the same inputs give the same
//! bits.

mod bracket;
mod disc;
mod mover_pass;
mod polygon;
mod shapes;

use serde::{Deserialize, Serialize};

use crate::cost::{self, Scale, Term, Weights};
use crate::field::DistanceField;
use crate::fuzzy::{FuzzyController, FuzzySystem};
use crate::grid::Grid;
use crate::movers::{RobotBody, TrackedMover};
use crate::params::{Normalization, ParamError, Params};
use crate::robot::{FootprintShape, Pose, Twist};
use crate::window::{push_samples, Window};
use disc::{DiscRollouts, CAP_HEADROOM_M};
use mover_pass::{MoverPass, PassOut};
use polygon::{RolloutOut, Rollouts, Scratch};
use shapes::{path_shapes, ShapeEnds};

/// The fixed range of the fuzzy input d_o (used when no fuzzy system says otherwise).
pub const D_O_RANGE_M: (f64, f64) = (0.0, 2.0);
/// The fixed range of the fuzzy input d_g.
pub const D_G_RANGE_M: (f64, f64) = (0.0, 15.0);

/// One evaluated candidate command, for drawing and teaching (captured on request).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Candidate {
    /// The candidate's constant command.
    pub twist: Twist,
    /// Raw heading term.
    pub head: f64,
    /// Raw dist term: min(clearance, dist_cap).
    pub dist: f64,
    /// Raw velocity term: vel' with the smooth-velocity improvement, else vel.
    pub vel: f64,
    /// Raw goal term (Eq. 8), computed even when the goal term is off.
    pub goal: f64,
    /// Raw path term of a guided cycle with a path term (0 in every other cycle).
    #[serde(default)]
    pub path: f64,
    /// Weighted normalised score; `-inf` for candidates that are not admissible.
    pub score: f64,
    /// Minimum clearance along the rollout (exact when captured), to the grid and to the
    /// movers the planner knows; for a candidate colliding with the grid, that of the first
    /// colliding pose (or less, nearer a mover).
    pub clearance_m: f64,
    /// Not colliding and within Va.
    pub admissible: bool,
    /// Some predicted pose has clearance ≤ 0.
    pub colliding: bool,
    /// The last predicted pose.
    pub endpoint: Pose,
}

impl Candidate {
    /// The raw value of `term` (normalise it with the cycle's [`Scale`]).
    pub fn raw(&self, term: Term) -> f64 {
        match term {
            Term::Head => self.head,
            Term::Dist => self.dist,
            Term::Vel => self.vel,
            Term::Goal => self.goal,
            Term::Path => self.path,
        }
    }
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
    /// The divisors the cycle normalised its terms with.
    pub scale: Scale,
    /// The dynamic window of the cycle.
    pub window: Window,
    /// Number of candidates (the window's lattice).
    pub candidate_count: usize,
    /// Number of admissible candidates.
    pub admissible_count: usize,
    /// No candidate was admissible: the command is the hardest brake Vd allows.
    pub braked: bool,
    /// Index of the chosen candidate in lattice order, `None` when braking.
    pub chosen_index: Option<usize>,
}

/// The per-cycle trace of a run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CycleRecord {
    /// Time at the start of the cycle.
    pub time_s: f64,
    /// Pose at the start of the cycle.
    pub pose: Pose,
    /// The chosen command.
    pub twist: Twist,
    /// The robot's clearance at the start of the cycle (metres).
    pub clearance_m: f64,
    /// The fuzzy input d_o (the clearance clamped to its range).
    pub d_o_m: f64,
    /// The fuzzy input d_g (the goal distance clamped to its range).
    pub d_g_m: f64,
    /// The weights used.
    pub weights: Weights,
    /// The divisors the cycle normalised its terms with: a captured candidate's term `t`
    /// entered the score as `scale.normalized(t, candidate.raw(t))`.
    #[serde(default)]
    pub scale: Scale,
    /// Firing strength of each fuzzy rule (empty when the fuzzy weights are off).
    pub rule_strengths: Vec<f64>,
    /// The dynamic window of the cycle.
    pub window: Window,
    /// Number of candidates.
    pub candidate_count: usize,
    /// Number of admissible candidates.
    pub admissible_count: usize,
    /// No candidate was admissible: the command brakes.
    pub braked: bool,
    /// Index of the chosen candidate in lattice order, `None` when braking.
    pub chosen_index: Option<usize>,
    /// Every candidate, when capture is on.
    pub candidates: Option<Vec<Candidate>>,
    /// The guidance of this cycle (guided runs only).
    #[serde(default)]
    pub guide: Option<crate::guide::GuideRecord>,
    /// Every mover's true pose at the start of the cycle, in the map's order (maps with
    /// movers only).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub movers: Vec<Pose>,
    /// The movers the planner knew in this cycle, as it saw them (their predicted poses at a
    /// trajectory's time steps are [`TrackedMover::pose_after`]).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub mover_view: Vec<TrackedMover>,
}

/// The world a cycle plans in: the grid and its distance field, borrowed together so that
/// every cycle has both (a polygon footprint's clearance needs the grid's squares, every
/// footprint the field).
#[derive(Clone, Copy, Debug)]
pub struct World<'a> {
    grid: &'a Grid,
    field: &'a DistanceField,
}

impl<'a> World<'a> {
    /// The world of `grid`; `field` must be its distance field (same size; checked in debug
    /// builds).
    pub fn new(grid: &'a Grid, field: &'a DistanceField) -> Self {
        debug_assert_eq!(
            (grid.width(), grid.height()),
            (field.width(), field.height()),
            "the distance field is not the grid's"
        );
        Self { grid, field }
    }

    /// The occupancy grid.
    pub fn grid(&self) -> &'a Grid {
        self.grid
    }

    /// The grid's distance field.
    pub fn field(&self) -> &'a DistanceField {
        self.field
    }
}

/// What one cycle needs to know about the world.
#[derive(Clone, Copy, Debug)]
pub struct PlanRequest<'a> {
    /// The robot's pose now.
    pub pose: Pose,
    /// The robot's velocity now (the last command).
    pub twist: Twist,
    /// The goal position (metres).
    pub goal: [f64; 2],
    /// Distance from the run's start to the goal (d of Eq. 8).
    pub start_goal_m: f64,
    /// What the planner knows of the world: the grid and its distance field.
    pub world: World<'a>,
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
    /// Whether the last cycle had a path term (else `path` is stale).
    path_term: bool,
    rule_strengths: Vec<f64>,
    /// The movers that can matter in this cycle (indices into the cycle's movers).
    active_movers: Vec<usize>,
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
    /// The validated polygon of a non-disc footprint (`None`: the disc), made once here.
    footprint: Option<FootprintShape>,
    /// The polygon rollouts' reused buffers.
    footprint_scratch: Scratch,
    /// Whether a cycle whose request equals the last one's reuses its evaluation (see
    /// [`Planner::set_reuse_evaluation`]).
    reuse_evaluation: bool,
    /// The last cycle's evaluation, kept while reuse is on.
    last: Option<Evaluation>,
    /// The footprint as the robot–mover queries see it.
    body: RobotBody,
}

/// What a cycle computed before the weights come in: the window, every candidate's terms
/// (in the workspace) and their scales. Everything here is the same for every (β, γ, θ).
#[derive(Clone, Copy, Debug)]
struct Evaluation {
    /// The request it was made for, bit for bit: pose, twist, goal, start–goal distance.
    key: [u64; 8],
    clearance_m: f64,
    goal_distance_m: f64,
    window: Window,
    n: usize,
    nw: usize,
    admissible_count: usize,
    scale: Scale,
    path_divisor: f64,
}

/// The bits of a request that an evaluation depends on besides the world.
fn request_key(req: &PlanRequest<'_>) -> [u64; 8] {
    [
        req.pose.x.to_bits(),
        req.pose.y.to_bits(),
        req.pose.heading_rad.to_bits(),
        req.twist.v_mps.to_bits(),
        req.twist.omega_radps.to_bits(),
        req.goal[0].to_bits(),
        req.goal[1].to_bits(),
        req.start_goal_m.to_bits(),
    ]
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
        let footprint = params.footprint.shape().map_err(|message| ParamError {
            parameter: "footprint",
            message,
        })?;
        let ws = Workspace {
            rule_strengths: vec![0.0; fuzzy.rule_count()],
            ..Workspace::default()
        };
        let body = RobotBody::new(footprint.as_ref(), params.robot_radius_m);
        Ok(Self {
            params,
            steps,
            fuzzy,
            exact_clearance: false,
            ws,
            footprint,
            footprint_scratch: Scratch::default(),
            reuse_evaluation: false,
            last: None,
            body,
        })
    }

    /// When on, a [`plan`](Self::plan) whose request is bit for bit the last one's reuses
    /// that cycle's window, rollouts and terms and only scores them again: for callers that
    /// plan the same state with several weights (weight sweeps) and guarantee that the
    /// world has not changed in between. Off by default; results are the same either way.
    pub fn set_reuse_evaluation(&mut self, on: bool) {
        self.reuse_evaluation = on;
        self.last = None;
    }

    /// Replaces the fixed β and γ (used when the fuzzy weights are off).
    pub fn set_fixed_weights(&mut self, beta: f64, gamma: f64) {
        self.params.beta = beta;
        self.params.gamma = gamma;
    }

    /// The parameters the planner was made with.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// The validated polygon of a non-disc footprint (`None` for the disc).
    pub fn footprint_shape(&self) -> Option<&FootprintShape> {
        self.footprint.as_ref()
    }

    /// The footprint as the robot–mover clearance queries see it.
    pub fn robot_body(&self) -> &RobotBody {
        &self.body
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
                path: if ws.path_term { ws.path[i] } else { 0.0 },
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

    /// One planning cycle: the dynamic window, every candidate's rollout and terms, and the
    /// best command (or braking when none is admissible). A non-disc footprint's clearance is
    /// exact against the world's grid (see [`crate::footprint`]).
    pub fn plan(&mut self, req: &PlanRequest<'_>) -> Decision {
        self.plan_cycle(req, None, &[])
    }

    /// One guided planning cycle: as [`plan`](Self::plan) with the request's goal the local
    /// goal, the fuzzy input d_g the path length still to go, and the path term added when
    /// its weight is positive.
    pub fn plan_guided(&mut self, req: &PlanRequest<'_>, guidance: &Guidance<'_>) -> Decision {
        self.plan_cycle(req, Some(guidance), &[])
    }

    /// A planning cycle among moving obstacles: as [`plan`](Self::plan) (or
    /// [`plan_guided`](Self::plan_guided) with `guidance`), with the movers the planner knows
    /// counted as obstacles in the current clearance and in every candidate's clearance,
    /// pose k checked against each mover's pose k·dt ahead ([`TrackedMover::pose_after`]).
    /// With no movers it is exactly `plan` (or `plan_guided`).
    pub fn plan_with_movers(
        &mut self,
        req: &PlanRequest<'_>,
        guidance: Option<&Guidance<'_>>,
        movers: &[TrackedMover],
    ) -> Decision {
        self.plan_cycle(req, guidance, movers)
    }

    fn plan_cycle(
        &mut self,
        req: &PlanRequest<'_>,
        guidance: Option<&Guidance<'_>>,
        movers: &[TrackedMover],
    ) -> Decision {
        let eval = self.evaluation(req, guidance, movers);
        let (d_o_m, d_g_m, weights) = self.weights(eval.clearance_m, eval.goal_distance_m);
        let path_term = guidance.filter(|g| g.path_weight > 0.0 && !g.path.is_empty());
        let best = best_candidate(&mut self.ws, &eval, &weights, path_term, true);
        let nw = eval.nw;
        let ws = &self.ws;
        let (twist, chosen_index, braked) = match best {
            Some((i, _)) => (Twist::new(ws.v[i / nw], ws.omega[i % nw]), Some(i), false),
            None => (eval.window.brake(), None, true),
        };
        Decision {
            twist,
            clearance_m: eval.clearance_m,
            d_o_m,
            d_g_m,
            weights,
            scale: eval.scale,
            window: eval.window,
            candidate_count: eval.n,
            admissible_count: eval.admissible_count,
            braked,
            chosen_index,
        }
    }

    /// The candidate each fixed `(β, γ)` of `pairs` would choose in the cycle of `req`
    /// (`None`: none is admissible, the cycle brakes), evaluating the cycle once for all of
    /// them. Only for fixed weights (fuzzy weights off) and cycles without guidance or
    /// movers; the choice for each pair is the one [`plan`](Self::plan) makes with those
    /// weights.
    pub fn choices_for_weights(
        &mut self,
        req: &PlanRequest<'_>,
        pairs: &[(f64, f64)],
        out: &mut Vec<Option<usize>>,
    ) {
        let eval = self.evaluation(req, None, &[]);
        let p = &self.params;
        let theta = if p.improvements.goal_term {
            p.theta
        } else {
            0.0
        };
        let alpha = p.alpha;
        out.clear();
        for &(beta, gamma) in pairs {
            let weights = Weights {
                alpha,
                beta,
                gamma,
                theta,
            };
            out.push(best_candidate(&mut self.ws, &eval, &weights, None, false).map(|(i, _)| i));
        }
    }

    /// The cycle's evaluation: reused when reuse is on and `req` is the last request (cycles
    /// without guidance or movers only: both change between cycles of the same state), else
    /// computed into the workspace.
    fn evaluation(
        &mut self,
        req: &PlanRequest<'_>,
        guidance: Option<&Guidance<'_>>,
        movers: &[TrackedMover],
    ) -> Evaluation {
        let key = request_key(req);
        let reusable = self.reuse_evaluation && guidance.is_none() && movers.is_empty();
        if reusable {
            if let Some(last) = self.last.filter(|last| last.key == key) {
                return last;
            }
        }
        let eval = self.evaluate(req, guidance, movers, key);
        self.last = reusable.then_some(eval);
        eval
    }

    fn evaluate(
        &mut self,
        req: &PlanRequest<'_>,
        guidance: Option<&Guidance<'_>>,
        movers: &[TrackedMover],
        key: [u64; 8],
    ) -> Evaluation {
        let pose = req.pose;
        let (grid, field) = (req.world.grid(), req.world.field());
        let radius = match &self.footprint {
            None => self.params.robot_radius_m,
            Some(shape) => shape.circumradius_m(),
        };
        let clearance_m = match &self.footprint {
            Some(shape) => shape.clearance_capped_m(
                grid,
                field,
                pose,
                f64::INFINITY,
                &mut self.footprint_scratch.vertices,
            ),
            None => field.distance_m(pose.x, pose.y) - radius,
        };
        let clearance_m = movers.iter().fold(clearance_m, |c, mover| {
            c.min(self.body.clearance_m(pose, &mover.shape, mover.pose))
        });
        let goal_distance_m = match guidance {
            Some(g) => g.d_g_m,
            None => pose.distance_to_point(req.goal),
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

        // Rollouts: the disc's from the distance field, a polygon's from exact footprint
        // queries; both bracket each pose from its lattice neighbours (see the modules).
        let (admissible_count, queries) = match &self.footprint {
            None => DiscRollouts {
                field,
                params: p,
                pose,
                steps,
                capture,
                radius,
                clearance_cap,
                distance_cap,
            }
            .evaluate(ws),
            Some(shape) => {
                let rollouts = Rollouts {
                    shape,
                    grid,
                    field,
                    pose,
                    v: &ws.v,
                    omega: &ws.omega,
                    shape_x: &ws.shape_x,
                    shape_y: &ws.shape_y,
                    steps,
                    params: p,
                    capture,
                };
                let out = RolloutOut {
                    clearance: &mut ws.clearance,
                    end_x: &mut ws.end_x,
                    end_y: &mut ws.end_y,
                    colliding: &mut ws.colliding,
                    admissible: &mut ws.admissible,
                };
                rollouts.evaluate(out, &mut self.footprint_scratch)
            }
        };

        ws.queries = queries;
        let admissible_count = if movers.is_empty() {
            admissible_count
        } else {
            MoverPass {
                movers,
                body: &self.body,
                params: p,
                pose,
                v: &ws.v,
                omega: &ws.omega,
                shape_x: &ws.shape_x,
                shape_y: &ws.shape_y,
                steps,
                capture,
                clearance_cap,
            }
            .apply(PassOut {
                clearance: &mut ws.clearance,
                colliding: &mut ws.colliding,
                admissible: &mut ws.admissible,
                active: &mut ws.active_movers,
            })
        };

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
        let mut scale = Scale::new(p.normalization, sums, p.dist_cap_m);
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
        ws.path_term = path_term.is_some();
        scale.path = path_divisor;

        Evaluation {
            key,
            clearance_m,
            goal_distance_m,
            window,
            n,
            nw,
            admissible_count,
            scale,
            path_divisor,
        }
    }
}

/// The best admissible candidate under `weights` (the first maximum in lattice order wins),
/// with its score; `None` when no candidate is admissible. `store_scores` writes every
/// candidate's score into the workspace (for capture).
fn best_candidate(
    ws: &mut Workspace,
    eval: &Evaluation,
    weights: &Weights,
    path_term: Option<&Guidance<'_>>,
    store_scores: bool,
) -> Option<(usize, f64)> {
    let mut best: Option<(usize, f64)> = None;
    for i in 0..eval.n {
        if !ws.admissible[i] {
            if store_scores {
                ws.score[i] = f64::NEG_INFINITY;
            }
            continue;
        }
        let mut g = cost::score(
            weights,
            &eval.scale,
            ws.head[i],
            ws.dist[i],
            ws.vel[i],
            ws.goal[i],
        );
        if let Some(guide) = path_term {
            if eval.path_divisor != 0.0 {
                g += guide.path_weight * ws.path[i] / eval.path_divisor;
            }
        }
        if store_scores {
            ws.score[i] = g;
        }
        match best {
            _ if g.is_nan() => {}
            Some((_, b)) if g <= b => {}
            _ => best = Some((i, g)),
        }
    }
    best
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
