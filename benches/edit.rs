//! Key press to redrawn frame in the editor, on the 20 × 20-tile default
//! and on a garment panel (the 4 × 4 swirl grown to 32 × 32 tiles on a
//! 960 mm fabric, as `bench/scale.sh` slices it): the update function
//! (validate, rebuild the stages the edit reaches) and a full draw on a
//! ratatui TestBackend. Target: under 16 ms (one frame).
//!
//! - `rule`: nudge the repetition's angle (every stage rebuilt);
//! - `tiling`: nudge the gap (the motif reused);
//! - `relief`: nudge the height (the 2-D stages reused);
//! - `preview`: the braille preview alone;
//! - `draw`: a redraw with no change.
//!
//! And the slicing screen's layers view (`layers-…`), once the design is
//! sliced: a redraw with no change, the next layer, and a pan and a zoom
//! step zoomed in 8×.
//!
//! The checks run on the editor's worker thread meanwhile, as they do in
//! use, so they share the machine with the measured thread.

use std::path::PathBuf;

use criterion::{Criterion, criterion_group, criterion_main};
use crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
use ratatui::Terminal;
use ratatui::backend::TestBackend;
use tessera::edit::App;
use tessera::edit::app::Focus;
use tessera::edit::view::{Theme, draw};

/// The two designs: a name and the pattern's text.
fn designs() -> [(&'static str, String); 2] {
    let fixture = |name: &str| {
        let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("fixtures")
            .join(name);
        std::fs::read_to_string(path).unwrap()
    };
    let panel = fixture("swirl-4x4.toml")
        .replace("count = [4, 4]", "count = [32, 32]")
        .replace("size = [180.0, 180.0]", "size = [960.0, 960.0]");
    assert!(panel.contains("[32, 32]") && panel.contains("[960.0, 960.0]"));
    [
        ("20x20", fixture("default-20x20.toml")),
        ("swirl-32x32", panel),
    ]
}

fn app(text: &str) -> App {
    let l = tessera::pattern::load::parse("bench.toml", text).unwrap();
    App::new(l.pattern, None, None).unwrap()
}

fn key(a: &mut App, c: char) {
    a.key(KeyEvent::new(KeyCode::Char(c), KeyModifiers::NONE));
}

fn bench(c: &mut Criterion) {
    for ((design, text), (w, h)) in designs()
        .into_iter()
        .flat_map(|d| [(d.clone(), (80u16, 24u16)), (d, (160, 48))])
    {
        let mut g = c.benchmark_group(format!("edit-{design}-{w}x{h}"));
        let mut term = Terminal::new(TestBackend::new(w, h)).unwrap();
        let theme = Theme { color: true };
        for (name, sel, path) in [
            ("rule", 1usize, "rotate"),
            ("tiling", 2, "gap"),
            ("relief", 3, "height"),
        ] {
            let mut a = app(&text);
            a.sel = sel;
            a.focus = Focus::Params;
            a.field = a.fields().iter().position(|f| f.path == path).unwrap();
            let mut up = true;
            g.bench_function(format!("key+frame/{name}"), |b| {
                b.iter(|| {
                    // alternate so the value stays in range
                    key(&mut a, if up { 'l' } else { 'h' });
                    up = !up;
                    a.poll();
                    term.draw(|f| draw(f, &a, theme)).unwrap();
                });
            });
            assert!(
                a.status
                    .as_ref()
                    .is_none_or(|s| s.1 == tessera::edit::app::Level::Info)
            );
        }
        let a = app(&text);
        let o = tessera::render::preview::Options {
            style: tessera::render::preview::Style::Braille,
            cols: (w - w / 3 - 2) as usize,
            rows: (h - 5) as usize,
        };
        g.bench_function("preview", |b| {
            b.iter(|| tessera::render::preview::of_built(a.built(), false, None, &[], o))
        });
        g.bench_function("draw", |b| {
            b.iter(|| {
                term.draw(|f| draw(f, &a, theme)).unwrap();
            })
        });
        g.finish();
    }
}

/// The slicing screen's layers view, once each design is sliced in the
/// editor (on the 1 m Klipper profile): a redraw with no change, the
/// next layer, and (zoomed in 8×) a pan and a zoom step, each a key and
/// a frame.
fn layers(c: &mut Criterion) {
    for ((design, text), (w, h)) in designs()
        .into_iter()
        .flat_map(|d| [(d.clone(), (80u16, 24u16)), (d, (160, 48))])
    {
        let mut g = c.benchmark_group(format!("layers-{design}-{w}x{h}"));
        let mut term = Terminal::new(TestBackend::new(w, h)).unwrap();
        let theme = Theme { color: true };
        // (the panel is larger than the default printer's bed)
        let mut p = tessera::pattern::load::parse("bench.toml", &text)
            .unwrap()
            .pattern;
        p.print.printer = Some("large-format-klipper".into());
        let mut a = App::new(p, None, None).unwrap();
        key(&mut a, 'p');
        a.key(KeyEvent::new(KeyCode::Enter, KeyModifiers::NONE));
        assert!(a.settle(std::time::Duration::from_secs(600)), "not sliced");
        assert!(a.slice.result.is_some(), "{:?}", a.status);
        g.bench_function("draw", |b| {
            b.iter(|| {
                term.draw(|f| draw(f, &a, theme)).unwrap();
            })
        });
        let mut up = true;
        g.bench_function("key+frame/layer", |b| {
            b.iter(|| {
                key(&mut a, if up { 'k' } else { 'j' });
                up = !up;
                term.draw(|f| draw(f, &a, theme)).unwrap();
            })
        });
        for _ in 0..6 {
            key(&mut a, '+');
        }
        assert!((a.slice.framing.zoom - 8.0).abs() < 1e-9);
        for (name, there, back) in [("pan", 'L', 'H'), ("zoom", '+', '-')] {
            let mut up = true;
            g.bench_function(format!("key+frame/{name} (8x)"), |b| {
                b.iter(|| {
                    key(&mut a, if up { there } else { back });
                    up = !up;
                    term.draw(|f| draw(f, &a, theme)).unwrap();
                })
            });
        }
        g.finish();
    }
}

criterion_group!(benches, bench, layers);
criterion_main!(benches);
