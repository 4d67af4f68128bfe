//! Layer: the candidate trajectories of the current cycle.
//!
//! Draw order, bottom to top: non-admissible (grey, thin), admissible from the lowest score to
//! the highest (coloured by [`score_color`](crate::palette::score_color)), colliding (red,
//! dashed), then the chosen one (orange on a white outline, thick), so the best ones are never
//! hidden under worse ones.

use glam::Vec2;

use crate::lines::{push_polyline, LineBatch, LinePipeline, LinePoint, Stroke};
use crate::palette;
use crate::scene::{CandidateKind, CandidatePath, LineStyle};

/// Dash period of colliding candidates, points.
const COLLIDING_DASH_PT: f32 = 7.0;

/// GPU state of the trajectory layer.
pub(crate) struct TrajectoryLayer {
    batch: LineBatch,
    scratch: Vec<LinePoint>,
    order: Vec<usize>,
    /// What the buffer holds: the scene's `candidates_revision` and the style it was built
    /// with (`None`: unknown, rebuild at the next `prepare`).
    uploaded: Option<(u64, LineStyle)>,
    /// Bytes written by the last `prepare` (0 when it kept the buffer).
    last_upload_bytes: u64,
}

impl TrajectoryLayer {
    pub(crate) fn new() -> Self {
        Self {
            batch: LineBatch::new("candidate segments"),
            scratch: Vec::new(),
            order: Vec::new(),
            uploaded: None,
            last_upload_bytes: 0,
        }
    }

    /// Builds and uploads the segments of `candidates`, unless `revision` (non-zero) and
    /// `style` are those of the segments already in the buffer: then nothing is touched, so
    /// showing the same cycle again (a paused run, ×1 playback between cycles, hovering)
    /// costs no CPU work and no upload.
    pub(crate) fn prepare(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        candidates: &[CandidatePath],
        revision: u64,
        style: &LineStyle,
    ) {
        let key = (revision != 0).then_some((revision, *style));
        if key.is_some() && key == self.uploaded {
            self.last_upload_bytes = 0;
            return;
        }
        sort_draw_order(candidates, &mut self.order);
        self.scratch.clear();
        let mut segments = 0;
        let scratch = &mut self.scratch;
        for_each_stroke(candidates, style, &self.order, |points, stroke| {
            segments += push_polyline(scratch, points, stroke);
        });
        self.batch.upload(device, queue, &self.scratch, segments);
        self.last_upload_bytes = std::mem::size_of_val(self.scratch.as_slice()) as u64;
        self.uploaded = key;
    }

    /// Bytes of segments the last `prepare` wrote (0: the buffer was already up to date).
    pub(crate) fn last_upload_bytes(&self) -> u64 {
        self.last_upload_bytes
    }

    pub(crate) fn paint(&self, pass: &mut wgpu::RenderPass<'_>, pipeline: &LinePipeline) {
        self.batch.paint(pass, pipeline);
    }

    pub(crate) fn segment_count(&self) -> u32 {
        self.batch.count()
    }

    pub(crate) fn capacity_bytes(&self) -> u64 {
        self.batch.capacity_bytes()
    }
}

/// The strokes of one candidate (the chosen one has two: outline, then colour).
fn strokes(c: &CandidatePath, style: &LineStyle) -> [Option<Stroke>; 2] {
    match c.kind {
        CandidateKind::NonAdmissible => [
            Some(Stroke {
                color: palette::NON_ADMISSIBLE,
                width_pt: style.rejected_width_pt,
                dash_pt: 0.0,
            }),
            None,
        ],
        CandidateKind::Admissible => [
            Some(Stroke {
                color: palette::score_color(c.score),
                width_pt: style.candidate_width_pt,
                dash_pt: 0.0,
            }),
            None,
        ],
        CandidateKind::Colliding => [
            Some(Stroke {
                color: palette::COLLIDING,
                width_pt: style.rejected_width_pt.max(1.25),
                dash_pt: COLLIDING_DASH_PT,
            }),
            None,
        ],
        CandidateKind::Chosen => [
            Some(Stroke {
                color: palette::CHOSEN_OUTLINE,
                width_pt: style.chosen_width_pt + 3.0,
                dash_pt: 0.0,
            }),
            Some(Stroke {
                color: palette::CHOSEN,
                width_pt: style.chosen_width_pt,
                dash_pt: 0.0,
            }),
        ],
    }
}

/// Fills `order` with the indices of `candidates` in draw order: by kind, then by score
/// (stable: ties keep the planner's lattice order; NaN scores sort as 0).
pub(crate) fn sort_draw_order(candidates: &[CandidatePath], order: &mut Vec<usize>) {
    order.clear();
    order.extend(0..candidates.len());
    let key = |c: &CandidatePath| {
        let s = if c.score.is_nan() { 0.0 } else { c.score };
        (c.kind, s)
    };
    order.sort_by(|&a, &b| {
        let (ka, sa) = key(&candidates[a]);
        let (kb, sb) = key(&candidates[b]);
        ka.cmp(&kb).then(sa.total_cmp(&sb))
    });
}

/// Calls `f` with each polyline to draw and its stroke, bottom first, for `candidates` in
/// `order` (from [`sort_draw_order`]).
pub(crate) fn for_each_stroke(
    candidates: &[CandidatePath],
    style: &LineStyle,
    order: &[usize],
    mut f: impl FnMut(&[Vec2], Stroke),
) {
    let chosen_start = order
        .iter()
        .position(|&i| candidates[i].kind == CandidateKind::Chosen)
        .unwrap_or(order.len());
    for &i in &order[..chosen_start] {
        if let [Some(s), _] = strokes(&candidates[i], style) {
            f(&candidates[i].points_m, s);
        }
    }
    // All chosen outlines first, then all chosen colours, so an outline never covers a colour.
    for pass in 0..2 {
        for &i in &order[chosen_start..] {
            if let Some(s) = strokes(&candidates[i], style)[pass] {
                f(&candidates[i].points_m, s);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn path(kind: CandidateKind, score: f32, y: f32) -> CandidatePath {
        CandidatePath {
            points_m: vec![Vec2::new(0.0, y), Vec2::new(1.0, y)],
            kind,
            score,
        }
    }

    #[test]
    fn draw_order_puts_best_and_chosen_on_top() {
        let candidates = vec![
            path(CandidateKind::Chosen, 1.0, 0.0),
            path(CandidateKind::Admissible, 0.9, 1.0),
            path(CandidateKind::Colliding, 0.0, 2.0),
            path(CandidateKind::Admissible, 0.1, 3.0),
            path(CandidateKind::NonAdmissible, 0.0, 4.0),
        ];
        let (mut order, mut out) = (Vec::new(), Vec::new());
        sort_draw_order(&candidates, &mut order);
        for_each_stroke(
            &candidates,
            &LineStyle::default(),
            &order,
            |points, stroke| {
                crate::lines::push_polyline(&mut out, points, stroke);
            },
        );
        // Two points per path.
        let ys: Vec<f32> = out.iter().step_by(2).map(|p| p.pos_m[1]).collect();
        assert_eq!(ys, vec![4.0, 3.0, 1.0, 2.0, 0.0, 0.0]);
        assert_eq!(out[10].color, palette::pack(palette::CHOSEN));
        assert_eq!(out[8].color, palette::pack(palette::CHOSEN_OUTLINE));
    }
}
