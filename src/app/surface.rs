//! What the shell does about its window surface, as pure decisions: given the window's size,
//! the size the surface was last configured to, whether the device was lost, and what
//! `get_current_texture` answered, which action to take. [`super::shell`] carries the
//! actions out; keeping the decisions here lets tests cover every case without a window or
//! a GPU.
//!
//! The cases:
//! - minimised (a zero-size window): no `configure` with 0 × 0 (wgpu refuses it), no draw;
//! - resized: configure to the new size before the next frame;
//! - `Outdated`: configure again and retry; `Lost`: recreate the surface and retry;
//! - `Suboptimal`: draw and present the frame, *then* configure (wgpu refuses `configure`
//!   while a frame is held: doing it first ended the app on a quick resize);
//! - `Timeout` / `Occluded`: skip the frame (retry a timeout; an occluded window is redrawn
//!   when it shows again);
//! - `Validation`: end with a message; device lost: end with a clear message, except for
//!   [`wgpu::DeviceLostReason::Destroyed`], which is the device being dropped at a normal exit.

/// A size in physical pixels: `[width, height]`.
pub type SizePx = [u32; 2];

/// What to do when a frame is due, before asking the surface for a texture.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Prepare {
    /// The device was lost: draw nothing and end the loop with this message.
    Exit(String),
    /// The window has no area (minimised): configure nothing, draw nothing.
    Skip,
    /// The surface is not configured for the window's size: configure it to this size, then
    /// acquire a frame.
    ConfigureThenAcquire(SizePx),
    /// The surface matches the window: acquire a frame.
    Acquire,
}

/// Decides what a due frame needs: `window_px` is the window's inner size now, `configured_px`
/// the size the surface was last configured to (`None`: never configured), `device_lost` the
/// message of a lost device (`None`: the device is fine).
pub fn prepare_frame(
    window_px: SizePx,
    configured_px: Option<SizePx>,
    device_lost: Option<&str>,
) -> Prepare {
    if let Some(message) = device_lost {
        return Prepare::Exit(message.to_string());
    }
    if !has_area(window_px) {
        return Prepare::Skip;
    }
    if configured_px == Some(window_px) {
        Prepare::Acquire
    } else {
        Prepare::ConfigureThenAcquire(window_px)
    }
}

/// Whether a surface of this size can be configured (wgpu refuses a zero side).
pub fn has_area(size_px: SizePx) -> bool {
    size_px[0] > 0 && size_px[1] > 0
}

/// The size to configure the surface to after a `Resized` event, or `None` when the window
/// has no area (minimised): the surface keeps its old configuration until it has one again.
pub fn on_resized(size_px: SizePx) -> Option<SizePx> {
    has_area(size_px).then_some(size_px)
}

/// What `get_current_texture` answered, without the texture (so tests can build it).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Acquired {
    /// A frame, matching the surface.
    Success,
    /// A frame, but the surface has changed (reconfigure for best results).
    Suboptimal,
    /// No frame in time.
    Timeout,
    /// The window is hidden or minimised.
    Occluded,
    /// The configuration no longer matches the window.
    Outdated,
    /// The surface is gone and must be recreated.
    Lost,
    /// A validation error was raised while acquiring.
    Validation,
}

impl Acquired {
    /// The status of a `get_current_texture` answer.
    pub fn of(answer: &wgpu::CurrentSurfaceTexture) -> Self {
        match answer {
            wgpu::CurrentSurfaceTexture::Success(_) => Self::Success,
            wgpu::CurrentSurfaceTexture::Suboptimal(_) => Self::Suboptimal,
            wgpu::CurrentSurfaceTexture::Timeout => Self::Timeout,
            wgpu::CurrentSurfaceTexture::Occluded => Self::Occluded,
            wgpu::CurrentSurfaceTexture::Outdated => Self::Outdated,
            wgpu::CurrentSurfaceTexture::Lost => Self::Lost,
            wgpu::CurrentSurfaceTexture::Validation => Self::Validation,
        }
    }
}

/// What to do with the answer of `get_current_texture`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum FrameAction {
    /// Draw and present the frame.
    Draw,
    /// Draw and present the frame, then configure the surface again (not before: wgpu
    /// refuses `configure` while the frame is held).
    DrawThenReconfigure,
    /// No frame: configure the surface again and ask for another redraw.
    ReconfigureAndRetry,
    /// No frame: recreate the surface from the window, configure it, ask for another redraw.
    RecreateAndRetry,
    /// No frame: skip this one and ask for another redraw.
    SkipAndRetry,
    /// No frame: skip it; the window asks for a redraw when it shows again.
    Skip,
    /// End the loop with this message.
    Exit(String),
}

/// Decides what to do with a `get_current_texture` answer.
pub fn after_acquire(acquired: Acquired) -> FrameAction {
    match acquired {
        Acquired::Success => FrameAction::Draw,
        Acquired::Suboptimal => FrameAction::DrawThenReconfigure,
        Acquired::Outdated => FrameAction::ReconfigureAndRetry,
        Acquired::Lost => FrameAction::RecreateAndRetry,
        // Acquiring already waited for the timeout, so retrying does not spin.
        Acquired::Timeout => FrameAction::SkipAndRetry,
        // Retrying while hidden would spin; winit sends a redraw when the window shows.
        Acquired::Occluded => FrameAction::Skip,
        Acquired::Validation => {
            FrameAction::Exit("the window surface raised a validation error".to_string())
        }
    }
}

/// The user-facing message for a lost device, or `None` when the loss is the device being
/// destroyed, which happens when the app drops it at a normal exit.
pub fn device_lost_message(reason: wgpu::DeviceLostReason, detail: &str) -> Option<String> {
    match reason {
        wgpu::DeviceLostReason::Destroyed => None,
        wgpu::DeviceLostReason::Unknown => {
            let detail = detail.trim();
            Some(if detail.is_empty() {
                "the graphics device was lost (driver reset or GPU removed); \
                 restart DWA Studio (unsaved edits are in the recovery file)"
                    .to_string()
            } else {
                format!(
                    "the graphics device was lost ({detail}); \
                     restart DWA Studio (unsaved edits are in the recovery file)"
                )
            })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_minimised_window_is_neither_configured_nor_drawn() {
        for window in [[0, 0], [0, 600], [800, 0]] {
            assert_eq!(prepare_frame(window, Some([800, 600]), None), Prepare::Skip);
            assert_eq!(prepare_frame(window, None, None), Prepare::Skip);
            assert_eq!(on_resized(window), None, "{window:?}");
        }
    }

    #[test]
    fn a_resized_window_is_configured_to_its_new_size_before_the_frame() {
        assert_eq!(
            prepare_frame([1024, 700], Some([800, 600]), None),
            Prepare::ConfigureThenAcquire([1024, 700])
        );
        // Only one side changed.
        assert_eq!(
            prepare_frame([800, 601], Some([800, 600]), None),
            Prepare::ConfigureThenAcquire([800, 601])
        );
        assert_eq!(on_resized([1, 1]), Some([1, 1]));
        assert_eq!(on_resized([1024, 700]), Some([1024, 700]));
    }

    #[test]
    fn a_surface_never_configured_is_configured_first() {
        // A window that started minimised: its surface was never configured, even if the
        // remembered configuration happens to equal the new size.
        assert_eq!(
            prepare_frame([1, 1], None, None),
            Prepare::ConfigureThenAcquire([1, 1])
        );
    }

    #[test]
    fn a_matching_surface_is_acquired_without_configuring() {
        assert_eq!(
            prepare_frame([800, 600], Some([800, 600]), None),
            Prepare::Acquire
        );
    }

    #[test]
    fn a_lost_device_ends_the_loop_before_anything_is_drawn() {
        let lost = "the graphics device was lost (x)";
        for (window, configured) in [
            ([800, 600], Some([800, 600])),
            ([0, 0], Some([800, 600])),
            ([1024, 700], None),
        ] {
            assert_eq!(
                prepare_frame(window, configured, Some(lost)),
                Prepare::Exit(lost.to_string())
            );
        }
    }

    #[test]
    fn every_surface_answer_has_its_action() {
        let cases = [
            (Acquired::Success, FrameAction::Draw),
            (Acquired::Suboptimal, FrameAction::DrawThenReconfigure),
            (Acquired::Outdated, FrameAction::ReconfigureAndRetry),
            (Acquired::Lost, FrameAction::RecreateAndRetry),
            (Acquired::Timeout, FrameAction::SkipAndRetry),
            (Acquired::Occluded, FrameAction::Skip),
        ];
        for (acquired, action) in cases {
            assert_eq!(after_acquire(acquired), action, "{acquired:?}");
        }
        match after_acquire(Acquired::Validation) {
            FrameAction::Exit(message) => assert!(message.contains("validation"), "{message}"),
            other => panic!("validation: {other:?}"),
        }
    }

    #[test]
    fn the_status_of_each_texture_less_answer_is_read() {
        use wgpu::CurrentSurfaceTexture as C;
        assert_eq!(Acquired::of(&C::Timeout), Acquired::Timeout);
        assert_eq!(Acquired::of(&C::Occluded), Acquired::Occluded);
        assert_eq!(Acquired::of(&C::Outdated), Acquired::Outdated);
        assert_eq!(Acquired::of(&C::Lost), Acquired::Lost);
        assert_eq!(Acquired::of(&C::Validation), Acquired::Validation);
    }

    #[test]
    fn a_device_destroyed_at_exit_is_not_an_error_but_a_lost_one_is() {
        assert_eq!(
            device_lost_message(wgpu::DeviceLostReason::Destroyed, "Device dropped."),
            None
        );
        let message = device_lost_message(wgpu::DeviceLostReason::Unknown, "driver reset")
            .expect("a lost device is reported");
        assert!(message.contains("graphics device was lost"), "{message}");
        assert!(message.contains("driver reset"), "{message}");
        let bare = device_lost_message(wgpu::DeviceLostReason::Unknown, "  ")
            .expect("a lost device is reported");
        assert!(!bare.contains("()"), "{bare}");
        assert!(bare.contains("restart"), "{bare}");
    }
}
