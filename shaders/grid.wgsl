// Layer: the occupancy grid. One full-viewport triangle; each fragment looks up its cell in an
// R8 texture (nearest, via textureLoad), and draws the background outside the map.

struct GridParams {
    origin_m: vec2<f32>,
    resolution_m: f32,
    _pad: f32,
    // Cells along x and y; zero when there is no grid (background only).
    size: vec2<u32>,
    _pad2: vec2<u32>,
    background: vec4<f32>,
    free: vec4<f32>,
    obstacle: vec4<f32>,
    unseen: vec4<f32>,
};

@group(1) @binding(0) var<uniform> grid: GridParams;
@group(1) @binding(1) var cells: texture_2d<f32>;

@vertex
fn vs_main(@builtin(vertex_index) index: u32) -> FullscreenOut {
    return fullscreen_vertex(index);
}

@fragment
fn fs_main(in: FullscreenOut) -> @location(0) vec4<f32> {
    let cell_f = floor((in.world_m - grid.origin_m) / grid.resolution_m);
    let size_f = vec2<f32>(grid.size);
    let inside = all(cell_f >= vec2<f32>(0.0)) && all(cell_f < size_f);
    if !inside {
        return to_target(grid.background);
    }
    let value = textureLoad(cells, vec2<i32>(cell_f), 0).r;
    var color = grid.free;
    if value > 0.75 {
        color = grid.obstacle;
    } else if value > 0.25 {
        color = grid.unseen;
    }
    return to_target(color);
}
