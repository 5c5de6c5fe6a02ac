//! The slicing screen: the slice's numbers and one layer's beads.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::style::{Color, Modifier};
use ratatui::text::Line;
use ratatui::widgets::{Block, Gauge, Paragraph, Wrap};

use super::{Theme, draw_raster};
use crate::edit::app::{App, Running, Sliced};
use crate::edit::fields;
use crate::render::preview::{Options, Style as PStyle};

pub(super) fn draw_slice_info(f: &mut Frame, r: Rect, app: &App, theme: Theme) {
    let block = theme.block("slice".into(), true);
    let inner = block.inner(r);
    f.render_widget(block, r);
    let mut lines = print_lines(&app.pattern().print);
    if let Some(s) = &app.slice.result {
        let stale = s.generation != app.generation;
        lines.extend(result_lines(s));
        if stale {
            lines.push(Line::styled(
                "design changed: Enter slices again",
                theme.fg(Color::Yellow),
            ));
        }
    } else if let Some(e) = &app.slice.error {
        lines.push(Line::styled(
            crate::edit::app::describe(e, app.pattern()),
            theme.fg(Color::Red),
        ));
        if crate::edit::app::fault_place(e, app.pattern()).is_some() {
            lines.push(Line::raw("E goes to the field at fault"));
        }
    } else if app.slice.running.is_none() {
        lines.push(Line::raw("Enter slices the design"));
    }
    let n = lines.len() as u16;
    f.render_widget(Paragraph::new(lines).wrap(Wrap { trim: false }), inner);
    if let Some(run) = &app.slice.running {
        let g = Rect {
            y: inner.y + n.min(inner.height.saturating_sub(1)),
            height: 1,
            ..inner
        };
        draw_progress(f, g, run, theme);
    }
}

/// The print's settings the slice is made with.
fn print_lines(p: &crate::pattern::sections::Print) -> Vec<Line<'static>> {
    vec![
        Line::raw(format!(
            "material  {}",
            p.material
                .as_deref()
                .unwrap_or(crate::profile::DEFAULT_MATERIAL)
        )),
        Line::raw(format!(
            "printer   {}",
            p.printer
                .as_deref()
                .unwrap_or(crate::profile::DEFAULT_PRINTER)
        )),
        Line::raw(format!(
            "adhesion  {} mm",
            fields::fmt_num(p.adhesion_height)
        )),
        Line::raw(format!(
            "fabric    {} mm",
            fields::fmt_num(crate::slice::fabric_thickness(p))
        )),
        Line::raw(""),
    ]
}

/// A slice's numbers: its layers, time, filament, pauses, fill measure
/// (once measured) and how long it took.
fn result_lines(s: &Sliced) -> Vec<Line<'static>> {
    let o = &s.output;
    vec![
        Line::raw(format!("layers    {}", o.layers)),
        Line::raw(format!(
            "time      {}",
            crate::slice::gcode::duration(o.time)
        )),
        Line::raw(format!(
            "filament  {:.2} m, {:.1} g",
            o.filament / 1000.0,
            o.mass
        )),
        Line::raw(format!(
            "pauses    after layer {}",
            s.paths
                .pauses_after
                .iter()
                .map(|i| (i + 1).to_string())
                .collect::<Vec<_>>()
                .join(", ")
        )),
        Line::raw(match &s.fit {
            Some(f) => format!("overfill  {:.1} %", f.overfill_ratio() * 100.0),
            None => "overfill  measuring ...".into(),
        }),
        Line::raw(match &s.fit {
            Some(f) => format!("voids     {:.1} %", f.void_ratio() * 100.0),
            None => "voids     measuring ...".into(),
        }),
        Line::raw(format!("sliced in {:.1} s", s.seconds)),
    ]
}

/// A running slice's progress bar in `g`: layers done and time taken.
fn draw_progress(f: &mut Frame, g: Rect, run: &Running, theme: Theme) {
    let done = run.done.load(std::sync::atomic::Ordering::Relaxed);
    let total = run.total.load(std::sync::atomic::Ordering::Relaxed);
    let ratio = if total == 0 {
        0.0
    } else {
        done as f64 / total as f64
    };
    let gauge = Gauge::default()
        .gauge_style(theme.fg(Color::Cyan))
        .ratio(ratio.clamp(0.0, 1.0))
        .label(format!(
            "{done}/{total} layers · {:.1} s",
            run.started.elapsed().as_secs_f64()
        ));
    f.render_widget(gauge, g);
}

pub(super) fn draw_layers(f: &mut Frame, r: Rect, app: &App, theme: Theme) {
    let Some(s) = &app.slice.result else {
        let block = theme.block("layers".into(), false);
        f.render_widget(block, r);
        return;
    };
    let layers = &s.paths.layers;
    let i = app.slice.layer.min(layers.len().saturating_sub(1));
    let Some(l) = layers.get(i) else {
        f.render_widget(theme.block("layers: none".into(), false), r);
        return;
    };
    let pause = s.paths.pauses_after.contains(&i);
    // what matters most first: a narrow panel cuts the title's end
    let title = format!(
        "layer {}/{}{} · z {} mm{} · ;LAYER:{i}",
        i + 1,
        layers.len(),
        if pause {
            " · PAUSE: lay the fabric"
        } else {
            ""
        },
        fields::fmt_num(l.z),
        super::zoom_label(&app.slice.framing),
    );
    let block = if pause {
        Block::bordered()
            .title(title)
            .border_style(theme.fg(Color::Yellow).add_modifier(Modifier::BOLD))
    } else {
        theme.block(title, false)
    };
    let inner = block.inner(r);
    f.render_widget(block, r);
    let o = Options {
        style: PStyle::Braille,
        cols: inner.width as usize,
        rows: inner.height as usize,
    };
    let lines = app.layer_lines(i, o);
    draw_raster(f, inner, lines, theme);
}
