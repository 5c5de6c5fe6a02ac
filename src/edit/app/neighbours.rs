//! The paper's slider with its neighbours in view: on a parameter, the
//! design a step (and two steps) down and up beside the current one, each
//! a small preview with its value and check verdict. They are built and
//! checked on a thread of their own and appear as they finish; ← → choose
//! and Enter takes the chosen value as one undoable step.

use std::sync::{Arc, mpsc};

use super::{App, Mode};
use crate::check::Report;
use crate::design::Built;
use crate::edit::fields::{Change, Kind};
use crate::error::Problem;
use crate::pattern::Pattern;

/// Most steps either side.
pub const REACH: i32 = 2;

/// A neighbour's design and its check (or why it has none), once in:
/// problems kept as such, worded only when the verdict is drawn.
pub type Outcome = Result<(Arc<Built>, Result<Report, Problem>), Problem>;

/// A preview as last drawn: (motif, columns, rows) and its lines.
type Drawn = Option<((bool, usize, usize), Vec<String>)>;

/// One design of the row.
pub struct Neighbour {
    /// Coarse steps from the current value (0 is the current design).
    pub steps: i32,
    /// The value as the parameters panel shows it.
    pub shown: String,
    /// The undo step's name, should it be taken.
    what: String,
    /// `None` past the parameter's limit, or where the step is refused.
    pattern: Option<Pattern>,
    /// Why the step cannot be taken, where it cannot.
    pub refused: Option<String>,
    /// Its design and check, once in.
    pub built: Option<Outcome>,
    /// Its preview as last drawn: (motif, columns, rows) and the lines.
    drawn: std::cell::RefCell<Drawn>,
}

impl Neighbour {
    /// Its braille preview in `cols` × `rows`, drawn again only when the
    /// size or the view changed; none until its design is in.
    pub fn preview(&self, motif: bool, cols: usize, rows: usize) -> Option<Vec<String>> {
        let Some(Ok((b, _))) = &self.built else {
            return None;
        };
        let key = (motif, cols, rows);
        let mut d = self.drawn.borrow_mut();
        if let Some((k, lines)) = d.as_ref()
            && *k == key
        {
            return Some(lines.clone());
        }
        let o = crate::render::preview::Options {
            style: crate::render::preview::Style::Braille,
            cols,
            rows,
        };
        let lines = crate::render::preview::of_built(b, motif, None, &[], o);
        *d = Some((key, lines.clone()));
        Some(lines)
    }

    /// The verdict under its preview: "✓" or the violations, or why not;
    /// a problem worded in its own pattern (the current one, `now`, for
    /// the middle design).
    pub fn verdict(&self, now: &Pattern) -> String {
        if let Some(why) = &self.refused {
            return why.clone();
        }
        let words = |e: &Problem| {
            format!(
                "✗ {}",
                super::describe(e, self.pattern.as_ref().unwrap_or(now))
            )
        };
        match &self.built {
            None if self.steps == 0 => "checking…".into(),
            None => "building…".into(),
            Some(Err(e)) | Some(Ok((_, Err(e)))) => words(e),
            Some(Ok((_, Ok(r)))) if r.is_clean() => "✓ printable".into(),
            Some(Ok((_, Ok(r)))) => format!("{} violations", r.violations.len()),
        }
    }
}

/// The row on the selected parameter.
pub struct Row {
    /// The parameter they vary.
    pub path: String,
    /// From [`REACH`] steps down to as many up.
    pub cells: Vec<Neighbour>,
    /// The chosen cell.
    pub chosen: usize,
    /// How many cells the last frame showed (3 or 5), which ← → keep to.
    pub showing: std::cell::Cell<usize>,
    /// The design generation they were made from.
    generation: u64,
    rx: mpsc::Receiver<(usize, Outcome)>,
}

impl Row {
    /// The cells shown in `n` places (3 or 5), around the current one.
    pub fn shown(&self, n: usize) -> &[Neighbour] {
        let mid = self.cells.len() / 2;
        let half = (n / 2).min(mid);
        &self.cells[mid - half..=mid + half]
    }
}

impl App {
    /// Open the row on the selected parameter, its neighbours building.
    pub fn open_neighbours(&mut self) {
        let all = self.fields();
        let Some(f) = all.get(self.field).copied() else {
            self.say_error("this entry has no parameters");
            return;
        };
        if !matches!(f.kind, Kind::Num { .. } | Kind::Choice(_)) {
            self.say_error(format!(
                "{} has no steps: neighbours are of a number or a choice",
                f.path
            ));
            return;
        }
        let shown_now = crate::edit::fields::current(&self.entry().table(self.pattern()), &f)
            .map(|v| crate::edit::fields::show(&v))
            .unwrap_or("—".into());
        let mut cells: Vec<Neighbour> = Vec::new();
        let mut jobs: Vec<(usize, Pattern)> = Vec::new();
        for steps in -REACH..=REACH {
            let mut cell = Neighbour {
                steps,
                shown: shown_now.clone(),
                what: String::new(),
                pattern: None,
                refused: None,
                built: None,
                drawn: Default::default(),
            };
            if steps == 0 {
                // the current design, its check once the worker has it
                cell.built = self.report().map(|r| Ok((self.built.clone(), r.clone())));
            } else {
                match self.changed(Change::Nudge { steps, fine: false }) {
                    Ok(Some(ch)) => {
                        // a step past the limit lands where a nearer one did
                        let dup = cells
                            .iter()
                            .any(|c| c.pattern.as_ref() == Some(&ch.pattern));
                        if dup {
                            cell.refused = Some("at the limit".into());
                        } else {
                            cell.shown = ch.shown;
                            cell.what = ch.what;
                            jobs.push((cells.len(), ch.pattern.clone()));
                            cell.pattern = Some(ch.pattern);
                        }
                    }
                    Ok(None) => cell.refused = Some("at the limit".into()),
                    Err(e) => cell.refused = Some(e),
                }
                if cell.refused.is_some() {
                    cell.shown = "—".into();
                }
            }
            cells.push(cell);
        }
        // the nearest first, so that the three of a narrow screen come in
        // before the outer two
        jobs.sort_by_key(|(i, _)| (*i as i32 - REACH).abs());
        let (tx, rx) = mpsc::channel();
        // each neighbour an edit of the current session: one that moves a
        // tiling or relief field reuses the motif
        let from = self.session.clone();
        std::thread::spawn(move || {
            for (i, p) in jobs {
                let r = from.edited(p.clone()).0.built().map(|b| {
                    let report = crate::check::against_pattern(&p, &b, None, None);
                    (b, report)
                });
                // the row was closed: stop
                if tx.send((i, r)).is_err() {
                    break;
                }
            }
        });
        let mid = cells.len() / 2;
        self.neighbours = Some(Row {
            path: f.path.to_string(),
            cells,
            chosen: mid,
            showing: std::cell::Cell::new(3),
            generation: self.generation,
            rx,
        });
        self.mode = Mode::Neighbours;
    }

    /// Take the neighbours that are in; true when one came.
    pub(super) fn poll_neighbours(&mut self) -> bool {
        let Some(row) = &mut self.neighbours else {
            return false;
        };
        let mut changed = false;
        while let Ok((i, r)) = row.rx.try_recv() {
            row.cells[i].built = Some(r);
            row.cells[i].drawn.take();
            changed = true;
        }
        // the current design's check, once it is in
        let mid = row.cells.len() / 2;
        if row.generation == self.generation
            && row.cells[mid].built.is_none()
            && let Some(r) = self.checked.report.as_ref()
            && self.checked.generation == self.generation
        {
            let b = self.built.clone();
            row.cells[mid].drawn.take();
            row.cells[mid].built = Some(Ok((b, r.clone())));
            changed = true;
        }
        changed
    }

    /// Move the choice along the row (as many as are shown), stopping at
    /// its ends.
    pub fn choose_neighbour(&mut self, d: i32) {
        if let Some(row) = &mut self.neighbours {
            let n = row.showing.get();
            let mid = (row.cells.len() / 2) as i32;
            let half = (n as i32 / 2).min(mid);
            let at = (row.chosen as i32 + d).clamp(mid - half, mid + half);
            row.chosen = at as usize;
        }
    }

    /// Enter: the chosen design becomes the pattern, one undoable step.
    pub fn take_neighbour(&mut self) {
        let Some(row) = self.neighbours.take() else {
            return;
        };
        self.mode = Mode::Normal;
        let cell = &row.cells[row.chosen];
        match (&cell.pattern, &cell.refused) {
            (_, Some(why)) => self.say_error(format!("{}: {why}", row.path)),
            (None, None) => {}
            (Some(p), None) => {
                if row.generation != self.generation {
                    self.say_error("the design changed since the row was made: open it again");
                    return;
                }
                let sel = self.sel;
                self.commit(p.clone(), &cell.what, sel);
            }
        }
    }

    /// Esc: the row closes, nothing changed.
    pub fn close_neighbours(&mut self) {
        self.neighbours = None;
        self.mode = Mode::Normal;
    }
}

#[cfg(test)]
mod tests {
    use super::Neighbour;
    use crate::error::{Key, Problem};

    /// A neighbour whose design failed keeps its problem, worded in its
    /// own pattern when drawn: the rule it names, and the help.
    #[test]
    fn a_failed_neighbour_names_the_rule_in_its_verdict() {
        let pat = crate::pattern::default_pattern();
        let at = vec![
            Key::Field("rules".into()),
            Key::Index(0),
            Key::Field("count".into()),
        ];
        let p = Problem::new(at, "too many copies").help("fewer");
        let cell = |pattern| Neighbour {
            steps: 1,
            shown: "9".into(),
            what: String::new(),
            pattern,
            refused: None,
            built: Some(Err(p.clone())),
            drawn: Default::default(),
        };
        let name = pat.rules[0].name();
        let want = format!("✗ rule 1 ({name}): too many copies — fewer");
        assert_eq!(cell(Some(pat.clone())).verdict(&pat), want);
        // the middle design's is worded in the current pattern
        assert_eq!(cell(None).verdict(&pat), want);
    }
}
