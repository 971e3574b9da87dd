//! CSV tables: the row writer and the number text of their cells.

use std::io::Write;

use crate::scenario::format_number;

/// A CSV cell of the summary: a number (written as [`write_number`] does) or text (an integer, `null`).
pub(super) enum Cell {
    Number(f64),
    Text(String),
}

/// A CSV table written row by row: each row is formatted into one buffer, which goes to `out` whenever it holds
/// [`CsvTable::CHUNK`] bytes or more, so that a million-row table costs one buffer, not a `String` a cell. Cells are
/// separated by `,` and rows end with `\n`; text is quoted only when it holds a `,`, a `"` or a line break, with its
/// quotes doubled (RFC 4180, as the `csv` crate's writer quotes by default).
pub(super) struct CsvTable<W: Write> {
    out: W,
    buffer: Vec<u8>,
    /// No cell yet in the current row.
    row_start: bool,
}

impl<W: Write> CsvTable<W> {
    /// The bytes gathered before they are written on: large enough that a buffered `out` passes them straight
    /// through.
    const CHUNK: usize = 1 << 16;

    pub(super) fn new(out: W) -> Self {
        CsvTable {
            out,
            buffer: Vec::with_capacity(Self::CHUNK + 1024),
            row_start: true,
        }
    }

    fn separate(&mut self) {
        if !self.row_start {
            self.buffer.push(b',');
        }
        self.row_start = false;
    }

    pub(super) fn number(&mut self, x: f64) {
        self.separate();
        write_number(&mut self.buffer, x);
    }

    pub(super) fn optional(&mut self, x: Option<f64>) {
        match x {
            Some(x) => self.number(x),
            None => self.empty(),
        }
    }

    /// 1 or 0.
    pub(super) fn flag(&mut self, on: bool) {
        self.separate();
        self.buffer.push(if on { b'1' } else { b'0' });
    }

    pub(super) fn count(&mut self, n: usize) {
        self.separate();
        // Writing into a Vec cannot fail.
        let _ = write!(self.buffer, "{n}");
    }

    pub(super) fn empty(&mut self) {
        self.separate();
    }

    pub(super) fn text(&mut self, text: &str) {
        self.separate();
        if text
            .bytes()
            .any(|b| matches!(b, b',' | b'"' | b'\r' | b'\n'))
        {
            self.buffer.push(b'"');
            for b in text.bytes() {
                if b == b'"' {
                    self.buffer.push(b'"');
                }
                self.buffer.push(b);
            }
            self.buffer.push(b'"');
        } else {
            self.buffer.extend_from_slice(text.as_bytes());
        }
    }

    pub(super) fn cell(&mut self, cell: &Cell) {
        match cell {
            Cell::Number(x) => self.number(*x),
            Cell::Text(text) => self.text(text),
        }
    }

    pub(super) fn end_row(&mut self) -> std::io::Result<()> {
        self.buffer.push(b'\n');
        self.row_start = true;
        if self.buffer.len() >= Self::CHUNK {
            self.out.write_all(&self.buffer)?;
            self.buffer.clear();
        }
        Ok(())
    }

    pub(super) fn finish(mut self) -> std::io::Result<()> {
        self.out.write_all(&self.buffer)?;
        self.out.flush()
    }
}

/// Appends the text [`format_number`] gives for `x` (the shortest text that reads back to the same `f64`, plain
/// between 0.001 and 10⁷ and in scientific notation outside: `1.5e-9`, not `0.0000000015`, which every CSV reader
/// parses), without the `String` and at about a third of `std::fmt`'s cost: the digits come from `ryu`, laid out as
/// `std::fmt` lays them out. Ryu and `std::fmt` both give the shortest digits that read back, and of those the
/// closest to `x`; they differ only on an exact tie between two closest, where Ryu rounds half to even. A tie needs
/// the exact decimal value of `x` to have at most 18 significant digits, so those `x` (odd mantissa times 2^e with
/// e > −27, e.g. every integer; below that the expansion of m·5^−e has at least 19 digits) go to `std::fmt` itself.
fn write_number(out: &mut Vec<u8>, x: f64) {
    if !x.is_finite() || x == 0.0 || may_tie(x) {
        // Writing into a Vec cannot fail.
        let _ = out.write_all(format_number(x).as_bytes());
        return;
    }
    let mut digits = ryu::Buffer::new();
    // Ryu writes `1.0`, `0.00012`, `12026.46` for 1e-5 ≤ |x| < 1e16 and `1.5e-9`, `1e16` (as std's `{:e}`) outside.
    let text = digits.format_finite(x).as_bytes();
    let magnitude = x.abs();
    if text.contains(&b'e') {
        out.extend_from_slice(text);
        return;
    }
    if (1e-3..1e7).contains(&magnitude) {
        out.extend_from_slice(text.strip_suffix(b".0").unwrap_or(text));
        return;
    }
    // Here 1e-5 ≤ |x| < 1e-3 or 1e7 ≤ |x| < 1e16: Ryu's plain text (always with a point) in scientific notation.
    let (sign, body) = match text {
        [b'-', body @ ..] => (&b"-"[..], body),
        body => (&b""[..], body),
    };
    let point = body.iter().position(|&b| b == b'.').unwrap_or(body.len());
    let (whole, fraction) = (&body[..point], body.get(point + 1..).unwrap_or_default());
    // The significant digits as a head and a tail to join, and the power of ten of the first.
    let (head, tail, exponent) = if magnitude < 1e-3 {
        // 0.000ddd: the digits after the zeros.
        let zeros = fraction.iter().take_while(|&&b| b == b'0').count();
        (&fraction[zeros..], &b""[..], -(zeros as i64 + 1))
    } else {
        // dddd.ff (dddd.0 for an integer): the trailing zeros dropped.
        match fraction {
            b"0" => (trim_trailing_zeros(whole), &b""[..], point as i64 - 1),
            fraction => (whole, fraction, point as i64 - 1),
        }
    };
    out.extend_from_slice(sign);
    out.push(head[0]);
    if head.len() > 1 || !tail.is_empty() {
        out.push(b'.');
        out.extend_from_slice(&head[1..]);
        out.extend_from_slice(tail);
    }
    out.push(b'e');
    if exponent < 0 {
        out.push(b'-');
    }
    // |exponent| is 4 or 5, or 7 to 15.
    let exponent = exponent.unsigned_abs();
    if exponent >= 10 {
        out.push(b'0' + (exponent / 10) as u8);
    }
    out.push(b'0' + (exponent % 10) as u8);
}

/// `digits` without its trailing zeros (one digit kept).
fn trim_trailing_zeros(digits: &[u8]) -> &[u8] {
    let kept = digits.iter().rposition(|&b| b != b'0').map_or(1, |i| i + 1);
    &digits[..kept]
}

/// Whether the exact decimal value of `x` (finite, not 0) may have 18 significant digits or fewer: x = m·2^e with m
/// odd and e > −27 (below, x = m·5^−e / 10^−e, whose digits m·5^−e number at least those of 5^27, 19).
fn may_tie(x: f64) -> bool {
    let bits = x.to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i32;
    let fraction = bits & ((1 << 52) - 1);
    let (mantissa, exponent) = match biased {
        0 => (fraction, -1074),
        _ => (fraction | (1 << 52), biased - 1075),
    };
    exponent + mantissa.trailing_zeros() as i32 > -27
}

#[cfg(test)]
mod tests {
    use super::*;

    fn number_text(x: f64) -> String {
        let mut text = Vec::new();
        write_number(&mut text, x);
        String::from_utf8(text).expect("ASCII")
    }

    #[test]
    fn csv_numbers_read_back_exactly_and_tiny_ones_in_scientific_notation() {
        for (x, text) in [
            (1.5e-9, "1.5e-9"),
            (-3.25e-6, "-3.25e-6"),
            (0.1 + 0.2, "0.30000000000000004"),
            (12026.463335195935, "12026.463335195935"),
            (0.0, "0"),
            (-0.0, "-0"),
            (2.5e9, "2.5e9"),
            (-1.9303611219666288e-4, "-1.9303611219666288e-4"),
            (0.001, "0.001"),
            (1e7, "1e7"),
            (12345678.9, "1.23456789e7"),
            (-4.4999999999999996e-5, "-4.4999999999999996e-5"),
            (1e16, "1e16"),
            (5e-324, "5e-324"),
        ] {
            assert_eq!(number_text(x), text);
            assert_eq!(text.parse::<f64>(), Ok(x));
        }
    }

    /// The fast writer against `std::fmt` (an independent implementation of shortest round-trip digits): random bit
    /// patterns, random values across 40 decades of either sign, and the decades' edges with their neighbours.
    #[test]
    fn numbers_are_written_as_std_fmt_writes_them() {
        // SplitMix64.
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = || {
            state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = state;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            z ^ (z >> 31)
        };
        let mut values = Vec::new();
        for _ in 0..100_000 {
            values.push(f64::from_bits(next()));
            let bits = next();
            let unit = (bits >> 11) as f64 / (1_u64 << 53) as f64;
            let x = unit * 10_f64.powi((bits % 40) as i32 - 20);
            values.extend([x, -x]);
        }
        for decade in -325..310 {
            for mantissa in [1.0, 1.5, 2.5, 9.999999999999999] {
                let x = mantissa * 10_f64.powi(decade);
                values.extend([x, x.next_up(), x.next_down(), -x]);
            }
        }
        values.extend([f64::MAX, f64::MIN_POSITIVE, f64::NAN, f64::INFINITY]);
        let mut mismatches = Vec::new();
        for x in values {
            if number_text(x) != format_number(x) {
                mismatches.push((x, number_text(x), format_number(x)));
            }
        }
        assert!(
            mismatches.is_empty(),
            "{:?}",
            &mismatches[..mismatches.len().min(5)]
        );
    }

    /// An exact tie between two closest 17-digit texts: Ryu rounds it half to even, `std::fmt` away from zero; the writer must
    /// take `std::fmt`'s (its exact value, 1308548795726862.25, has 18 digits).
    #[test]
    fn a_tie_is_written_as_std_fmt_breaks_it() {
        // 1308548795726862.25, exactly (a quarter is the spacing of doubles there).
        let x = 1_308_548_795_726_862.0 + 0.25;
        assert_eq!(ryu::Buffer::new().format(x), "1308548795726862.2");
        assert_eq!(format_number(x), "1.3085487957268623e15");
        assert_eq!(number_text(x), "1.3085487957268623e15");
    }

    /// Rows with awkward text come out as the `csv` crate's writer (RFC 4180 quoting) writes them.
    #[test]
    fn the_table_quotes_text_as_the_csv_crate_does() {
        let rows: [&[&str]; 4] = [
            &["a", "b,c", "say \"hi\""],
            &["", "line\nbreak", "carriage\rreturn"],
            &["plain", "", ""],
            &["\"", ",", "velocity-matching"],
        ];
        let mut reference = csv::Writer::from_writer(Vec::new());
        let mut ours = CsvTable::new(Vec::new());
        for row in rows {
            reference.write_record(row).unwrap();
            row.iter().for_each(|cell| ours.text(cell));
            ours.end_row().unwrap();
        }
        ours.out.write_all(&ours.buffer).unwrap();
        assert_eq!(
            String::from_utf8(ours.out).unwrap(),
            String::from_utf8(reference.into_inner().unwrap()).unwrap()
        );
    }
}
