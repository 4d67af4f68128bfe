//! Playback: how many planning cycles to run in a frame.
//!
//! The run itself is deterministic; playback only decides how many `step()`s a frame makes,
//! from the time the frame took and the chosen speed, carrying fractions of a cycle over so
//! that ×1 runs one cycle per `dt` of wall time.

/// The speeds offered, as multiples of real time; the last entry is "as fast as possible".
pub const SPEEDS: [Speed; 8] = [
    Speed::Times(0.25),
    Speed::Times(0.5),
    Speed::Times(1.0),
    Speed::Times(2.0),
    Speed::Times(4.0),
    Speed::Times(8.0),
    Speed::Times(16.0),
    Speed::Max,
];

/// A playback speed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Speed {
    /// Simulated seconds per wall-clock second.
    Times(f64),
    /// As many cycles as fit in [`MAX_SPEED_BUDGET_S`] of each frame.
    Max,
}

impl Speed {
    /// The label in the speed menu.
    pub fn label(self) -> String {
        match self {
            Speed::Times(f) => format!("×{f}"),
            Speed::Max => "max".to_string(),
        }
    }
}

/// At "max" speed, a frame spends at most this long stepping (seconds), so the window stays
/// responsive.
pub const MAX_SPEED_BUDGET_S: f64 = 0.012;

/// No frame runs more than this many cycles at a fixed speed; a long stall (a minimised
/// window, a debugger) drops the backlog instead of freezing to catch up.
pub const MAX_CYCLES_PER_FRAME: usize = 400;

/// Playback state.
#[derive(Clone, Debug)]
pub struct Playback {
    /// Whether cycles run by themselves.
    pub playing: bool,
    /// Index into [`SPEEDS`].
    pub speed_index: usize,
    /// Simulated time owed to the run but not yet stepped (seconds).
    carry_s: f64,
}

impl Default for Playback {
    fn default() -> Self {
        Self {
            playing: false,
            speed_index: 2,
            carry_s: 0.0,
        }
    }
}

/// How a frame should step the run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FrameSteps {
    /// Exactly this many cycles.
    Cycles(usize),
    /// Step until the time budget is used.
    UntilBudget,
}

impl Playback {
    /// The current speed.
    pub fn speed(&self) -> Speed {
        SPEEDS[self.speed_index.min(SPEEDS.len() - 1)]
    }

    /// Starts or pauses; pausing drops any owed fraction of a cycle.
    pub fn toggle(&mut self) {
        self.playing = !self.playing;
        self.carry_s = 0.0;
    }

    /// Stops (the run ended or was reset).
    pub fn stop(&mut self) {
        self.playing = false;
        self.carry_s = 0.0;
    }

    /// Seconds of wall time until the next cycle is due while playing at a fixed speed with
    /// cycles of `dt_s`; `None` at "max" speed (every frame steps) or when paused.
    pub fn until_next_cycle_s(&self, dt_s: f64) -> Option<f64> {
        match self.speed() {
            Speed::Times(factor) if self.playing && factor > 0.0 && dt_s > 0.0 => {
                Some(((dt_s - self.carry_s) / factor).clamp(0.0, dt_s / factor))
            }
            _ => None,
        }
    }

    /// The cycles to run for a frame that took `frame_s` seconds, with cycles of `dt_s`.
    pub fn steps_for_frame(&mut self, frame_s: f64, dt_s: f64) -> FrameSteps {
        if !self.playing {
            return FrameSteps::Cycles(0);
        }
        match self.speed() {
            Speed::Max => FrameSteps::UntilBudget,
            Speed::Times(factor) => {
                if !(frame_s.is_finite() && frame_s > 0.0 && dt_s > 0.0) {
                    return FrameSteps::Cycles(0);
                }
                self.carry_s += frame_s * factor;
                // The small tolerance keeps 6 frames of 1/60 s at ×1 from landing just
                // below one 0.1 s cycle through rounding.
                let cycles = ((self.carry_s + 1e-9) / dt_s).floor();
                if cycles >= MAX_CYCLES_PER_FRAME as f64 {
                    self.carry_s = 0.0;
                    return FrameSteps::Cycles(MAX_CYCLES_PER_FRAME);
                }
                self.carry_s = (self.carry_s - cycles * dt_s).max(0.0);
                FrameSteps::Cycles(cycles as usize)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn times_one_runs_one_cycle_per_dt_of_wall_time() {
        let mut p = Playback {
            playing: true,
            ..Playback::default()
        };
        let mut total = 0;
        for _ in 0..60 {
            if let FrameSteps::Cycles(n) = p.steps_for_frame(1.0 / 60.0, 0.1) {
                total += n;
            }
        }
        assert_eq!(total, 10, "one second at ×1 is ten 0.1 s cycles");
        p.speed_index = 6; // ×16
        assert_eq!(p.steps_for_frame(0.1, 0.1), FrameSteps::Cycles(16));
        assert_eq!(
            p.steps_for_frame(1000.0, 0.1),
            FrameSteps::Cycles(MAX_CYCLES_PER_FRAME)
        );
        p.stop();
        assert_eq!(p.steps_for_frame(0.1, 0.1), FrameSteps::Cycles(0));
    }
}
