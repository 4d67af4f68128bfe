//! Tests of the fuzzy controller against the paper (Table 1, Figure 4) and brute force.

use super::*;
use proptest::prelude::*;

/// The paper's system built in code from the paper's Table 1, independently of the RON file.
fn hand_built_paper() -> FuzzySystem {
    let cmf = |max: f64| {
        let mid = max / 2.0;
        vec![
            FuzzySet::new("C", 0.0, 0.0, mid),
            FuzzySet::new("M", 0.0, mid, max),
            FuzzySet::new("F", mid, max, max),
        ]
    };
    let sml = vec![
        FuzzySet::new("S", 0.0, 0.0, 1.0),
        FuzzySet::new("M", 0.0, 1.0, 2.0),
        FuzzySet::new("L", 1.0, 2.0, 2.0),
    ];
    let gamma_sets = vec![
        FuzzySet::new("XS", 0.0, 0.0, 0.5),
        FuzzySet::new("S", 0.0, 0.5, 1.0),
        FuzzySet::new("M", 0.5, 1.0, 1.5),
        FuzzySet::new("L", 1.0, 1.5, 2.0),
        FuzzySet::new("XL", 1.5, 2.0, 2.0),
    ];
    let table1 = [
        ("C", "C", "M", "XS", "L"),
        ("C", "M", "L", "S", "M"),
        ("C", "F", "L", "M", "S"),
        ("M", "C", "M", "M", "L"),
        ("M", "M", "M", "L", "M"),
        ("M", "F", "M", "XL", "S"),
        ("F", "C", "S", "M", "L"),
        ("F", "M", "S", "L", "M"),
        ("F", "F", "S", "XL", "S"),
    ];
    FuzzySystem {
        name: "Paper (Section 3.2, Table 1)".to_string(),
        d_o: FuzzyVariable::new("d_o", "m", 0.0, 2.0, cmf(2.0)),
        d_g: FuzzyVariable::new("d_g", "m", 0.0, 15.0, cmf(15.0)),
        beta: FuzzyVariable::new("beta", "", 0.0, 2.0, sml.clone()),
        gamma: FuzzyVariable::new("gamma", "", 0.0, 2.0, gamma_sets),
        theta: FuzzyVariable::new("theta", "", 0.0, 2.0, sml),
        rules: table1
            .iter()
            .map(|&(o, g, b, ga, t)| FuzzyRule::new(o, g, b, ga, t))
            .collect(),
    }
}

/// Brute-force Mamdani straight from the data (label look-ups, no compiled form): the
/// centroid of the aggregated curve sampled at 10 001 evenly spaced points.
fn brute_force(system: &FuzzySystem, out: VarId, d_o: f64, d_g: f64) -> f64 {
    let x_o = system.d_o.clamp(d_o);
    let x_g = system.d_g.clamp(d_g);
    let strengths: Vec<f64> = system
        .rules
        .iter()
        .map(|r| {
            let a = system.membership(VarId::DO, &r.d_o, x_o).unwrap();
            let b = system.membership(VarId::DG, &r.d_g, x_g).unwrap();
            a.min(b)
        })
        .collect();
    let v = system.variable(out);
    // Labels resolved once (to the data's own sets) only to keep the debug-build test fast.
    let concluded: Vec<&FuzzySet> = system
        .rules
        .iter()
        .map(|r| &v.sets[v.set_index(r.label(out)).unwrap()])
        .collect();
    let n = 10_001;
    let (mut sum_mu, mut sum_x_mu) = (0.0, 0.0);
    for i in 0..n {
        let x = v.min + (v.max - v.min) * i as f64 / (n - 1) as f64;
        let mut mu: f64 = 0.0;
        for (set, s) in concluded.iter().zip(&strengths) {
            mu = mu.max(s.min(set.membership(x)));
        }
        sum_mu += mu;
        sum_x_mu += x * mu;
    }
    if sum_mu == 0.0 {
        v.midpoint()
    } else {
        sum_x_mu / sum_mu
    }
}

fn outputs(c: &FuzzyController, d_o: f64, d_g: f64) -> [f64; 3] {
    let o = c.infer(d_o, d_g);
    [o.beta, o.gamma, o.theta]
}

fn check_against_brute_force(system: &FuzzySystem, c: &FuzzyController, d_o: f64, d_g: f64) {
    let got = outputs(c, d_o, d_g);
    for (k, out) in [VarId::Beta, VarId::Gamma, VarId::Theta].iter().enumerate() {
        let want = brute_force(system, *out, d_o, d_g);
        assert!(
            (got[k] - want).abs() < 1e-3,
            "{:?} at d_o={d_o}, d_g={d_g}: exact {} vs brute force {want}",
            out,
            got[k]
        );
    }
}

/// A small deterministic generator (tests must not depend on time or global state).
struct Lcg(u64);

impl Lcg {
    fn next_f64(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn below(&mut self, n: usize) -> usize {
        ((self.next_f64() * n as f64) as usize).min(n - 1)
    }
}

/// A random valid system: random ranges, 1..=MAX sets per variable (overlapping freely, some
/// shoulders, some inner shoulders), random rules. Exercises the breakpoint logic far beyond
/// the paper's tidy partitions.
fn random_system(seed: u64) -> FuzzySystem {
    let mut rng = Lcg(seed ^ 0x9E37_79B9_7F4A_7C15);
    let mut var = |name: &str| {
        let min = rng.next_f64() * 4.0 - 2.0;
        let max = min + 0.5 + rng.next_f64() * 10.0;
        let n = 1 + rng.below(MAX_SETS_PER_VARIABLE);
        let sets = (0..n)
            .map(|i| {
                let span = max - min;
                let mut p = [rng.next_f64(), rng.next_f64(), rng.next_f64()];
                p.sort_by(f64::total_cmp);
                let (mut a, mut b, mut c) =
                    (min + p[0] * span, min + p[1] * span, min + p[2] * span);
                if c - a < 0.05 * span {
                    a = (a - 0.05 * span).max(min);
                    c = (a + 0.1 * span).min(max);
                    b = b.clamp(a, c);
                }
                match rng.below(4) {
                    0 => b = a,
                    1 => b = c,
                    _ => {}
                }
                FuzzySet::new(&format!("s{i}"), a, b, c)
            })
            .collect::<Vec<_>>();
        FuzzyVariable::new(name, "", min, max, sets)
    };
    let d_o = var("x");
    let d_g = var("y");
    let beta = var("p");
    let gamma = var("q");
    let theta = var("r");
    let n_rules = 1 + rng.below(20);
    let pick = |rng: &mut Lcg, v: &FuzzyVariable| v.sets[rng.below(v.sets.len())].label.clone();
    let rules = (0..n_rules)
        .map(|_| FuzzyRule {
            d_o: pick(&mut rng, &d_o),
            d_g: pick(&mut rng, &d_g),
            beta: pick(&mut rng, &beta),
            gamma: pick(&mut rng, &gamma),
            theta: pick(&mut rng, &theta),
        })
        .collect();
    FuzzySystem {
        name: format!("random {seed}"),
        d_o,
        d_g,
        beta,
        gamma,
        theta,
        rules,
    }
}

// ---------------------------------------------------------------- the paper's system

#[test]
fn paper_file_equals_hand_built_system() {
    let system = FuzzySystem::paper();
    assert_eq!(system, hand_built_paper());
    assert_eq!(system.rules.len(), 9);
    assert!(system.validate().is_ok());
}

#[test]
fn exact_centroid_matches_brute_force_on_a_41_by_41_grid() {
    let system = FuzzySystem::paper();
    let c = system.compile().unwrap();
    for i in 0..41 {
        for j in 0..41 {
            let d_o = 2.0 * i as f64 / 40.0;
            let d_g = 15.0 * j as f64 / 40.0;
            check_against_brute_force(&system, &c, d_o, d_g);
        }
    }
}

#[test]
fn exact_centroid_matches_brute_force_on_random_inputs() {
    let system = FuzzySystem::paper();
    let c = system.compile().unwrap();
    let mut rng = Lcg(7);
    for _ in 0..300 {
        // A little beyond the ranges on purpose: clamping is part of the definition.
        let d_o = rng.next_f64() * 2.4 - 0.2;
        let d_g = rng.next_f64() * 16.0 - 0.5;
        check_against_brute_force(&system, &c, d_o, d_g);
    }
}

#[test]
fn hand_computed_corner_values() {
    // At (0, 0) only rule C,C → M, XS, L fires, fully: β = centroid of the triangle (0,1,2)
    // = 1; γ = centroid of the shoulder XS (0,0,0.5) = 0.5/3; θ = centroid of L (1,2,2) = 5/3.
    let c = FuzzySystem::paper().compile().unwrap();
    let [b, g, t] = outputs(&c, 0.0, 0.0);
    assert!((b - 1.0).abs() < 1e-12, "{b}");
    assert!((g - 0.5 / 3.0).abs() < 1e-12, "{g}");
    assert!((t - 5.0 / 3.0).abs() < 1e-12, "{t}");
    // At (2, 15) only rule F,F → S, XL, S: β = θ = 1/3, γ = 2 − 0.5/3.
    let [b, g, t] = outputs(&c, 2.0, 15.0);
    assert!((b - 1.0 / 3.0).abs() < 1e-12, "{b}");
    assert!((g - (2.0 - 0.5 / 3.0)).abs() < 1e-12, "{g}");
    assert!((t - 1.0 / 3.0).abs() < 1e-12, "{t}");
}

#[test]
fn at_set_peaks_exactly_one_rule_fires_with_strength_one() {
    let system = FuzzySystem::paper();
    let c = system.compile().unwrap();
    for o in &system.d_o.sets {
        for g in &system.d_g.sets {
            let out = c.infer(o.b, g.b);
            for (r, (rule, s)) in system.rules.iter().zip(&out.rule_strengths).enumerate() {
                let expected = if rule.d_o == o.label && rule.d_g == g.label {
                    1.0
                } else {
                    0.0
                };
                assert_eq!(*s, expected, "rule {r} at d_o={}, d_g={}", o.b, g.b);
            }
        }
    }
    // d_o = 0, d_g = 0 fires only rule 0 (C, C).
    let out = c.infer(0.0, 0.0);
    assert_eq!(out.rule_strengths[0], 1.0);
    assert_eq!(out.rule_strengths[1..].iter().sum::<f64>(), 0.0);
}

#[test]
fn rule_strength_is_the_min_of_the_memberships() {
    // d_o = 0.25: C 0.75, M 0.25; d_g = 3: C 0.6, M 0.4.
    let c = FuzzySystem::paper().compile().unwrap();
    let s = c.infer(0.25, 3.0).rule_strengths;
    let expect = [0.6, 0.4, 0.0, 0.25, 0.25, 0.0, 0.0, 0.0, 0.0];
    for (got, want) in s.iter().zip(expect) {
        assert!((got - want).abs() < 1e-12, "{s:?}");
    }
}

fn grid_values(c: &FuzzyController, out: OutputId, n: usize) -> Vec<(f64, f64, f64)> {
    let surface = c.surface(out, n, n);
    let mut v = Vec::new();
    for j in 0..n {
        for i in 0..n {
            let d_o = 2.0 * i as f64 / (n - 1) as f64;
            let d_g = 15.0 * j as f64 / (n - 1) as f64;
            v.push((d_o, d_g, surface[j * n + i]));
        }
    }
    v
}

#[test]
fn beta_is_largest_close_to_obstacles_and_far_from_goal() {
    let c = FuzzySystem::paper().compile().unwrap();
    let b = |o, g| c.infer(o, g).beta;
    let best = b(0.0, 15.0);
    for (o, g) in [(0.0, 0.0), (2.0, 0.0), (2.0, 15.0)] {
        assert!(best > b(o, g) + 0.1, "corner ({o},{g})");
    }
    let grid = grid_values(&c, OutputId::Beta, 41);
    let max = grid.iter().map(|p| p.2).fold(f64::MIN, f64::max);
    let min = grid.iter().map(|p| p.2).fold(f64::MAX, f64::min);
    assert!(best >= max - 1e-12);
    // Every maximiser is at the closest d_o; every minimiser at the farthest d_o.
    for &(o, _, v) in &grid {
        if v >= max - 1e-9 {
            assert_eq!(o, 0.0);
        }
        if v <= min + 1e-9 {
            assert_eq!(o, 2.0);
        }
    }
}

#[test]
fn theta_grows_as_the_goal_gets_closer() {
    let c = FuzzySystem::paper().compile().unwrap();
    let grid = grid_values(&c, OutputId::Theta, 41);
    for i in 0..41 {
        for j in 1..41 {
            let nearer = grid[(j - 1) * 41 + i].2;
            let farther = grid[j * 41 + i].2;
            assert!(
                farther <= nearer + 1e-12,
                "θ rises with d_g at d_o index {i}, d_g index {j}: {nearer} → {farther}"
            );
        }
        // And it really changes: large at the goal, small far away.
        assert!(grid[i].2 > grid[40 * 41 + i].2 + 1.0);
    }
}

#[test]
fn gamma_is_largest_far_from_both_and_smallest_close_to_both() {
    let c = FuzzySystem::paper().compile().unwrap();
    let g = |o, d| c.infer(o, d).gamma;
    let far = g(2.0, 15.0);
    let close = g(0.0, 0.0);
    for (o, d) in [(0.0, 15.0), (2.0, 0.0)] {
        assert!(
            far > g(o, d) + 0.1 && close < g(o, d) - 0.1,
            "corner ({o},{d})"
        );
    }
    let grid = grid_values(&c, OutputId::Gamma, 41);
    let max = grid.iter().map(|p| p.2).fold(f64::MIN, f64::max);
    let min = grid.iter().map(|p| p.2).fold(f64::MAX, f64::min);
    assert!(far >= max - 1e-12);
    assert!(close <= min + 1e-12);
}

#[test]
fn no_rule_firing_gives_the_range_midpoint() {
    let mut system = FuzzySystem::paper();
    system.rules.truncate(1); // only C, C
    let c = system.compile().unwrap();
    let out = c.infer(2.0, 15.0);
    assert_eq!(out.rule_strengths, vec![0.0]);
    assert_eq!((out.beta, out.gamma, out.theta), (1.0, 1.0, 1.0));
    assert_eq!(brute_force(&system, VarId::Beta, 2.0, 15.0), 1.0);
}

#[test]
fn non_finite_inputs_are_clamped_and_nan_reads_as_the_lower_end() {
    let c = FuzzySystem::paper().compile().unwrap();
    assert_eq!(c.infer(f64::INFINITY, f64::INFINITY), c.infer(2.0, 15.0));
    assert_eq!(
        c.infer(f64::NEG_INFINITY, f64::NEG_INFINITY),
        c.infer(0.0, 0.0)
    );
    assert_eq!(c.infer(f64::NAN, 3.0), c.infer(0.0, 3.0));
    assert_eq!(c.infer(1.3, f64::NAN), c.infer(1.3, 0.0));
    assert_eq!(c.infer(-5.0, 99.0), c.infer(0.0, 15.0));
    let o = c.infer(f64::NAN, f64::NAN);
    assert!(o.beta.is_finite() && o.gamma.is_finite() && o.theta.is_finite());
}

#[test]
fn infer_into_equals_infer_and_tolerates_any_slice_length() {
    let c = FuzzySystem::paper().compile().unwrap();
    let full = c.infer(0.7, 4.2);
    let mut short = [f64::NAN; 2];
    let w = c.infer_into(0.7, 4.2, &mut short);
    assert_eq!(w, (full.beta, full.gamma, full.theta));
    assert_eq!(&short[..], &full.rule_strengths[..2]);
    let mut long = [-1.0; 12];
    c.infer_into(0.7, 4.2, &mut long);
    assert_eq!(&long[..9], &full.rule_strengths[..]);
    assert_eq!(&long[9..], &[-1.0; 3]);
    assert_eq!(c.infer_into(0.7, 4.2, &mut []), w);
}

#[test]
fn drawing_helpers_agree_with_inference() {
    let system = FuzzySystem::paper();
    let c = system.compile().unwrap();
    let out = c.infer(0.4, 9.0);
    // aggregated_value equals the brute-force curve.
    for k in 0..=40 {
        let x = 2.0 * k as f64 / 40.0;
        let mut want: f64 = 0.0;
        for (r, s) in system.rules.iter().zip(&out.rule_strengths) {
            want = want.max(s.min(system.membership(VarId::Gamma, &r.gamma, x).unwrap()));
        }
        assert!((c.aggregated_value(OutputId::Gamma, &out.rule_strengths, x) - want).abs() < 1e-12);
    }
    assert_eq!(
        c.aggregated_value(OutputId::Gamma, &out.rule_strengths, 2.5),
        0.0
    );
    assert_eq!(c.centroid(OutputId::Beta, &out.rule_strengths), out.beta);
    assert_eq!(c.centroid(OutputId::Theta, &out.rule_strengths), out.theta);
    // Clip levels: max strength of the rules concluding each set.
    let clip = c.clip_levels(OutputId::Beta, &out.rule_strengths);
    assert_eq!(clip.len(), 3);
    for (k, set) in system.beta.sets.iter().enumerate() {
        let want = system
            .rules
            .iter()
            .zip(&out.rule_strengths)
            .filter(|(r, _)| r.beta == set.label)
            .map(|(_, s)| *s)
            .fold(0.0, f64::max);
        assert_eq!(clip[k], want);
    }
    // Surface layout: element j * n_do + i.
    let s = c.surface(OutputId::Gamma, 5, 3);
    assert_eq!(s.len(), 15);
    assert_eq!(s[2 * 5 + 1], c.infer(0.5, 15.0).gamma);
    assert_eq!(s[5 + 4], c.infer(2.0, 7.5).gamma);
    assert!(c.surface(OutputId::Beta, 0, 4).is_empty());
    // Memberships, shoulders included.
    assert_eq!(system.membership(VarId::DO, "C", -1.0), Some(1.0));
    assert_eq!(system.membership(VarId::DO, "C", 0.5), Some(0.5));
    assert_eq!(system.membership(VarId::DO, "F", 3.0), Some(1.0));
    assert_eq!(system.membership(VarId::DO, "M", 3.0), Some(0.0));
    assert_eq!(system.membership(VarId::DO, "Q", 1.0), None);
    assert_eq!(system.membership(VarId::DO, "M", f64::NAN), Some(0.0));
}

#[test]
fn inner_shoulders_stay_at_one_toward_their_side() {
    let s = FuzzySet::new("L", 0.5, 0.5, 1.0);
    assert_eq!(s.membership(0.0), 1.0);
    assert_eq!(s.membership(0.75), 0.5);
    assert_eq!(s.membership(1.2), 0.0);
    let r = FuzzySet::new("R", 0.5, 1.0, 1.0);
    assert_eq!(r.membership(0.4), 0.0);
    assert_eq!(r.membership(0.75), 0.5);
    assert_eq!(r.membership(7.0), 1.0);
}

#[test]
fn exact_centroid_matches_brute_force_on_random_systems() {
    for seed in 0..60u64 {
        let system = random_system(seed);
        system.validate().unwrap();
        let c = system.compile().unwrap();
        let mut rng = Lcg(seed);
        for _ in 0..12 {
            let d_o = system.d_o.min + rng.next_f64() * (system.d_o.max - system.d_o.min);
            let d_g = system.d_g.min + rng.next_f64() * (system.d_g.max - system.d_g.min);
            // Outputs span up to 10.5 units; 10 001 samples still resolve 1e-3 comfortably.
            check_against_brute_force(&system, &c, d_o, d_g);
        }
    }
}

#[test]
fn invalid_system_infers_midpoints() {
    let mut system = FuzzySystem::paper();
    system.rules.clear();
    let o = system.infer(0.0, 0.0);
    assert_eq!((o.beta, o.gamma, o.theta), (1.0, 1.0, 1.0));
    assert!(o.rule_strengths.is_empty());
    // And the convenience path equals the compiled path for a valid one.
    let p = FuzzySystem::paper();
    assert_eq!(p.infer(0.3, 4.0), p.compile().unwrap().infer(0.3, 4.0));
}

// ---------------------------------------------------------------- validation

fn error_of(edit: impl Fn(&mut FuzzySystem)) -> FuzzyError {
    let mut system = FuzzySystem::paper();
    edit(&mut system);
    match system.validate() {
        Err(e) => e,
        Ok(()) => panic!("edit was accepted"),
    }
}

#[test]
fn validation_names_the_problem() {
    let e = error_of(|s| s.rules[3].d_g = "Z".into());
    assert_eq!(e.location, "rules[3].d_g");
    assert!(e.message.contains("unknown label \"Z\"") && e.message.contains("C, M, F"));

    let e = error_of(|s| s.rules[0].gamma = "XXL".into());
    assert_eq!(e.location, "rules[0].gamma");

    let e = error_of(|s| s.rules.clear());
    assert_eq!(e.location, "rules");
    assert!(e.message.contains("at least one rule"));

    let e = error_of(|s| s.d_g.max = -1.0);
    assert_eq!(e.location, "d_g.min/max");
    assert!(e.message.contains("min < max"));

    let e = error_of(|s| s.beta.min = f64::NAN);
    assert!(e.message.contains("finite"));

    let e = error_of(|s| s.gamma.sets[2] = FuzzySet::new("M", 1.0, 0.5, 1.5));
    assert_eq!(e.location, "gamma.sets[2]");
    assert!(e.message.contains("a <= b <= c"));

    let e = error_of(|s| s.theta.sets[2].c = 2.5);
    assert_eq!(e.location, "theta.sets[2]");
    assert!(e.message.contains("outside the range [0, 2]"));

    let e = error_of(|s| s.d_o.sets[1] = FuzzySet::new("M", 1.0, 1.0, 1.0));
    assert!(e.message.contains("zero width"));

    let e = error_of(|s| s.d_o.sets[1].label = "C".into());
    assert_eq!(e.location, "d_o.sets[1]");
    assert!(e.message.contains("used twice"));

    let e = error_of(|s| s.d_o.sets[1].label = "very far".into());
    assert!(e.message.contains("letters, digits"));

    let e = error_of(|s| s.d_o.sets.clear());
    assert_eq!(e.location, "d_o.sets");

    let e = error_of(|s| {
        s.d_o.sets = (0..=MAX_SETS_PER_VARIABLE)
            .map(|i| FuzzySet::new(&format!("s{i}"), 0.0, 1.0, 2.0))
            .collect()
    });
    assert!(e.message.contains("supported"));

    let e = error_of(|s| s.theta.name = "beta".into());
    assert_eq!(e.location, "theta.name");
    assert!(e.to_string().starts_with("theta.name: name \"beta\""));

    assert!(FuzzyController::new(&{
        let mut s = FuzzySystem::paper();
        s.rules.clear();
        s
    })
    .is_err());
}

// ---------------------------------------------------------------- RON and .fll

#[test]
fn ron_round_trip() {
    let paper = FuzzySystem::paper();
    let text = paper.to_ron_string();
    assert_eq!(FuzzySystem::from_ron_str(&text).unwrap(), paper);

    let mut edited = random_system(3);
    edited.name = "edited \"quoted\" name".into();
    edited.d_o.unit = "m".into();
    let back = FuzzySystem::from_ron_str(&edited.to_ron_string()).unwrap();
    assert_eq!(back, edited);
}

#[test]
fn ron_errors_are_reported() {
    let e = FuzzySystem::from_ron_str("(name: \"x\", d_o: ").unwrap_err();
    assert!(e.starts_with("fuzzy system RON:"), "{e}");
    let bad = PAPER_RON.replace("(label: \"XL\", a: 1.5", "(label: \"XL\", a: 2.5");
    let e = FuzzySystem::from_ron_str(&bad).unwrap_err();
    assert!(e.contains("gamma.sets[4]"), "{e}");
    let typo = PAPER_RON.replace("unit: \"m\"", "units: \"m\"");
    assert!(FuzzySystem::from_ron_str(&typo).is_err());
}

#[test]
fn fll_export_has_the_expected_form() {
    let text = FuzzySystem::paper().to_fll_string();
    for line in [
        "Engine: Paper__Section_3_2__Table_1_",
        "InputVariable: d_o",
        "  range: 0 15",
        "  lock-range: true",
        "  term: C Triangle 0 0 1",
        "  term: XL Triangle 1.5 2 2",
        "OutputVariable: gamma",
        "  aggregation: Maximum",
        "  defuzzifier: Centroid 10001",
        "RuleBlock: mamdani",
        "  conjunction: Minimum",
        "  implication: Minimum",
        "  activation: General",
        "  rule: if d_o is C and d_g is C then beta is M and gamma is XS and theta is L",
        "  rule: if d_o is F and d_g is F then beta is S and gamma is XL and theta is S",
    ] {
        assert!(
            text.lines().any(|l| l == line),
            "missing {line:?} in\n{text}"
        );
    }
    assert_eq!(text.matches("  rule: ").count(), 9);
}

#[test]
fn fll_round_trip() {
    let paper = FuzzySystem::paper();
    assert_eq!(
        FuzzySystem::from_fll_str(&paper.to_fll_string()).unwrap(),
        paper
    );
    // Inner shoulders go out as trapezoids and come back as shoulders.
    let mut edited = paper.clone();
    edited.beta.sets[0] = FuzzySet::new("S", 0.25, 0.25, 1.0);
    edited.beta.sets[2] = FuzzySet::new("L", 1.0, 1.75, 1.75);
    let text = edited.to_fll_string();
    assert!(text.contains("term: S Trapezoid 0 0 0.25 1"));
    assert!(text.contains("term: L Trapezoid 1 1.75 2 2"));
    assert_eq!(FuzzySystem::from_fll_str(&text).unwrap(), edited);
    for seed in 0..20 {
        let s = random_system(seed);
        assert_eq!(FuzzySystem::from_fll_str(&s.to_fll_string()).unwrap(), s);
    }
}

#[test]
fn fll_import_refuses_other_semantics() {
    let text = FuzzySystem::paper().to_fll_string();
    let e = FuzzySystem::from_fll_str(
        &text.replace("implication: Minimum", "implication: AlgebraicProduct"),
    )
    .unwrap_err();
    assert!(e.contains("implication") && e.contains("line "), "{e}");
    let e = FuzzySystem::from_fll_str(&text.replace(" and d_g is C then", " or d_g is C then"))
        .unwrap_err();
    assert!(e.contains("supported form"), "{e}");
    let e =
        FuzzySystem::from_fll_str(&text.replace("term: C Triangle 0 0 1", "term: C Gaussian 0 1"))
            .unwrap_err();
    assert!(e.contains("Triangle"), "{e}");
    let e =
        FuzzySystem::from_fll_str(&text.replace("then beta is M", "then beta is Q")).unwrap_err();
    assert!(e.contains("unknown label \"Q\""), "{e}");
    // fuzzylite 5 keywords are accepted.
    let old = text
        .replace("conjunction:", "and:")
        .replace("aggregation:", "accumulation:");
    assert_eq!(
        FuzzySystem::from_fll_str(&old).unwrap(),
        FuzzySystem::paper()
    );
}

#[test]
fn fll_written_by_fuzzylite_reads_back_as_the_paper() {
    // Our export, loaded and exported again by pyfuzzylite 8.0.6 (its number format, its key
    // order). pyfuzzylite also agreed with our exact centroid to within 1e-7 on a 21 x 21
    // grid (checked by hand with `examples/fuzzy_fll_export.rs`; fuzzylite is not a dependency).
    let text = include_str!("testdata/paper-exported-by-pyfuzzylite-8.0.6.fll");
    assert_eq!(
        FuzzySystem::from_fll_str(text).unwrap(),
        FuzzySystem::paper()
    );
}

// ---------------------------------------------------------------- properties

proptest! {
    #[test]
    fn prop_finite_inputs_give_finite_outputs_in_range(
        d_o in -1e300f64..1e300,
        d_g in -1e300f64..1e300,
    ) {
        let c = FuzzySystem::paper().compile().unwrap();
        let o = c.infer(d_o, d_g);
        for v in [o.beta, o.gamma, o.theta] {
            prop_assert!(v.is_finite() && (0.0..=2.0).contains(&v));
        }
        for s in &o.rule_strengths {
            prop_assert!((0.0..=1.0).contains(s));
        }
    }

    #[test]
    fn prop_any_f64_input_gives_no_nan(d_o in any::<f64>(), d_g in any::<f64>()) {
        let c = FuzzySystem::paper().compile().unwrap();
        let o = c.infer(d_o, d_g);
        prop_assert!(o.beta.is_finite() && o.gamma.is_finite() && o.theta.is_finite());
        prop_assert!(o.rule_strengths.iter().all(|s| s.is_finite()));
    }
}

proptest! {
    // Each case runs three 10 001-point brute-force centroids: fewer cases keep debug tests fast.
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn prop_matches_brute_force_in_range(d_o in 0.0f64..=2.0, d_g in 0.0f64..=15.0) {
        let system = FuzzySystem::paper();
        let c = system.compile().unwrap();
        let got = outputs(&c, d_o, d_g);
        for (k, out) in [VarId::Beta, VarId::Gamma, VarId::Theta].iter().enumerate() {
            let want = brute_force(&system, *out, d_o, d_g);
            prop_assert!((got[k] - want).abs() < 1e-3);
        }
    }
}

proptest! {
    #[test]
    fn prop_random_systems_are_finite_and_in_range(seed in any::<u64>(), x in any::<f64>(), y in any::<f64>()) {
        let system = random_system(seed);
        let c = system.compile().unwrap();
        let o = c.infer(x, y);
        for (v, var) in [(o.beta, &system.beta), (o.gamma, &system.gamma), (o.theta, &system.theta)] {
            prop_assert!(v.is_finite() && v >= var.min && v <= var.max);
        }
    }
}
