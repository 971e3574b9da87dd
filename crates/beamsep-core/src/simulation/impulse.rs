//! The scratch of a landing's impulses ([`super::landing`]), kept by the event loop so that a landing allocates nothing.

/// Scratch of a landing's impulses: the wheels in the system and their right-hand sides.
pub(super) struct ImpulseScratch {
    pub(super) wheels: Vec<usize>,
    pub(super) values: Vec<f64>,
}

impl ImpulseScratch {
    pub(super) fn new(wheels: usize) -> ImpulseScratch {
        ImpulseScratch {
            wheels: Vec::with_capacity(wheels),
            values: Vec::with_capacity(wheels),
        }
    }
}
