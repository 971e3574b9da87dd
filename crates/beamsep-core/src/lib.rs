//! The physics of beamsep: an Euler–Bernoulli beam crossed by a moving two-mass oscillator that may
//! separate from the beam and land again (Stăncioiu, Ouyang & Mottershead, J. Sound Vib. 2008).
//!
//! Nothing here knows of a terminal: the explorer and the command line are thin layers over it.

// The module maps in the docs name private modules and helpers, for a reader of `cargo doc --document-private-items`
// and of the source; without that flag rustdoc shows them as plain text.
#![allow(rustdoc::private_intra_doc_links)]

pub mod beam;
pub mod choices;
pub mod contact;
pub mod convergence;
pub mod design;
pub mod envelope;
pub mod hslm;
pub mod input;
pub mod integrate;
pub mod key_reference;
pub mod number_text;
pub mod numeric;
pub mod output;
pub mod present;
pub mod scenario;
pub mod schema;
pub mod simulation;
pub mod suggest;
pub mod sweep;
pub mod track;
pub mod train_model;
pub mod vehicle;
