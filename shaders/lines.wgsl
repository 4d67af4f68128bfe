// Layers: candidate trajectories, executed trails and footprint outlines. Polylines come as
// a stream of points; instance i is the segment from point i to point i + 1 (the same buffer
// bound a second time one point further on), expanded in the vertex shader to a
// screen-aligned quad a few pixels wide; the fragment shader gives it round caps (so
// consecutive segments join cleanly), anti-aliased edges and, optionally, dashes measured
// along the polyline. A point whose width is NO_SEGMENT starts no segment (the last point of
// a polyline: the next point belongs to the next polyline).

// Widths and dash periods are in 1/256 point.
const WIDTH_UNITS_PER_PT: f32 = 256.0;
const NO_SEGMENT: u32 = 65535u;

struct SegmentIn {
    // First end, world metres, and the style of the segment starting there.
    @location(0) a_m: vec2<f32>,
    @location(1) color: vec4<f32>,
    // Distance along the polyline at the first end, metres.
    @location(2) along_m: f32,
    // (width, dash period or 0 for a solid line), 1/256 point.
    @location(3) width_dash: vec2<u32>,
    // Second end (the next point), world metres.
    @location(4) b_m: vec2<f32>,
};

struct SegmentOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) color: vec4<f32>,
    // (along, across) in pixels from the first end.
    @location(1) local_px: vec2<f32>,
    // (segment length, half width) in pixels.
    @location(2) @interpolate(flat) shape_px: vec2<f32>,
    // (distance along the polyline at the first end, dash period), pixels.
    @location(3) @interpolate(flat) dash_px: vec2<f32>,
};

fn px_from_world(p: vec2<f32>) -> vec2<f32> {
    let clip = view.clip_from_world * vec4<f32>(p, 0.0, 1.0);
    return clip.xy * view.viewport_px * 0.5;
}

@vertex
fn vs_main(@builtin(vertex_index) index: u32, seg: SegmentIn) -> SegmentOut {
    var out: SegmentOut;
    if seg.width_dash.x == NO_SEGMENT {
        // No segment: all six corners at one point outside the clip volume, nothing drawn.
        out.clip = vec4<f32>(2.0, 2.0, 2.0, 1.0);
        out.color = vec4<f32>(0.0);
        out.local_px = vec2<f32>(0.0);
        out.shape_px = vec2<f32>(0.0);
        out.dash_px = vec2<f32>(0.0);
        return out;
    }
    let width_pt = f32(seg.width_dash.x) / WIDTH_UNITS_PER_PT;
    let dash_pt = f32(seg.width_dash.y) / WIDTH_UNITS_PER_PT;
    let a = px_from_world(seg.a_m);
    let b = px_from_world(seg.b_m);
    let delta = b - a;
    let len = length(delta);
    var dir = vec2<f32>(1.0, 0.0);
    if len > 1e-4 {
        dir = delta / len;
    }
    let normal = vec2<f32>(-dir.y, dir.x);
    let half_width = 0.5 * width_pt * view.px_per_point;
    // One pixel of margin for the anti-aliased edge.
    let reach = half_width + 1.0;

    // Two triangles: corners (end, side) = (0,-) (1,-) (0,+) (0,+) (1,-) (1,+).
    var ends = array<f32, 6>(0.0, 1.0, 0.0, 0.0, 1.0, 1.0);
    var sides = array<f32, 6>(-1.0, -1.0, 1.0, 1.0, -1.0, 1.0);
    let end = ends[index];
    let side = sides[index];
    let along = mix(-reach, len + reach, end);
    let across = side * reach;
    let pos = a + dir * along + normal * across;

    out.clip = vec4<f32>(pos / (view.viewport_px * 0.5), 0.0, 1.0);
    out.color = seg.color;
    out.local_px = vec2<f32>(along, across);
    out.shape_px = vec2<f32>(len, half_width);
    out.dash_px = vec2<f32>(seg.along_m * view.px_per_m, dash_pt * view.px_per_point);
    return out;
}

@fragment
fn fs_main(in: SegmentOut) -> @location(0) vec4<f32> {
    let len = in.shape_px.x;
    let half_width = in.shape_px.y;
    let along = clamp(in.local_px.x, 0.0, len);
    let dist = length(vec2<f32>(in.local_px.x - along, in.local_px.y));
    var coverage = clamp(half_width + 0.5 - dist, 0.0, 1.0);
    let period = in.dash_px.y;
    if period > 0.0 {
        let phase = fract((in.dash_px.x + along) / period);
        coverage = coverage * f32(phase < 0.6);
    }
    var color = in.color;
    color.a = color.a * coverage;
    return to_target(color);
}
