//! What a pattern reads from the files it names (an image field's
//! picture, a garment piece's outline), kept with it.

use std::sync::Arc;

/// A file's contents as read when the pattern was loaded, shared between
/// the pattern's copies: not part of the pattern's value (two patterns
/// that say the same are equal, whether or not their files were read)
/// and not written back.
pub struct Attached<T>(Option<Arc<T>>);

/// How an attached value shows in a pattern's `Debug`: its kind's name
/// and a few words, not its contents.
pub trait Brief {
    /// `Picture`, `Piece`.
    const NAME: &'static str;
    fn brief(&self) -> String;
}

impl<T> Attached<T> {
    pub fn of(t: T) -> Attached<T> {
        Attached(Some(Arc::new(t)))
    }

    /// The contents, when the file was read.
    pub fn get(&self) -> Option<&T> {
        self.0.as_deref()
    }
}

impl<T> Default for Attached<T> {
    fn default() -> Self {
        Attached(None)
    }
}

impl<T> Clone for Attached<T> {
    fn clone(&self) -> Self {
        Attached(self.0.clone())
    }
}

impl<T> PartialEq for Attached<T> {
    fn eq(&self, _: &Attached<T>) -> bool {
        true
    }
}

impl<T: Brief> std::fmt::Debug for Attached<T> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.get() {
            Some(t) => write!(f, "{}({})", T::NAME, t.brief()),
            None => write!(f, "{}(not read)", T::NAME),
        }
    }
}
