// Layer: the distance-field overlay. Per-cell distances (R32Float, read with textureLoad and
// interpolated bilinearly between cell centres) shaded warm near obstacles and fading out with
// distance, with contour lines every `contour_step_m`.

struct DistanceParams {
    origin_m: vec2<f32>,
    resolution_m: f32,
    max_m: f32,
    size: vec2<u32>,
    contour_step_m: f32,
    _pad: f32,
    near: vec4<f32>,
    far: vec4<f32>,
    contour: vec4<f32>,
};

@group(1) @binding(0) var<uniform> params: DistanceParams;
@group(1) @binding(1) var values: texture_2d<f32>;

@vertex
fn vs_main(@builtin(vertex_index) index: u32) -> FullscreenOut {
    return fullscreen_vertex(index);
}

fn value_at(cell: vec2<i32>) -> f32 {
    let hi = vec2<i32>(params.size) - vec2<i32>(1);
    return textureLoad(values, clamp(cell, vec2<i32>(0), hi), 0).r;
}

@fragment
fn fs_main(in: FullscreenOut) -> @location(0) vec4<f32> {
    let local = (in.world_m - params.origin_m) / params.resolution_m;
    let size_f = vec2<f32>(params.size);
    let inside = all(local >= vec2<f32>(0.0)) && all(local < size_f) && params.size.x > 0u;

    // Bilinear between the four nearest cell centres.
    let p = local - vec2<f32>(0.5);
    let base = floor(p);
    let f = p - base;
    let c = vec2<i32>(base);
    let d00 = value_at(c);
    let d10 = value_at(c + vec2<i32>(1, 0));
    let d01 = value_at(c + vec2<i32>(0, 1));
    let d11 = value_at(c + vec2<i32>(1, 1));
    let d_m = mix(mix(d00, d10, f.x), mix(d01, d11, f.x), f.y);
    let own = value_at(vec2<i32>(floor(local)));

    // Contours, computed in uniform control flow (derivatives need it).
    let step_m = max(params.contour_step_m, 1e-6);
    let bands = d_m / step_m;
    let width = max(fwidth(bands), 1e-6);
    let to_line = abs(fract(bands + 0.5) - 0.5) / width;
    // On ridges and plateaus of the field (where two obstacles are equally near) the
    // distance is flat, and a level that falls on it would fill a whole area: fade contours
    // out where the slope (metres per metre) is small.
    let slope = fwidth(d_m) * view.px_per_m;
    let contour_on = f32(params.contour_step_m > 0.0) * f32(d_m < params.max_m)
        * smoothstep(0.15, 0.4, slope);
    let contour_cov = clamp(1.0 - to_line, 0.0, 1.0) * contour_on;

    let t = clamp(d_m / max(params.max_m, 1e-6), 0.0, 1.0);
    var shade = mix(params.near, params.far, t);
    shade.a = shade.a * (1.0 - t);
    var line = params.contour;
    line.a = line.a * contour_cov;
    var color = over(shade, line);
    // Obstacle cells (distance 0) keep their own colour.
    color.a = color.a * f32(inside) * f32(own > 0.0);
    return to_target(color);
}
