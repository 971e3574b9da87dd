//! The glyphs the explorer draws with: the marker set of the charts (`--marker`), a distinct glyph for every curve
//! and map layer (so that nothing is told by colour alone), and the ASCII fallback for terminals whose locale is not
//! UTF-8.

use std::fmt;
use std::str::FromStr;

use ratatui::buffer::Buffer;
use ratatui::symbols::Marker;

/// How curves are drawn: fine Braille dots, half blocks, or plain ASCII characters.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum MarkerSet {
    #[default]
    Braille,
    HalfBlock,
    Ascii,
}

impl MarkerSet {
    pub const ALL: [MarkerSet; 3] = [MarkerSet::Braille, MarkerSet::HalfBlock, MarkerSet::Ascii];

    pub fn name(self) -> &'static str {
        match self {
            MarkerSet::Braille => "braille",
            MarkerSet::HalfBlock => "halfblock",
            MarkerSet::Ascii => "ascii",
        }
    }

    /// The requested set, or Braille when the locale is UTF-8 (LC_ALL, then LC_CTYPE, then LANG) and ASCII otherwise.
    pub fn resolve(requested: Option<MarkerSet>) -> MarkerSet {
        requested.unwrap_or_else(|| {
            let var = |name| std::env::var(name).ok();
            if locale_is_utf8(
                var("LC_ALL").as_deref(),
                var("LC_CTYPE").as_deref(),
                var("LANG").as_deref(),
            ) {
                MarkerSet::Braille
            } else {
                MarkerSet::Ascii
            }
        })
    }

    pub fn is_ascii(self) -> bool {
        self == MarkerSet::Ascii
    }

    /// The glyph of curve number `slot` of a chart: the set's fine marker for the first, then characters that differ
    /// in shape: six in all, one per curve of the most a chart draws (u and w of the run, the comparison run and the
    /// pinned run).
    pub fn curve(self, slot: usize) -> Glyph {
        const UNICODE: [Glyph; 5] = [
            Glyph {
                marker: Marker::Dot,
                sample: "•",
            },
            Glyph {
                marker: Marker::Custom('+'),
                sample: "+",
            },
            Glyph {
                marker: Marker::Custom('x'),
                sample: "x",
            },
            Glyph {
                marker: Marker::Custom('o'),
                sample: "o",
            },
            Glyph {
                marker: Marker::Custom('@'),
                sample: "@",
            },
        ];
        const ASCII: [Glyph; 5] = [
            Glyph {
                marker: Marker::Custom('o'),
                sample: "o",
            },
            Glyph {
                marker: Marker::Custom('+'),
                sample: "+",
            },
            Glyph {
                marker: Marker::Custom('x'),
                sample: "x",
            },
            Glyph {
                marker: Marker::Custom('@'),
                sample: "@",
            },
            Glyph {
                marker: Marker::Custom('$'),
                sample: "$",
            },
        ];
        match (self, slot) {
            (MarkerSet::Braille, 0) => Glyph {
                marker: Marker::Braille,
                sample: "⣿",
            },
            (MarkerSet::HalfBlock, 0) => Glyph {
                marker: Marker::HalfBlock,
                sample: "▀",
            },
            (MarkerSet::Ascii, 0) => Glyph {
                marker: Marker::Custom('*'),
                sample: "*",
            },
            (MarkerSet::Ascii, n) => ASCII[(n - 1) % ASCII.len()],
            (_, n) => UNICODE[(n - 1) % UNICODE.len()],
        }
    }

    /// The dot that marks a map cell whose runs have not finished yet.
    pub fn pending(self) -> &'static str {
        if self.is_ascii() { "." } else { "·" }
    }
}

impl fmt::Display for MarkerSet {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for MarkerSet {
    type Err = String;

    fn from_str(text: &str) -> Result<Self, String> {
        MarkerSet::ALL
            .into_iter()
            .find(|m| m.name() == text)
            .ok_or_else(|| {
                let names: Vec<&str> = MarkerSet::ALL.iter().map(|m| m.name()).collect();
                format!("'{text}' is not one of {}", names.join(", "))
            })
    }
}

/// Whether the locale the variables name is UTF-8. The first variable that is set and not empty decides; with none
/// set the locale is "C", which is not.
pub fn locale_is_utf8(lc_all: Option<&str>, lc_ctype: Option<&str>, lang: Option<&str>) -> bool {
    [lc_all, lc_ctype, lang]
        .into_iter()
        .flatten()
        .find(|value| !value.is_empty())
        .is_some_and(|value| {
            let value = value.to_ascii_lowercase();
            value.contains("utf-8") || value.contains("utf8")
        })
}

/// How one curve is drawn, and the character that stands for it in a legend.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Glyph {
    pub marker: Marker,
    pub sample: &'static str,
}

/// The glyphs of the layers of a separation map (at most 10 layers; a cell where several fly shows their count).
pub const LAYER_GLYPHS: [char; 10] = ['o', 'x', '+', '*', '=', '%', '@', '&', '#', '$'];

/// Replaces every character that is not ASCII in a drawn frame by its nearest ASCII look-alike (box lines by `-`, `|`,
/// `+`; blocks by `#`; arrows by `<`, `>`, `^`, `v`), so that an ASCII frame shows no character the terminal lacks.
pub fn fold_to_ascii(buffer: &mut Buffer) {
    for cell in &mut buffer.content {
        if !cell.symbol().is_ascii() {
            let folded = ascii_look_alike(cell.symbol());
            cell.set_symbol(folded);
        }
    }
}

fn ascii_look_alike(symbol: &str) -> &'static str {
    let Some(c) = symbol.chars().next() else {
        return " ";
    };
    match c {
        '─' | '━' | '═' | '┄' | '┅' | '╌' | '╍' | '−' | '–' | '—' => "-",
        '│' | '┃' | '║' | '┆' | '┇' | '╎' | '╏' | '‖' => "|",
        '\u{2500}'..='\u{257F}' => "+",
        '\u{2580}'..='\u{259F}' => "#",
        '\u{2800}'..='\u{28FF}' => "*",
        '•' | '●' => "*",
        '·' | '…' => ".",
        '‹' | '◂' | '◀' | '←' => "<",
        '›' | '▸' | '▶' | '→' => ">",
        '↑' | '▲' => "^",
        '↓' | '▼' => "v",
        '²' => "2",
        '³' => "3",
        'ζ' => "z",
        'ρ' => "r",
        // The micro prefix as SI writes it where µ is missing ("650 um"); the other Greek letters and subscripts of
        // the form's labels by their Latin look-alikes.
        'µ' | 'μ' => "u",
        'α' => "a",
        'δ' => "d",
        'λ' | 'ℓ' => "l",
        'π' => "p",
        '₀' => "0",
        '₁' => "1",
        '₂' => "2",
        '₃' => "3",
        '×' => "x",
        '≈' => "~",
        '✓' => "+",
        '⟳' => "@",
        _ => "?",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for marker in MarkerSet::ALL {
            assert_eq!(marker.to_string().parse::<MarkerSet>(), Ok(marker));
        }
        assert!(
            "dots"
                .parse::<MarkerSet>()
                .unwrap_err()
                .contains("braille, halfblock, ascii")
        );
    }

    #[test]
    fn the_first_locale_variable_set_decides() {
        assert!(locale_is_utf8(None, None, Some("en_US.UTF-8")));
        assert!(locale_is_utf8(Some("C.utf8"), None, Some("C")));
        assert!(!locale_is_utf8(Some("C"), None, Some("en_US.UTF-8")));
        assert!(locale_is_utf8(Some(""), Some("de_DE.UTF-8"), None));
        assert!(!locale_is_utf8(None, None, None));
        assert!(!locale_is_utf8(None, None, Some("POSIX")));
    }

    #[test]
    fn a_requested_set_wins() {
        assert_eq!(
            MarkerSet::resolve(Some(MarkerSet::HalfBlock)),
            MarkerSet::HalfBlock
        );
    }

    #[test]
    fn every_curve_has_its_own_glyph() {
        for marker in MarkerSet::ALL {
            let samples: Vec<&str> = (0..6).map(|slot| marker.curve(slot).sample).collect();
            let mut unique = samples.clone();
            unique.sort();
            unique.dedup();
            assert_eq!(unique.len(), 6, "{marker}: {samples:?}");
        }
    }

    #[test]
    fn folding_leaves_only_ascii() {
        let mut buffer = Buffer::with_lines(["┌─┐ ⣿ • ▶ ² ζ ✓ ", "└─┘ │ █ … ← 漢"]);
        fold_to_ascii(&mut buffer);
        assert!(buffer.content.iter().all(|cell| cell.symbol().is_ascii()));
        assert_eq!(buffer.content[0].symbol(), "+");
        assert_eq!(buffer.content[1].symbol(), "-");
    }

    #[test]
    fn micro_folds_to_u() {
        let mut buffer = Buffer::with_lines(["max gap 650 µm, 3 μs; wavelength λ, x₀"]);
        fold_to_ascii(&mut buffer);
        let text: String = buffer.content.iter().map(|cell| cell.symbol()).collect();
        assert_eq!(text, "max gap 650 um, 3 us; wavelength l, x0");
    }
}
