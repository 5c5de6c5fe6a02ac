//! What opens over the panels: the help (drawn from the keymap), the
//! metrics, the add-rule menu and the recovery question.

use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Clear, Paragraph, Wrap};

use super::{Theme, centered, fit};
use crate::edit::app::App;
use crate::pattern::spec::RULES;

/// The help's rows (place, keys, what they do), from the keymap the
/// handlers use.
pub fn keys() -> Vec<(&'static str, &'static str, &'static str)> {
    crate::edit::keymap::help_rows()
        .map(|r| (r.place.name(), r.keys, r.help))
        .collect()
}

/// The help as lines: a heading for each place, then its keys.
fn help_lines(keys: &[(&str, &str, &str)], w: usize) -> Vec<Line<'static>> {
    let kw = 15.min(w / 2);
    let mut out = Vec::new();
    let mut ctx = "";
    for (c, k, what) in keys {
        if *c != ctx {
            ctx = c;
            out.push(Line::styled(
                c.to_string(),
                Style::default().add_modifier(Modifier::BOLD | Modifier::UNDERLINED),
            ));
        }
        out.push(Line::from(vec![
            Span::styled(fit(k, kw), Style::default().add_modifier(Modifier::BOLD)),
            Span::raw(fit(what, w.saturating_sub(kw))),
        ]));
    }
    out
}

/// The design's metrics (`info --metrics`) in the preview's place: its
/// texture, and how much it stiffens the fabric with the polar plot;
/// "measuring" until the worker has them, after each edit too.
pub(super) fn draw_metrics(f: &mut Frame, r: Rect, app: &App, theme: Theme) {
    let text = match app.metrics() {
        None => "measuring the relief in the background…".to_string(),
        Some(Ok(m)) => m.to_string(),
        Some(Err(e)) => format!(
            "no metrics: {}",
            crate::edit::app::describe(e, app.pattern())
        ),
    };
    let lines: Vec<Line<'static>> = text.lines().map(|l| Line::raw(l.to_string())).collect();
    let box_ = r;
    f.render_widget(Clear, box_);
    let block = theme.block("metrics (i closes)".into(), true);
    let inner = block.inner(box_);
    f.render_widget(block, box_);
    f.render_widget(Paragraph::new(lines).wrap(Wrap { trim: false }), inner);
}

pub(super) fn draw_help(f: &mut Frame, r: Rect, theme: Theme) {
    let box_ = centered(r, 84, r.height);
    f.render_widget(Clear, box_);
    let block = theme.block("keys (any key closes)".into(), true);
    let inner = block.inner(box_);
    f.render_widget(block, box_);
    let keys = keys();
    let places = keys
        .iter()
        .map(|k| k.0)
        .collect::<std::collections::BTreeSet<_>>()
        .len();
    let one = help_lines(&keys, inner.width as usize);
    if one.len() <= inner.height as usize || inner.width < 60 {
        f.render_widget(Paragraph::new(one), inner);
        return;
    }
    // two columns, split where a place starts, near the middle
    let half = (keys.len() + places) / 2;
    let mut split = 0;
    let mut rows = 0;
    for (i, k) in keys.iter().enumerate() {
        if i == 0 || keys[i - 1].0 != k.0 {
            if rows >= half {
                split = i;
                break;
            }
            rows += 1;
        }
        rows += 1;
    }
    let [a, _, b] = Layout::horizontal([
        Constraint::Fill(1),
        Constraint::Length(2),
        Constraint::Fill(1),
    ])
    .areas(inner);
    f.render_widget(
        Paragraph::new(help_lines(&keys[..split], a.width as usize)),
        a,
    );
    f.render_widget(
        Paragraph::new(help_lines(&keys[split..], b.width as usize)),
        b,
    );
}

pub(super) fn draw_menu(f: &mut Frame, r: Rect, sel: usize, theme: Theme) {
    let box_ = centered(r, 58, RULES.len() as u16 + 2);
    f.render_widget(Clear, box_);
    let block = theme.block("add a rule".into(), true);
    let inner = block.inner(box_);
    f.render_widget(block, box_);
    let lines: Vec<Line> = RULES
        .iter()
        .map(|r| r.help)
        .enumerate()
        .map(|(i, h)| {
            let t = fit(&format!("{} {h}", i + 1), inner.width as usize);
            if i == sel {
                Line::styled(t, theme.selected(true))
            } else {
                Line::raw(t)
            }
        })
        .collect();
    f.render_widget(Paragraph::new(lines), inner);
}

pub(super) fn draw_recover(f: &mut Frame, r: Rect, app: &App, theme: Theme) {
    let box_ = centered(r, 60, 7);
    f.render_widget(Clear, box_);
    let block = theme.block("recover unsaved changes?".into(), true);
    let inner = block.inner(box_);
    f.render_widget(block, box_);
    let file = app
        .recovery
        .as_ref()
        .map_or(String::new(), |p| p.display().to_string());
    let text = vec![
        Line::raw(format!(
            "A previous session of {} ended with",
            app.file_name()
        )),
        Line::raw("unsaved changes. They are kept in"),
        Line::styled(file, theme.dim()),
        Line::styled(
            "r recover them · d discard them",
            Style::default().add_modifier(Modifier::BOLD),
        ),
    ];
    f.render_widget(Paragraph::new(text).wrap(Wrap { trim: false }), inner);
}

/// The neighbour row over the panels: three designs side by side (five
/// where the screen is at least 150 × 30), the current one in the middle,
/// each with its value and verdict under its preview; the chosen one's
/// border stands out, and its title is marked ▶ ◀ for a screen without
/// colour.
pub(super) fn draw_neighbours(f: &mut Frame, r: Rect, app: &App, theme: Theme) {
    let Some(row) = &app.neighbours else {
        return;
    };
    let n = if r.width >= 150 && r.height >= 30 {
        5
    } else {
        3
    };
    row.showing.set(n);
    f.render_widget(Clear, r);
    let [head, cells] = Layout::vertical([Constraint::Length(1), Constraint::Min(6)]).areas(r);
    f.render_widget(
        Paragraph::new(Line::styled(
            fit(
                &format!(
                    "neighbours of {} · {} · a step is the parameter's coarse nudge",
                    app.entry_title(app.entry()),
                    row.path
                ),
                head.width as usize,
            ),
            Style::default().add_modifier(Modifier::BOLD),
        )),
        head,
    );
    let shown = row.shown(n);
    let first = (row.cells.len() - shown.len()) / 2;
    let areas = Layout::horizontal(vec![Constraint::Ratio(1, shown.len() as u32); shown.len()])
        .split(cells);
    for (k, (cell, area)) in shown.iter().zip(areas.iter()).enumerate() {
        let chosen = first + k == row.chosen;
        let title = match (chosen, cell.steps) {
            (true, 0) => "▶ now ◀".to_string(),
            (true, s) => format!("▶ {s:+} ◀"),
            (false, 0) => "now".to_string(),
            (false, s) => format!("{s:+}"),
        };
        let block = theme.block(title, chosen);
        let inner = block.inner(*area);
        f.render_widget(block, *area);
        let [pic, value, verdict] = Layout::vertical([
            Constraint::Min(1),
            Constraint::Length(1),
            Constraint::Length(1),
        ])
        .areas(inner);
        let w = inner.width as usize;
        if let Some(lines) = cell.preview(app.view.motif, pic.width as usize, pic.height as usize) {
            super::draw_raster(f, pic, lines, theme);
        }
        let label = format!(
            "{} = {}",
            row.path.rsplit('.').next().unwrap_or(""),
            cell.shown
        );
        f.render_widget(
            Paragraph::new(Line::styled(
                fit(&label, w),
                Style::default().add_modifier(Modifier::BOLD),
            )),
            value,
        );
        let v = cell.verdict(app.pattern());
        let ink = if v.starts_with('✓') {
            theme.fg(ratatui::style::Color::Green)
        } else if v.starts_with('✗') || v.ends_with("violations") {
            theme.fg(ratatui::style::Color::Yellow)
        } else {
            theme.dim()
        };
        f.render_widget(Paragraph::new(Line::styled(fit(&v, w), ink)), verdict);
    }
}
