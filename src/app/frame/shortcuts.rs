//! Keyboard shortcuts and files dropped onto the window.

use std::path::PathBuf;

use egui::{Key, KeyboardShortcut, Modifiers};

use super::App;
use crate::app::file_dialog::Mode;

impl App {
    /// Files dropped onto the window open through the same path as the file dialog.
    pub(super) fn take_dropped_files(&mut self, ctx: &egui::Context) {
        let dropped: Vec<PathBuf> = ctx.input(|i| {
            i.raw
                .dropped_files
                .iter()
                .map(|f| f.path().to_path_buf())
                .filter(|p| !p.as_os_str().is_empty())
                .collect()
        });
        // One map at a time: the last one dropped wins.
        if let Some(path) = dropped.into_iter().last() {
            self.state.request_open(path);
        }
    }

    pub(super) fn shortcuts(&mut self, ctx: &egui::Context) {
        let (redos, undos, do_save, do_open) = ctx.input_mut(|i| {
            // The more specific shortcut first: Ctrl+Shift+Z must not also undo. Counted, so
            // that presses arriving in one frame each undo one edit.
            let redos = i.count_and_consume_key(Modifiers::COMMAND | Modifiers::SHIFT, Key::Z)
                + i.count_and_consume_key(Modifiers::COMMAND, Key::Y);
            let undos = i.count_and_consume_key(Modifiers::COMMAND, Key::Z);
            let save = i.consume_shortcut(&KeyboardShortcut::new(Modifiers::COMMAND, Key::S));
            let open = i.consume_shortcut(&KeyboardShortcut::new(Modifiers::COMMAND, Key::O));
            (redos, undos, save, open)
        });
        for _ in 0..undos {
            self.state.undo();
        }
        for _ in 0..redos {
            self.state.redo();
        }
        if do_save {
            self.save_or_ask();
        }
        if do_open {
            self.open_dialog(Mode::Open);
        }
        // Single keys only when no text field has the keyboard.
        if ctx.egui_wants_keyboard_input() {
            return;
        }
        let (space, steps, reset) = ctx.input_mut(|i| {
            (
                i.consume_key(Modifiers::NONE, Key::Space),
                // Holding the arrow (key repeat) steps once per repeat.
                i.count_and_consume_key(Modifiers::NONE, Key::ArrowRight),
                i.consume_key(Modifiers::NONE, Key::R),
            )
        });
        if space {
            self.toggle_play();
        }
        if steps > 0 {
            self.state.playback.stop();
            for _ in 0..steps {
                self.state.step_once();
            }
        }
        if reset {
            self.state.reset_run();
        }
    }
}
