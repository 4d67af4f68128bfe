//! The weight sweep of the app's map: the original planner at every fixed (β, γ) of a grid,
//! computed on background threads while the app goes on, cancellable, its results shown as
//! they come, and started again (after a pause, so that a brush stroke does not start ten)
//! when the map or the robot's parameters change.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use dwa_planner::evidence::batch::ItemResult;
use dwa_planner::evidence::sweep::{run_sweep, Axis, SweepGrid};
use dwa_planner::{Map, Metrics, Params};

use crate::app::compare::original_params;

/// How long the inputs must stay unchanged before a new sweep starts.
pub const DEBOUNCE: Duration = Duration::from_millis(600);

/// One sweep on its threads.
pub struct SweepJob {
    /// The pairs.
    pub grid: SweepGrid,
    map: Map,
    params: Params,
    results: Arc<Mutex<Vec<Option<Metrics>>>>,
    finished: Arc<AtomicUsize>,
    cancel: Arc<AtomicBool>,
    thread: Option<JoinHandle<()>>,
}

impl SweepJob {
    /// Starts the sweep of `grid` on `map` with the robot and window of `params` (the
    /// original planner's cost, as compare mode runs it). Uses every core but one, so that
    /// the app keeps one.
    pub fn start(map: &Map, params: &Params, grid: SweepGrid) -> Result<SweepJob, String> {
        let results = Arc::new(Mutex::new(vec![None; grid.len()]));
        let finished = Arc::new(AtomicUsize::new(0));
        let cancel = Arc::new(AtomicBool::new(false));
        let threads = std::thread::available_parallelism()
            .map_or(1, |n| n.get().saturating_sub(1))
            .max(1);
        let thread = {
            let (results, finished, cancel) = (results.clone(), finished.clone(), cancel.clone());
            let (map, base, grid) = (map.clone(), original_params(params, 0.0, 0.0), grid.clone());
            std::thread::Builder::new()
                .name("weight sweep".to_string())
                .spawn(move || {
                    let on_result = |i: usize, result: &ItemResult| {
                        if let Ok(mut results) = results.lock() {
                            results[i] = result.as_ref().ok().copied();
                        }
                        finished.fetch_add(1, Ordering::Relaxed);
                    };
                    let _ = run_sweep(&[map], &base, &grid, threads, &on_result, &cancel);
                })
                .map_err(|error| format!("cannot start the sweep: {error}"))?
        };
        Ok(SweepJob {
            grid,
            map: map.clone(),
            params: params.clone(),
            results,
            finished,
            cancel,
            thread: Some(thread),
        })
    }

    /// Whether this sweep was started for `map` and `params` (and `grid`).
    pub fn is_for(&self, map: &Map, params: &Params, grid: &SweepGrid) -> bool {
        &self.grid == grid && &self.params == params && &self.map == map
    }

    /// Pairs finished and pairs in all.
    pub fn progress(&self) -> (usize, usize) {
        (
            self.finished.load(Ordering::Relaxed).min(self.grid.len()),
            self.grid.len(),
        )
    }

    /// Whether every pair has finished (or the sweep was cancelled and its threads ended).
    pub fn is_done(&self) -> bool {
        self.thread.as_ref().is_none_or(JoinHandle::is_finished)
    }

    /// Whether it was cancelled.
    pub fn is_cancelled(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }

    /// Each pair's metrics, `None` while it is pending (or did not finish).
    pub fn results(&self) -> Vec<Option<Metrics>> {
        self.results
            .lock()
            .map_or_else(|_| vec![None; self.grid.len()], |r| r.clone())
    }

    /// Asks the threads to stop; they do within a cycle.
    pub fn cancel(&self) {
        self.cancel.store(true, Ordering::Relaxed);
    }
}

impl Drop for SweepJob {
    fn drop(&mut self) {
        // The threads stop within a cycle; nothing waits for them.
        self.cancel();
    }
}

/// The sweep view's state: whether it is shown, its grid, the current sweep, and when the
/// inputs last changed.
pub struct SweepView {
    /// Whether the view is open (a sweep runs only while it is).
    pub open: bool,
    /// Step of both axes over 0…2.
    pub step: f64,
    /// The current (or last) sweep.
    pub job: Option<SweepJob>,
    /// When the map or parameters were first seen to differ from the sweep's.
    changed_at: Option<Instant>,
    /// An error starting a sweep, shown in the view.
    pub error: Option<String>,
    /// Where the heat map's cells were drawn last frame (`None` while it is not shown).
    pub cells_rect: Option<egui::Rect>,
}

impl Default for SweepView {
    fn default() -> Self {
        Self {
            open: false,
            step: 0.1,
            job: None,
            changed_at: None,
            error: None,
            cells_rect: None,
        }
    }
}

impl SweepView {
    /// The grid of the current step: β and γ over 0…2.
    pub fn grid(&self) -> SweepGrid {
        let axis = Axis {
            lo: 0.0,
            hi: 2.0,
            step: self.step,
        };
        SweepGrid::new(axis, axis)
    }

    /// Starts, keeps or restarts the sweep for `map` and `params`: a first sweep at once,
    /// a new one once the inputs have been unchanged for [`DEBOUNCE`]. Returns how soon the
    /// app should look again (a frame), `None` when nothing is running or waiting.
    pub fn update(&mut self, map: &Map, params: &Params, now: Instant) -> Option<Duration> {
        if !self.open {
            return None;
        }
        let grid = self.grid();
        let current = self
            .job
            .as_ref()
            .is_some_and(|job| job.is_for(map, params, &grid) && !job.is_cancelled());
        if current {
            self.changed_at = None;
        } else {
            let changed_at = *self.changed_at.get_or_insert(now);
            let first = self.job.is_none();
            if first || now.duration_since(changed_at) >= DEBOUNCE {
                self.restart(map, params, grid);
            } else {
                return Some(DEBOUNCE.saturating_sub(now.duration_since(changed_at)));
            }
        }
        let running = self.job.as_ref().is_some_and(|job| !job.is_done());
        running.then_some(Duration::from_millis(100))
    }

    /// Cancels the sweep (it stays cancelled until [`SweepView::restart`] or the inputs
    /// change and settle).
    pub fn cancel(&mut self) {
        if let Some(job) = &self.job {
            job.cancel();
        }
    }

    /// Cancels any sweep and starts a new one now.
    pub fn restart(&mut self, map: &Map, params: &Params, grid: SweepGrid) {
        self.cancel();
        self.changed_at = None;
        match SweepJob::start(map, params, grid) {
            Ok(job) => {
                self.job = Some(job);
                self.error = None;
            }
            Err(error) => self.error = Some(error),
        }
    }

    /// Whether the current sweep is out of date (the map or parameters changed since).
    pub fn is_stale(&self, map: &Map, params: &Params) -> bool {
        self.job
            .as_ref()
            .is_some_and(|job| !job.is_for(map, params, &self.grid()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn wait(job: &SweepJob) {
        let start = Instant::now();
        while !job.is_done() {
            assert!(
                start.elapsed() < Duration::from_secs(60),
                "the sweep did not end"
            );
            std::thread::sleep(Duration::from_millis(5));
        }
    }

    #[test]
    fn a_job_fills_every_pair_and_matches_its_inputs() {
        let map = dwa_planner::builtin_map1();
        let params = Params::paper_improved();
        let grid = SweepGrid::new(Axis::parse("1:2:1").unwrap(), Axis::parse("1:2:1").unwrap());
        let job = SweepJob::start(&map, &params, grid.clone()).unwrap();
        wait(&job);
        assert_eq!(job.progress(), (4, 4));
        assert!(job.results().iter().all(Option::is_some));
        assert!(job.is_for(&map, &params, &grid));
        let mut other = map.clone();
        other.goal[0] -= 1.0;
        assert!(!job.is_for(&other, &params, &grid));
    }

    #[test]
    fn cancelling_stops_the_job_early() {
        let map = dwa_planner::builtin_map1();
        let job = SweepJob::start(
            &map,
            &Params::paper_improved(),
            SweepGrid::new(Axis::PAPER, Axis::PAPER),
        )
        .unwrap();
        job.cancel();
        wait(&job);
        assert!(job.is_cancelled());
        assert!(job.progress().0 < 441, "a cancelled sweep ran every pair");
    }

    #[test]
    fn a_change_waits_for_the_debounce_before_restarting() {
        let mut view = SweepView {
            open: true,
            step: 1.0,
            ..SweepView::default()
        };
        let map = dwa_planner::builtin_map1();
        let params = Params::paper_improved();
        let t0 = Instant::now();
        view.update(&map, &params, t0);
        assert!(view
            .job
            .as_ref()
            .unwrap()
            .is_for(&map, &params, &view.grid()));
        let mut edited = map.clone();
        edited.goal[1] -= 1.0;
        let wait_for = view.update(&edited, &params, t0 + Duration::from_millis(10));
        assert!(wait_for.is_some());
        assert!(
            view.is_stale(&edited, &params),
            "restarted before the debounce"
        );
        view.update(&edited, &params, t0 + Duration::from_millis(10) + DEBOUNCE);
        assert!(!view.is_stale(&edited, &params));
    }
}
