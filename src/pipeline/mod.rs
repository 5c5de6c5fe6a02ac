//! The stages run in order behind every front end: the [`Session`] that
//! keeps each stage's output until an edit reaches it, the exports made
//! from it (the SCAD program, the 3MF package), the slice written a batch
//! at a time ([`mod@slice`]), and `check --fix`'s search over edits ([`fix`]).

mod exports;
pub mod fix;
mod session;
pub mod slice;

pub use session::{Runs, Session, Stage, stage_of};
pub use slice::{Discard, Sliced};
