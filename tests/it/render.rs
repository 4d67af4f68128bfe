//! Offscreen pixel tests of the renderer: render a hand-built scene, read the image back, and
//! check that things are where the camera says and have the palette's colours.

use crate::common::gpu;

use std::sync::Arc;

use dwa_render::glam::Vec2;
use dwa_render::palette;
use dwa_render::scene::cell;
use dwa_render::{
    save_png, score_color, Camera, CandidateKind, CandidatePath, CellBox, DistanceImage,
    GoalMarker, GridImage, RobotMarker, Scene, StartMarker, Trail,
};
use image::RgbaImage;

const W: u32 = 200;
const H: u32 = 160;

/// An 8 × 6 m map of 1 m cells with a few obstacles, seen at 20 px/m centred on the map, so
/// the map covers pixels x 20..180, y 20..140.
fn test_grid() -> GridImage {
    let mut g = GridImage::new(8, 6, 1.0, [0.0, 0.0]);
    g.set(0, 5, cell::OBSTACLE); // top-left cell
    g.set(3, 2, cell::OBSTACLE);
    g.set(4, 2, cell::OBSTACLE);
    g.set(7, 0, cell::UNSEEN_OBSTACLE); // bottom-right cell
    g
}

fn camera() -> Camera {
    Camera::new([4.0, 3.0], 20.0)
}

fn pixel_at(img: &RgbaImage, world_m: [f64; 2], cam: &Camera) -> [u8; 4] {
    let s = cam.screen_point(world_m, [W as f32, H as f32]);
    img.get_pixel(s.x.floor() as u32, s.y.floor() as u32).0
}

/// The world point at the centre of pixel (x, y).
fn world_at_pixel(x: u32, y: u32, cam: &Camera) -> Vec2 {
    cam.world_point([x as f32 + 0.5, y as f32 + 0.5], [W as f32, H as f32])
        .as_vec2()
}

/// World points from `[x, y]` pairs.
fn points(xy: &[[f32; 2]]) -> Vec<Vec2> {
    xy.iter().copied().map(Vec2::from).collect()
}

fn close(a: [u8; 4], b: [u8; 4], tol: u8) -> bool {
    a.iter().zip(b).all(|(x, y)| x.abs_diff(y) <= tol)
}

#[test]
fn cells_have_the_obstacle_free_and_background_colours() {
    let mut off = gpu::offscreen();
    let scene = Scene::with_grid(test_grid());
    let cam = camera();
    let img = off.render(&scene, &cam, W, H).expect("render");

    // Worked out by hand, not through the camera: cell (0, 5) spans x 20..40 and, because
    // world y points up, the top rows y 20..40.
    assert_eq!(img.get_pixel(30, 30).0, palette::OBSTACLE, "top-left cell");
    assert_eq!(img.get_pixel(30, 130).0, palette::FREE, "bottom-left cell");
    assert_eq!(
        img.get_pixel(170, 130).0,
        palette::UNSEEN_OBSTACLE,
        "bottom-right cell"
    );
    assert_eq!(
        img.get_pixel(5, 5).0,
        palette::BACKGROUND,
        "outside the map"
    );
    assert_eq!(
        img.get_pixel(195, 80).0,
        palette::BACKGROUND,
        "outside the map"
    );

    // Every cell centre through the camera.
    let grid = scene.grid.as_ref().expect("grid");
    for iy in 0..grid.height {
        for ix in 0..grid.width {
            let c = grid.cell_center_m(ix, iy);
            let got = pixel_at(&img, [f64::from(c[0]), f64::from(c[1])], &cam);
            let want = match grid.get(ix, iy) {
                Some(cell::OBSTACLE) => palette::OBSTACLE,
                Some(cell::UNSEEN_OBSTACLE) => palette::UNSEEN_OBSTACLE,
                _ => palette::FREE,
            };
            assert_eq!(got, want, "cell ({ix}, {iy})");
        }
    }
}

#[test]
fn grid_lines_darken_cell_edges_only_when_on() {
    let mut off = gpu::offscreen();
    let cam = camera();
    let mut scene = Scene::with_grid(GridImage::new(8, 6, 1.0, [0.0, 0.0]));
    scene.grid_lines = true;
    let on = off.render(&scene, &cam, W, H).expect("render");
    scene.grid_lines = false;
    let off_img = off.render(&scene, &cam, W, H).expect("render");
    // x = 60 is the edge between cells 1 and 2; pixel column 60 straddles it.
    assert_ne!(on.get_pixel(60, 90).0, palette::FREE, "a line on the edge");
    assert_eq!(
        on.get_pixel(70, 90).0,
        palette::FREE,
        "cell middle stays free"
    );
    assert_eq!(
        off_img.get_pixel(60, 90).0,
        palette::FREE,
        "no lines when off"
    );
    // The map outline is drawn either way.
    assert_ne!(off_img.get_pixel(20, 90).0, palette::FREE);
}

#[test]
fn robot_disc_is_where_its_world_position_maps() {
    let mut off = gpu::offscreen();
    let cam = camera();
    let mut scene = Scene::with_grid(GridImage::new(8, 6, 1.0, [0.0, 0.0]));
    scene.grid_lines = false;
    // Robot centres on pixel centres, so the heading lines run through pixel centres too.
    let a = world_at_pixel(66, 106, &cam);
    let b = world_at_pixel(132, 55, &cam);
    scene.robots.push(RobotMarker {
        position_m: a,
        heading_rad: 0.0,
        radius_m: 0.4,
        color: palette::ROBOT_A,
        sensor_range_m: None,
    });
    scene.robots.push(RobotMarker {
        position_m: b,
        heading_rad: std::f32::consts::FRAC_PI_2,
        radius_m: 0.4,
        color: palette::ROBOT_B,
        sensor_range_m: None,
    });
    let img = off.render(&scene, &cam, W, H).expect("render");
    let at = |p: Vec2, dx: f64, dy: f64| {
        pixel_at(&img, [f64::from(p[0]) + dx, f64::from(p[1]) + dy], &cam)
    };
    // The robot at pixel (66, 106) by hand: world (x, y) = (66.5 - 100) / 20 + 4, ...
    assert!((a[0] - 2.325).abs() < 1e-5 && (a[1] - 1.675).abs() < 1e-5);

    assert_eq!(
        at(a, 0.0, 0.0),
        palette::ROBOT_A,
        "centre has the robot colour"
    );
    assert_eq!(
        at(a, 0.0, 0.25),
        palette::ROBOT_A,
        "inside, beside the heading line"
    );
    assert_eq!(at(a, 0.6, 0.0), palette::FREE, "beyond the radius");
    assert_eq!(
        at(a, 0.25, 0.0),
        palette::HEADING,
        "heading line points along +x"
    );
    assert_eq!(
        at(a, -0.25, 0.0),
        palette::ROBOT_A,
        "no heading line behind"
    );

    assert_eq!(at(b, 0.0, 0.0), palette::ROBOT_B);
    assert_eq!(at(b, 0.0, 0.25), palette::HEADING, "heading π/2 points up");
    assert_eq!(at(b, 0.25, 0.0), palette::ROBOT_B);
    assert_eq!(at(b, 0.0, -0.25), palette::ROBOT_B);
}

#[test]
fn candidates_are_coloured_by_kind_and_the_chosen_one_is_highlighted() {
    let mut off = gpu::offscreen();
    let cam = camera();
    let mut scene = Scene::with_grid(GridImage::new(8, 6, 1.0, [0.0, 0.0]));
    scene.grid_lines = false;
    // Horizontal candidates through pixel-row centres, from x = 40 to x = 160 px.
    let row = |y_px: u32| {
        [
            world_at_pixel(40, y_px, &cam),
            world_at_pixel(160, y_px, &cam),
        ]
    };
    let path = |y_px: u32, kind, score| CandidatePath {
        points_m: row(y_px).to_vec(),
        kind,
        score,
    };
    scene.candidates = vec![
        path(50, CandidateKind::Chosen, 1.0),
        path(70, CandidateKind::Admissible, 0.5),
        path(90, CandidateKind::Admissible, 0.0),
        path(110, CandidateKind::NonAdmissible, 0.0),
        path(130, CandidateKind::Colliding, 0.0),
        // Drawn in the list before the chosen one but with a higher score: still underneath.
        path(50, CandidateKind::Admissible, 0.99),
    ];
    let img = off.render(&scene, &cam, W, H).expect("render");

    assert_eq!(img.get_pixel(100, 50).0, palette::CHOSEN, "chosen on top");
    assert_eq!(img.get_pixel(100, 49).0, palette::CHOSEN, "chosen is thick");
    assert_eq!(img.get_pixel(100, 51).0, palette::CHOSEN, "chosen is thick");
    let halo = img.get_pixel(100, 53).0;
    assert!(
        halo.iter().all(|&c| c >= 252),
        "white outline beside it: {halo:?}"
    );
    assert_eq!(img.get_pixel(100, 70).0, score_color(0.5));
    assert_eq!(img.get_pixel(100, 90).0, score_color(0.0));
    assert_eq!(
        img.get_pixel(100, 93).0,
        palette::FREE,
        "thin lines stay thin"
    );

    // Translucent grey over the free colour.
    let grey = img.get_pixel(100, 110).0;
    let blend = |c: u8, a: u8, d: u8| {
        ((f32::from(c) * f32::from(a) + f32::from(d) * (255.0 - f32::from(a))) / 255.0).round()
            as u8
    };
    let a = palette::NON_ADMISSIBLE[3];
    let want: [u8; 4] = [0, 1, 2, 3].map(|i| {
        if i == 3 {
            255
        } else {
            blend(palette::NON_ADMISSIBLE[i], a, palette::FREE[i])
        }
    });
    assert!(close(grey, want, 2), "{grey:?} vs {want:?}");

    // Colliding is dashed: along its row some pixels are red-ish and some stay free.
    let red_ish = |p: [u8; 4]| p[0] > p[1].saturating_add(60);
    let colliding: Vec<[u8; 4]> = (45..155).map(|x| img.get_pixel(x, 130).0).collect();
    assert!(colliding.iter().any(|&p| red_ish(p)), "red dashes");
    assert!(colliding.contains(&palette::FREE), "gaps between dashes");
}

#[test]
fn grid_texture_update_touches_only_the_edited_cell() {
    let mut off = gpu::offscreen();
    let cam = camera();
    let mut grid = test_grid();
    let mut scene = Scene::with_grid(grid.clone());
    scene.grid_lines = false;
    let before = off.render(&scene, &cam, W, H).expect("render");
    let full = off
        .renderer()
        .stats()
        .grid_upload
        .expect("first frame uploads");
    assert_eq!(full.cell_count(), 48, "first upload is the whole grid");

    let again = off.render(&scene, &cam, W, H).expect("render");
    assert_eq!(
        off.renderer().stats().grid_upload,
        None,
        "same revision: no upload"
    );
    assert_eq!(before, again);

    grid.set(6, 4, cell::OBSTACLE);
    scene.grid = Some(Arc::new(grid.clone()));
    let after = off.render(&scene, &cam, W, H).expect("render");
    assert_eq!(
        off.renderer().stats().grid_upload,
        Some(CellBox {
            min_ix: 6,
            min_iy: 4,
            max_ix: 7,
            max_iy: 5
        })
    );
    // Cell (6, 4) covers x 140..160 and y 40..60 (rows counted from the top).
    for (x, y, p) in after.enumerate_pixels() {
        let in_cell = (140..160).contains(&x) && (40..60).contains(&y);
        if in_cell {
            assert_eq!(p.0, palette::OBSTACLE, "edited cell at ({x}, {y})");
        } else {
            assert_eq!(p.0, before.get_pixel(x, y).0, "unchanged pixel ({x}, {y})");
        }
    }

    // A new revision with identical cells uploads nothing.
    grid.touch();
    scene.grid = Some(Arc::new(grid));
    off.render(&scene, &cam, W, H).expect("render");
    assert_eq!(off.renderer().stats().grid_upload, None);
}

#[test]
fn markers_and_trail_are_drawn() {
    let mut off = gpu::offscreen();
    let cam = camera();
    let mut scene = Scene::with_grid(GridImage::new(8, 6, 1.0, [0.0, 0.0]));
    scene.grid_lines = false;
    let y = world_at_pixel(0, 120, &cam)[1];
    scene.trails.push(Trail {
        points_m: points(&[[0.5, y], [2.0, y], [3.0, y]]),
        color: palette::ROBOT_A,
    });
    scene.goal = Some(GoalMarker {
        position_m: Vec2::new(6.5, 4.5),
        tolerance_m: 0.5,
    });
    scene.start = Some(StartMarker {
        position_m: Vec2::new(1.0, 4.5),
        heading_rad: 0.0,
    });
    let img = off.render(&scene, &cam, W, H).expect("render");
    assert_eq!(
        pixel_at(&img, [1.5, f64::from(y)], &cam),
        palette::ROBOT_A,
        "trail"
    );
    assert_eq!(pixel_at(&img, [6.5, 4.5], &cam), palette::GOAL, "goal dot");
    let area = pixel_at(&img, [6.5 + 0.3, 4.5], &cam);
    assert!(
        area != palette::FREE && area[1] > area[0],
        "translucent green goal area"
    );
    let ring = pixel_at(&img, [1.0 + 0.3, 4.5], &cam);
    assert_ne!(ring, palette::FREE, "start ring and heading tick");
}

#[test]
fn distance_overlay_tints_near_obstacles_and_fades_far_away() {
    let mut off = gpu::offscreen();
    let cam = camera();
    let grid = test_grid();
    let mut values = Vec::new();
    for iy in 0..grid.height {
        for ix in 0..grid.width {
            // Distance from the column x = 0 (a stand-in for a real field).
            values.push(if grid.get(ix, iy) == Some(cell::OBSTACLE) {
                0.0
            } else {
                ix as f32
            });
        }
    }
    let mut scene = Scene::with_grid(grid.clone());
    scene.grid_lines = false;
    scene.distance = Some(Arc::new(DistanceImage {
        width: grid.width,
        height: grid.height,
        resolution_m: 1.0,
        origin_m: Vec2::ZERO,
        values_m: values,
        max_m: 3.0,
        contour_step_m: 0.0,
        revision: dwa_render::scene::next_revision(),
    }));
    let img = off.render(&scene, &cam, W, H).expect("render");
    let near = pixel_at(&img, [1.5, 0.5], &cam);
    assert_ne!(near, palette::FREE, "tinted near x = 0");
    assert!(near[0] > near[2], "warm tint");
    assert_eq!(
        pixel_at(&img, [6.5, 0.5], &cam),
        palette::FREE,
        "beyond max_m: no tint"
    );
    assert_eq!(
        pixel_at(&img, [3.5, 2.5], &cam),
        palette::OBSTACLE,
        "obstacles untouched"
    );
}

#[test]
fn many_candidates_reuse_their_buffer() {
    let mut off = gpu::offscreen();
    let cam = camera();
    let mut scene = Scene::with_grid(GridImage::new(8, 6, 1.0, [0.0, 0.0]));
    // About the dense benchmark setting: 3 700 candidates of 30 poses.
    for i in 0..3700 {
        let omega = -0.8 + 1.6 * (i as f32 / 3699.0);
        let (mut x, mut y, mut th) = (1.0f32, 3.0f32, 0.0f32);
        let mut pts = vec![Vec2::new(x, y)];
        for _ in 0..30 {
            x += 0.1 * th.cos();
            y += 0.1 * th.sin();
            th += omega * 0.1;
            pts.push(Vec2::new(x, y));
        }
        scene.candidates.push(CandidatePath {
            points_m: pts,
            kind: CandidateKind::Admissible,
            score: i as f32 / 3699.0,
        });
    }
    off.render(&scene, &cam, W, H).expect("render");
    let first = off.renderer().stats();
    assert_eq!(first.candidate_segments, 3700 * 30);
    scene.candidates.truncate(100);
    off.render(&scene, &cam, W, H).expect("render");
    let second = off.renderer().stats();
    assert_eq!(second.candidate_segments, 100 * 30);
    assert_eq!(
        second.candidate_capacity_bytes, first.candidate_capacity_bytes,
        "no shrink, no realloc"
    );
}

#[test]
fn candidate_segments_are_uploaded_once_per_revision() {
    use dwa_render::scene::next_revision;
    let mut off = gpu::offscreen();
    let cam = camera();
    let mut scene = Scene::with_grid(GridImage::new(8, 6, 1.0, [0.0, 0.0]));
    scene.grid_lines = false;
    // Two horizontal candidates of 3 segments each, through pixel rows 60 and 100.
    let path = |y_px: u32, kind, score| CandidatePath {
        points_m: [40, 80, 120, 160]
            .map(|x| world_at_pixel(x, y_px, &cam))
            .to_vec(),
        kind,
        score,
    };
    scene.candidates = vec![
        path(60, CandidateKind::Admissible, 0.0),
        path(100, CandidateKind::Admissible, 1.0),
    ];
    scene.candidates_revision = next_revision();
    let uploaded = |off: &dwa_render::Offscreen| off.renderer().stats().candidate_upload_bytes;

    let first = off.render(&scene, &cam, W, H).expect("render");
    // Both paths' points (the size of a point is the renderer's business).
    let both = uploaded(&off);
    assert!(both > 0, "first prepare uploads");
    let one = both / 2;
    assert_eq!(first.get_pixel(100, 60).0, score_color(0.0));
    assert_eq!(first.get_pixel(100, 100).0, score_color(1.0));

    // The same cycle again: nothing uploaded, and the buffer still draws the same picture.
    let again = off.render(&scene, &cam, W, H).expect("render");
    assert_eq!(uploaded(&off), 0, "same revision and style: no upload");
    assert_eq!(off.renderer().stats().candidate_segments, 6);
    assert!(again == first, "the kept segments draw the same pixels");

    // A new cycle (new revision): uploaded, and the new colours are drawn.
    scene.candidates[0].score = 1.0;
    scene.candidates.truncate(1);
    scene.candidates_revision = next_revision();
    let changed = off.render(&scene, &cam, W, H).expect("render");
    assert_eq!(uploaded(&off), one, "new revision uploads");
    assert_eq!(changed.get_pixel(100, 60).0, score_color(1.0));
    assert_eq!(
        changed.get_pixel(100, 100).0,
        palette::FREE,
        "old path gone"
    );

    // The same revision with another line width is drawn differently: uploaded.
    scene.style.candidate_width_pt = 5.0;
    let wide = off.render(&scene, &cam, W, H).expect("render");
    assert_eq!(uploaded(&off), one, "new style uploads");
    assert_eq!(wide.get_pixel(100, 62).0, score_color(1.0), "wider line");
    off.render(&scene, &cam, W, H).expect("render");
    assert_eq!(uploaded(&off), 0);

    // Candidates hidden (empty, untracked) and shown again with the old revision: the
    // buffer held nothing in between, so they are uploaded again.
    let shown = std::mem::take(&mut scene.candidates);
    let revision = std::mem::replace(&mut scene.candidates_revision, 0);
    off.render(&scene, &cam, W, H).expect("render");
    assert_eq!(off.renderer().stats().candidate_segments, 0);
    scene.candidates = shown;
    scene.candidates_revision = revision;
    let back = off.render(&scene, &cam, W, H).expect("render");
    assert_eq!(uploaded(&off), one);
    assert_eq!(back.get_pixel(100, 62).0, score_color(1.0));

    // Revision 0 means untracked: every prepare uploads.
    scene.candidates_revision = 0;
    for _ in 0..2 {
        off.render(&scene, &cam, W, H).expect("render");
        assert_eq!(uploaded(&off), one, "untracked: always uploaded");
    }
}

#[test]
fn bad_sizes_are_errors_not_panics() {
    let mut off = gpu::offscreen();
    let scene = Scene::default();
    let err = off
        .render(&scene, &camera(), 0, 10)
        .expect_err("zero width");
    assert!(err.to_string().contains("0x10"), "{err}");
    let err = off
        .render(&scene, &camera(), 10, 1_000_000)
        .expect_err("too tall");
    assert!(err.to_string().contains("1000000"), "{err}");
}

#[test]
fn odd_widths_read_back_without_row_padding() {
    // 37 px × 4 bytes = 148 bytes per row, padded to 256 on the GPU side.
    let mut off = gpu::offscreen();
    let cam = Camera::new([0.5, 0.5], 16.0);
    let mut grid = GridImage::new(1, 1, 1.0, [0.0, 0.0]);
    grid.set(0, 0, cell::OBSTACLE);
    let mut scene = Scene::with_grid(grid);
    scene.grid_lines = false;
    let img = off.render(&scene, &cam, 37, 23).expect("render");
    assert_eq!((img.width(), img.height()), (37, 23));
    // The cell spans x 10.5..26.5 and y 3.5..19.5 (its outline blends the pixels beside).
    assert_eq!(img.get_pixel(14, 7).0, palette::OBSTACLE);
    assert_eq!(img.get_pixel(22, 16).0, palette::OBSTACLE);
    assert_eq!(img.get_pixel(2, 11).0, palette::BACKGROUND);
    assert_eq!(img.get_pixel(34, 11).0, palette::BACKGROUND);
    assert_eq!(img.get_pixel(18, 0).0, palette::BACKGROUND);
}

/// A scene like the app shows mid-run, saved as PNG and read back. Set DWA_RENDER_SAMPLE to
/// keep the PNG at that path (to look at it).
#[test]
fn sample_scene_saves_as_png() {
    let mut off = gpu::offscreen();
    let mut grid = GridImage::new(48, 48, 0.25, [0.0, 0.0]);
    for (cx, cy, r) in [(14, 30, 4), (30, 16, 5), (34, 36, 3), (22, 10, 2)] {
        for iy in 0..48u32 {
            for ix in 0..48u32 {
                let (dx, dy) = (ix as i32 - cx, iy as i32 - cy);
                if dx * dx + dy * dy <= r * r {
                    grid.set(ix, iy, cell::OBSTACLE);
                }
            }
        }
    }
    for ix in 0..10 {
        grid.set(20 + ix, 42, cell::UNSEEN_OBSTACLE);
    }
    let mut scene = Scene::with_grid(grid);
    let pose = (Vec2::new(3.0, 3.6), 0.6f32);
    for vi in 0..6 {
        for wi in 0..19 {
            let v = 0.3 + 0.1 * vi as f32;
            let w = -0.785 + wi as f32 * (1.57 / 18.0);
            let (mut x, mut y, mut th) = (pose.0[0], pose.0[1], pose.1);
            let mut pts = vec![Vec2::new(x, y)];
            for _ in 0..30 {
                x += v * th.cos() * 0.1;
                y += v * th.sin() * 0.1;
                th += w * 0.1;
                pts.push(Vec2::new(x, y));
            }
            let kind = if vi == 5 && wi < 6 {
                CandidateKind::Colliding
            } else if vi == 5 {
                CandidateKind::NonAdmissible
            } else if vi == 3 && wi == 11 {
                CandidateKind::Chosen
            } else {
                CandidateKind::Admissible
            };
            let score = (1.0 - (wi as f32 - 11.0).abs() / 11.0) * (0.4 + 0.15 * vi as f32);
            scene.candidates.push(CandidatePath {
                points_m: pts,
                kind,
                score: score.clamp(0.0, 1.0),
            });
        }
    }
    scene.trails.push(Trail {
        points_m: points(&[[1.0, 1.0], [1.5, 1.6], [2.1, 2.3], [2.6, 3.0], [3.0, 3.6]]),
        color: palette::ROBOT_A,
    });
    scene.trails.push(Trail {
        points_m: points(&[[1.0, 1.0], [1.8, 1.2], [2.6, 1.7], [3.3, 2.2]]),
        color: palette::ROBOT_B,
    });
    scene.robots.push(RobotMarker {
        position_m: pose.0,
        heading_rad: pose.1,
        radius_m: 0.2,
        color: palette::ROBOT_A,
        sensor_range_m: Some(2.5),
    });
    scene.robots.push(RobotMarker {
        position_m: Vec2::new(3.3, 2.2),
        heading_rad: 0.5,
        radius_m: 0.2,
        color: palette::ROBOT_B,
        sensor_range_m: None,
    });
    scene.start = Some(StartMarker {
        position_m: Vec2::new(1.0, 1.0),
        heading_rad: 0.314,
    });
    scene.goal = Some(GoalMarker {
        position_m: Vec2::new(10.5, 10.0),
        tolerance_m: 0.25,
    });
    let (w, h) = (640, 640);
    let cam = dwa_render::offscreen::fit_camera(&scene, w, h);
    let img = off.render(&scene, &cam, w, h).expect("render");

    let keep = std::env::var_os("DWA_RENDER_SAMPLE");
    let path = keep
        .clone()
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| {
            std::env::temp_dir().join(format!("dwa-render-sample-{}.png", std::process::id()))
        });
    save_png(&img, &path).expect("save");
    let back = image::open(&path).expect("read back").to_rgba8();
    assert_eq!(back, img, "PNG round trip is lossless");
    match keep {
        None => std::fs::remove_file(&path).expect("remove temp"),
        Some(_) => {
            // A close-up around the robot, to look at line and marker quality.
            let mut close_up = cam;
            close_up.center_m = [3.4, 4.0].into();
            close_up.pixels_per_m *= 4.0;
            let zoomed = off.render(&scene, &close_up, w, h).expect("render");
            save_png(&zoomed, &path.with_extension("zoom.png")).expect("save");
        }
    }
}

#[test]
fn save_png_names_the_file_on_error() {
    let img = RgbaImage::new(2, 2);
    let path = std::path::Path::new("/nonexistent-dir-for-dwa-test/out.png");
    let err = save_png(&img, path).expect_err("directory does not exist");
    assert!(
        err.to_string()
            .contains("/nonexistent-dir-for-dwa-test/out.png"),
        "{err}"
    );
}

/// A 12 × 12 m map at 0.5 m with two blocks, for runs.
fn run_on_test_map() -> dwa_planner::Run {
    run_on_test_map_with(dwa_planner::Params::paper_improved())
}

/// [`run_on_test_map`] with `params`.
fn run_on_test_map_with(params: dwa_planner::Params) -> dwa_planner::Run {
    let mut rows = vec![vec![false; 24]; 24];
    for row in rows.iter_mut().take(14).skip(8) {
        for c in row.iter_mut().take(14).skip(9) {
            *c = true;
        }
    }
    for row in rows.iter_mut().take(6).skip(3) {
        for c in row.iter_mut().take(20).skip(16) {
            *c = true;
        }
    }
    let grid = dwa_planner::Grid::from_rows_top_first(&rows, 0.5, [0.0, 0.0]).expect("rectangular");
    let mut run = dwa_planner::Run::from_parts(
        grid,
        dwa_planner::Pose::new(1.0, 1.0, 18f64.to_radians()),
        [11.0, 10.0],
        params,
        dwa_planner::FuzzySystem::paper(),
    )
    .expect("paper parameters are valid");
    run.set_capture_candidates(true);
    run
}

#[test]
fn scene_from_a_run_puts_robot_and_chosen_candidate_where_the_run_says() {
    use dwa_render::fit_camera;
    use dwa_studio::app::scene_from_run::{scene_from_run, SceneOptions};
    let mut run = run_on_test_map();
    for _ in 0..40 {
        run.step();
    }
    let options = SceneOptions {
        distance_overlay: true,
        ..SceneOptions::default()
    };
    let scene = scene_from_run(&run, &options);
    let last = run.trace().last().expect("40 cycles ran");
    assert_eq!(scene.candidates.len(), last.candidate_count);
    let chosen: Vec<&CandidatePath> = scene
        .candidates
        .iter()
        .filter(|c| c.kind == CandidateKind::Chosen)
        .collect();
    assert_eq!(chosen.len(), usize::from(last.chosen_index.is_some()));
    assert_eq!(scene.trails[0].points_m.len(), run.trail().len());

    let (w, h) = (480, 480);
    let cam = fit_camera(&scene, w, h);
    let mut off = gpu::offscreen();
    let img = off.render(&scene, &cam, w, h).expect("render");
    let pose = run.pose();
    assert_eq!(
        pixel_at_size(&img, [pose.x, pose.y], &cam, w, h),
        palette::ROBOT_A
    );
    if let Some(c) = chosen.first() {
        let end = c.points_m.last().expect("30 poses");
        let got = pixel_at_size(&img, [f64::from(end[0]), f64::from(end[1])], &cam, w, h);
        assert_eq!(got, palette::CHOSEN, "end of the chosen trajectory");
    }
    if let Some(path) = std::env::var_os("DWA_RENDER_SAMPLE_RUN") {
        save_png(&img, std::path::Path::new(&path)).expect("save");
    }
}

#[test]
fn candidate_paths_are_the_planners_predicted_poses() {
    use dwa_planner::robot::rollout;
    use dwa_studio::app::scene_from_run::candidate_paths;
    // The dense window (3 700 candidates, many ω), several cycles into a run so the heading
    // is not a round number.
    let mut run = run_on_test_map_with(dwa_planner::bench::dense_params());
    for _ in 0..5 {
        run.step();
    }
    let record = run.trace().last().expect("5 cycles ran");
    let candidates = record.candidates.as_ref().expect("capture is on");
    assert!(candidates.len() > 1000, "{} candidates", candidates.len());
    let paths = candidate_paths(record, run.params());
    assert_eq!(paths.len(), candidates.len());
    let mut worst_m = 0.0f64;
    for (path, c) in paths.iter().zip(candidates) {
        let poses = rollout(record.pose, c.twist, run.params());
        assert_eq!(path.points_m.len(), poses.len() + 1);
        assert_eq!(
            path.points_m[0],
            Vec2::new(record.pose.x as f32, record.pose.y as f32)
        );
        for (p, pose) in path.points_m[1..].iter().zip(&poses) {
            let d = (f64::from(p[0]) - pose.x).hypot(f64::from(p[1]) - pose.y);
            worst_m = worst_m.max(d);
        }
    }
    // f32 has 24 bits: one unit in the last place is below 1e-6 m on this 12 m map.
    assert!(worst_m < 2e-6, "worst difference {worst_m} m");
}

#[test]
fn grid_image_follows_run_edits_and_keeps_its_revision_otherwise() {
    use dwa_studio::app::scene_from_run::{grid_image, update_grid_image};
    let mut run = run_on_test_map();
    let mut image = grid_image(run.world_grid(), run.known_grid());
    assert_eq!(
        image.get(9, 10),
        Some(cell::OBSTACLE),
        "block row 13 from top is iy 10"
    );
    assert_eq!(image.get(0, 0), Some(cell::FREE));
    let r0 = image.revision;
    update_grid_image(&mut image, run.world_grid(), run.known_grid());
    assert_eq!(image.revision, r0, "nothing changed");
    run.set_cells(dwa_planner::CellRect::cell(2, 20), true);
    update_grid_image(&mut image, run.world_grid(), run.known_grid());
    assert_ne!(image.revision, r0);
    assert_eq!(image.get(2, 20), Some(cell::OBSTACLE));
}

fn pixel_at_size(img: &RgbaImage, world_m: [f64; 2], cam: &Camera, w: u32, h: u32) -> [u8; 4] {
    let s = cam.screen_point(world_m, [w as f32, h as f32]);
    img.get_pixel(s.x.floor() as u32, s.y.floor() as u32).0
}

#[test]
fn render_run_png_writes_a_png_of_the_requested_size() {
    use dwa_studio::app::scene_from_run::{render_run_png, SceneOptions};
    let mut run = run_on_test_map();
    for _ in 0..5 {
        run.step();
    }
    let path = std::env::temp_dir().join(format!("dwa-render-run-{}.png", std::process::id()));
    render_run_png(&run, &SceneOptions::default(), 321, 203, &path).expect("render");
    let img = image::open(&path).expect("a PNG").to_rgba8();
    std::fs::remove_file(&path).expect("remove temp");
    assert_eq!((img.width(), img.height()), (321, 203));
    assert!(
        img.pixels().any(|p| p.0 == palette::OBSTACLE),
        "the map's blocks are drawn"
    );
}

/// A scene with one robot at the world origin, for the egui tests.
fn origin_robot_scene() -> Scene {
    let mut scene = Scene::with_grid(GridImage::new(4, 4, 1.0, [-2.0, -2.0]));
    scene.grid_lines = false;
    scene.robots.push(RobotMarker {
        position_m: Vec2::new(0.0, 0.0),
        heading_rad: 0.0,
        radius_m: 0.5,
        color: palette::ROBOT_A,
        sensor_range_m: None,
    });
    scene
}

/// Renders a 200 × 160 point egui window (at `pixels_per_point`) whose central area at
/// (40, 30)–(160, 130) is the canvas, with or without the renderer installed.
fn egui_canvas_image(install: bool, pixels_per_point: f32) -> RgbaImage {
    use dwa_render::egui_bridge;
    let render_state = egui_kittest::wgpu::create_render_state(
        egui_kittest::wgpu::default_wgpu_setup(),
        egui_wgpu::RendererOptions::PREDICTABLE,
    );
    if install {
        egui_bridge::install(&render_state);
        assert!(egui_bridge::is_installed(&render_state));
    } else {
        assert!(!egui_bridge::is_installed(&render_state));
    }
    let scene = Arc::new(origin_robot_scene());
    let mut harness = egui_kittest::Harness::builder()
        .with_size(egui::vec2(200.0, 160.0))
        .with_pixels_per_point(pixels_per_point)
        .renderer(egui_kittest::wgpu::WgpuTestRenderer::from_render_state(
            render_state,
        ))
        .build_ui(move |ui| {
            let rect = egui::Rect::from_min_max(egui::pos2(40.0, 30.0), egui::pos2(160.0, 130.0));
            // Camera in points: the origin at the canvas centre, 20 points per metre.
            let camera = Camera::new([0.0, 0.0], 20.0);
            ui.painter()
                .add(egui_bridge::canvas_callback(rect, scene.clone(), camera));
        });
    harness.run();
    harness.render().expect("egui frame renders")
}

#[test]
fn egui_bridge_draws_the_scene_inside_the_canvas_rect() {
    for ppp in [1.0f32, 2.0] {
        let img = egui_canvas_image(true, ppp);
        let px = |x: f32, y: f32| img.get_pixel((x * ppp) as u32, (y * ppp) as u32).0;
        // The canvas centre (100, 80) shows the robot at the world origin.
        assert!(
            close(px(100.5, 80.5), palette::ROBOT_A, 2),
            "ppp {ppp}: {:?}",
            px(100.5, 80.5)
        );
        // Inside the canvas, away from the robot: a free cell (the map spans ±2 m = ±40 pt).
        assert!(
            close(px(75.5, 60.5), palette::FREE, 2),
            "ppp {ppp}: {:?}",
            px(75.5, 60.5)
        );
        // Outside the canvas rect egui's own background remains.
        let outside = px(10.5, 10.5);
        assert!(!close(outside, palette::FREE, 2) && !close(outside, palette::BACKGROUND, 2));
    }
}

#[test]
fn egui_bridge_without_install_draws_nothing_and_does_not_panic() {
    let img = egui_canvas_image(false, 1.0);
    let centre = img.get_pixel(100, 80).0;
    assert!(!close(centre, palette::ROBOT_A, 10), "{centre:?}");
}

/// A rectangle footprint at a known pose: its outline passes through the rotated corners'
/// screen positions (through the camera), edge midpoints are drawn, the inside stays free; the
/// disc footprint adds no outline (its drawing is the robot marker, unchanged).
#[test]
fn rectangle_footprint_outline_is_drawn_at_its_rotated_corners() {
    use dwa_planner::{Footprint, Params, Pose};
    use dwa_studio::app::scene_from_run::{add_footprints, footprint_outline};
    let mut off = gpu::offscreen();
    let cam = camera();
    let mut params = Params::paper_improved();
    assert!(footprint_outline(&params, Pose::new(4.0, 3.0, 0.0), palette::ROBOT_A, 3.0).is_none());
    let mut disc_scene = Scene::default();
    add_footprints(
        &mut disc_scene,
        &params,
        Pose::new(4.0, 3.0, 0.0),
        palette::ROBOT_A,
        None,
        None,
    );
    assert!(disc_scene.outlines.is_empty(), "a disc adds no outline");

    params.footprint = Footprint::Rectangle {
        length_m: 3.0,
        width_m: 1.6,
        center_offset_m: 0.5,
    };
    let pose = Pose::new(4.0, 3.0, 30f64.to_radians());
    let mut scene = Scene::with_grid(GridImage::new(8, 6, 1.0, [0.0, 0.0]));
    scene.grid_lines = false;
    let outline = footprint_outline(&params, pose, palette::ROBOT_A, 3.0).expect("a rectangle");
    scene.outlines.push(outline);
    let img = off.render(&scene, &cam, W, H).expect("render");

    // The corners by hand: the rectangle's centre lies 0.5 m behind the rotation centre.
    let (c, s) = (pose.heading_rad.cos(), pose.heading_rad.sin());
    let corners: Vec<[f64; 2]> = [[-2.0, -0.8], [1.0, -0.8], [1.0, 0.8], [-2.0, 0.8]]
        .iter()
        .map(|[x, y]| [pose.x + c * x - s * y, pose.y + s * x + c * y])
        .collect();
    for (i, corner) in corners.iter().enumerate() {
        let got = pixel_at(&img, *corner, &cam);
        assert!(
            close(got, palette::ROBOT_A, 3),
            "corner {i} {corner:?}: {got:?}"
        );
        let next = corners[(i + 1) % 4];
        let mid = [0.5 * (corner[0] + next[0]), 0.5 * (corner[1] + next[1])];
        let got = pixel_at(&img, mid, &cam);
        assert!(close(got, palette::ROBOT_A, 3), "edge {i} middle: {got:?}");
    }
    // Only the outline: the rotation centre and the rectangle's centre stay free.
    assert_eq!(pixel_at(&img, [pose.x, pose.y], &cam), palette::FREE);
    let centre = [pose.x - 0.5 * c, pose.y - 0.5 * s];
    assert_eq!(pixel_at(&img, centre, &cam), palette::FREE);
    // An unrotated corner (heading 0) is not drawn.
    assert_eq!(
        pixel_at(&img, [pose.x + 1.0, pose.y - 0.8], &cam),
        palette::FREE
    );
    if let Some(path) = std::env::var_os("DWA_RENDER_FOOTPRINT") {
        save_png(&img, std::path::Path::new(&path)).expect("save");
    }
}

#[test]
fn a_guided_run_draws_its_global_path_and_local_goal() {
    use dwa_render::fit_camera;
    use dwa_studio::app::scene_from_run::{
        scene_from_run, SceneOptions, LOCAL_GOAL_COLOR, PATH_COLOR,
    };
    let params = dwa_planner::Params {
        guided: true,
        ..dwa_planner::Params::paper_improved()
    };
    let mut run = run_on_test_map_with(params);
    for _ in 0..20 {
        run.step();
    }
    let options = SceneOptions {
        candidates: false,
        ..SceneOptions::default()
    };
    let scene = scene_from_run(&run, &options);
    let path = run
        .guide()
        .and_then(|g| g.path())
        .expect("a guided run has a path");
    // The path is the first line, under the robot's trail.
    assert_eq!(scene.trails[0].color, PATH_COLOR);
    assert_eq!(scene.trails[0].points_m.len(), path.points().len());
    let (w, h) = (480, 480);
    let cam = fit_camera(&scene, w, h);
    let mut off = gpu::offscreen();
    let img = off.render(&scene, &cam, w, h).expect("render");
    // Pixels of the path's colour lie along the path ahead of the robot (blended over the
    // floor, so compared loosely), and the local goal's diamond is drawn.
    let near = |c: [u8; 4], want: [u8; 4], tol: u8| (0..3).all(|i| c[i].abs_diff(want[i]) <= tol);
    let bluish = img
        .pixels()
        .filter(|p| p.0[2] > 180 && p.0[0] < 170 && p.0[2] > p.0[0] + 40)
        .count();
    assert!(bluish > 100, "{bluish} path-coloured pixels");
    let orange = img
        .pixels()
        .filter(|p| near(p.0, LOCAL_GOAL_COLOR, 40))
        .count();
    assert!(orange > 10, "{orange} local-goal pixels");
    // Without guidance neither is drawn.
    let mut local = run_on_test_map();
    for _ in 0..20 {
        local.step();
    }
    let plain = scene_from_run(&local, &options);
    assert!(plain.trails.iter().all(|t| t.color != PATH_COLOR));
    assert!(plain.outlines.is_empty());
    if let Some(out) = std::env::var_os("DWA_RENDER_SAMPLE_GUIDED") {
        save_png(&img, std::path::Path::new(&out)).expect("save");
    }
}
