//! Where a rule's transformation is centred: the pivot of R3, R4, R5,
//! R6 and R7.

use serde::de::{self, Visitor};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// Where a transformation is centred.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum Pivot {
    /// The world origin: the matrices of Table 1 exactly.
    Origin,
    /// The centre of the bounding box of the selected shapes (default).
    #[default]
    Center,
    /// Each shape about its own centroid.
    Each,
    /// A point in mm.
    Point([f64; 2]),
}

impl Pivot {
    /// The named pivots, the default first, as the file spells them.
    pub const NAMED: [Pivot; 3] = [Pivot::Center, Pivot::Origin, Pivot::Each];
    /// Their names, in that order: the editor's choices and the messages'.
    pub const NAMES: [&'static str; 3] = [
        Pivot::NAMED[0].name(),
        Pivot::NAMED[1].name(),
        Pivot::NAMED[2].name(),
    ];

    /// The name of a named pivot (a point has none: "").
    pub const fn name(&self) -> &'static str {
        match self {
            Pivot::Origin => "origin",
            Pivot::Center => "center",
            Pivot::Each => "each",
            Pivot::Point(_) => "",
        }
    }

    /// The named pivot spelled `v` (`centre` too).
    fn named(v: &str) -> Option<Pivot> {
        let v = if v == "centre" { "center" } else { v };
        Pivot::NAMED.into_iter().find(|p| p.name() == v)
    }

    /// The names for a message: `"center", "origin", "each"`.
    fn listed() -> String {
        let quoted: Vec<String> = Pivot::NAMES.iter().map(|n| format!("\"{n}\"")).collect();
        quoted.join(", ")
    }
}

impl Serialize for Pivot {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Pivot::Point(p) => p.serialize(s),
            named => s.serialize_str(named.name()),
        }
    }
}

impl<'de> Deserialize<'de> for Pivot {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Pivot;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                write!(f, "{} or a point [x, y] in mm", Pivot::listed())
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<Pivot, E> {
                Pivot::named(v).ok_or_else(|| {
                    E::custom(format!(
                        "unknown pivot `{v}`, expected {} or a point [x, y]",
                        Pivot::listed()
                    ))
                })
            }
            fn visit_seq<A: de::SeqAccess<'de>>(self, mut a: A) -> Result<Pivot, A::Error> {
                let x: f64 = a
                    .next_element()?
                    .ok_or_else(|| de::Error::invalid_length(0, &self))?;
                let y: f64 = a
                    .next_element()?
                    .ok_or_else(|| de::Error::invalid_length(1, &self))?;
                if a.next_element::<f64>()?.is_some() {
                    return Err(de::Error::invalid_length(3, &self));
                }
                Ok(Pivot::Point([x, y]))
            }
        }
        d.deserialize_any(V)
    }
}

pub(super) fn is_default_pivot(p: &Pivot) -> bool {
    *p == Pivot::Center
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_named_pivot_reads_back_by_its_name_and_the_default_comes_first() {
        assert_eq!(Pivot::default(), Pivot::NAMED[0]);
        for (p, n) in Pivot::NAMED.iter().zip(Pivot::NAMES) {
            let v: Pivot = toml::Value::String(n.into()).try_into().unwrap();
            assert_eq!(v, *p);
            assert_eq!(toml::Value::try_from(p).unwrap().as_str(), Some(n));
        }
        assert_eq!(Pivot::named("centre"), Some(Pivot::Center));
        let bad: Result<Pivot, _> = toml::Value::String("middle".into()).try_into();
        let e = bad.unwrap_err().to_string();
        assert!(
            e.contains(r#"unknown pivot `middle`, expected "center", "origin", "each" or a point"#),
            "{e}"
        );
        let p: Pivot = toml::Value::try_from([1.5, -2.0])
            .unwrap()
            .try_into()
            .unwrap();
        assert_eq!(p, Pivot::Point([1.5, -2.0]));
    }
}
