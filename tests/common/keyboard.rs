//! Keys typed into the explorer's state as a person types them, through `update` (no terminal). Shared by the test
//! files that drive an `App`; each includes it with `#[path = "common/keyboard.rs"] mod keyboard;` and uses what it
//! needs of it.
#![allow(dead_code)]

use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};

use beamsep::tui::app::App;
use beamsep::tui::message::{Command, Message};
use beamsep::tui::update::update;

/// A key pressed without modifiers, as a message.
pub fn key(code: KeyCode) -> Message {
    Message::Key(KeyEvent::new(code, KeyModifiers::NONE))
}

/// Presses a key; returns what the explorer asks to be done.
pub fn press(app: &mut App, code: KeyCode) -> Vec<Command> {
    update(app, key(code))
}

/// Presses Ctrl and a letter.
pub fn press_ctrl(app: &mut App, c: char) -> Vec<Command> {
    update(
        app,
        Message::Key(KeyEvent::new(KeyCode::Char(c), KeyModifiers::CONTROL)),
    )
}

/// Types each character of `text` in turn.
pub fn type_text(app: &mut App, text: &str) {
    for c in text.chars() {
        press(app, KeyCode::Char(c));
    }
}
