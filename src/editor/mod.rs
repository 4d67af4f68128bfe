//! The map editor: one file per tool and an undo history. Tools turn pointer gestures into
//! [`history::Edit`]s; every change to the map goes through the history.
