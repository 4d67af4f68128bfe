// Layer: thin lines along cell edges (fading out when cells get small on screen) and the
// outline of the map. One full-viewport triangle; line coverage from the distance in pixels.

struct LinesParams {
    origin_m: vec2<f32>,
    resolution_m: f32,
    // 1 to draw the cell lines, 0 for the map outline only.
    cell_lines: u32,
    size: vec2<u32>,
    _pad: vec2<u32>,
    line_color: vec4<f32>,
    border_color: vec4<f32>,
};

@group(1) @binding(0) var<uniform> params: LinesParams;

@vertex
fn vs_main(@builtin(vertex_index) index: u32) -> FullscreenOut {
    return fullscreen_vertex(index);
}

@fragment
fn fs_main(in: FullscreenOut) -> @location(0) vec4<f32> {
    let px_per_cell = params.resolution_m * view.px_per_m;
    let local = (in.world_m - params.origin_m) / params.resolution_m;
    let size_f = vec2<f32>(params.size);

    // Distance (pixels) to the nearest interior cell edge.
    let to_edge_cells = abs(fract(local + vec2<f32>(0.5)) - vec2<f32>(0.5));
    let to_edge_px = min(to_edge_cells.x, to_edge_cells.y) * px_per_cell;
    let half_line_px = 0.5 * view.px_per_point;
    let line_cov = clamp(half_line_px + 0.5 - to_edge_px, 0.0, 1.0);
    let fade = smoothstep(4.0, 12.0, px_per_cell) * f32(params.cell_lines);
    let inside = all(local >= vec2<f32>(0.0)) && all(local <= size_f);
    var color = params.line_color;
    color.a = color.a * line_cov * fade * f32(inside);

    // Distance (pixels) to the map outline, inside or outside.
    let lo = -local;
    let hi = local - size_f;
    let outside_cells = max(max(lo, hi), vec2<f32>(0.0));
    let inside_cells = min(max(max(lo.x, hi.x), max(lo.y, hi.y)), 0.0);
    let to_border_px = abs(length(outside_cells) + inside_cells) * px_per_cell;
    let border_cov = clamp(view.px_per_point + 0.5 - to_border_px, 0.0, 1.0);
    var border = params.border_color;
    border.a = border.a * border_cov * f32(params.size.x > 0u);

    return to_target(over(color, border));
}
