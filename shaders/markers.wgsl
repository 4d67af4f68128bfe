// Layer: round markers drawn as signed-distance shapes on screen-aligned quads: the robot
// disc with its heading, the start pose, the goal with its tolerance disc, and the dashed
// sensor-range circle. Sizes have a minimum in points so markers stay visible when zoomed out.

const KIND_ROBOT: u32 = 0u;
const KIND_RING: u32 = 1u;
const KIND_GOAL: u32 = 2u;
const KIND_START: u32 = 3u;

struct MarkerIn {
    // (x, y) centre in world metres, radius in metres, heading in radians.
    @location(0) shape: vec4<f32>,
    @location(1) fill: vec4<f32>,
    @location(2) stroke: vec4<f32>,
    // (kind, stroke width in points, minimum radius in points, dash period in points).
    @location(3) params: vec4<f32>,
};

struct MarkerOut {
    @builtin(position) clip: vec4<f32>,
    // Offset from the centre in pixels, y up.
    @location(0) local_px: vec2<f32>,
    @location(1) @interpolate(flat) fill: vec4<f32>,
    @location(2) @interpolate(flat) stroke: vec4<f32>,
    // (radius px, stroke px, heading rad, dash period px).
    @location(3) @interpolate(flat) geom: vec4<f32>,
    @location(4) @interpolate(flat) kind: u32,
};

// How far beyond its radius each kind draws (the start marker's heading tick sticks out).
fn extent(kind: u32) -> f32 {
    if kind == KIND_START {
        return 2.2;
    }
    return 1.0;
}

@vertex
fn vs_main(@builtin(vertex_index) index: u32, m: MarkerIn) -> MarkerOut {
    let kind = u32(m.params.x + 0.5);
    let radius_px = max(m.shape.z * view.px_per_m, m.params.z * view.px_per_point);
    let stroke_px = m.params.y * view.px_per_point;
    let reach = radius_px * extent(kind) + stroke_px + 2.0;

    var xs = array<f32, 6>(-1.0, 1.0, -1.0, -1.0, 1.0, 1.0);
    var ys = array<f32, 6>(-1.0, -1.0, 1.0, 1.0, -1.0, 1.0);
    let local = vec2<f32>(xs[index], ys[index]) * reach;
    let center = view.clip_from_world * vec4<f32>(m.shape.xy, 0.0, 1.0);

    var out: MarkerOut;
    out.clip = vec4<f32>(center.xy + local / (view.viewport_px * 0.5), 0.0, 1.0);
    out.local_px = local;
    out.fill = m.fill;
    out.stroke = m.stroke;
    out.geom = vec4<f32>(radius_px, stroke_px, m.shape.w, m.params.w * view.px_per_point);
    out.kind = kind;
    return out;
}

// Coverage of a signed distance (negative inside), one pixel of anti-aliasing.
fn cover(sd: f32) -> f32 {
    return clamp(0.5 - sd, 0.0, 1.0);
}

// Distance from p to the segment a-b.
fn segment_distance(p: vec2<f32>, a: vec2<f32>, b: vec2<f32>) -> f32 {
    let ab = b - a;
    let t = clamp(dot(p - a, ab) / max(dot(ab, ab), 1e-6), 0.0, 1.0);
    return length(p - a - ab * t);
}

fn with_alpha(c: vec4<f32>, coverage: f32) -> vec4<f32> {
    return vec4<f32>(c.rgb, c.a * coverage);
}

@fragment
fn fs_main(in: MarkerOut) -> @location(0) vec4<f32> {
    let p = in.local_px;
    let r = in.geom.x;
    let stroke = in.geom.y;
    let dir = vec2<f32>(cos(in.geom.z), sin(in.geom.z));
    let d = length(p);
    var color = vec4<f32>(0.0);

    if in.kind == KIND_ROBOT {
        color = with_alpha(in.fill, cover(d - r));
        // Outline: a band of `stroke` just inside the rim.
        let ring = abs(d - (r - 0.5 * stroke)) - 0.5 * stroke;
        color = over(color, with_alpha(in.stroke, cover(ring)));
        // Heading: from a third of the radius out to the rim, so the centre keeps the fill.
        let half_w = max(0.1 * r, 1.0 * view.px_per_point);
        let heading = segment_distance(p, dir * (0.33 * r), dir * (r - stroke)) - half_w;
        color = over(color, with_alpha(vec4<f32>(1.0, 1.0, 1.0, 1.0), cover(heading)));
    } else if in.kind == KIND_RING {
        let ring = abs(d - r) - 0.5 * stroke;
        var coverage = cover(ring);
        let period = in.geom.w;
        if period > 0.0 {
            let arc_px = (atan2(p.y, p.x) + 3.14159265) * r;
            coverage = coverage * f32(fract(arc_px / period) < 0.6);
        }
        color = with_alpha(in.stroke, coverage);
    } else if in.kind == KIND_GOAL {
        color = with_alpha(in.fill, cover(d - r));
        let ring = abs(d - r) - 0.5 * stroke;
        color = over(color, with_alpha(in.stroke, cover(ring)));
        let dot_r = max(min(0.3 * r, 6.0 * view.px_per_point), 2.0 * view.px_per_point);
        color = over(color, with_alpha(in.stroke, cover(d - dot_r)));
    } else {
        // Start: a ring with a tick pointing along the start heading.
        let ring = abs(d - r) - 0.5 * stroke;
        color = with_alpha(in.stroke, cover(ring));
        let tick = segment_distance(p, dir * r, dir * (2.1 * r)) - 0.5 * stroke;
        color = over(color, with_alpha(in.stroke, cover(tick)));
        color = over(color, with_alpha(in.fill, cover(d - (r - stroke))));
    }
    return to_target(color);
}
