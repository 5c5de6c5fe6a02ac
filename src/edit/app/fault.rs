//! Where a problem lies in the pattern, and its words: the stack entry
//! and field to jump to, and the one line the status bar shows. A
//! refused edit's problem is kept with the pattern it was found in, since
//! its rules may stand elsewhere in the design on screen.

use super::fields::{self, Entry};
use crate::error::Problem;
use crate::pattern::Pattern;
use crate::pattern::load::Source;

/// A problem kept for [`App::go_to_fault`](super::App::go_to_fault):
/// the design on screen's own, or a refused edit's, with the refused
/// pattern whose rule indices its place counts.
#[derive(Clone, Debug, PartialEq)]
pub struct Fault {
    pub problem: Problem,
    pub refused: Option<Box<Pattern>>,
}

impl Fault {
    /// A problem of the design on screen (a failed slice's, a fix's).
    pub fn here(problem: Problem) -> Fault {
        Fault {
            problem,
            refused: None,
        }
    }

    /// A problem of `refused`, an edit of the design that was not taken.
    pub fn refused(problem: Problem, refused: Pattern) -> Fault {
        Fault {
            problem,
            refused: Some(Box::new(refused)),
        }
    }

    /// The problem in one line, its rule named as the pattern it was
    /// found in numbers it.
    pub fn words(&self, now: &Pattern) -> String {
        describe(&self.problem, self.refused.as_deref().unwrap_or(now))
    }

    /// The problem placed in `now`, the design on screen: a refused
    /// edit's rule is found there as it stands (moved, or with another
    /// deleted before it), else at its own index when the edit kept the
    /// stack's length (a field changed in place). `None` for a rule that
    /// only the refused edit holds (one it added).
    pub fn on_screen(&self, now: &Pattern) -> Option<Problem> {
        use crate::error::Key;
        let Some(refused) = &self.refused else {
            return Some(self.problem.clone());
        };
        let mut p = self.problem.clone();
        if let [Key::Field(r), Key::Index(i), ..] = p.path.as_mut_slice()
            && r == "rules"
        {
            let rule = refused.rules.get(*i)?;
            *i = (now.rules.iter().position(|x| x == rule))
                .or_else(|| (now.rules.len() == refused.rules.len()).then_some(*i))?;
        }
        Some(p)
    }
}

/// The stack entry and the index of the field in it that a problem's key
/// names: the field whose path is the key's, else the first under it,
/// else the one the key lies under (`tiling.fabric.pieces` is the
/// tiling's `fabric.pieces`; a key that names a whole section selects its
/// first field). None for a key outside the pattern's sections.
pub fn fault_place(p: &Problem, pat: &Pattern) -> Option<(Entry, usize)> {
    use crate::error::Key;
    let (entry, rest) = match p.path.as_slice() {
        [Key::Field(r), Key::Index(i), rest @ ..] if r == "rules" && *i < pat.rules.len() => {
            (Entry::Rule(*i), rest)
        }
        [Key::Field(s), rest @ ..] => (
            match s.as_str() {
                "primitive" => Entry::Primitive,
                "tiling" => Entry::Tiling,
                "relief" => Entry::Relief,
                "print" => Entry::Print,
                _ => return None,
            },
            rest,
        ),
        _ => return None,
    };
    let dotted = rest
        .iter()
        .map(|k| match k {
            Key::Field(f) => f.clone(),
            Key::Index(i) => i.to_string(),
        })
        .collect::<Vec<_>>()
        .join(".");
    let fields = fields::fields(entry, pat);
    let under = |a: &str, b: &str| a.strip_prefix(b).is_some_and(|t| t.starts_with('.'));
    let k = fields
        .iter()
        .position(|f| f.path == dotted)
        .or_else(|| fields.iter().position(|f| under(f.path, &dotted)))
        .or_else(|| fields.iter().position(|f| under(&dotted, f.path)))
        .unwrap_or(0);
    Some((entry, k))
}

/// A problem of an edited pattern in one line, naming the rule.
pub fn describe(p: &crate::error::Problem, pat: &Pattern) -> String {
    let d = Source::new("", "").locate(p, Some(pat));
    let mut s = String::new();
    // (outside the rules, the section it is in)
    if let (None, Some(crate::error::Key::Field(f))) = (&d.rule, p.path.first()) {
        s.push_str(&format!("{f}: "));
    }
    s.push_str(&d.in_rule());
    if let Some(h) = &d.help {
        s.push_str(&format!(" — {h}"));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::{Fault, Problem};
    use crate::edit::app::App;
    use crate::edit::fields::Entry;
    use crate::error::Key;

    /// The default, its repetition at `count` copies, with a rotation
    /// after it.
    fn two_rules(count: u32) -> crate::pattern::Pattern {
        let text = crate::pattern::DEFAULT_SOURCE
            .replace("count = 8", &format!("count = {count}"))
            .replace(
                "\n[paint]\n",
                "\n[[rules]]\nrule = \"rotate\"\nangle = 5.0\n\n[paint]\n",
            );
        let p = crate::pattern::load::parse("default.toml", &text)
            .unwrap()
            .pattern;
        assert_eq!(p.rules.len(), 2);
        p
    }

    fn at_rule(i: usize) -> Problem {
        let path = vec![
            Key::Field("rules".into()),
            Key::Index(i),
            Key::Field("angle".into()),
        ];
        Problem::new(path, "x")
    }

    /// A refused edit's rule is found in the design on screen where it
    /// stands there: moved, edited in place, or only in the edit.
    #[test]
    fn a_refused_edits_rule_is_placed_where_it_stands_on_screen() {
        let now = two_rules(8);
        let rule_of = |f: &Fault| match f.on_screen(&now).map(|p| p.path[1].clone()) {
            Some(Key::Index(i)) => Some(i),
            _ => None,
        };
        // the two rules swapped: the rotation at fault is rule 1 in the
        // edit, rule 2 on screen
        let mut moved = now.clone();
        moved.rules.swap(0, 1);
        assert_eq!(rule_of(&Fault::refused(at_rule(0), moved)), Some(1));
        // the rotation's angle changed in place: where it was
        let mut edited = now.clone();
        edited.rules[1] = {
            let mut r = now.rules[1].clone();
            if let crate::pattern::rule::Rule::Rotate(x) = &mut r {
                x.angle = 999.0;
            }
            r
        };
        assert_ne!(edited.rules[1], now.rules[1]);
        assert_eq!(rule_of(&Fault::refused(at_rule(1), edited)), Some(1));
        // a rule the edit added is nowhere on screen
        let mut added = now.clone();
        added.rules.insert(0, {
            let mut r = now.rules[1].clone();
            r.set_enabled(false);
            r
        });
        assert_eq!(rule_of(&Fault::refused(at_rule(0), added)), None);
        // and the fields outside the rules are where they were
        let f = Fault::refused(
            Problem::new(vec![Key::Field("tiling".into())], "x"),
            now.clone(),
        );
        assert_eq!(f.on_screen(&now).unwrap().path, f.problem.path);
        // a problem of the design on screen is its own
        assert_eq!(rule_of(&Fault::here(at_rule(1))), Some(1));
    }

    /// A duplicated rule that would make too many shapes is refused at
    /// the copy, which the design on screen does not have: E goes to the
    /// rule it copies, not to the one that follows it, and names it.
    #[test]
    fn e_after_a_refused_duplicate_goes_to_the_rule_it_copies() {
        let mut a = App::new(two_rules(150), None, None).unwrap();
        let before = a.pattern().clone();
        a.sel = a
            .entries()
            .iter()
            .position(|e| *e == Entry::Rule(0))
            .unwrap();
        a.duplicate_rule();
        assert_eq!(*a.pattern(), before, "150 × 150 shapes is over the limit");
        let said = a.status.clone().unwrap().0;
        assert!(
            said.starts_with("rule 2 (repeat): this rule would make 22500"),
            "{said}"
        );
        assert!(said.ends_with("(E goes to it)"), "{said}");
        a.sel = 0;
        a.go_to_fault();
        assert_eq!(a.entry(), Entry::Rule(0));
        let said = a.status.clone().unwrap().0;
        assert!(
            said.starts_with("rule 1 (repeat): this rule would make"),
            "{said}"
        );
    }
}
