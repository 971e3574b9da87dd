//! A one-line text buffer with a cursor: the value being typed into a form field, or the path of a preset to save.

/// The text and the cursor (a char index, 0 ..= the number of chars).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct LineEdit {
    text: String,
    cursor: usize,
}

impl LineEdit {
    /// A buffer holding `text` with the cursor at its end.
    pub fn new(text: &str) -> LineEdit {
        LineEdit {
            text: text.to_string(),
            cursor: text.chars().count(),
        }
    }

    pub fn text(&self) -> &str {
        &self.text
    }

    fn byte_index(&self, chars: usize) -> usize {
        self.text
            .char_indices()
            .nth(chars)
            .map_or(self.text.len(), |(i, _)| i)
    }

    pub fn insert(&mut self, c: char) {
        let at = self.byte_index(self.cursor);
        self.text.insert(at, c);
        self.cursor += 1;
    }

    /// Deletes the character before the cursor (Backspace).
    pub fn delete_back(&mut self) {
        if self.cursor > 0 {
            self.cursor -= 1;
            let at = self.byte_index(self.cursor);
            self.text.remove(at);
        }
    }

    /// Deletes the character under the cursor (Delete).
    pub fn delete_forward(&mut self) {
        if self.cursor < self.text.chars().count() {
            let at = self.byte_index(self.cursor);
            self.text.remove(at);
        }
    }

    pub fn left(&mut self) {
        self.cursor = self.cursor.saturating_sub(1);
    }

    pub fn right(&mut self) {
        self.cursor = (self.cursor + 1).min(self.text.chars().count());
    }

    pub fn home(&mut self) {
        self.cursor = 0;
    }

    pub fn end(&mut self) {
        self.cursor = self.text.chars().count();
    }

    /// The part of the text to show in `width` columns so that the cursor stays visible, and the cursor's column in
    /// it.
    pub fn window(&self, width: usize) -> (String, usize) {
        let chars: Vec<char> = self.text.chars().collect();
        let width = width.max(1);
        let start = (self.cursor + 1).saturating_sub(width);
        let shown: String = chars.iter().skip(start).take(width).collect();
        (shown, self.cursor - start)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn editing_in_the_middle() {
        let mut edit = LineEdit::new("4.5");
        edit.left();
        edit.delete_back();
        assert_eq!(edit.text(), "45");
        edit.insert('0');
        assert_eq!(edit.text(), "405");
        assert_eq!(edit.window(10), ("405".to_string(), 2));
        edit.home();
        edit.delete_forward();
        edit.end();
        edit.insert('ζ');
        assert_eq!(edit.text(), "05ζ");
        edit.right();
        assert_eq!(edit.window(10).1, 3);
    }

    #[test]
    fn the_window_follows_the_cursor() {
        let mut edit = LineEdit::new("oscillator.speed_kmh");
        assert_eq!(edit.window(6), ("d_kmh".to_string(), 5));
        edit.home();
        assert_eq!(edit.window(6), ("oscill".to_string(), 0));
    }
}
