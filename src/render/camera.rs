//! The one place that converts between screen coordinates and world metres.
//!
//! Screen coordinates are measured from the top-left corner of the canvas with y pointing down
//! (egui's convention, in egui points or in physical pixels — the camera does not care, as long
//! as `pixels_per_m` and the viewport use the same unit). World coordinates are metres with y
//! pointing up (the map's convention). Nothing else in the project flips y.

/// The smallest and largest zoom the camera accepts, in screen units per metre.
pub const PIXELS_PER_M_RANGE: (f64, f64) = (1e-3, 1e6);

/// A 2-D orthographic camera: which world point sits at the centre of the canvas, and how many
/// screen units one metre covers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// World position (metres) shown at the centre of the viewport.
    pub center_m: [f64; 2],
    /// Screen units (points or pixels) per metre; always positive.
    pub pixels_per_m: f64,
}

impl Default for Camera {
    fn default() -> Self {
        Self {
            center_m: [0.0, 0.0],
            pixels_per_m: 50.0,
        }
    }
}

impl Camera {
    /// A camera looking at `center_m` with the given zoom (clamped to [`PIXELS_PER_M_RANGE`]).
    pub fn new(center_m: [f64; 2], pixels_per_m: f64) -> Self {
        Self {
            center_m,
            pixels_per_m: clamp_zoom(pixels_per_m),
        }
    }

    /// The world point (metres, y up) under the screen point `screen_px` (y down, measured from
    /// the viewport's top-left corner) of a viewport `viewport_px` wide and high.
    pub fn world_from_screen(&self, screen_px: [f32; 2], viewport_px: [f32; 2]) -> [f64; 2] {
        let dx_px = f64::from(screen_px[0]) - 0.5 * f64::from(viewport_px[0]);
        let dy_px = f64::from(screen_px[1]) - 0.5 * f64::from(viewport_px[1]);
        [
            self.center_m[0] + dx_px / self.pixels_per_m,
            self.center_m[1] - dy_px / self.pixels_per_m,
        ]
    }

    /// The screen point (y down, from the viewport's top-left corner) where the world point
    /// `world_m` (metres, y up) appears.
    pub fn screen_from_world(&self, world_m: [f64; 2], viewport_px: [f32; 2]) -> [f32; 2] {
        let x =
            0.5 * f64::from(viewport_px[0]) + (world_m[0] - self.center_m[0]) * self.pixels_per_m;
        let y =
            0.5 * f64::from(viewport_px[1]) - (world_m[1] - self.center_m[1]) * self.pixels_per_m;
        [x as f32, y as f32]
    }

    /// Multiplies the zoom by `factor`, keeping the world point under `cursor_px` where it is
    /// on screen (zoom at the cursor). Non-finite or non-positive factors are ignored.
    pub fn zoom_at(&mut self, cursor_px: [f32; 2], factor: f64, viewport_px: [f32; 2]) {
        if !(factor.is_finite() && factor > 0.0) {
            return;
        }
        let anchor_m = self.world_from_screen(cursor_px, viewport_px);
        self.pixels_per_m = clamp_zoom(self.pixels_per_m * factor);
        // Move the centre so that the anchor maps back onto the cursor.
        let after_m = self.world_from_screen(cursor_px, viewport_px);
        self.center_m[0] += anchor_m[0] - after_m[0];
        self.center_m[1] += anchor_m[1] - after_m[1];
    }

    /// Drags the world with the cursor: the content moves by `screen_delta_px` (y down).
    pub fn pan_by(&mut self, screen_delta_px: [f32; 2]) {
        self.center_m[0] -= f64::from(screen_delta_px[0]) / self.pixels_per_m;
        self.center_m[1] += f64::from(screen_delta_px[1]) / self.pixels_per_m;
    }

    /// A camera that shows the whole world rectangle `min_m..max_m` centred in the viewport,
    /// leaving at least `margin_px` free on every side. Degenerate inputs give a sane camera.
    pub fn fit(min_m: [f64; 2], max_m: [f64; 2], viewport_px: [f32; 2], margin_px: f32) -> Self {
        let center_m = [0.5 * (min_m[0] + max_m[0]), 0.5 * (min_m[1] + max_m[1])];
        let width_m = (max_m[0] - min_m[0]).abs().max(1e-6);
        let height_m = (max_m[1] - min_m[1]).abs().max(1e-6);
        let usable_w_px = (f64::from(viewport_px[0]) - 2.0 * f64::from(margin_px)).max(1.0);
        let usable_h_px = (f64::from(viewport_px[1]) - 2.0 * f64::from(margin_px)).max(1.0);
        let pixels_per_m = (usable_w_px / width_m).min(usable_h_px / height_m);
        Self::new(center_m, pixels_per_m)
    }

    /// The column-major matrix that maps world metres (x, y, 0, 1) to clip space for a viewport
    /// of `viewport_px`. Clip y points up like world y, so no flip is needed here; the flip to
    /// screen y happens in the viewport transform.
    pub fn clip_from_world(&self, viewport_px: [f32; 2]) -> [[f32; 4]; 4] {
        let sx = 2.0 * self.pixels_per_m / f64::from(viewport_px[0].max(1.0));
        let sy = 2.0 * self.pixels_per_m / f64::from(viewport_px[1].max(1.0));
        let tx = -self.center_m[0] * sx;
        let ty = -self.center_m[1] * sy;
        [
            [sx as f32, 0.0, 0.0, 0.0],
            [0.0, sy as f32, 0.0, 0.0],
            [0.0, 0.0, 1.0, 0.0],
            [tx as f32, ty as f32, 0.0, 1.0],
        ]
    }

    /// The inverse of [`Camera::clip_from_world`]: clip space back to world metres.
    pub fn world_from_clip(&self, viewport_px: [f32; 2]) -> [[f32; 4]; 4] {
        let hx = 0.5 * f64::from(viewport_px[0].max(1.0)) / self.pixels_per_m;
        let hy = 0.5 * f64::from(viewport_px[1].max(1.0)) / self.pixels_per_m;
        [
            [hx as f32, 0.0, 0.0, 0.0],
            [0.0, hy as f32, 0.0, 0.0],
            [0.0, 0.0, 1.0, 0.0],
            [self.center_m[0] as f32, self.center_m[1] as f32, 0.0, 1.0],
        ]
    }

    /// The same view in another screen unit: `scale` new units per old unit (for example
    /// egui's pixels per point, to turn a camera in points into one in physical pixels).
    pub fn scaled(&self, scale: f64) -> Self {
        Self::new(self.center_m, self.pixels_per_m * scale)
    }
}

fn clamp_zoom(pixels_per_m: f64) -> f64 {
    if pixels_per_m.is_finite() {
        pixels_per_m.clamp(PIXELS_PER_M_RANGE.0, PIXELS_PER_M_RANGE.1)
    } else {
        PIXELS_PER_M_RANGE.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const VIEW: [f32; 2] = [800.0, 600.0];

    fn close(a: [f64; 2], b: [f64; 2], tol: f64) -> bool {
        (a[0] - b[0]).abs() <= tol && (a[1] - b[1]).abs() <= tol
    }

    #[test]
    fn centre_of_viewport_is_camera_centre() {
        let cam = Camera::new([3.0, -2.0], 40.0);
        assert_eq!(cam.world_from_screen([400.0, 300.0], VIEW), [3.0, -2.0]);
    }

    #[test]
    fn screen_y_grows_down_while_world_y_grows_up() {
        let cam = Camera::new([0.0, 0.0], 10.0);
        let above = cam.screen_from_world([0.0, 1.0], VIEW);
        let right = cam.screen_from_world([1.0, 0.0], VIEW);
        assert_eq!(above, [400.0, 290.0]);
        assert_eq!(right, [410.0, 300.0]);
    }

    #[test]
    fn round_trip_world_screen_world() {
        let cam = Camera::new([6.0, 6.0], 37.5);
        for &p in &[[0.0, 0.0], [12.0, 12.0], [1.25, 10.5], [-3.0, 7.0]] {
            let s = cam.screen_from_world(p, VIEW);
            let back = cam.world_from_screen(s, VIEW);
            assert!(close(p, back, 1e-4), "{p:?} -> {s:?} -> {back:?}");
        }
    }

    #[test]
    fn zoom_at_keeps_the_point_under_the_cursor() {
        let mut cam = Camera::new([6.0, 6.0], 50.0);
        let cursor = [123.0, 456.0];
        let before = cam.world_from_screen(cursor, VIEW);
        cam.zoom_at(cursor, 1.7, VIEW);
        assert!((cam.pixels_per_m - 85.0).abs() < 1e-9);
        let after = cam.world_from_screen(cursor, VIEW);
        assert!(close(before, after, 1e-9), "{before:?} vs {after:?}");
        cam.zoom_at(cursor, 0.0, VIEW);
        assert!((cam.pixels_per_m - 85.0).abs() < 1e-9, "bad factor ignored");
    }

    #[test]
    fn pan_moves_content_with_the_cursor() {
        let mut cam = Camera::new([0.0, 0.0], 20.0);
        let p = [1.0, 1.0];
        let s0 = cam.screen_from_world(p, VIEW);
        cam.pan_by([30.0, -10.0]);
        let s1 = cam.screen_from_world(p, VIEW);
        assert!((s1[0] - s0[0] - 30.0).abs() < 1e-4);
        assert!((s1[1] - s0[1] + 10.0).abs() < 1e-4);
    }

    #[test]
    fn fit_shows_the_whole_rectangle_with_margin() {
        let cam = Camera::fit([0.0, 0.0], [12.0, 6.0], VIEW, 10.0);
        // Width limits: (800 - 20) / 12 = 65 px/m; height would allow 580 / 6 ≈ 96.7.
        assert!((cam.pixels_per_m - 65.0).abs() < 1e-9);
        let lo = cam.screen_from_world([0.0, 0.0], VIEW);
        let hi = cam.screen_from_world([12.0, 6.0], VIEW);
        assert!((lo[0] - 10.0).abs() < 1e-3 && (hi[0] - 790.0).abs() < 1e-3);
        assert!(lo[1] <= 600.0 - 10.0 && hi[1] >= 10.0);
    }

    #[test]
    fn clip_matrix_agrees_with_screen_mapping() {
        let cam = Camera::new([2.0, 3.0], 25.0);
        let m = cam.clip_from_world(VIEW);
        let inv = cam.world_from_clip(VIEW);
        for &p in &[[2.0, 3.0], [0.0, 0.0], [10.0, -4.0]] {
            let cx = m[0][0] * p[0] as f32 + m[3][0];
            let cy = m[1][1] * p[1] as f32 + m[3][1];
            // Clip to screen: x right, y down.
            let sx = (cx + 1.0) * 0.5 * VIEW[0];
            let sy = (1.0 - cy) * 0.5 * VIEW[1];
            let s = cam.screen_from_world(p, VIEW);
            assert!((sx - s[0]).abs() < 1e-3 && (sy - s[1]).abs() < 1e-3);
            let wx = inv[0][0] * cx + inv[3][0];
            let wy = inv[1][1] * cy + inv[3][1];
            assert!(close([f64::from(wx), f64::from(wy)], p, 1e-4));
        }
    }

    #[test]
    fn zoom_is_clamped() {
        let cam = Camera::new([0.0, 0.0], f64::NAN);
        assert!(cam.pixels_per_m > 0.0);
        let cam = Camera::new([0.0, 0.0], 1e12);
        assert_eq!(cam.pixels_per_m, PIXELS_PER_M_RANGE.1);
    }
}
