//! Pictures of the design for the eye: the braille or ASCII preview that
//! the CLI and the editor draw, and the PNG thumbnails a G-code header
//! carries for printer hosts.

pub mod preview;
pub mod thumbnail;
