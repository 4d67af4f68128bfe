//! The one place that converts between screen coordinates and world metres.
//!
//! Screen coordinates are measured from the top-left corner of the canvas with y pointing down
//! (egui's convention, in egui points or in physical pixels — the camera does not care, as long
//! as `pixels_per_m` and the viewport use the same unit). World coordinates are metres with y
//! pointing up (the map's convention). Nothing else in the project flips y.
//!
//! The conversions are affine maps ([`Camera::world_from_screen`],
//! [`Camera::screen_from_world`], [`Camera::clip_from_world`]); [`Camera::world_point`] and
//! [`Camera::screen_point`] apply them to one point.

use glam::{DAffine2, DVec2, Mat4, Vec2};

/// The smallest and largest zoom the camera accepts, in screen units per metre.
pub const PIXELS_PER_M_RANGE: (f64, f64) = (1e-3, 1e6);

/// A 2-D orthographic camera: which world point sits at the centre of the canvas, and how many
/// screen units one metre covers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// World position (metres) shown at the centre of the viewport.
    pub center_m: DVec2,
    /// Screen units (points or pixels) per metre; always positive.
    pub pixels_per_m: f64,
}

impl Default for Camera {
    fn default() -> Self {
        Self {
            center_m: DVec2::ZERO,
            pixels_per_m: 50.0,
        }
    }
}

impl Camera {
    /// A camera looking at `center_m` with the given zoom (clamped to [`PIXELS_PER_M_RANGE`]).
    pub fn new(center_m: impl Into<DVec2>, pixels_per_m: f64) -> Self {
        Self {
            center_m: center_m.into(),
            pixels_per_m: clamp_zoom(pixels_per_m),
        }
    }

    /// The map from screen points (y down, measured from the top-left corner of a viewport
    /// `viewport_px` wide and high) to world metres (y up).
    pub fn world_from_screen(&self, viewport_px: impl Into<Vec2>) -> DAffine2 {
        let half_viewport = 0.5 * viewport_px.into().as_dvec2();
        let flip_and_unzoom = DAffine2::from_scale(DVec2::new(1.0, -1.0) / self.pixels_per_m);
        DAffine2::from_translation(self.center_m)
            * flip_and_unzoom
            * DAffine2::from_translation(-half_viewport)
    }

    /// The map from world metres (y up) to screen points (y down, from the top-left corner of
    /// a viewport `viewport_px` wide and high).
    pub fn screen_from_world(&self, viewport_px: impl Into<Vec2>) -> DAffine2 {
        let half_viewport = 0.5 * viewport_px.into().as_dvec2();
        let screen_from_centered = DAffine2::from_translation(half_viewport);
        let flip_and_zoom = DAffine2::from_scale(DVec2::new(self.pixels_per_m, -self.pixels_per_m));
        screen_from_centered * flip_and_zoom * DAffine2::from_translation(-self.center_m)
    }

    /// The world point (metres, y up) under the screen point `screen_px` (y down, measured from
    /// the viewport's top-left corner) of a viewport `viewport_px` wide and high.
    pub fn world_point(&self, screen_px: impl Into<Vec2>, viewport_px: impl Into<Vec2>) -> DVec2 {
        self.world_from_screen(viewport_px)
            .transform_point2(screen_px.into().as_dvec2())
    }

    /// The screen point (y down, from the viewport's top-left corner) where the world point
    /// `world_m` (metres, y up) appears.
    pub fn screen_point(&self, world_m: impl Into<DVec2>, viewport_px: impl Into<Vec2>) -> Vec2 {
        self.screen_from_world(viewport_px)
            .transform_point2(world_m.into())
            .as_vec2()
    }

    /// Multiplies the zoom by `factor`, keeping the world point under `cursor_px` where it is
    /// on screen (zoom at the cursor). Non-finite or non-positive factors are ignored.
    pub fn zoom_at(
        &mut self,
        cursor_px: impl Into<Vec2>,
        factor: f64,
        viewport_px: impl Into<Vec2>,
    ) {
        if !(factor.is_finite() && factor > 0.0) {
            return;
        }
        let (cursor_px, viewport_px) = (cursor_px.into(), viewport_px.into());
        let anchor_m = self.world_point(cursor_px, viewport_px);
        self.pixels_per_m = clamp_zoom(self.pixels_per_m * factor);
        // Move the centre so that the anchor maps back onto the cursor.
        self.center_m += anchor_m - self.world_point(cursor_px, viewport_px);
    }

    /// Drags the world with the cursor: the content moves by `screen_delta_px` (y down).
    pub fn pan_by(&mut self, screen_delta_px: impl Into<Vec2>) {
        let delta_px = screen_delta_px.into().as_dvec2();
        self.center_m += DVec2::new(-delta_px.x, delta_px.y) / self.pixels_per_m;
    }

    /// A camera that shows the whole world rectangle `min_m..max_m` centred in the viewport,
    /// leaving at least `margin_px` free on every side. Degenerate inputs give a sane camera.
    pub fn fit(
        min_m: impl Into<DVec2>,
        max_m: impl Into<DVec2>,
        viewport_px: impl Into<Vec2>,
        margin_px: f32,
    ) -> Self {
        let (min_m, max_m) = (min_m.into(), max_m.into());
        let size_m = (max_m - min_m).abs().max(DVec2::splat(1e-6));
        let usable_px =
            (viewport_px.into().as_dvec2() - 2.0 * f64::from(margin_px)).max(DVec2::ONE);
        let pixels_per_m = (usable_px / size_m).min_element();
        Self::new(0.5 * (min_m + max_m), pixels_per_m)
    }

    /// The matrix that maps world metres (x, y, 0, 1) to clip space for a viewport of
    /// `viewport_px`. Clip y points up like world y, so no flip is needed here; the flip to
    /// screen y happens in the viewport transform.
    pub fn clip_from_world(&self, viewport_px: impl Into<Vec2>) -> Mat4 {
        let scale = 2.0 * self.pixels_per_m / viewport_px.into().max(Vec2::ONE).as_dvec2();
        let clip_from_world =
            DAffine2::from_scale(scale) * DAffine2::from_translation(-self.center_m);
        mat4_from_affine(clip_from_world)
    }

    /// The inverse of [`Camera::clip_from_world`]: clip space back to world metres.
    pub fn world_from_clip(&self, viewport_px: impl Into<Vec2>) -> Mat4 {
        let half_extent_m = 0.5 * viewport_px.into().max(Vec2::ONE).as_dvec2() / self.pixels_per_m;
        mat4_from_affine(
            DAffine2::from_translation(self.center_m) * DAffine2::from_scale(half_extent_m),
        )
    }

    /// The same view in another screen unit: `scale` new units per old unit (for example
    /// egui's pixels per point, to turn a camera in points into one in physical pixels).
    pub fn scaled(&self, scale: f64) -> Self {
        Self::new(self.center_m, self.pixels_per_m * scale)
    }
}

/// A 2-D affine map as the 4 × 4 matrix that applies it to (x, y, z, 1), z unchanged.
fn mat4_from_affine(a: DAffine2) -> Mat4 {
    let m = a.matrix2.as_mat2();
    let t = a.translation.as_vec2();
    Mat4::from_cols_array_2d(&[
        [m.x_axis.x, m.x_axis.y, 0.0, 0.0],
        [m.y_axis.x, m.y_axis.y, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
        [t.x, t.y, 0.0, 1.0],
    ])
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

    fn close(a: DVec2, b: impl Into<DVec2>, tol: f64) -> bool {
        (a - b.into()).abs().max_element() <= tol
    }

    #[test]
    fn centre_of_viewport_is_camera_centre() {
        let cam = Camera::new([3.0, -2.0], 40.0);
        assert!(close(
            cam.world_point([400.0f32, 300.0], VIEW),
            [3.0, -2.0],
            1e-12
        ));
    }

    #[test]
    fn screen_y_grows_down_while_world_y_grows_up() {
        let cam = Camera::new([0.0, 0.0], 10.0);
        let above = cam.screen_point([0.0, 1.0], VIEW);
        let right = cam.screen_point([1.0, 0.0], VIEW);
        assert_eq!(above, Vec2::new(400.0, 290.0));
        assert_eq!(right, Vec2::new(410.0, 300.0));
    }

    #[test]
    fn round_trip_world_screen_world() {
        let cam = Camera::new([6.0, 6.0], 37.5);
        for &p in &[[0.0, 0.0], [12.0, 12.0], [1.25, 10.5], [-3.0, 7.0]] {
            let s = cam.screen_point(p, VIEW);
            let back = cam.world_point(s, VIEW);
            assert!(close(back, p, 1e-4), "{p:?} -> {s:?} -> {back:?}");
        }
    }

    #[test]
    fn the_two_maps_are_inverses() {
        let cam = Camera::new([2.5, -1.0], 64.0);
        let identity = cam.world_from_screen(VIEW) * cam.screen_from_world(VIEW);
        assert!(
            identity.abs_diff_eq(DAffine2::IDENTITY, 1e-12),
            "{identity:?}"
        );
    }

    #[test]
    fn zoom_at_keeps_the_point_under_the_cursor() {
        let mut cam = Camera::new([6.0, 6.0], 50.0);
        let cursor = [123.0f32, 456.0];
        let before = cam.world_point(cursor, VIEW);
        cam.zoom_at(cursor, 1.7, VIEW);
        assert!((cam.pixels_per_m - 85.0).abs() < 1e-9);
        let after = cam.world_point(cursor, VIEW);
        assert!(close(before, after, 1e-9), "{before:?} vs {after:?}");
        cam.zoom_at(cursor, 0.0, VIEW);
        assert!((cam.pixels_per_m - 85.0).abs() < 1e-9, "bad factor ignored");
    }

    #[test]
    fn pan_moves_content_with_the_cursor() {
        let mut cam = Camera::new([0.0, 0.0], 20.0);
        let p = [1.0, 1.0];
        let s0 = cam.screen_point(p, VIEW);
        cam.pan_by([30.0f32, -10.0]);
        let s1 = cam.screen_point(p, VIEW);
        assert!((s1.x - s0.x - 30.0).abs() < 1e-4);
        assert!((s1.y - s0.y + 10.0).abs() < 1e-4);
    }

    #[test]
    fn fit_shows_the_whole_rectangle_with_margin() {
        let cam = Camera::fit([0.0, 0.0], [12.0, 6.0], VIEW, 10.0);
        // Width limits: (800 - 20) / 12 = 65 px/m; height would allow 580 / 6 ≈ 96.7.
        assert!((cam.pixels_per_m - 65.0).abs() < 1e-9);
        let lo = cam.screen_point([0.0, 0.0], VIEW);
        let hi = cam.screen_point([12.0, 6.0], VIEW);
        assert!((lo.x - 10.0).abs() < 1e-3 && (hi.x - 790.0).abs() < 1e-3);
        assert!(lo.y <= 600.0 - 10.0 && hi.y >= 10.0);
    }

    #[test]
    fn clip_matrix_agrees_with_screen_mapping() {
        let cam = Camera::new([2.0, 3.0], 25.0);
        let clip_from_world = cam.clip_from_world(VIEW);
        let world_from_clip = cam.world_from_clip(VIEW);
        for &p in &[[2.0, 3.0], [0.0, 0.0], [10.0, -4.0]] {
            let world = DVec2::from(p).as_vec2().extend(0.0).extend(1.0);
            let clip = clip_from_world * world;
            // Clip to screen: x right, y down.
            let sx = (clip.x + 1.0) * 0.5 * VIEW[0];
            let sy = (1.0 - clip.y) * 0.5 * VIEW[1];
            let s = cam.screen_point(p, VIEW);
            assert!((sx - s.x).abs() < 1e-3 && (sy - s.y).abs() < 1e-3);
            let back = world_from_clip * clip;
            assert!(close(back.truncate().truncate().as_dvec2(), p, 1e-4));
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
