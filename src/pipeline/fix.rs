//! `check --fix`'s search: each candidate change of [`crate::check::fix`]
//! made as an edit of a session, so that it redoes only the stages it
//! reaches (a gap retiles the motif, a relief height keeps the layout),
//! and kept when the re-check finds fewer violations.

use super::Session;
use crate::check::fix::{Change, Fixed, candidates, value_at};
use crate::check::{Limits, check};
use crate::error::Problem;

/// The checked design with every change that lowers its violations,
/// tried in turn and re-checked after each (up to three passes, as one
/// change can bring another's violations to light).
pub fn fix(session: &Session, limits: &Limits) -> Result<Fixed, Problem> {
    let mut now_s = session.clone();
    let mut built = now_s.built()?;
    let before = check(now_s.pattern(), &built, None, limits);
    let mut now = before.clone();
    let mut changes = Vec::new();
    for _ in 0..3 {
        let mut changed = false;
        let tried = candidates(now_s.pattern(), &built, &now, &mut |h| stiffest(&now_s, h));
        for (key, edit) in tried {
            let mut q = now_s.pattern().clone();
            edit(&mut q);
            if !crate::pattern::validate::validate(&q).is_empty() {
                continue;
            }
            let (mut t, _) = now_s.edited(q);
            let Ok(qb) = t.built() else { continue };
            let r = check(t.pattern(), &qb, None, limits);
            if r.violations.len() < now.violations.len() {
                changes.push(Change {
                    key,
                    before: value_at(now_s.pattern(), key),
                    after: value_at(t.pattern(), key),
                    violations: r.violations.len(),
                });
                (now_s, built, now) = (t, qb, r);
                changed = true;
            }
        }
        if !changed || now.is_clean() {
            break;
        }
    }
    Ok(Fixed {
        pattern: now_s.pattern().clone(),
        built: (*built).clone(),
        before,
        after: now,
        changes,
    })
}

/// The stiffest direction's ratio to bare fabric of `s`'s design with a
/// relief `h` mm high: a relief edit, so the design is reused.
fn stiffest(s: &Session, h: f64) -> Option<f64> {
    let mut q = s.pattern().clone();
    q.relief.height = h;
    let (mut t, _) = s.edited(q);
    let b = t.built().ok()?;
    let m = t.mesh().ok()?;
    crate::measure::metrics::flex_of_design(t.pattern(), &b, &m)
        .ok()
        .map(|f| f.stiffest[1])
}
