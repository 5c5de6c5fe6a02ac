//! The nine rules of Table 1. Generative: [`replace`] (R1), [`add`] (R2).
//! Derivative: [`scale`] (R3), [`mirror`] (R4), [`repeat`] (R5),
//! [`rotate`] (R6), [`skew`] (R7), [`screen`] (R8), [`bezier`] (R9).

pub mod add;
pub mod bezier;
pub mod mirror;
pub mod repeat;
pub mod replace;
pub mod rotate;
pub mod scale;
pub mod screen;
pub mod skew;

#[cfg(test)]
pub(crate) mod testutil {
    use crate::grammar::{Ctx, Motif, build};
    use crate::pattern::{Pattern, Primitive, ShapeKind};

    pub fn pattern() -> Pattern {
        let mut p: Pattern =
            toml::from_str("[primitive]\nshape = \"square\"\nsize = 10.0\n").unwrap();
        p.labels = vec!["a".into(), "b".into()];
        p
    }

    pub fn ctx(p: &Pattern) -> Ctx<'_> {
        Ctx {
            pattern: p,
            tol: 0.01,
            rule: 0,
        }
    }

    /// A 10 mm square at `c`, labelled.
    pub fn square_at(c: [f64; 2], label: &str) -> crate::grammar::Shape {
        let mut q = Primitive::of(ShapeKind::Square);
        q.size = Some(10.0);
        q.center = Some(c);
        q.label = Some(label.into());
        build::primitive(&q, 0.01, None)
    }

    pub fn motif(shapes: Vec<crate::grammar::Shape>) -> Motif {
        Motif { shapes }
    }

    pub fn close(a: glam::DVec2, b: glam::DVec2) -> bool {
        (a - b).length() < 1e-9
    }
}
