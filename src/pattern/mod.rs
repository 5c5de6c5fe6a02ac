//! The pattern file: a shape grammar SG = ⟨S, L, R, I⟩ (section 2.2 of the
//! paper) plus the tiling, relief and print settings of the later stages.
//!
//! - [`primitive`]: S and its initial configuration I;
//! - [`rule`]: the rule stack R (Table 1, R1..R9);
//! - [`sections`]: tiling, relief, print, quality; [`resolve`]: their
//!   optional relief keys as typed values with the defaults applied;
//! - [`pivot`]: where R3 to R7 are centred; [`region`]: what a region Ω or
//!   a fabric means in mm;
//! - [`spec`]: every field as data (kind, range, typed default, help), for
//!   the editor, the validator and the help;
//! - [`load`]: reading with located errors; [`keep`]: writing back only
//!   what changed, comments and order kept;
//! - [`validate`]: the checks serde cannot express;
//! - [`picture`]: the pictures image fields read;
//! - [`attached`]: how those and the pieces are kept with the pattern;
//! - [`piece`]: the garment pieces DXF and SVG fabrics read.

pub mod attached;
pub mod keep;
pub mod load;
pub mod picture;
pub mod piece;
pub mod pivot;
pub mod primitive;
pub mod region;
pub mod resolve;
pub mod rule;
pub mod sections;
pub mod spec;
pub mod validate;

use serde::{Deserialize, Serialize};

pub use primitive::{PaintMode, Primitive, ShapeKind};
pub use rule::Rule;
pub use sections::{Print, Quality, Relief, Tiling};

/// A whole pattern file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Pattern {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// L: the labels that shapes may carry and rules may target.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub labels: Vec<String>,
    /// S with I.
    pub primitive: Primitive,
    /// R, applied top to bottom.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub rules: Vec<Rule>,
    /// The paint stage's rounding of the motif region.
    #[serde(default, skip_serializing_if = "sections::Paint::is_off")]
    pub paint: sections::Paint,
    #[serde(default)]
    pub tiling: Tiling,
    #[serde(default)]
    pub relief: Relief,
    #[serde(default)]
    pub print: Print,
    #[serde(default)]
    pub quality: Quality,
}

impl Pattern {
    /// Rule `i` (from 0) as users see it named: `rule 2 (repeat)`.
    pub fn rule_title(&self, i: usize) -> String {
        crate::error::rule_title(i + 1, self.rules[i].name())
    }
}

/// The embedded default pattern's source: the paper's exemplar.
pub const DEFAULT_SOURCE: &str = include_str!("../../fixtures/default.toml");

/// The embedded default's pattern, for tests to start from.
#[cfg(test)]
pub(crate) fn default_pattern() -> Pattern {
    match load::parse(DEFAULT_NAME, DEFAULT_SOURCE) {
        Ok(l) => l.pattern,
        Err(e) => panic!("the embedded default does not load: {e}"),
    }
}

/// The name under which the embedded default is reported.
pub const DEFAULT_NAME: &str = "<default pattern>";
