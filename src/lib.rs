//! beamsep as a library: the command line, the presets and the terminal explorer, thin layers over `beamsep-core`.

// The docs name private helpers for a reader of `cargo doc --document-private-items` and of the source.
#![allow(rustdoc::private_intra_doc_links)]

pub mod atomic_file;
pub mod cli;
pub mod docgen;
pub mod export;
pub mod interrupt;
pub mod plot;
pub mod presets;
pub mod tui;
pub mod view_section;
