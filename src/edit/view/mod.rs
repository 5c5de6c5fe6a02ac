//! Drawing the editor's state. Everything here reads [`App`] and writes a
//! ratatui frame; no state changes.
//!
//! The previews are tessera's own braille rasters ([`crate::render::preview`]),
//! capped at [`crate::render::preview::MAX_COLS`] × [`crate::render::preview::MAX_ROWS`],
//! so a huge terminal cannot blow up a canvas. Colour is the 16 basic
//! colours only, and none at all under `NO_COLOR`: selection and focus are
//! also shown by reverse video and bold, so nothing depends on colour.

use glam::DVec2;
use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Color, Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Paragraph, Wrap};

use super::app::{App, Focus, Level, Mode, Purpose};
use super::fields::{self, Entry, Kind};
use crate::pattern::spec;
use crate::render::preview::{self, Options, Style as PStyle};

mod overlay;
mod slicing;

pub use overlay::keys;
use overlay::{draw_help, draw_menu, draw_recover};
use slicing::{draw_layers, draw_slice_info};

/// Colours on or off (off for `NO_COLOR`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Theme {
    pub color: bool,
}

impl Theme {
    /// From the environment: `NO_COLOR` set and not empty turns colour off.
    pub fn from_env() -> Theme {
        Theme {
            color: std::env::var_os("NO_COLOR").is_none_or(|v| v.is_empty()),
        }
    }

    pub(super) fn fg(self, c: Color) -> Style {
        if self.color {
            Style::default().fg(c)
        } else {
            Style::default()
        }
    }

    fn selected(self, focused: bool) -> Style {
        if focused {
            Style::default().add_modifier(Modifier::REVERSED)
        } else {
            Style::default().add_modifier(Modifier::BOLD | Modifier::UNDERLINED)
        }
    }

    pub(super) fn dim(self) -> Style {
        if self.color {
            Style::default().fg(Color::DarkGray)
        } else {
            Style::default()
        }
    }

    pub(super) fn block(self, title: String, focused: bool) -> Block<'static> {
        let b = Block::bordered().title(title);
        if focused {
            b.border_style(self.fg(Color::Cyan).add_modifier(Modifier::BOLD))
        } else {
            b
        }
    }
}

/// Draw the whole editor.
pub fn draw(f: &mut Frame, app: &App, theme: Theme) {
    let area = f.area();
    if area.width < 40 || area.height < 12 {
        let p = Paragraph::new("tessera needs at least 40 × 12 cells: make the terminal larger")
            .wrap(Wrap { trim: true });
        f.render_widget(p, area);
        return;
    }
    // an error takes the rows it needs to read whole, up to ERROR_ROWS
    let needs = |e: Option<&str>| e.map_or(1, |e| rows(e, area.width, ERROR_ROWS).len() as u16);
    let [title, main, status, hints] = Layout::vertical([
        Constraint::Length(1),
        Constraint::Min(8),
        Constraint::Length(needs(status_error(app))),
        Constraint::Length(needs(input_error(app))),
    ])
    .areas(area);
    draw_title(f, title, app, theme);
    let side = (area.width / 3).clamp(30, 44);
    let [left, right] =
        Layout::horizontal([Constraint::Length(side), Constraint::Min(10)]).areas(main);
    if app.mode == Mode::Slice {
        draw_slice_info(f, left, app, theme);
        draw_layers(f, right, app, theme);
    } else {
        let n = app.entries().len() as u16 + 2;
        let [stack, params] = Layout::vertical([
            Constraint::Length(n.min(left.height / 2).max(5)),
            Constraint::Min(4),
        ])
        .areas(left);
        draw_stack(f, stack, app, theme);
        draw_params(f, params, app, theme);
        draw_preview(f, right, app, theme);
    }
    draw_status(f, status, app, theme);
    draw_hints(f, hints, app, theme);
    match &app.mode {
        Mode::Help => draw_help(f, main, theme),
        // beside the panels where the preview's place is wide enough for
        // the figures, over them (the status line naming each edit) where not
        Mode::Metrics => {
            overlay::draw_metrics(f, if right.width >= 64 { right } else { main }, app, theme)
        }
        Mode::Neighbours => overlay::draw_neighbours(f, main, app, theme),
        Mode::AddRule(i) => draw_menu(f, main, *i, theme),
        Mode::Recover => draw_recover(f, main, app, theme),
        _ => {}
    }
}

fn draw_title(f: &mut Frame, r: Rect, app: &App, theme: Theme) {
    let name = app.pattern().name.clone().unwrap_or_default();
    let mut spans = vec![
        Span::styled(
            " tessera ",
            theme.fg(Color::Cyan).add_modifier(Modifier::BOLD),
        ),
        Span::raw(app.file_name()),
    ];
    if app.dirty() {
        spans.push(Span::styled(" [modified]", theme.fg(Color::Yellow)));
    }
    if !name.is_empty() {
        spans.push(Span::styled(format!(" · {name}"), theme.dim()));
    }
    f.render_widget(Paragraph::new(Line::from(spans)), r);
}

fn entry_line(app: &App, e: Entry) -> (String, bool) {
    let p = app.pattern();
    match e {
        Entry::Primitive => (
            format!(
                "S  {} {} mm",
                p.primitive.shape.name(),
                fields::fmt_num(p.primitive.size.unwrap_or(10.0))
            ),
            true,
        ),
        Entry::Rule(i) => {
            let r = &p.rules[i];
            (
                format!("{:<2} {:<8}{}", i + 1, r.name(), spec::summary(r)),
                r.enabled(),
            )
        }
        Entry::Tiling => {
            let t = &p.tiling;
            // what lays the tiles: the aperiodic kind, the group, or the
            // lattice
            let lat = if t.kind.is_lattice() {
                if t.symmetry.is_none() {
                    t.lattice.name()
                } else {
                    t.symmetry.name()
                }
            } else {
                t.kind.name()
            };
            (
                format!("·  tiling  {lat} g {}", fields::fmt_num(t.gap)),
                true,
            )
        }
        Entry::Relief => {
            let k = format!("{:?}", p.relief.kind).to_lowercase();
            (
                format!("·  relief  {k} {} mm", fields::fmt_num(p.relief.height)),
                true,
            )
        }
        Entry::Print => (
            format!(
                "·  print   {}",
                p.print
                    .material
                    .as_deref()
                    .unwrap_or(crate::profile::DEFAULT_MATERIAL)
            ),
            true,
        ),
    }
}

fn draw_stack(f: &mut Frame, r: Rect, app: &App, theme: Theme) {
    let focused = app.focus == Focus::Stack && matches!(app.mode, Mode::Normal | Mode::Metrics);
    let block = theme.block(
        format!("rule stack ({})", app.pattern().rules.len()),
        focused,
    );
    let inner = block.inner(r);
    f.render_widget(block, r);
    let entries = app.entries();
    let h = inner.height as usize;
    let first = app.sel.saturating_sub(h.saturating_sub(1));
    let w = inner.width as usize;
    let lines: Vec<Line> = entries
        .iter()
        .enumerate()
        .skip(first)
        .take(h)
        .map(|(i, e)| {
            let (text, on) = entry_line(app, *e);
            let text = if on { text } else { format!("{text} (off)") };
            let text = fit(&text, w);
            let mut st = if on {
                Style::default()
            } else {
                theme.dim().add_modifier(Modifier::CROSSED_OUT)
            };
            if i == app.sel {
                st = st.patch(theme.selected(focused));
            }
            Line::styled(text, st)
        })
        .collect();
    f.render_widget(Paragraph::new(lines), inner);
}

/// Pad or cut to exactly `w` characters.
fn fit(s: &str, w: usize) -> String {
    let n = s.chars().count();
    if n > w {
        let mut t: String = s.chars().take(w.saturating_sub(1)).collect();
        t.push('…');
        t
    } else {
        format!("{s}{}", " ".repeat(w - n))
    }
}

fn draw_params(f: &mut Frame, r: Rect, app: &App, theme: Theme) {
    let focused = app.focus == Focus::Params && matches!(app.mode, Mode::Normal | Mode::Metrics)
        || matches!(
            app.mode,
            Mode::Input {
                purpose: Purpose::Value,
                ..
            }
        );
    let e = app.entry();
    let block = theme.block(app.entry_title(e), focused);
    let inner = block.inner(r);
    f.render_widget(block, r);
    let t = e.table(app.pattern());
    let all = app.fields();
    let h = inner.height as usize;
    let first = app.field.saturating_sub(h.saturating_sub(1));
    let w = inner.width as usize;
    let key_w = all
        .iter()
        .map(|x| x.path.len())
        .max()
        .unwrap_or(8)
        .min(w / 2);
    let lines: Vec<Line> = all
        .iter()
        .enumerate()
        .skip(first)
        .take(h)
        .map(|(i, fd)| {
            let set = fields::get(&t, fd.path).is_some();
            let val = match fields::current(&t, fd) {
                Some(v) => fields::show(&v),
                None => "—".into(),
            };
            let unit = match fd.kind {
                Kind::Num { int: false, .. }
                    if fd.path.contains("angle") || fd.path.contains("rotat") =>
                {
                    "°"
                }
                _ => "",
            };
            let text = fit(&format!("{:<key_w$} {val}{unit}", fd.path), w);
            let mut st = if set { Style::default() } else { theme.dim() };
            if i == app.field {
                st = st.patch(theme.selected(focused));
            }
            Line::styled(text, st)
        })
        .collect();
    f.render_widget(Paragraph::new(lines), inner);
}

/// ` · zoom 2×` in a view's title when it is zoomed in, else nothing.
pub(super) fn zoom_label(f: &crate::edit::app::Framing) -> String {
    if f.zoom > 1.0 + crate::geom::tol::SAME {
        format!(
            " · zoom {}×",
            fields::fmt_num((f.zoom * 10.0).round() / 10.0)
        )
    } else {
        String::new()
    }
}

fn draw_preview(f: &mut Frame, r: Rect, app: &App, theme: Theme) {
    let b = app.built();
    let v = app.view;
    let tiles = b.layout.tiles.len();
    let what = if v.motif {
        format!("motif · {} shapes", b.motif.shapes.len())
    } else {
        format!("tiled · {tiles} tiles")
    };
    let zoom = zoom_label(&v.framing);
    let focused = app.focus == Focus::Preview && app.mode == Mode::Normal;
    let block = theme.block(format!("preview · {what}{zoom}"), focused);
    let inner = block.inner(r);
    f.render_widget(block, r);
    let marks: Vec<DVec2> = match app.report() {
        Some(Ok(rep)) if v.marks && !v.motif => rep.marks(),
        _ => Vec::new(),
    };
    let view = v.framing.view(preview::home_view(b, v.motif));
    let o = Options {
        style: PStyle::Braille,
        cols: inner.width as usize,
        rows: inner.height as usize,
    };
    let lines = app.preview_lines(v.motif, view, &marks, o);
    draw_raster(f, inner, lines, theme);
}

/// Centre braille lines in an area; marks stand out in colour.
fn draw_raster(f: &mut Frame, inner: Rect, lines: Vec<String>, theme: Theme) {
    let top = (inner.height as usize).saturating_sub(lines.len()) / 2;
    let mut out: Vec<Line> = vec![Line::raw(""); top];
    for l in lines {
        let w = l.chars().count();
        let pad = (inner.width as usize).saturating_sub(w) / 2;
        if l.contains(preview::MARK) {
            let mut spans = vec![Span::raw(" ".repeat(pad))];
            let mut cur = String::new();
            for c in l.chars() {
                if c == preview::MARK {
                    if !cur.is_empty() {
                        spans.push(Span::raw(std::mem::take(&mut cur)));
                    }
                    spans.push(Span::styled(
                        c.to_string(),
                        theme.fg(Color::Red).add_modifier(Modifier::BOLD),
                    ));
                } else {
                    cur.push(c);
                }
            }
            spans.push(Span::raw(cur));
            out.push(Line::from(spans));
        } else {
            out.push(Line::raw(format!("{}{l}", " ".repeat(pad))));
        }
    }
    f.render_widget(Paragraph::new(out), inner);
}

/// The printability summary: the count and the first violation.
pub fn check_line(app: &App) -> (String, Option<Color>) {
    match app.report() {
        None => ("checking …".into(), None),
        Some(Err(e)) => (
            format!("check: {}", super::app::describe(e, app.pattern())),
            Some(Color::Red),
        ),
        Some(Ok(rep)) if rep.is_clean() => ("printable: no violations".into(), Some(Color::Green)),
        Some(Ok(rep)) => {
            let v = &rep.violations[0];
            (
                format!(
                    "{} violations · {} {} {} < {} {} at ({:.1}, {:.1}) · m marks them · {}",
                    rep.violations.len(),
                    v.kind.name(),
                    fields::fmt_num((v.measured * 100.0).round() / 100.0),
                    v.unit,
                    fields::fmt_num(v.limit),
                    v.unit,
                    v.at[0],
                    v.at[1],
                    v.message
                ),
                Some(Color::Yellow),
            )
        }
    }
}

/// The most rows an error on the status line, or under a typed line,
/// takes: enough for a refusal's reason and its help on 80 columns.
const ERROR_ROWS: usize = 3;

/// `s` broken between words into rows of at most `width` cells, at most
/// `most` of them, the last ending in "…" when the rest does not fit (a
/// word wider than a row has one of its own, cut at its edge).
fn rows(s: &str, width: u16, most: usize) -> Vec<String> {
    let (width, cells) = (width as usize, |t: &str| Span::raw(t).width());
    let mut out = vec![String::new()];
    for word in s.split(' ') {
        if let Some(row) = out.last()
            && !row.is_empty()
            && cells(row) + 1 + cells(word) > width
        {
            out.push(String::new());
        }
        let row = out.last_mut().expect("a row");
        if !row.is_empty() {
            row.push(' ');
        }
        row.push_str(word);
    }
    if out.len() > most {
        out.truncate(most.max(1));
        let last = out.last_mut().expect("a row");
        while !last.is_empty() && cells(last) + 1 > width {
            last.pop();
        }
        last.push('…');
    }
    out
}

/// The error the status line shows, if it shows one.
fn status_error(app: &App) -> Option<&str> {
    match (&app.mode, &app.status) {
        (Mode::Input { .. } | Mode::ConfirmQuit, _) => None,
        (_, Some((s, Level::Error))) => Some(s),
        _ => None,
    }
}

/// Why a typed line was refused, shown under it.
fn input_error(app: &App) -> Option<&str> {
    match &app.mode {
        Mode::Input { error: Some(e), .. } => Some(e),
        _ => None,
    }
}

/// An error in red and bold, over as many rows as `r` has for it.
fn draw_error(f: &mut Frame, r: Rect, e: &str, theme: Theme) {
    let style = theme.fg(Color::Red).add_modifier(Modifier::BOLD);
    let lines: Vec<Line> = (rows(e, r.width, r.height.max(1) as usize).into_iter())
        .map(|row| Line::styled(row, style))
        .collect();
    f.render_widget(Paragraph::new(lines), r);
}

fn draw_status(f: &mut Frame, r: Rect, app: &App, theme: Theme) {
    if let Some(e) = status_error(app) {
        return draw_error(f, r, e, theme);
    }
    let line = match &app.mode {
        Mode::Input { purpose, buf, .. } => {
            let what = match purpose {
                Purpose::Value => {
                    let fd = app.fields().get(app.field).copied();
                    match fd {
                        Some(fd) => match fd.kind {
                            Kind::Num { min, max, .. } => {
                                format!(
                                    "{} ({} to {})",
                                    fd.path,
                                    fields::fmt_num(min),
                                    fields::fmt_num(max)
                                )
                            }
                            Kind::Choice(o) => format!("{} ({})", fd.path, o.join(" ")),
                            Kind::Bool => format!("{} (on off)", fd.path),
                            Kind::Text => fd.path.to_string(),
                        },
                        None => "value".into(),
                    }
                }
                Purpose::SaveAs => "save as".into(),
                Purpose::Gcode => "write G-code to".into(),
                Purpose::Host => format!("send to host ({})", app.slice.hosts.join(" ")),
            };
            Line::from(vec![
                Span::styled(
                    format!("{what}: "),
                    Style::default().add_modifier(Modifier::BOLD),
                ),
                Span::raw(buf.clone()),
                Span::styled("█", Style::default().add_modifier(Modifier::SLOW_BLINK)),
            ])
        }
        Mode::ConfirmQuit => Line::styled(
            "unsaved changes: s save and quit · d discard and quit · any other key stays",
            theme.fg(Color::Yellow).add_modifier(Modifier::BOLD),
        ),
        _ => match &app.status {
            Some((s, _)) => Line::raw(s.clone()),
            None => {
                let (s, c) = check_line(app);
                Line::styled(s, c.map_or(Style::default(), |c| theme.fg(c)))
            }
        },
    };
    f.render_widget(Paragraph::new(line), r);
}

fn draw_hints(f: &mut Frame, r: Rect, app: &App, theme: Theme) {
    let text: String = match &app.mode {
        Mode::Input { error: Some(e), .. } => return draw_error(f, r, e, theme),
        Mode::Input { .. } => "Enter accept · Esc cancel · Backspace delete · Ctrl-u clear".into(),
        Mode::Help => "any key closes the help".into(),
        Mode::Metrics => "i or Esc closes the metrics · the keys edit as ever, and the figures follow".into(),
        Mode::Neighbours => "← → choose · Enter takes the value (u undoes it) · Esc leaves".into(),
        Mode::AddRule(_) => "j k choose · Enter or 1-9 add · Esc cancel".into(),
        Mode::Recover => "r recover the changes · d discard them".into(),
        Mode::ConfirmQuit => String::new(),
        Mode::Slice if app.slice.running.is_some() => "slicing in the background · Esc stops it".into(),
        Mode::Slice => "Enter slice · m material · n printer · j k layer · P pause · w write · Esc back".into(),
        // on a parameter: what it is, then the keys
        Mode::Normal if app.focus == Focus::Params => match app.fields().get(app.field) {
            Some(fd) => format!("{} · h l nudge · Enter type · x default · n neighbours · ? keys", fd.help),
            None => "? help · Esc stack · u undo · s save".into(),
        },
        Mode::Normal => match app.focus {
            Focus::Stack => "? help · a add · x del · c dup · J K move · Space on/off · Enter params · u undo · s save · p slice · q quit",
            Focus::Params | Focus::Preview => "? help · h j k l pan · + - zoom · 0 whole · v motif/tiled · m marks · Esc stack",
        }
        .into(),
    };
    f.render_widget(Paragraph::new(Line::styled(text, theme.dim())), r);
}

/// A box in the middle of `r`.
fn centered(r: Rect, w: u16, h: u16) -> Rect {
    let w = w.min(r.width);
    let h = h.min(r.height);
    Rect {
        x: r.x + (r.width - w) / 2,
        y: r.y + (r.height - h) / 2,
        width: w,
        height: h,
    }
}
