//! The editor's keys: a build still going on and the prompts take them
//! first; everything else goes through the [`keymap`] to an [`Action`],
//! which [`App::act`] carries out.

use std::path::{Path, PathBuf};

use crossterm::event::{KeyCode, KeyEvent, KeyModifiers};

use super::{App, Focus, Framing, Level, Mode, Purpose};
use crate::edit::fields::{self, Change};
use crate::edit::keymap::{self, Action, Place};

/// `i` moved by `d` within `0..n`, stopping at the ends.
fn step(i: usize, d: i32, n: usize) -> usize {
    let last = n.saturating_sub(1);
    if d < 0 {
        i.saturating_sub(d.unsigned_abs() as usize)
    } else {
        (i + d as usize).min(last)
    }
}

impl App {
    /// A key: first to a build still going on, then to the mode's prompt,
    /// else through the [`keymap`] to an [`Action`].
    pub fn key(&mut self, k: KeyEvent) {
        let ctrl = k.modifiers.contains(KeyModifiers::CONTROL);
        // while an edit builds in the background, Esc cancels it and the
        // other keys wait for it
        if let Some(pb) = &self.pending {
            match k.code {
                KeyCode::Esc => self.cancel_pending(),
                KeyCode::Char('c') if ctrl => {
                    self.cancel_pending();
                    self.ask_quit();
                }
                _ => {
                    let what = pb.what.clone();
                    self.say(format!("still building: {what} (Esc cancels it)"));
                }
            }
            return;
        }
        // not while a line is being typed: Ctrl-c must not throw it away
        if ctrl
            && k.code == KeyCode::Char('c')
            && !matches!(self.mode, Mode::ConfirmQuit | Mode::Input { .. })
        {
            self.ask_quit();
            return;
        }
        match self.mode.clone() {
            Mode::Help => self.mode = Mode::Normal,
            // the metrics stay open while the keys edit the design, and
            // follow each edit; `i` or Esc closes them
            Mode::Metrics if matches!(k.code, KeyCode::Esc | KeyCode::Char('i')) => {
                self.mode = Mode::Normal
            }
            Mode::Metrics => self.key_panels(k),
            Mode::Neighbours => match k.code {
                KeyCode::Left | KeyCode::Char('h') => self.choose_neighbour(-1),
                KeyCode::Right | KeyCode::Char('l') => self.choose_neighbour(1),
                KeyCode::Enter => self.take_neighbour(),
                KeyCode::Esc | KeyCode::Char('n') | KeyCode::Char('q') => self.close_neighbours(),
                _ => self.say("← → choose · Enter takes the value · Esc leaves"),
            },
            Mode::AddRule(i) => self.key_menu(k, i),
            Mode::Input { purpose, buf, .. } => self.key_input(k, purpose, buf),
            Mode::ConfirmQuit => match k.code {
                // only the two keys the prompt names act: any other
                // key, `y` and `n` too, stays, as the prompt promises
                KeyCode::Char('s') => {
                    self.mode = Mode::Normal;
                    if self.save(None) {
                        self.quit = true;
                    }
                }
                KeyCode::Char('d') => self.discard_and_quit(),
                _ => {
                    self.mode = Mode::Normal;
                    self.say("not quitting");
                }
            },
            Mode::Recover => match k.code {
                KeyCode::Char('r') | KeyCode::Enter => self.resolve_recovery(true),
                KeyCode::Char('d') => self.resolve_recovery(false),
                _ => {}
            },
            Mode::Slice => {
                if let Some(a) = keymap::lookup(Place::Slicing, &k) {
                    self.act(a);
                }
            }
            Mode::Normal => self.key_panels(k),
        }
    }

    /// A key for the focused panel, else for anywhere.
    fn key_panels(&mut self, k: KeyEvent) {
        if self.status.as_ref().is_some_and(|s| s.1 == Level::Info) {
            self.status = None;
        }
        let place = match self.focus {
            Focus::Stack => Place::Stack,
            Focus::Params => Place::Params,
            Focus::Preview => Place::Preview,
        };
        let a = keymap::lookup(place, &k).or_else(|| keymap::lookup(Place::Anywhere, &k));
        if let Some(a) = a {
            self.act(a);
        }
    }

    pub(super) fn ask_quit(&mut self) {
        if self.dirty() {
            self.mode = Mode::ConfirmQuit;
        } else {
            self.quit = true;
        }
    }

    /// Do what a key of the keymap asks.
    pub fn act(&mut self, a: Action) {
        let r = match a {
            Action::Field(d) => {
                let n = self.fields().len();
                self.field = step(self.field, d, n);
                Ok(())
            }
            Action::Nudge { steps, fine } => self.change_field(Change::Nudge { steps, fine }),
            Action::ClearField => self.change_field(Change::Clear),
            Action::TypeValue => {
                self.type_value();
                Ok(())
            }
            Action::Neighbours => {
                self.open_neighbours();
                Ok(())
            }
            other => {
                self.act_view(other);
                Ok(())
            }
        };
        if let Err(e) = r {
            self.say_error(e);
        }
    }

    /// The actions that change no parameter.
    pub(super) fn act_view(&mut self, a: Action) {
        match a {
            Action::Help => self.mode = Mode::Help,
            Action::Metrics => self.open_metrics(),
            Action::GoToFault => self.go_to_fault(),
            Action::FocusNext => self.cycle_focus(false),
            Action::FocusBack => self.cycle_focus(true),
            Action::Undo => self.undo(),
            Action::Redo => self.redo(),
            Action::Save => {
                self.save(None);
            }
            Action::SaveAs => self.ask_save_as(),
            Action::ToggleCells => self.view.cells = !self.view.cells,
            Action::ToggleMotif => {
                self.view.motif = !self.view.motif;
                self.view.framing = Framing::default();
            }
            Action::ZoomIn => self.framing().zoom_by(2.0f64.sqrt()),
            Action::ZoomOut => self.framing().zoom_by(1.0 / 2.0f64.sqrt()),
            Action::ZoomReset => *self.framing() = Framing::default(),
            Action::ToggleMarks => self.view.marks = !self.view.marks,
            Action::OpenSlicing => self.mode = Mode::Slice,
            Action::FixPrintability => self.fix_printability(),
            Action::Quit => self.ask_quit(),
            Action::Select(d) => {
                let n = self.entries().len();
                self.select(step(self.sel, d, n));
            }
            Action::SelectFirst => self.select(0),
            Action::SelectLast => self.select(self.entries().len() - 1),
            Action::AddRule => self.mode = Mode::AddRule(0),
            Action::DeleteRule => self.delete_rule(),
            Action::DuplicateRule => self.duplicate_rule(),
            Action::MoveRule(d) => self.move_rule(d),
            Action::ToggleRule => self.toggle_rule(),
            Action::EditParams => self.focus = Focus::Params,
            Action::Back => self.focus = Focus::Stack,
            Action::Pan(x, y) => self.framing().pan_by(x, y),
            Action::Slice
            | Action::NextMaterial
            | Action::NextPrinter
            | Action::Layer(_)
            | Action::FirstLayer
            | Action::LastLayer
            | Action::NextPause
            | Action::WriteGcode
            | Action::SendGcode
            | Action::LeaveSlicing => self.act_slicing(a),
            Action::Field(_)
            | Action::Nudge { .. }
            | Action::ClearField
            | Action::TypeValue
            | Action::Neighbours => {}
        }
    }

    /// The slicing screen's actions: slice, the profiles, the layer shown,
    /// writing and sending the G-code, and leaving.
    fn act_slicing(&mut self, a: Action) {
        let last_layer = || {
            self.slice
                .result
                .as_ref()
                .map_or(0, |s| s.paths.layers.len())
                .saturating_sub(1)
        };
        match a {
            Action::Slice => self.start_slice(),
            Action::NextMaterial => self.cycle_profile(false),
            Action::NextPrinter => self.cycle_profile(true),
            Action::Layer(d) => {
                let last = last_layer();
                self.slice.layer = step(self.slice.layer, d, last + 1);
            }
            Action::FirstLayer => self.slice.layer = 0,
            Action::LastLayer => self.slice.layer = last_layer(),
            Action::NextPause => self.next_pause(),
            Action::WriteGcode => {
                if self.slice.result.is_some() {
                    self.mode = Mode::Input {
                        purpose: Purpose::Gcode,
                        buf: self.gcode_name(),
                        error: None,
                    };
                } else {
                    self.say_error("nothing sliced yet: press Enter to slice");
                }
            }
            Action::SendGcode => self.ask_host(),
            // Esc stops an upload first, then a slice going on
            Action::LeaveSlicing if !self.stop_upload() && !self.stop_slice() => {
                self.mode = Mode::Normal
            }
            _ => {}
        }
    }

    /// The focus to the next pane (stack, parameters, preview), or back.
    fn cycle_focus(&mut self, back: bool) {
        self.focus = match (self.focus, back) {
            (Focus::Stack, false) | (Focus::Preview, true) => Focus::Params,
            (Focus::Params, false) | (Focus::Stack, true) => Focus::Preview,
            (Focus::Preview, false) | (Focus::Params, true) => Focus::Stack,
        }
    }

    /// The typed line for a file to save as, opened on the file's name.
    fn ask_save_as(&mut self) {
        let buf = self
            .path
            .as_ref()
            .map_or("pattern.toml".into(), |p| p.display().to_string());
        self.mode = Mode::Input {
            purpose: Purpose::SaveAs,
            buf,
            error: None,
        };
    }

    /// The typed line for the selected parameter, opened on its value.
    pub(super) fn type_value(&mut self) {
        let buf = self
            .fields()
            .get(self.field)
            .and_then(|f| fields::current(&self.entry().table(self.pattern()), f))
            .map(|v| match v {
                toml::Value::Boolean(b) => if b { "on" } else { "off" }.to_string(),
                v => fields::show(&v),
            })
            .unwrap_or_default();
        self.mode = Mode::Input {
            purpose: Purpose::Value,
            buf,
            error: None,
        };
    }

    /// The layer browser to the next pause (around to the first).
    pub(super) fn next_pause(&mut self) {
        if let Some(s) = &self.slice.result {
            let pauses = &s.paths.pauses_after;
            if let Some(&next) = pauses
                .iter()
                .find(|&&p| p > self.slice.layer)
                .or(pauses.first())
            {
                self.slice.layer = next;
            }
        }
    }

    /// The framing the zoom and pan keys move: the layers view's on the
    /// slicing screen, else the preview's.
    fn framing(&mut self) -> &mut Framing {
        if self.mode == Mode::Slice {
            &mut self.slice.framing
        } else {
            &mut self.view.framing
        }
    }

    pub(super) fn select(&mut self, i: usize) {
        if i != self.sel {
            self.sel = i;
            self.field = 0;
        }
    }

    pub(super) fn key_menu(&mut self, k: KeyEvent, i: usize) {
        let n = crate::pattern::spec::RULES.len();
        match k.code {
            KeyCode::Up | KeyCode::Char('k') => self.mode = Mode::AddRule((i + n - 1) % n),
            KeyCode::Down | KeyCode::Char('j') => self.mode = Mode::AddRule((i + 1) % n),
            KeyCode::Enter | KeyCode::Char('l') | KeyCode::Right => {
                self.mode = Mode::Normal;
                self.add_rule(i);
            }
            KeyCode::Char(c @ '1'..='9') => {
                self.mode = Mode::Normal;
                self.add_rule(c as usize - '1' as usize);
            }
            KeyCode::Esc | KeyCode::Char('q') | KeyCode::Char('h') | KeyCode::Left => {
                self.mode = Mode::Normal
            }
            _ => {}
        }
    }

    pub(super) fn key_input(&mut self, k: KeyEvent, purpose: Purpose, mut buf: String) {
        match k.code {
            KeyCode::Esc => {
                // (a host is chosen on the slicing screen, and back to it)
                self.mode = if purpose == Purpose::Host {
                    Mode::Slice
                } else {
                    Mode::Normal
                };
                self.say("cancelled");
                return;
            }
            KeyCode::Enter => {
                let r: Result<(), String> = match purpose {
                    Purpose::Value => self.change_field(Change::Typed(buf.clone())),
                    Purpose::SaveAs => {
                        if buf.trim().is_empty() {
                            Err("type a file name".into())
                        } else {
                            self.mode = Mode::Normal;
                            if self.save(Some(PathBuf::from(buf.trim()))) {
                                Ok(())
                            } else {
                                Err(self.status.clone().map(|s| s.0).unwrap_or_default())
                            }
                        }
                    }
                    Purpose::Gcode => {
                        self.mode = Mode::Slice;
                        if self.write_gcode(Path::new(buf.trim())) {
                            return;
                        }
                        Err(self.status.clone().map(|s| s.0).unwrap_or_default())
                    }
                    Purpose::Host => match self.send_gcode(buf.trim()) {
                        Ok(()) => {
                            self.mode = Mode::Slice;
                            return;
                        }
                        Err(e) => Err(e),
                    },
                };
                match r {
                    Ok(()) => {
                        if matches!(self.mode, Mode::Input { .. }) {
                            self.mode = Mode::Normal;
                        }
                    }
                    Err(e) => {
                        // the line stays, with the reason
                        self.mode = Mode::Input {
                            purpose,
                            buf,
                            error: Some(e),
                        };
                    }
                }
                return;
            }
            KeyCode::Backspace => {
                buf.pop();
            }
            KeyCode::Char('u') if k.modifiers.contains(KeyModifiers::CONTROL) => buf.clear(),
            KeyCode::Char(c) if !k.modifiers.contains(KeyModifiers::CONTROL) => buf.push(c),
            _ => {}
        }
        self.mode = Mode::Input {
            purpose,
            buf,
            error: None,
        };
    }
}
