// Shared by every layer shader: the renderer prepends this file to each of them.
// Colours arrive as sRGB with straight alpha; `to_target` converts them for the colour target
// (linear when the target format is sRGB) and premultiplies alpha for the blend state.

struct View {
    clip_from_world: mat4x4<f32>,
    world_from_clip: mat4x4<f32>,
    // Viewport size in physical pixels.
    viewport_px: vec2<f32>,
    // Physical pixels per metre.
    px_per_m: f32,
    // Physical pixels per screen point (egui's pixels_per_point; 1 offscreen).
    px_per_point: f32,
    // 1 when the target format is sRGB (the GPU encodes), 0 when shaders write sRGB values.
    srgb_target: u32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
};

@group(0) @binding(0) var<uniform> view: View;

fn srgb_to_linear(c: vec3<f32>) -> vec3<f32> {
    let lo = c / 12.92;
    let hi = pow((c + vec3<f32>(0.055)) / 1.055, vec3<f32>(2.4));
    return select(hi, lo, c <= vec3<f32>(0.04045));
}

// Straight sRGB colour in, premultiplied colour for the target out.
fn to_target(c: vec4<f32>) -> vec4<f32> {
    var rgb = c.rgb;
    if view.srgb_target != 0u {
        rgb = srgb_to_linear(rgb);
    }
    return vec4<f32>(rgb * c.a, c.a);
}

// Source-over compositing of straight colours: `src` over `dst`, both straight alpha.
fn over(dst: vec4<f32>, src: vec4<f32>) -> vec4<f32> {
    let a = src.a + dst.a * (1.0 - src.a);
    if a <= 0.0 {
        return vec4<f32>(0.0);
    }
    let rgb = (src.rgb * src.a + dst.rgb * dst.a * (1.0 - src.a)) / a;
    return vec4<f32>(rgb, a);
}

// A triangle that covers the whole viewport, with the world position of each corner.
struct FullscreenOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world_m: vec2<f32>,
};

fn fullscreen_vertex(index: u32) -> FullscreenOut {
    // (-1,-1), (3,-1), (-1,3): one triangle over the clip square.
    let x = f32(i32(index & 1u) * 4 - 1);
    let y = f32(i32(index >> 1u) * 4 - 1);
    var out: FullscreenOut;
    out.clip = vec4<f32>(x, y, 0.0, 1.0);
    out.world_m = (view.world_from_clip * vec4<f32>(x, y, 0.0, 1.0)).xy;
    return out;
}
