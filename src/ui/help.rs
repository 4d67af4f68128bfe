//! Explain in place: the short texts shown as tooltips on every control and view, in the
//! paper's terms ("A Local Path Planning Algorithm for Robots Based on Improved DWA").

/// "Paper defaults" button.
pub const PAPER_DEFAULTS: &str =
    "Restore every parameter to the paper's Tables 2–4 and the improved DWA (Eq. 9), \
     with the SPEC's choices where the paper gives none (l = 0.5, k = 1, radius 0.2 m).";
/// Original preset.
pub const PRESET_ORIGINAL: &str =
    "Original DWA, Eq. (6): G = α·head + β·dist + γ·vel with fixed α, β, γ.";
/// Improved preset.
pub const PRESET_IMPROVED: &str =
    "Improved DWA, Eq. (9): G' = α·head + β·dist + γ·vel' + θ·goal, with β, γ, θ from the \
     fuzzy controller (Table 1) every cycle and α fixed.";
/// vel' switch.
pub const SWITCH_SMOOTH_VELOCITY: &str =
    "Eq. (7): vel' = (v − l·|v − v_prev|) / v_max penalises changing speed, for smoother driving.";
/// Goal-term switch.
pub const SWITCH_GOAL_TERM: &str =
    "Eq. (8): goal = k·(1 − d_g/d) rewards ending the prediction closer to the goal.";
/// Fuzzy switch.
pub const SWITCH_FUZZY: &str =
    "Section 3.2: β, γ, θ are inferred each cycle from d_o (clearance) and d_g (distance to \
     goal) with the 9 Mamdani rules of Table 1. Off: the fixed values below are used.";
/// α.
pub const ALPHA: &str = "Weight of the heading term (Table 4: α = 0.5, fixed in both planners).";
/// Fixed β.
pub const BETA_FIXED: &str =
    "Weight of the clearance term dist. Fixed in the original DWA (Tables 5–6 try several).";
/// Fixed γ.
pub const GAMMA_FIXED: &str = "Weight of the velocity term vel (or vel'), when fixed.";
/// Fixed θ.
pub const THETA_FIXED: &str =
    "Weight of the goal term when it is on and the fuzzy controller is off.";
/// v max.
pub const V_MAX: &str =
    "Maximum linear velocity (Table 2: 1.0 m/s); the velocity terms divide by it.";
/// v min.
pub const V_MIN: &str = "Minimum linear velocity (Table 2: 0 m/s; negative allows reversing).";
/// ω max.
pub const OMEGA_MAX: &str = "Maximum angular velocity (Table 2: 45 °/s).";
/// ω min.
pub const OMEGA_MIN: &str = "Minimum angular velocity (Table 2: −45 °/s).";
/// a_v.
pub const ACCEL_V: &str =
    "Linear acceleration a_v (Table 2: 0.2 m/s²): the dynamic window Vd spans v ± a_v·dt.";
/// a_ω.
pub const ACCEL_OMEGA: &str = "Angular acceleration a_ω (Table 2: 45 °/s²): Vd spans ω ± a_ω·dt.";
/// Robot radius.
pub const ROBOT_RADIUS: &str =
    "Disc footprint radius (the paper gives none; 0.2 m). Clearance = distance to the nearest \
     obstacle boundary minus this.";
/// dt.
pub const DT: &str = "Sampling interval: one control cycle (Table 3: 0.1 s).";
/// Prediction time.
pub const PREDICT_TIME: &str =
    "Path prediction time (Table 3: 3.0 s): each candidate is rolled out this long at constant (v, ω).";
/// v resolution.
pub const V_RESOLUTION: &str =
    "Velocity resolution of the samples in the window (Table 3: 0.01 m/s).";
/// ω resolution.
pub const OMEGA_RESOLUTION: &str =
    "Angular velocity resolution of the samples in the window (Table 3: 0.5 °/s).";
/// l.
pub const L_PENALTY: &str =
    "l of Eq. (7), below 1 (the paper gives none; 0.5). With l ≥ 1 a robot at rest never speeds up.";
/// k.
pub const K_GOAL: &str =
    "k of Eq. (8) (1). It cancels under sum normalisation and matters under bounds.";
/// dist cap.
pub const DIST_CAP: &str =
    "dist = min(clearance, cap): beyond this clearance a candidate gains nothing (2 m, the d_o range).";
/// Normalisation.
pub const NORMALIZATION: &str =
    "sum: each term divided by its sum over the admissible candidates (Fox et al.). bounds: raw \
     terms, dist / cap; with it fixed-weight robots stop about 2 m before obstacles.";
/// Angular admissibility.
pub const ANGULAR_ADMISSIBILITY: &str =
    "The angular half of Va (Eq. 4), |ω| ≤ sqrt(2·dist·a_ω). It mixes metres with rad/s², and a \
     disc can always turn in place, so it is off by default.";
/// Goal tolerance.
pub const GOAL_TOLERANCE: &str = "A run has reached the goal when it is this close (0.25 m).";
/// Max steps.
pub const MAX_STEPS: &str = "A run ends as timeout after this many control cycles (3000 = 300 s).";
/// Sensor range.
pub const SENSOR_RANGE: &str =
    "Off: the planner knows the whole map. On: it knows only obstacle cells seen within this range so far.";

/// Fuzzy gauges view.
pub const GAUGES: &str =
    "This cycle's weights of Eq. (9): β (clearance), γ (velocity), θ (goal) from the fuzzy \
     controller on [0, 2], α fixed; and its inputs d_o (clearance, 0–2 m) and d_g (distance to \
     goal, 0–15 m).";
/// Rule table view.
pub const RULES: &str =
    "Table 1: the 9 fuzzy rules. Each fires with strength min(μ(d_o), μ(d_g)) this cycle; the \
     strongest is outlined.";
/// Plots view.
pub const PLOTS: &str =
    "The run over time: linear velocity v, angular velocity ω, the safe distance (clearance) and \
     the weights β, γ, θ, on one shared time axis. The red line marks the selected cycle; click a \
     plot to select a cycle.";
/// Metrics box.
pub const METRICS: &str =
    "Like the paper's Table 5: the outcome, the number of control cycles (steps), path length, \
     minimum clearance, time, mean speed, and smoothness (mean |Δv| and how often the \
     acceleration changes sign, what Eq. 7 is for).";
/// Velocity space view.
pub const VELOCITY_SPACE: &str =
    "The dynamic window in the (v, ω) plane, as in Fox et al.: Vs (all velocities the robot can \
     have, grey box), Vd (those reachable in one cycle, the rectangle), and each sampled candidate \
     coloured by its score G (Eq. 6 or 9). × marks colliding samples, hollow ones fail Va (too \
     fast to stop before the obstacle); the white ring is the chosen command.";
/// Membership view.
pub const MEMBERSHIP: &str =
    "Figure 3: the membership functions of the inputs d_o (C, M, F over 0–2 m) and d_g (C, M, F \
     over 0–15 m); the vertical line is this cycle's input and the dots its memberships.";
/// Output sets view.
pub const OUTPUT_SETS: &str =
    "Mamdani inference: each output set is clipped at the strength of the rules that conclude it \
     (min), the clipped sets are joined (max, the filled area), and the weight is the centroid \
     of that area (the vertical line).";
/// Surface view.
pub const SURFACES: &str =
    "Figure 4: the control surfaces β, γ, θ over (d_o, d_g) as colour maps (dark low, yellow \
     high). The white dot is this cycle's operating point, the line its trail over the run.";
/// Candidate inspector.
pub const INSPECTOR: &str =
    "One candidate (v, ω) of this cycle: its raw terms head, dist, vel or vel', goal; the \
     weights; each weighted (normalised) contribution; its score G; and why it is or is not \
     admissible (collision, or Va: v ≤ sqrt(2·dist·a_v)).";
/// Timeline.
pub const TIMELINE: &str =
    "Scrub back to any cycle of the run: the canvas, gauges, velocity space, fuzzy views and plots \
     all show that cycle. Live follows the newest cycle.";
/// Fuzzy editor.
pub const FUZZY_EDITOR: &str =
    "Edit the triangles (a, b, c) of every set and the output labels of the 9 rules of Table 1. \
     Changes apply when valid; Restore paper brings back Section 3.2 as printed.";

/// The "Global path" switch.
pub const GUIDED: &str = "Guided navigation (beyond the paper): plan a global path on the \
known map (A*, 8-connected, kept away from walls by the inflation cost) and let the DWA aim at \
a local goal on it, the look-ahead distance ahead of the robot. The path is replanned when a \
newly seen or painted obstacle blocks it, when the robot strays more than 1 m from it, and \
after a recovery. Off: the paper's purely local planner, which heads straight for the goal.";
/// The recovery switch.
pub const RECOVERY: &str = "Under guidance: when the robot makes less than 0.1 m of progress \
along the path in 3 s, it turns in place toward the local goal, backs up 0.3 m where that is \
clear, and replans. After 3 recoveries without progress the run ends stuck.";
/// Look-ahead of the local goal.
pub const LOOKAHEAD: &str = "How far along the global path, ahead of the robot, the local \
goal lies. The heading and goal terms aim at it; d_g becomes the path length still to go.";
/// Inflation distance.
pub const INFLATION: &str = "Path steps cost more where the robot's clearance is below this \
distance (like a costmap's inflation), so the path keeps to the middle of corridors and still \
passes narrow doors.";
/// Path-term weight.
pub const PATH_WEIGHT: &str = "Weight of the path term: how close a candidate's endpoint ends \
to the global path ahead (normalised like the other terms). 0: no path term.";
/// What the candidates are coloured by.
pub const COLOUR_BY: &str = "Colour the candidates on the canvas and in velocity space by the \
score G, or by one of its terms as the planner normalised it this cycle (the value its weight \
multiplied): head, dist, vel or vel', goal (improved planner), path (guided, with a path \
weight). The colours span this cycle's admissible candidates, lowest dark to highest green; \
colliding and refused candidates keep their marks.";
