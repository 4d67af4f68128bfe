//! The path shapes of a cycle: with constant (v, ω), pose k is `p0 + v·dt·S_k`, where
//! `S_k = Σ_{j<k} (cos θ_j, sin θ_j)` depends on ω only, so every v of an ω sample shares it.

/// ω samples whose path shapes are computed together, in registers.
pub(super) const SHAPE_LANES: usize = 8;

/// Where [`path_shapes`] leaves the endpoint heading of each ω and its heading vector.
pub(super) struct ShapeEnds<'a> {
    pub heading: &'a mut [f64],
    pub cos: &'a mut [f64],
    pub sin: &'a mut [f64],
}

/// The path shapes `S_k = Σ_{j<k} (cos θ_j, sin θ_j)` of every ω sample (k-major: `S_k` of
/// sample `iw` at `k * nw + iw`) by a rotation recurrence: the heading vector, starting at
/// `heading_rad`, is turned by `cos/sin(ω·dt)` each step. The endpoint heading is summed
/// exactly as [`crate::robot::step_pose`] does. The samples go in blocks of
/// [`SHAPE_LANES`] independent lanes kept in registers (then 4, 2, 1 for the rest), so
/// that every store is a whole block of constant size.
pub(super) fn path_shapes(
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
