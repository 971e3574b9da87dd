//! What several test files share: comparing a generated part of the documentation with what the program makes. The
//! tests only compare; `cargo run --example regenerate-docs` writes the parts anew (`beamsep::docgen`).

use std::path::Path;

use beamsep::docgen::{self, Section};

/// Checks that the part of `section`'s file between its markers is `expected`, failing with what differs and the
/// command that writes it anew.
pub fn doc_section_matches(section: &Section, expected: &str) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    if let Err(why) = docgen::check_section(root, section, expected) {
        panic!("{why}");
    }
}
