//! Changes to the design: every edit is validated and built (in the
//! background past [`App::build_wait`]), then committed as one undoable
//! step and written to the recovery file.

use std::path::Path;
use std::sync::mpsc;
use std::time::Instant;

use super::{
    App, Fault, Level, Mode, PendingBuild, Rebuilt, Snapshot, new_rule, rebuild, recovery,
};
use crate::edit::fields::{self, Change, Entry};
use crate::pattern::Pattern;
use crate::pipeline::Session;

impl App {
    /// Install a new pattern: validate it, rebuild the stages it
    /// reaches, write the recovery file and start its check. Returns the
    /// pattern it replaced, or why `new` is refused.
    pub(super) fn accept(&mut self, new: Pattern, sel: usize) -> Result<Pattern, Fault> {
        if let Err(p) = self.validate_new(&new) {
            return Err(Fault::refused(p, new));
        }
        let r = rebuild(&self.session, new.clone());
        self.install(new, sel, r)
    }

    pub(super) fn validate_new(&self, new: &Pattern) -> Result<(), crate::error::Problem> {
        match crate::pattern::validate::validate(new).into_iter().next() {
            Some(p) => Err(p),
            None => Ok(()),
        }
    }

    /// Install `new` with its build, or why its build failed.
    pub(super) fn install(
        &mut self,
        new: Pattern,
        sel: usize,
        r: Rebuilt,
    ) -> Result<Pattern, Fault> {
        let (session, built, stage) = match r {
            Ok(b) => b,
            Err(p) => return Err(Fault::refused(p, new)),
        };
        // the relief's own checks, without building the mesh
        if let Err(p) = crate::relief::check_settings(&built.layout, &new.relief) {
            return Err(Fault::refused(p, new));
        }
        // (a design that builds has mended what was refused before)
        self.fault = None;
        let old = std::mem::replace(&mut self.session, session).into_pattern();
        self.built = built;
        self.last_stage = stage;
        self.generation += 1;
        self.sel = sel.min(self.entries().len() - 1);
        self.field = self.field.min(self.fields().len().saturating_sub(1));
        self.write_recovery();
        self.request_check();
        Ok(old)
    }

    /// Build `new` on a thread, waiting for it up to [`App::build_wait`]:
    /// the build, or its receiver when it goes on in the background.
    pub(super) fn build_bounded(&self, new: &Pattern) -> Result<Rebuilt, mpsc::Receiver<Rebuilt>> {
        let Some(wait) = self.build_wait else {
            return Ok(rebuild(&self.session, new.clone()));
        };
        let (tx, rx) = mpsc::channel();
        let (from, new): (Session, Pattern) = (self.session.clone(), new.clone());
        std::thread::spawn(move || {
            let _ = tx.send(rebuild(&from, new));
        });
        if wait.is_zero() {
            return Err(rx);
        }
        match rx.recv_timeout(wait) {
            Ok(r) => Ok(r),
            Err(_) => Err(rx),
        }
    }

    /// The background build, if it is done: installed, or its error said
    /// (and a typed line it came from reopened). True when it ended.
    pub(super) fn finish_pending(&mut self) -> bool {
        let Some(pb) = &self.pending else {
            return false;
        };
        let r = match pb.rx.try_recv() {
            Ok(r) => r,
            Err(mpsc::TryRecvError::Empty) => return false,
            Err(mpsc::TryRecvError::Disconnected) => Err(crate::error::Problem::new(
                Vec::new(),
                "the build stopped unexpectedly",
            )),
        };
        let Some(pb) = self.pending.take() else {
            return false;
        };
        let seconds = pb.started.elapsed().as_secs_f64();
        match self.install(pb.new, pb.sel, r) {
            Ok(old) => {
                self.push_undo(old, pb.from, &pb.what);
                self.say(format!("{} (built in {seconds:.1} s)", pb.what));
            }
            Err(f) => {
                let e = self.say_fault(f);
                if let Some(Mode::Input { purpose, buf, .. }) = pb.retry {
                    self.mode = Mode::Input {
                        purpose,
                        buf,
                        error: Some(e),
                    };
                }
            }
        }
        true
    }

    /// Drop the edit whose build goes on in the background.
    pub fn cancel_pending(&mut self) {
        if let Some(pb) = self.pending.take() {
            self.say(format!("cancelled: {} (the design is as it was)", pb.what));
        }
    }

    pub(super) fn push_undo(&mut self, old: Pattern, (sel, field): (usize, usize), what: &str) {
        self.undo.push(Snapshot {
            pattern: old,
            sel,
            field,
            what: what.to_string(),
        });
        self.redo.clear();
    }

    pub(super) fn write_recovery(&mut self) {
        let Some(rp) = self.recovery.clone() else {
            return;
        };
        if !self.dirty() {
            recovery::remove(&rp);
        } else if let Err(e) = recovery::write(&rp, self.pattern()) {
            self.say_error(format!("cannot write the recovery file: {e}"));
        }
    }

    /// Try a new pattern and keep it undoably, or say why not. A build
    /// that outlasts [`App::build_wait`] goes on in the background (see
    /// [`App::pending`]); that counts as taken.
    pub(super) fn commit(&mut self, new: Pattern, what: &str, sel: usize) -> bool {
        if new == *self.pattern() {
            return false;
        }
        let from = (self.sel, self.field);
        let r = self.validate_new(&new).map(|()| self.build_bounded(&new));
        match r {
            Ok(Ok(built)) => match self.install(new, sel, built) {
                Ok(old) => {
                    self.push_undo(old, from, what);
                    if !matches!(self.status, Some((_, Level::Error))) {
                        self.say(what.to_string());
                    }
                    true
                }
                Err(f) => {
                    self.say_fault(f);
                    false
                }
            },
            Ok(Err(rx)) => {
                self.pending = Some(PendingBuild {
                    rx,
                    new,
                    sel,
                    from,
                    what: what.to_string(),
                    retry: matches!(self.mode, Mode::Input { .. }).then(|| self.mode.clone()),
                    started: Instant::now(),
                });
                self.say(format!(
                    "building: {what} (the last design stays on screen; Esc cancels)"
                ));
                true
            }
            Err(p) => {
                self.say_fault(Fault::refused(p, new));
                false
            }
        }
    }

    pub fn undo(&mut self) {
        self.step_history(true);
    }

    pub fn redo(&mut self) {
        self.step_history(false);
    }

    pub(super) fn step_history(&mut self, back: bool) {
        let from = if back { &mut self.undo } else { &mut self.redo };
        let Some(snap) = from.pop() else {
            self.say(if back {
                "nothing to undo"
            } else {
                "nothing to redo"
            });
            return;
        };
        let (s, f) = (self.sel, self.field);
        let what = snap.what.clone();
        match self.accept(snap.pattern, snap.sel) {
            Ok(old) => {
                self.field = snap.field.min(self.fields().len().saturating_sub(1));
                let back_snap = Snapshot {
                    pattern: old,
                    sel: s,
                    field: f,
                    what: what.clone(),
                };
                if back {
                    self.redo.push(back_snap);
                    self.say(format!("undid: {what}"));
                } else {
                    self.undo.push(back_snap);
                    self.say(format!("redid: {what}"));
                }
            }
            Err(fault) => {
                // (the step stays, for when what refused it is mended:
                // a garment or picture file the design reads, say)
                if let Some(pattern) = fault.refused.as_deref().cloned() {
                    let from = if back { &mut self.undo } else { &mut self.redo };
                    from.push(Snapshot {
                        pattern,
                        sel: snap.sel,
                        field: snap.field,
                        what,
                    });
                }
                self.say_fault(fault);
                if let Some((said, _)) = &mut self.status {
                    said.insert_str(0, if back { "not undone: " } else { "not redone: " });
                }
            }
        }
    }

    /// The rule index at or after which a new rule goes.
    pub(super) fn insert_at(&self) -> usize {
        match self.entry() {
            Entry::Primitive => 0,
            Entry::Rule(i) => i + 1,
            _ => self.pattern().rules.len(),
        }
    }

    /// Add a rule of Table 1 (by its index in [`crate::pattern::spec::RULES`]) below the
    /// selected entry.
    pub fn add_rule(&mut self, which: usize) {
        let rule = new_rule(which, self.pattern());
        let at = self.insert_at();
        let mut p = self.pattern().clone();
        p.rules.insert(at, rule);
        let what = format!("added {}", p.rule_title(at));
        self.field = 0;
        self.commit(p, &what, at + 1);
    }

    pub fn delete_rule(&mut self) {
        let Entry::Rule(i) = self.entry() else {
            self.say_error(
                "only rules can be deleted (the primitive, tiling, relief and print stay)",
            );
            return;
        };
        let what = format!("deleted {}", self.pattern().rule_title(i));
        let mut p = self.pattern().clone();
        p.rules.remove(i);
        // the next rule takes its place, or the one above when it was last
        let sel = self.sel.min(p.rules.len()).max(1.min(p.rules.len()));
        self.commit(p, &what, sel);
    }

    pub fn duplicate_rule(&mut self) {
        let Entry::Rule(i) = self.entry() else {
            self.say_error("select a rule to duplicate");
            return;
        };
        let what = format!("duplicated {}", self.pattern().rule_title(i));
        let mut p = self.pattern().clone();
        p.rules.insert(i + 1, p.rules[i].clone());
        self.commit(p, &what, self.sel + 1);
    }

    /// Move the selected rule up (`-1`) or down (`1`).
    pub fn move_rule(&mut self, d: i32) {
        let Entry::Rule(i) = self.entry() else {
            self.say_error("select a rule to move");
            return;
        };
        let j = i as i64 + d as i64;
        if j < 0 || j >= self.pattern().rules.len() as i64 {
            self.say("the rule is already at that end of the stack");
            return;
        }
        let j = j as usize;
        let mut p = self.pattern().clone();
        p.rules.swap(i, j);
        let name = p.rules[j].name();
        self.commit(p, &format!("moved rule {name} to {}", j + 1), j + 1);
    }

    pub fn toggle_rule(&mut self) {
        let Entry::Rule(i) = self.entry() else {
            self.say_error("only rules switch on and off");
            return;
        };
        let mut p = self.pattern().clone();
        let on = !p.rules[i].enabled();
        p.rules[i].set_enabled(on);
        let state = if on { "on" } else { "off" };
        let what = format!("{} {state}", p.rule_title(i));
        self.commit(p, &what, self.sel);
    }

    /// The garment piece `steps` on from `current` (by name, in the
    /// file's order, round), from the fabric's file, passing over those
    /// `taken` (the other pieces printed beside it).
    fn next_piece(
        &self,
        current: Option<&str>,
        taken: &[&str],
        steps: i32,
    ) -> Result<String, String> {
        use crate::pattern::piece::{self, Format};
        use crate::pattern::rule::RegionShape;
        let f = &self.pattern().tiling.fabric;
        let Some(file) = f.file.as_deref() else {
            return Err("the fabric names no file".into());
        };
        let path = crate::pattern::load::beside(self.path.as_deref().and_then(Path::parent), file);
        let format = if f.shape == RegionShape::Dxf {
            Format::Dxf
        } else {
            Format::Svg
        };
        let names: Vec<String> =
            piece::list(&path, format, f.scale, self.pattern().quality.tolerance)
                .map_err(|b| b.message)?
                .into_iter()
                .filter(|l| l.outline.is_ok())
                .filter(|l| {
                    // a piece may be taken by its block's name or its label
                    Some(l.name.as_str()) == current
                        || !taken
                            .iter()
                            .any(|t| *t == l.name || Some(*t) == l.label.as_deref())
                })
                .map(|l| l.name)
                .collect();
        if names.is_empty() {
            return Err(format!("{} has no named pieces", path.display()));
        }
        if names.len() == 1 && !taken.is_empty() && current.is_some() {
            return Err(format!(
                "{} has no other piece: each of the rest is printed beside it",
                path.display()
            ));
        }
        let n = names.len() as i32;
        let at = current.and_then(|c| names.iter().position(|x| x == c));
        let j = match at {
            Some(i) => (i as i32 + steps).rem_euclid(n),
            None if steps >= 0 => 0,
            None => n - 1,
        };
        Ok(names[j as usize].clone())
    }

    /// Change the selected field.
    pub fn change_field(&mut self, c: Change) -> Result<(), String> {
        let Some(ch) = self.changed(c)? else {
            return Ok(());
        };
        let sel = self.sel;
        if self.commit(ch.pattern, &ch.what, sel) {
            Ok(())
        } else {
            Err(self.status.clone().map(|s| s.0).unwrap_or_default())
        }
    }

    /// The pattern with the selected field changed, what the change is
    /// called and the value it shows; `None` when it changes nothing (a
    /// nudge past the field's limit).
    pub(super) fn changed(&self, c: Change) -> Result<Option<Changed>, String> {
        let e = self.entry();
        let all = self.fields();
        let Some(f) = all.get(self.field).copied() else {
            return Err("this entry has no parameters".into());
        };
        // a garment file's pieces, stepped through by name
        let c = match c {
            Change::Nudge { steps, .. } if f.path == "fabric.piece" => {
                let current = self.pattern().tiling.fabric.piece_name.as_deref();
                Change::Typed(self.next_piece(current, &[], steps)?)
            }
            Change::Nudge { steps, .. } if f.path.starts_with("fabric.pieces.") => {
                let k: usize = f.path["fabric.pieces.".len()..].parse().unwrap_or(0);
                let all = self
                    .pattern()
                    .tiling
                    .fabric
                    .pieces
                    .as_deref()
                    .unwrap_or(&[]);
                let taken: Vec<&str> = (all.iter().enumerate())
                    .filter(|(i, _)| *i != k)
                    .map(|(_, n)| n.as_str())
                    .collect();
                Change::Typed(self.next_piece(all.get(k).map(String::as_str), &taken, steps)?)
            }
            c => c,
        };
        let mut t = e.table(self.pattern());
        fields::change(&mut t, &f, &all, &c)?;
        if f.path.ends_with("shape")
            && let Some(k) = fields::get(&t, f.path)
                .and_then(|v| v.as_str())
                .map(str::to_owned)
        {
            let prefix = f
                .path
                .strip_suffix("shape")
                .unwrap_or("")
                .trim_end_matches('.');
            fields::reshape(&mut t, prefix, &k);
        }
        if e == Entry::Tiling
            && f.path == "kind"
            && let Some(k) = fields::get(&t, f.path)
                .and_then(|v| v.as_str())
                .map(str::to_owned)
        {
            fields::rekind(&mut t, &k);
        }
        let mut p = self.pattern().clone();
        e.store(&mut p, t)
            .map_err(|m| format!("{}: {m}", self.entry_title(e)))?;
        // a piece named anew is read from its file again
        if f.path.starts_with("fabric.") && p.tiling.fabric.shape.is_piece() {
            let dir = self.path.as_deref().and_then(Path::parent);
            if let Some(bad) = crate::pattern::load::read_files(&mut p, dir).first() {
                return Err(format!(
                    "{}{}",
                    bad.message,
                    bad.help
                        .as_deref()
                        .map_or(String::new(), |h| format!(" · {h}"))
                ));
            }
        }
        let shown = fields::current(&e.table(&p), &f)
            .map(|v| fields::show(&v))
            .unwrap_or("—".into());
        let what = format!("{}: {} = {shown}", self.entry_title(e), f.path);
        if p == *self.pattern() {
            return Ok(None);
        }
        Ok(Some(Changed {
            pattern: p,
            what,
            shown,
        }))
    }

    /// `tessera check --fix` on the open design: its changes as one
    /// undoable step, and the violations before and after on the status
    /// line.
    pub fn fix_printability(&mut self) {
        let limits = match crate::check::Limits::of(self.pattern()) {
            Ok(l) => l,
            Err(e) => return self.say_problem(e),
        };
        let fixed = match crate::pipeline::fix::fix(&self.session, &limits) {
            Ok(f) => f,
            Err(e) => return self.say_problem(e),
        };
        let (before, after) = (fixed.before.violations.len(), fixed.after.violations.len());
        if fixed.changes.is_empty() {
            let what = if before == 0 {
                "printable already: nothing to fix".to_string()
            } else {
                format!("no parameter change mends the {before} violations (see ? and m)")
            };
            return self.say(what);
        }
        let what: Vec<String> = fixed
            .changes
            .iter()
            .map(|c| format!("{} = {}", c.key, c.after))
            .collect();
        let sel = self.sel;
        self.commit(
            fixed.pattern,
            &format!("fix: {} · {before} → {after} violations", what.join(", ")),
            sel,
        );
    }
}

/// A field's change, worked out and not yet made.
pub(super) struct Changed {
    pub pattern: Pattern,
    /// "rule 1 (repeat): count = 9", as the undo step and the status
    /// line name it.
    pub what: String,
    /// The value as the parameters panel shows it.
    pub shown: String,
}

#[cfg(test)]
mod tests {
    use crate::edit::app::App;

    /// An undo that the design refuses now (a file it reads changed, say)
    /// keeps its step, to be taken once what refused it is mended.
    #[test]
    fn a_refused_undo_keeps_its_step() {
        let pat = crate::pattern::default_pattern();
        let mut a = App::new(pat.clone(), None, None).unwrap();
        let mut bad = pat.clone();
        bad.relief.height = -1.0;
        a.push_undo(bad.clone(), (0, 0), "a step");
        for _ in 0..2 {
            a.undo();
            assert_eq!(*a.pattern(), pat);
            assert_eq!(a.undo.len(), 1, "{:?}", a.status);
            assert_eq!(a.undo[0].pattern, bad);
            assert!(a.fault.is_some());
            let said = &a.status.as_ref().unwrap().0;
            assert!(said.starts_with("not undone: relief: height"), "{said}");
        }
    }
}
