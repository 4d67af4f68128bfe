// Layers: candidate trajectories and executed trails. Each instance is one segment of a
// polyline, expanded in the vertex shader to a screen-aligned quad a few pixels wide; the
// fragment shader gives it round caps (so consecutive segments join cleanly), anti-aliased
// edges and, optionally, dashes measured along the polyline.

struct SegmentIn {
    // Segment ends, world metres: (x0, y0, x1, y1).
    @location(0) ends_m: vec4<f32>,
    @location(1) color: vec4<f32>,
    // (width in points, distance along the polyline at the first end in metres,
    //  dash period in points or 0 for a solid line).
    @location(2) params: vec3<f32>,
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
    let a = px_from_world(seg.ends_m.xy);
    let b = px_from_world(seg.ends_m.zw);
    let delta = b - a;
    let len = length(delta);
    var dir = vec2<f32>(1.0, 0.0);
    if len > 1e-4 {
        dir = delta / len;
    }
    let normal = vec2<f32>(-dir.y, dir.x);
    let half_width = 0.5 * seg.params.x * view.px_per_point;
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

    var out: SegmentOut;
    out.clip = vec4<f32>(pos / (view.viewport_px * 0.5), 0.0, 1.0);
    out.color = seg.color;
    out.local_px = vec2<f32>(along, across);
    out.shape_px = vec2<f32>(len, half_width);
    out.dash_px = vec2<f32>(seg.params.y * view.px_per_m, seg.params.z * view.px_per_point);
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
