//! Dismissable messages: errors the user caused (a bad file, a refused edit) and information.

/// How serious a notice is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Level {
    Info,
    Error,
}

/// One message.
#[derive(Clone, Debug, PartialEq)]
pub struct Notice {
    pub level: Level,
    pub text: String,
}

/// The messages on screen, oldest first.
#[derive(Clone, Debug, Default)]
pub struct Notices {
    items: Vec<Notice>,
}

/// At most this many notices are kept; older ones go first.
const MAX_NOTICES: usize = 5;

impl Notices {
    /// Adds an error. The same text twice in a row is shown once.
    pub fn error(&mut self, text: impl Into<String>) {
        self.push(Level::Error, text.into());
    }

    /// Adds an information message.
    pub fn info(&mut self, text: impl Into<String>) {
        self.push(Level::Info, text.into());
    }

    fn push(&mut self, level: Level, text: String) {
        if self.items.last().is_some_and(|n| n.text == text) {
            return;
        }
        self.items.push(Notice { level, text });
        if self.items.len() > MAX_NOTICES {
            self.items.remove(0);
        }
    }

    /// The notices, oldest first.
    pub fn items(&self) -> &[Notice] {
        &self.items
    }

    /// Removes notice `index`.
    pub fn dismiss(&mut self, index: usize) {
        if index < self.items.len() {
            self.items.remove(index);
        }
    }

    /// Whether any error is shown.
    pub fn has_error(&self) -> bool {
        self.items.iter().any(|n| n.level == Level::Error)
    }
}
