//! Colours of the canvas, in sRGB bytes (RGBA, straight alpha), and the score colormap.
//!
//! Everything the renderer draws takes its colour from here, so the UI's legend and the
//! offscreen tests can name the same values.

/// An sRGB colour with straight (not premultiplied) alpha.
pub type Rgba8 = [u8; 4];

/// Canvas outside the map.
pub const BACKGROUND: Rgba8 = [226, 229, 234, 255];
/// A free cell.
pub const FREE: Rgba8 = [250, 250, 247, 255];
/// An obstacle cell the planner knows about.
pub const OBSTACLE: Rgba8 = [46, 52, 64, 255];
/// An obstacle cell that exists in the world but the planner has not seen yet (sensor mode).
pub const UNSEEN_OBSTACLE: Rgba8 = [170, 176, 188, 255];
/// Cell grid lines (drawn translucent over the cells).
pub const GRID_LINE: Rgba8 = [60, 70, 90, 46];
/// The outline of the map.
pub const MAP_BORDER: Rgba8 = [60, 70, 90, 200];
/// A candidate that does not pass the admissibility test (Va).
pub const NON_ADMISSIBLE: Rgba8 = [150, 155, 162, 110];
/// A candidate whose predicted path collides (drawn dashed).
pub const COLLIDING: Rgba8 = [214, 39, 40, 200];
/// The candidate the planner chose this cycle.
pub const CHOSEN: Rgba8 = [255, 122, 0, 255];
/// The outline drawn under the chosen candidate so it stands out on any colour.
pub const CHOSEN_OUTLINE: Rgba8 = [255, 255, 255, 255];
/// The first robot and its trail.
pub const ROBOT_A: Rgba8 = [31, 119, 180, 255];
/// The second robot and its trail (compare mode).
pub const ROBOT_B: Rgba8 = [190, 60, 150, 255];
/// Outline of robot discs and markers.
pub const MARKER_OUTLINE: Rgba8 = [30, 34, 42, 255];
/// The robot's heading line.
pub const HEADING: Rgba8 = [255, 255, 255, 255];
/// The start marker.
pub const START: Rgba8 = [90, 100, 115, 255];
/// The goal marker.
pub const GOAL: Rgba8 = [34, 160, 80, 255];
/// The goal tolerance disc (translucent).
pub const GOAL_AREA: Rgba8 = [34, 160, 80, 60];
/// The sensor-range circle.
pub const SENSOR: Rgba8 = [31, 119, 180, 150];

/// Viridis at t = 0, 1/8, …, 1 (the matplotlib colormap), sRGB.
const VIRIDIS: [[u8; 3]; 9] = [
    [68, 1, 84],
    [72, 40, 120],
    [62, 74, 137],
    [49, 104, 142],
    [38, 130, 142],
    [31, 158, 137],
    [53, 183, 121],
    [109, 205, 89],
    [253, 231, 37],
];

/// The part of viridis the score scale uses: its bright yellow end is cut off because it
/// vanishes against the light free-cell colour.
const VIRIDIS_RANGE: f32 = 0.9;

/// The colour of a candidate with normalised score `t` (0 worst, 1 best of the cycle), opaque.
/// Low scores are dark purple, high scores green-yellow. Out-of-range and NaN values clamp
/// (NaN counts as 0). Use it for the UI's legend so it matches the canvas.
pub fn score_color(t: f32) -> Rgba8 {
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
    let x = t * VIRIDIS_RANGE * (VIRIDIS.len() - 1) as f32;
    let i = (x.floor() as usize).min(VIRIDIS.len() - 2);
    let f = x - i as f32;
    let lerp = |a: u8, b: u8| (f32::from(a) + (f32::from(b) - f32::from(a)) * f).round() as u8;
    let (a, b) = (VIRIDIS[i], VIRIDIS[i + 1]);
    [lerp(a[0], b[0]), lerp(a[1], b[1]), lerp(a[2], b[2]), 255]
}

/// `color` with its alpha replaced.
pub fn with_alpha(color: Rgba8, alpha: u8) -> Rgba8 {
    [color[0], color[1], color[2], alpha]
}

/// Packs a colour for a GPU `Unorm8x4` vertex attribute (bytes in R, G, B, A order).
pub(crate) fn pack(color: Rgba8) -> u32 {
    u32::from_le_bytes(color)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn score_color_ends_and_clamps() {
        assert_eq!(score_color(0.0), [68, 1, 84, 255]);
        assert_eq!(score_color(-3.0), score_color(0.0));
        assert_eq!(score_color(f32::NAN), score_color(0.0));
        assert_eq!(score_color(7.0), score_color(1.0));
        assert_ne!(score_color(1.0), score_color(0.0));
    }

    #[test]
    fn score_color_brightens_monotonically() {
        let luma = |c: Rgba8| {
            0.2126 * f32::from(c[0]) + 0.7152 * f32::from(c[1]) + 0.0722 * f32::from(c[2])
        };
        let mut last = -1.0;
        for i in 0..=20 {
            let l = luma(score_color(i as f32 / 20.0));
            assert!(l > last, "luma must rise with the score");
            last = l;
        }
    }

    #[test]
    fn pack_keeps_byte_order() {
        assert_eq!(pack([1, 2, 3, 4]).to_le_bytes(), [1, 2, 3, 4]);
    }
}
