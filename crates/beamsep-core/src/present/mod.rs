//! How numbers, axes and keys are written for a person to read: the explorer's readouts and charts, the figures of
//! `beamsep plot`, and the messages of errors. One number style (three significant digits with an SI prefix), one
//! 1–2–5 axis ticker and one way of naming keys and sweep layers, so that a value reads the same on the screen, in a
//! figure and in an error. Data (JSON, CSV, TOML) is written elsewhere, with every digit it needs to read back.

pub mod axis;
pub mod labels;
pub mod number;
