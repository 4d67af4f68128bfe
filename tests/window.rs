//! The real app window under a virtual X server: the binary is started on a private `Xvfb`.
//! - Its window is resized in a storm (down to 1 × 1 pixel), unmapped and mapped again, and
//!   closed the way a window manager closes it (`WM_DELETE_WINDOW`). The app must draw at the
//!   final size afterwards and exit 0 with nothing on stderr but its frame trace.
//! - Left alone it draws nothing; playing at ×1 it draws at the run's rate of change (ten
//!   cycles a second), counted from the frames it presents.
//!
//! The decisions behind this (minimised, resized, lost, outdated, suboptimal, timeout,
//! occluded, device lost) are unit-tested in `src/app/surface.rs`; this test shows that the
//! shell carries them out against a real X server and a real (software) Vulkan surface.
//!
//! Needs `Xvfb` (Debian: `xvfb`; `.ci/run` installs it) and a Vulkan driver (llvmpipe). It
//! fails, and does not skip, when `Xvfb` is missing. X is spoken directly with x11rb, so no
//! other X tool is needed.

#![cfg(target_os = "linux")]

use std::io::{BufRead, BufReader, Read};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use x11rb::connection::Connection;
use x11rb::protocol::xproto::{
    AtomEnum, ClientMessageEvent, ConfigureWindowAux, ConnectionExt as _, EventMask, MapState,
    Window,
};
use x11rb::rust_connection::RustConnection;

const BIN: &str = env!("CARGO_BIN_EXE_dwa-studio");

/// A child process killed when dropped (a failed assertion must not leave Xvfb running).
struct Killed(Child);

impl Drop for Killed {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// A fresh folder under cargo's target tmp dir, mode 0700 (usable as XDG_RUNTIME_DIR).
fn private_dir(name: &str) -> PathBuf {
    use std::os::unix::fs::PermissionsExt;
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("window")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("tmp dir");
    std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o700)).expect("chmod");
    dir
}

/// Starts `Xvfb` on a free display; returns it and the display name (`:N`).
fn start_xvfb() -> (Killed, String) {
    let mut xvfb = match Command::new("Xvfb")
        .args([
            "-displayfd",
            "1",
            "-screen",
            "0",
            "1600x1000x24",
            "-nolisten",
            "tcp",
        ])
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
    {
        Ok(child) => Killed(child),
        Err(error) => panic!(
            "cannot start Xvfb ({error}): this test needs it \
             (Debian/Ubuntu: apt-get install xvfb; .ci/run installs it)"
        ),
    };
    // Xvfb writes the display number it chose on the fd given (its stdout) once it listens.
    let stdout = xvfb.0.stdout.take().expect("piped stdout");
    let (sender, receiver) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let mut line = String::new();
        let _ = BufReader::new(stdout).read_line(&mut line);
        let _ = sender.send(line);
    });
    let line = receiver
        .recv_timeout(Duration::from_secs(30))
        .expect("Xvfb names its display within 30 s");
    let number = line.trim();
    assert!(
        !number.is_empty() && number.chars().all(|c| c.is_ascii_digit()),
        "Xvfb did not start: {line:?}"
    );
    (xvfb, format!(":{number}"))
}

/// The app's stderr lines, collected by a thread as they come.
type Lines = Arc<Mutex<Vec<String>>>;

fn collect_lines(stream: impl Read + Send + 'static) -> Lines {
    let lines: Lines = Arc::default();
    let sink = lines.clone();
    std::thread::spawn(move || {
        for line in BufReader::new(stream).lines() {
            let Ok(line) = line else { break };
            sink.lock().expect("lines").push(line);
        }
    });
    lines
}

/// Waits until `done` holds, polling; `false` on timeout.
fn wait_until(timeout: Duration, mut done: impl FnMut() -> bool) -> bool {
    let start = Instant::now();
    while start.elapsed() < timeout {
        if done() {
            return true;
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    done()
}

fn atom(conn: &RustConnection, name: &str) -> u32 {
    conn.intern_atom(false, name.as_bytes())
        .expect("intern_atom")
        .reply()
        .expect("atom")
        .atom
}

/// The viewable top-level window whose `_NET_WM_PID` is `pid`.
fn window_of(conn: &RustConnection, root: Window, pid: u32) -> Option<Window> {
    let net_wm_pid = atom(conn, "_NET_WM_PID");
    let tree = conn.query_tree(root).ok()?.reply().ok()?;
    tree.children.into_iter().find(|&window| {
        let owner = conn
            .get_property(false, window, net_wm_pid, AtomEnum::CARDINAL, 0, 1)
            .ok()
            .and_then(|cookie| cookie.reply().ok())
            .and_then(|reply| reply.value32().and_then(|mut values| values.next()));
        let viewable = conn
            .get_window_attributes(window)
            .ok()
            .and_then(|cookie| cookie.reply().ok())
            .is_some_and(|attributes| attributes.map_state == MapState::VIEWABLE);
        owner == Some(pid) && viewable
    })
}

fn resize(conn: &RustConnection, window: Window, width: u32, height: u32) {
    conn.configure_window(
        window,
        &ConfigureWindowAux::new().width(width).height(height),
    )
    .expect("configure_window");
    conn.flush().expect("flush");
}

/// Asks the window to close as a window manager does (`WM_PROTOCOLS` / `WM_DELETE_WINDOW`).
fn request_close(conn: &RustConnection, window: Window) {
    let protocols = atom(conn, "WM_PROTOCOLS");
    let delete = atom(conn, "WM_DELETE_WINDOW");
    let event = ClientMessageEvent::new(32, window, protocols, [delete, 0, 0, 0, 0]);
    conn.send_event(false, window, EventMask::NO_EVENT, event)
        .expect("send_event");
    conn.flush().expect("flush");
}

/// Frames presented at `size` ("WxH") among `lines` from index `from`.
fn frames_at(lines: &Lines, from: usize, size: &str) -> usize {
    let wanted = format!("dwa-studio: frame presented {size}");
    lines.lock().expect("lines")[from..]
        .iter()
        .filter(|line| **line == wanted)
        .count()
}

fn line_count(lines: &Lines) -> usize {
    lines.lock().expect("lines").len()
}

/// One real window at a time: the frame counts below must not share the CPU with a resize
/// storm in a test running beside them.
static ONE_WINDOW: Mutex<()> = Mutex::new(());

/// Starts the app with `args` on `display` with the frame trace on, settings and recovery
/// in private folders named after `label`.
fn spawn_app(display: &str, label: &str, args: &[&str]) -> (Killed, Lines) {
    let home = private_dir(&format!("{label}-home"));
    let runtime = private_dir(&format!("{label}-runtime"));
    let mut app = Killed(
        Command::new(BIN)
            .args(args)
            .env("DISPLAY", display)
            .env_remove("WAYLAND_DISPLAY")
            .env("XDG_RUNTIME_DIR", &runtime)
            .env("HOME", &home)
            .env("XDG_CONFIG_HOME", home.join("config"))
            .env("DWA_STUDIO_TRACE_FRAMES", "1")
            .env("RUST_BACKTRACE", "1")
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .expect("the binary starts"),
    );
    let lines = collect_lines(app.0.stderr.take().expect("piped stderr"));
    (app, lines)
}

/// Frames presented (any size) among `lines` from index `from`.
fn frames_since(lines: &Lines, from: usize) -> usize {
    lines.lock().expect("lines")[from..]
        .iter()
        .filter(|line| line.starts_with("dwa-studio: frame presented"))
        .count()
}

/// Waits for the first frame, lets start-up settle for `settle`, then counts the frames
/// presented in `window`.
fn frames_in(lines: &Lines, settle: Duration, window: Duration) -> usize {
    assert!(
        wait_until(Duration::from_secs(60), || frames_since(lines, 0) > 0),
        "the app drew no frame within 60 s: {:?}",
        lines.lock().expect("lines")
    );
    std::thread::sleep(settle);
    let from = line_count(lines);
    std::thread::sleep(window);
    frames_since(lines, from)
}

#[test]
fn the_app_at_rest_draws_nothing_and_plays_at_the_cycle_rate() {
    let _one = ONE_WINDOW
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner());
    let (_xvfb, display) = start_xvfb();
    // At rest: paused, no input. Start-up frames (fonts, the first layout passes) settle
    // within a few seconds; after that nothing changes, so nothing may be drawn.
    let (mut idle, idle_lines) = spawn_app(&display, "idle", &[]);
    let at_rest = frames_in(&idle_lines, Duration::from_secs(3), Duration::from_secs(2));
    assert!(
        idle.0.try_wait().expect("try_wait").is_none(),
        "the app ended: {:?}",
        idle_lines.lock().expect("lines")
    );
    drop(idle);
    assert!(at_rest <= 2, "{at_rest} frames in 2 s at rest (at most 2)");

    // Playing at x1: the run changes 10 times a second (dt = 0.1 s), and so does the window.
    let (playing, play_lines) = spawn_app(&display, "play", &["--play"]);
    let frames = frames_in(&play_lines, Duration::from_secs(2), Duration::from_secs(3));
    drop(playing);
    assert!(
        (10..=45).contains(&frames),
        "{frames} frames in 3 s playing at x1 (about 30 expected)"
    );
}

#[test]
fn the_window_survives_a_resize_storm_and_an_unmap_then_closes_cleanly() {
    let _one = ONE_WINDOW
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner());
    let (_xvfb, display) = start_xvfb();
    let home = private_dir("home");
    let runtime = private_dir("runtime");
    let mut app = Killed(
        Command::new(BIN)
            .env("DISPLAY", &display)
            .env_remove("WAYLAND_DISPLAY")
            .env("XDG_RUNTIME_DIR", &runtime)
            // Settings and the recovery file go to a private place, not the user's.
            .env("HOME", &home)
            .env("XDG_CONFIG_HOME", home.join("config"))
            .env("DWA_STUDIO_TRACE_FRAMES", "1")
            .env("RUST_BACKTRACE", "1")
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .expect("the binary starts"),
    );
    let lines = collect_lines(app.0.stderr.take().expect("piped stderr"));
    let dump = |lines: &Lines| {
        let lines = lines.lock().expect("lines");
        let others: Vec<&String> = lines
            .iter()
            .filter(|line| !line.starts_with("dwa-studio: frame presented"))
            .collect();
        format!("{} lines; not frames: {others:#?}", lines.len())
    };

    let (conn, screen) = x11rb::connect(Some(&display)).expect("connect to Xvfb");
    let root = conn.setup().roots[screen].root;
    let pid = app.0.id();
    let mut window = None;
    assert!(
        wait_until(Duration::from_secs(60), || {
            window = window_of(&conn, root, pid);
            window.is_some()
        }),
        "the app opened no window within 60 s: {}",
        dump(&lines)
    );
    let window = window.expect("found");
    assert!(
        wait_until(Duration::from_secs(60), || line_count(&lines) > 0),
        "the app drew no frame within 60 s: {}",
        dump(&lines)
    );

    // A storm: 60 sizes 30 ms apart, down to 1 × 1 (no window manager enforces the minimum
    // size), faster than the app can draw. Before the Suboptimal fix this ended the app with
    // a wgpu validation error in 5 of 6 storms.
    for i in 1..=60u32 {
        resize(&conn, window, 1 + (i * 137) % 1200, 1 + (i * 91) % 800);
        std::thread::sleep(Duration::from_millis(30));
    }
    resize(&conn, window, 1, 1);
    std::thread::sleep(Duration::from_millis(200));
    assert!(
        app.0.try_wait().expect("try_wait").is_none(),
        "the app ended during the resize storm: {}",
        dump(&lines)
    );

    // Hidden and shown again (without a window manager, unmapping is what minimising does
    // to the X window), then a last resize.
    conn.unmap_window(window).expect("unmap");
    conn.flush().expect("flush");
    std::thread::sleep(Duration::from_millis(500));
    conn.map_window(window).expect("map");
    conn.flush().expect("flush");
    std::thread::sleep(Duration::from_millis(200));
    let before_final = line_count(&lines);
    resize(&conn, window, 1000, 700);
    assert!(
        wait_until(Duration::from_secs(60), || frames_at(
            &lines,
            before_final,
            "1000x700"
        ) > 0),
        "no frame at the final size 1000x700 within 60 s: {}",
        dump(&lines)
    );
    assert!(
        app.0.try_wait().expect("try_wait").is_none(),
        "the app ended after the storm: {}",
        dump(&lines)
    );

    // Closed as a window manager closes it: a clean exit, code 0, within 30 s.
    request_close(&conn, window);
    let mut status = None;
    assert!(
        wait_until(Duration::from_secs(30), || {
            status = app.0.try_wait().expect("try_wait");
            status.is_some()
        }),
        "the app did not exit within 30 s of WM_DELETE_WINDOW: {}",
        dump(&lines)
    );
    // Let the reader thread take the last lines.
    std::thread::sleep(Duration::from_millis(200));
    let status = status.expect("exited");
    assert!(status.success(), "exit status {status}: {}", dump(&lines));
    let lines = lines.lock().expect("lines");
    let others: Vec<&String> = lines
        .iter()
        .filter(|line| !line.starts_with("dwa-studio: frame presented"))
        .filter(|line| !line.contains("XDG_RUNTIME_DIR"))
        .collect();
    assert!(
        others.is_empty(),
        "stderr holds more than the frame trace: {others:#?}"
    );
}
