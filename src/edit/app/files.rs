//! The design's file: saving it (keeping its comments), and the recovery
//! file offered at start.

use std::path::PathBuf;

use super::{App, Mode, Purpose, recovery};
use crate::files::write_atomic;
use crate::pattern::keep;
use crate::pattern::load::to_toml;

impl App {
    /// Save to the file (`Some` path saves as).
    pub fn save(&mut self, to: Option<PathBuf>) -> bool {
        let path = match to.or_else(|| self.path.clone()) {
            Some(p) => p,
            None => {
                self.mode = Mode::Input {
                    purpose: Purpose::SaveAs,
                    buf: "pattern.toml".into(),
                    error: None,
                };
                return false;
            }
        };
        // a pattern may replace a pattern, never a mesh or G-code
        let text =
            crate::output::guard(&path, &[], crate::output::Kind::Pattern, false).and_then(|()| {
                match &self.saved_text {
                    Some(t) => keep::save_text(t, &self.saved, self.pattern()),
                    None => to_toml(self.pattern()).map(keep::Saved::Kept),
                }
            });
        let mut note = String::new();
        let r = text.and_then(|t| {
            let t = match t {
                keep::Saved::Kept(t) => t,
                keep::Saved::Canonical(t, why) => {
                    // the file's comments stay in a copy beside it
                    if path.exists() {
                        match recovery::keep_copy(&path) {
                            Some(old) => {
                                note = format!(
                                    "; {why}: the file as it was, comments and all, is {}",
                                    old.display()
                                )
                            }
                            None => {
                                return Err(crate::error::Error::usage(
                                    path.display().to_string(),
                                    format!("{why}, and no copy of the file could be kept"),
                                    "save under another name (S)",
                                ));
                            }
                        }
                    }
                    t
                }
            };
            write_atomic(&path, t.as_bytes()).map(|()| t)
        });
        match r {
            Ok(text) => {
                if let Some(rp) = &self.recovery {
                    recovery::remove(rp);
                }
                if self.path.as_ref() != Some(&path) {
                    self.recovery = self
                        .recovery
                        .as_ref()
                        .map(|_| recovery::path_for(Some(&path)));
                    self.path = Some(path.clone());
                }
                self.saved = self.pattern().clone();
                self.saved_text = Some(text);
                self.say(format!("saved {}{note}", path.display()));
                true
            }
            Err(e) => {
                self.say_error(format!("not saved: {e}"));
                false
            }
        }
    }

    /// Take a recovery file's pattern (true) or throw it away (false).
    pub fn resolve_recovery(&mut self, take: bool) {
        self.mode = Mode::Normal;
        let Some(p) = self.recovered.take() else {
            return;
        };
        if take {
            if self.commit(p, "recovered unsaved changes", 0) {
                self.say("recovered the unsaved changes (save with s)");
            }
        } else if let Some(rp) = &self.recovery {
            recovery::remove(rp);
            self.say("discarded the recovery file");
        }
    }

    /// Quit now, throwing away unsaved changes (and their recovery file).
    pub fn discard_and_quit(&mut self) {
        if let Some(rp) = &self.recovery {
            recovery::remove(rp);
        }
        self.quit = true;
    }
}
