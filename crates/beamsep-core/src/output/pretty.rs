//! The JSON documents' pretty printer: `serde_json`'s own layout, written in fewer, larger pieces.

use std::io::Write;

use serde::Serialize;

use super::OutputError;

/// Writes `value` pretty-printed and ended by a newline. The serialiser's many small writes (a number, an indent)
/// go to a buffer of its own, so that `out` (often a `&mut dyn Write`) sees only 64 KiB chunks.
pub(super) fn write_json(value: &impl Serialize, out: impl Write) -> Result<(), OutputError> {
    let mut buffered = std::io::BufWriter::with_capacity(1 << 16, out);
    let mut serializer = serde_json::Serializer::with_formatter(&mut buffered, Pretty::default());
    value.serialize(&mut serializer)?;
    writeln!(buffered)?;
    buffered.flush()?;
    Ok(())
}

/// Spaces for [`Pretty`]'s indents, after the separator and the newline that start an array value or an object key.
const SEPARATOR_AND_INDENT: &[u8; 2 + 2 * MAX_ONE_WRITE_DEPTH] = &{
    let mut bytes = [b' '; 2 + 2 * MAX_ONE_WRITE_DEPTH];
    bytes[0] = b',';
    bytes[1] = b'\n';
    bytes
};
/// The deepest nesting whose indent [`Pretty`] writes in one piece (deeper ones in several).
const MAX_ONE_WRITE_DEPTH: usize = 32;

/// `serde_json`'s `PrettyFormatter` (two spaces an indent level) byte for byte, with the separator, the newline and
/// the indent of a value written in one piece, not one write each and one a level: at every number of a series
/// those small writes cost more than the number itself.
#[derive(Default)]
struct Pretty {
    current_indent: usize,
    has_value: bool,
}

impl Pretty {
    /// `,` (unless `first`), a newline and the current indent.
    fn new_line<W: ?Sized + Write>(&self, writer: &mut W, first: bool) -> std::io::Result<()> {
        let start = usize::from(first);
        let depth = self.current_indent;
        if depth <= MAX_ONE_WRITE_DEPTH {
            return writer.write_all(&SEPARATOR_AND_INDENT[start..2 + 2 * depth]);
        }
        writer.write_all(&SEPARATOR_AND_INDENT[start..2])?;
        for _ in 0..depth {
            writer.write_all(b"  ")?;
        }
        Ok(())
    }

    fn close<W: ?Sized + Write>(&mut self, writer: &mut W, bracket: &[u8]) -> std::io::Result<()> {
        self.current_indent -= 1;
        if self.has_value {
            self.new_line(writer, true)?;
        }
        writer.write_all(bracket)
    }
}

impl serde_json::ser::Formatter for Pretty {
    fn begin_array<W: ?Sized + Write>(&mut self, writer: &mut W) -> std::io::Result<()> {
        self.current_indent += 1;
        self.has_value = false;
        writer.write_all(b"[")
    }

    fn end_array<W: ?Sized + Write>(&mut self, writer: &mut W) -> std::io::Result<()> {
        self.close(writer, b"]")
    }

    fn begin_array_value<W: ?Sized + Write>(
        &mut self,
        writer: &mut W,
        first: bool,
    ) -> std::io::Result<()> {
        self.new_line(writer, first)
    }

    fn end_array_value<W: ?Sized + Write>(&mut self, _writer: &mut W) -> std::io::Result<()> {
        self.has_value = true;
        Ok(())
    }

    fn begin_object<W: ?Sized + Write>(&mut self, writer: &mut W) -> std::io::Result<()> {
        self.current_indent += 1;
        self.has_value = false;
        writer.write_all(b"{")
    }

    fn end_object<W: ?Sized + Write>(&mut self, writer: &mut W) -> std::io::Result<()> {
        self.close(writer, b"}")
    }

    fn begin_object_key<W: ?Sized + Write>(
        &mut self,
        writer: &mut W,
        first: bool,
    ) -> std::io::Result<()> {
        self.new_line(writer, first)
    }

    fn begin_object_value<W: ?Sized + Write>(&mut self, writer: &mut W) -> std::io::Result<()> {
        writer.write_all(b": ")
    }

    fn end_object_value<W: ?Sized + Write>(&mut self, _writer: &mut W) -> std::io::Result<()> {
        self.has_value = true;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The formatter against `serde_json`'s own pretty printer, on a document with empty and nested arrays and
    /// objects, numbers, strings, null, and nesting deeper than the indents written in one piece.
    #[test]
    fn pretty_writes_what_serde_json_pretty_writes() {
        let mut deep = serde_json::json!([1.5, {"a": []}]);
        for level in 0..(MAX_ONE_WRITE_DEPTH + 5) {
            deep = serde_json::json!({ "level": level, "inner": deep, "empty": {}, "list": [[], [0.1, -2e-300]] });
        }
        let documents = [
            serde_json::json!({}),
            serde_json::json!([]),
            serde_json::json!({"t": [0.0, 1e-7, 3.0], "name": "x \"y\"", "none": null, "flag": true}),
            deep,
        ];
        for document in documents {
            let mut ours = Vec::new();
            write_json(&document, &mut ours).unwrap();
            let theirs = serde_json::to_string_pretty(&document).unwrap() + "\n";
            assert_eq!(String::from_utf8(ours).unwrap(), theirs);
        }
    }
}
