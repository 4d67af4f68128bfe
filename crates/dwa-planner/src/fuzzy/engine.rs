//! The compiled controller: allocation-free Mamdani inference with an exact centroid.
//!
//! # How the centroid is exact
//! The aggregated output curve `F(x) = max_k min(h_k, μ_k(x))` (h_k = clip level of set k) is
//! continuous and piecewise linear. At compile time the output range is cut at every triangle
//! vertex; inside each such *static interval* every set is one straight line (or absent). At
//! inference the remaining breakpoints of `F` inside an interval are where a line meets a clip
//! level (its own: the clip corner; another set's: where the max switches to a plateau) and
//! where two lines cross. Between consecutive breakpoints `F` is linear, so `∫F` and `∫xF` are
//! integrated exactly from the end values (trapezoid rule, exact for linear pieces). Extra
//! candidate points that are not real breakpoints are harmless.

use super::{
    triangle_membership, FuzzyError, FuzzySystem, FuzzyVariable, OutputId, MAX_SETS_PER_VARIABLE,
};
use serde::{Deserialize, Serialize};

/// Capacity for the breakpoints of one static interval: both ends, every line against every
/// clip level (n²), every pair of lines (n(n−1)/2).
const POINTS_CAP: usize = 2
    + MAX_SETS_PER_VARIABLE * MAX_SETS_PER_VARIABLE
    + MAX_SETS_PER_VARIABLE * (MAX_SETS_PER_VARIABLE - 1) / 2;

/// The result of one inference.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FuzzyOutput {
    /// Weight of the dist term.
    pub beta: f64,
    /// Weight of the velocity term.
    pub gamma: f64,
    /// Weight of the goal term.
    pub theta: f64,
    /// Firing strength of each rule, in the system's rule order.
    pub rule_strengths: Vec<f64>,
}

/// An input variable, reduced to what fuzzification needs.
#[derive(Debug, Clone)]
struct CompiledInput {
    min: f64,
    max: f64,
    /// Triangles `[a, b, c]`, in the variable's set order.
    sets: Vec<[f64; 3]>,
}

impl CompiledInput {
    fn new(v: &FuzzyVariable) -> Self {
        Self {
            min: v.min,
            max: v.max,
            sets: v.sets.iter().map(|s| [s.a, s.b, s.c]).collect(),
        }
    }

    /// Clamps like [`FuzzyVariable::clamp`] and fills `mu` with every set's membership.
    #[inline]
    fn fuzzify(&self, x: f64, mu: &mut [f64; MAX_SETS_PER_VARIABLE]) {
        let x = if x.is_nan() {
            self.min
        } else {
            x.clamp(self.min, self.max)
        };
        for (m, t) in mu.iter_mut().zip(&self.sets) {
            *m = triangle_membership(t[0], t[1], t[2], x);
        }
    }
}

/// One set on one static interval: `μ(p + t) = mu_p + slope · t` for `t ∈ [0, q − p]`.
#[derive(Debug, Clone, Copy)]
struct Piece {
    set: usize,
    mu_p: f64,
    slope: f64,
}

/// A static interval `[p, q]` and the pieces `pieces[first..end]` of the sets present on it.
#[derive(Debug, Clone, Copy)]
struct Interval {
    p: f64,
    q: f64,
    first: usize,
    end: usize,
}

/// An output variable, pre-cut into static intervals.
#[derive(Debug, Clone)]
struct CompiledOutput {
    min: f64,
    max: f64,
    sets: Vec<[f64; 3]>,
    intervals: Vec<Interval>,
    pieces: Vec<Piece>,
}

impl CompiledOutput {
    fn new(v: &FuzzyVariable) -> Self {
        let sets: Vec<[f64; 3]> = v.sets.iter().map(|s| [s.a, s.b, s.c]).collect();
        let mut cuts: Vec<f64> = vec![v.min, v.max];
        for t in &sets {
            cuts.extend_from_slice(t);
        }
        cuts.sort_by(f64::total_cmp);
        cuts.dedup();
        let mut intervals = Vec::new();
        let mut pieces = Vec::new();
        for w in cuts.windows(2) {
            let (p, q) = (w[0], w[1]);
            let first = pieces.len();
            for (k, t) in sets.iter().enumerate() {
                let mu_p = triangle_membership(t[0], t[1], t[2], p);
                let mu_q = triangle_membership(t[0], t[1], t[2], q);
                // No vertex lies strictly inside [p, q], so a set that is 0 at both ends is
                // 0 throughout.
                if mu_p > 0.0 || mu_q > 0.0 {
                    pieces.push(Piece {
                        set: k,
                        mu_p,
                        slope: (mu_q - mu_p) / (q - p),
                    });
                }
            }
            intervals.push(Interval {
                p,
                q,
                first,
                end: pieces.len(),
            });
        }
        Self {
            min: v.min,
            max: v.max,
            sets,
            intervals,
            pieces,
        }
    }

    fn midpoint(&self) -> f64 {
        0.5 * (self.min + self.max)
    }

    /// The aggregated curve at `x` (0 outside the range).
    fn aggregated_value(&self, clip: &[f64], x: f64) -> f64 {
        if !(x >= self.min && x <= self.max) {
            return 0.0;
        }
        let mut f: f64 = 0.0;
        for (t, &h) in self.sets.iter().zip(clip) {
            f = f.max(h.min(triangle_membership(t[0], t[1], t[2], x)));
        }
        f
    }

    /// Exact centroid of the aggregated curve for clip levels `clip` (one per set); the range
    /// midpoint when the curve is zero everywhere.
    fn centroid(&self, clip: &[f64; MAX_SETS_PER_VARIABLE]) -> f64 {
        // Active lines of the current interval: (mu_p, slope, clip level).
        let mut lines = [(0.0f64, 0.0f64, 0.0f64); MAX_SETS_PER_VARIABLE];
        let mut points = [0.0f64; POINTS_CAP];
        let mut area = 0.0;
        let mut moment = 0.0;
        for iv in &self.intervals {
            let mut n = 0;
            for pc in &self.pieces[iv.first..iv.end] {
                let h = clip[pc.set];
                if h > 0.0 {
                    lines[n] = (pc.mu_p, pc.slope, h);
                    n += 1;
                }
            }
            if n == 0 {
                continue;
            }
            let lines = &lines[..n];
            let width = iv.q - iv.p;
            // Candidate breakpoints in local coordinates t = x − p, strictly inside (0, width).
            let mut np = 0;
            let mut push = |t: f64| {
                if t > 0.0 && t < width {
                    points[np] = t;
                    np += 1;
                }
            };
            for (i, &(u_i, m_i, _)) in lines.iter().enumerate() {
                if m_i != 0.0 {
                    // Line i meets each clip level (its own gives the clip corner).
                    for &(_, _, h_j) in lines {
                        push((h_j - u_i) / m_i);
                    }
                }
                for &(u_j, m_j, _) in &lines[i + 1..] {
                    if m_i != m_j {
                        push((u_j - u_i) / (m_i - m_j));
                    }
                }
            }
            let inner = &mut points[..np];
            insertion_sort(inner);
            let eval = |t: f64| -> f64 {
                let mut f: f64 = 0.0;
                for &(u, m, h) in lines {
                    f = f.max(h.min(u + m * t));
                }
                f
            };
            let mut t0 = 0.0;
            let mut f0 = eval(0.0);
            for &t1 in inner.iter().chain(std::iter::once(&width)) {
                if t1 <= t0 {
                    continue;
                }
                let f1 = eval(t1);
                let w = t1 - t0;
                let x0 = iv.p + t0;
                let x1 = iv.p + t1;
                area += 0.5 * w * (f0 + f1);
                moment += w * (x0 * (2.0 * f0 + f1) + x1 * (f0 + 2.0 * f1)) / 6.0;
                t0 = t1;
                f0 = f1;
            }
        }
        let c = moment / area;
        if area > 0.0 && c.is_finite() {
            // Rounding could put c a hair outside the range.
            c.clamp(self.min, self.max)
        } else {
            self.midpoint()
        }
    }
}

/// In-place insertion sort: the arrays are tiny (a handful of points per interval).
#[inline]
fn insertion_sort(v: &mut [f64]) {
    for i in 1..v.len() {
        let x = v[i];
        let mut j = i;
        while j > 0 && v[j - 1] > x {
            v[j] = v[j - 1];
            j -= 1;
        }
        v[j] = x;
    }
}

/// A rule with its labels resolved to set indices.
#[derive(Debug, Clone, Copy)]
struct CompiledRule {
    d_o: usize,
    d_g: usize,
    /// Set index in β, γ, θ.
    out: [usize; 3],
}

/// A validated [`FuzzySystem`] compiled for fast, allocation-free inference.
///
/// Build it once (when a run starts or the user edits the system) and call
/// [`FuzzyController::infer_into`] every cycle.
///
/// # Example
/// ```
/// use dwa_planner::FuzzySystem;
/// let controller = FuzzySystem::paper().compile().unwrap();
/// let mut strengths = vec![0.0; controller.rule_count()];
/// let (beta, gamma, theta) = controller.infer_into(0.0, 0.0, &mut strengths);
/// // Close to an obstacle and at the goal only rule 1 (C, C → M, XS, L) fires.
/// assert_eq!(strengths[0], 1.0);
/// assert!((beta - 1.0).abs() < 1e-12 && gamma < 0.2 && theta > 1.6);
/// ```
#[derive(Debug, Clone)]
pub struct FuzzyController {
    system: FuzzySystem,
    inputs: [CompiledInput; 2],
    outputs: [CompiledOutput; 3],
    rules: Vec<CompiledRule>,
}

impl FuzzyController {
    /// Validates `system` and compiles it.
    pub fn new(system: &FuzzySystem) -> Result<Self, FuzzyError> {
        system.validate()?;
        let index = |v: &FuzzyVariable, label: &str| -> Result<usize, FuzzyError> {
            v.set_index(label).ok_or_else(|| {
                // Internal invariant: validate() checked every label.
                FuzzyError::new("rules", format!("unknown label \"{label}\""))
            })
        };
        let mut rules = Vec::with_capacity(system.rules.len());
        for r in &system.rules {
            rules.push(CompiledRule {
                d_o: index(&system.d_o, &r.d_o)?,
                d_g: index(&system.d_g, &r.d_g)?,
                out: [
                    index(&system.beta, &r.beta)?,
                    index(&system.gamma, &r.gamma)?,
                    index(&system.theta, &r.theta)?,
                ],
            });
        }
        Ok(Self {
            system: system.clone(),
            inputs: [
                CompiledInput::new(&system.d_o),
                CompiledInput::new(&system.d_g),
            ],
            outputs: [
                CompiledOutput::new(&system.beta),
                CompiledOutput::new(&system.gamma),
                CompiledOutput::new(&system.theta),
            ],
            rules,
        })
    }

    /// The system this controller was compiled from.
    pub fn system(&self) -> &FuzzySystem {
        &self.system
    }

    /// Number of rules (the length `infer_into` wants for its strengths slice).
    pub fn rule_count(&self) -> usize {
        self.rules.len()
    }

    /// Rule strengths → clip level of every set of every output.
    #[inline]
    fn clip_levels_all(
        &self,
        strength_of: impl Fn(usize) -> f64,
    ) -> [[f64; MAX_SETS_PER_VARIABLE]; 3] {
        let mut clip = [[0.0; MAX_SETS_PER_VARIABLE]; 3];
        for (r, rule) in self.rules.iter().enumerate() {
            let s = strength_of(r);
            for (levels, &k) in clip.iter_mut().zip(&rule.out) {
                // Clipping one set at s1 and at s2 and taking the max is clipping it at
                // max(s1, s2): one level per set is enough.
                if s > levels[k] {
                    levels[k] = s;
                }
            }
        }
        clip
    }

    /// One inference without allocating: returns `(β, γ, θ)` and writes each rule's strength
    /// into `strengths_out` (pass a slice of [`FuzzyController::rule_count`] elements; a shorter
    /// one receives the first strengths only, extra elements are left untouched).
    ///
    /// Inputs are clamped to their ranges, NaN reads as the lower end (see the module docs).
    /// The outputs are always finite and within their ranges.
    pub fn infer_into(&self, d_o_m: f64, d_g_m: f64, strengths_out: &mut [f64]) -> (f64, f64, f64) {
        let mut mu_do = [0.0; MAX_SETS_PER_VARIABLE];
        let mut mu_dg = [0.0; MAX_SETS_PER_VARIABLE];
        self.inputs[0].fuzzify(d_o_m, &mut mu_do);
        self.inputs[1].fuzzify(d_g_m, &mut mu_dg);
        let strength = |r: usize| {
            let rule = &self.rules[r];
            mu_do[rule.d_o].min(mu_dg[rule.d_g])
        };
        for (r, slot) in strengths_out.iter_mut().take(self.rules.len()).enumerate() {
            *slot = strength(r);
        }
        let clip = self.clip_levels_all(strength);
        (
            self.outputs[0].centroid(&clip[0]),
            self.outputs[1].centroid(&clip[1]),
            self.outputs[2].centroid(&clip[2]),
        )
    }

    /// One inference (allocates the strengths vector).
    pub fn infer(&self, d_o_m: f64, d_g_m: f64) -> FuzzyOutput {
        let mut rule_strengths = vec![0.0; self.rules.len()];
        let (beta, gamma, theta) = self.infer_into(d_o_m, d_g_m, &mut rule_strengths);
        FuzzyOutput {
            beta,
            gamma,
            theta,
            rule_strengths,
        }
    }

    /// Strength of rule `r` from a caller's slice; missing or non-finite entries count as 0,
    /// and strengths are limited to [0, 1].
    fn given_strength(strengths: &[f64], r: usize) -> f64 {
        match strengths.get(r) {
            Some(&s) if s.is_finite() => s.clamp(0.0, 1.0),
            _ => 0.0,
        }
    }

    /// Clip level of each set of `output` for the given rule strengths (for drawing the
    /// clipped sets one by one). One value per set, in the variable's set order.
    pub fn clip_levels(&self, output: OutputId, rule_strengths: &[f64]) -> Vec<f64> {
        let clip = self.clip_levels_all(|r| Self::given_strength(rule_strengths, r));
        clip[output.index()][..self.outputs[output.index()].sets.len()].to_vec()
    }

    /// The aggregated (clipped, max) curve of `output` at `x` for the given rule strengths
    /// (as in [`FuzzyOutput::rule_strengths`]); 0 outside the output's range.
    pub fn aggregated_value(&self, output: OutputId, rule_strengths: &[f64], x: f64) -> f64 {
        let clip = self.clip_levels_all(|r| Self::given_strength(rule_strengths, r));
        self.outputs[output.index()].aggregated_value(&clip[output.index()], x)
    }

    /// The exact centroid of the aggregated curve of `output` for the given rule strengths
    /// (the range midpoint when it is zero everywhere): the crisp output, for drawing.
    pub fn centroid(&self, output: OutputId, rule_strengths: &[f64]) -> f64 {
        let clip = self.clip_levels_all(|r| Self::given_strength(rule_strengths, r));
        self.outputs[output.index()].centroid(&clip[output.index()])
    }

    /// The control surface of `output` over the input ranges (the paper's Figure 4):
    /// `n_do × n_dg` values, row-major with d_o fastest: element `j * n_do + i` is the output at
    /// `d_o = min + i·(max − min)/(n_do − 1)` and `d_g` likewise with `j` (a count of 1 samples
    /// the lower end only). Empty when either count is 0.
    pub fn surface(&self, output: OutputId, n_do: usize, n_dg: usize) -> Vec<f64> {
        if n_do == 0 || n_dg == 0 {
            return Vec::new();
        }
        let grid = |v: &FuzzyVariable, i: usize, n: usize| {
            if n == 1 {
                v.min
            } else {
                v.min + (v.max - v.min) * i as f64 / (n - 1) as f64
            }
        };
        let mut strengths = vec![0.0; self.rules.len()];
        let mut out = Vec::with_capacity(n_do * n_dg);
        for j in 0..n_dg {
            let d_g = grid(&self.system.d_g, j, n_dg);
            for i in 0..n_do {
                let d_o = grid(&self.system.d_o, i, n_do);
                let (b, g, t) = self.infer_into(d_o, d_g, &mut strengths);
                out.push(match output {
                    OutputId::Beta => b,
                    OutputId::Gamma => g,
                    OutputId::Theta => t,
                });
            }
        }
        out
    }
}
