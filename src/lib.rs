//! beamsep as a library: the command line, the presets and the terminal explorer, thin layers over `beamsep-core`.

pub mod atomic_file;
pub mod cli;
pub mod docgen;
pub mod export;
pub mod interrupt;
pub mod plot;
pub mod presets;
pub mod tui;
pub mod view_section;
