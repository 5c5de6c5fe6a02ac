//! The terminal editor (`tessera edit`): the rule stack, a parameter
//! panel, a live braille preview, the checks and the slicer, all from the
//! keyboard.
//!
//! - [`app`]: plain state and the update function from keys to changes;
//! - [`view`]: drawing that state with ratatui (nothing else draws);
//! - [`fields`]: what each entry's parameters are and how they step;
//! - [`recovery`]: the file that keeps unsaved changes;
//! - [`term`]: the terminal loop, signals and restoring the terminal.

pub mod app;
pub mod fields;
pub mod keymap;
pub mod recovery;
pub mod term;
pub mod view;

pub use app::App;
