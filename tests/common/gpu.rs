//! The headless GPU helper for integration tests: an offscreen renderer on whatever adapter
//! wgpu finds without a surface (llvmpipe on machines without a GPU). Tests never skip: with
//! no adapter they fail with the message that says what to install.
//!
//! Use from a test file with `#[path = "common/gpu.rs"] mod gpu;`.

#![allow(dead_code)]

use dwa_studio::render::{headless_device, HeadlessGpu, Offscreen};

/// An offscreen renderer, or a test failure naming the packages to install.
pub fn offscreen() -> Offscreen {
    match Offscreen::new() {
        Ok(o) => o,
        Err(e) => panic!("{e}"),
    }
}

/// A bare headless device and queue, or a test failure naming the packages to install.
pub fn device() -> HeadlessGpu {
    match headless_device() {
        Ok(g) => g,
        Err(e) => panic!("{e}"),
    }
}
