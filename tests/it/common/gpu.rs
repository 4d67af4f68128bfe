//! The headless GPU helper for integration tests: an offscreen renderer on whatever adapter
//! wgpu finds without a surface (llvmpipe on machines without a GPU). Tests never skip: with
//! no adapter they fail with the message that says what to install.

use dwa_render::Offscreen;

/// An offscreen renderer, or a test failure naming the packages to install.
pub fn offscreen() -> Offscreen {
    match Offscreen::new() {
        Ok(o) => o,
        Err(e) => panic!("{e}"),
    }
}
