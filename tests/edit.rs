//! The editor's update function, key by key, and its screens drawn on a
//! ratatui TestBackend (held as insta snapshots at 80 × 24 and 160 × 48).

mod common;

use std::path::PathBuf;
use std::sync::Arc;
use std::time::Duration;

use crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
use ratatui::Terminal;
use ratatui::backend::TestBackend;
use tessera::edit::app::{Focus, Level, Mode, Purpose};
use tessera::edit::fields::Entry;
use tessera::edit::view::{Theme, draw};
use tessera::edit::{App, recovery};
use tessera::pattern::load::{load, parse};
use tessera::pattern::{Pattern, Rule};
use tessera::pipeline::Stage;

const WAIT: Duration = Duration::from_secs(120);

fn default_pattern() -> Pattern {
    load(None).unwrap().pattern
}

/// The default pattern with one tile, so slicing is quick.
fn one_tile() -> Pattern {
    let mut p = default_pattern();
    p.tiling.count = Some([1, 1]);
    p.tiling.fabric = tessera::pattern::rule::Region::rect([0.0, 0.0], [60.0, 60.0]);
    p
}

fn app() -> App {
    App::new(default_pattern(), None, None).unwrap()
}

fn press(a: &mut App, code: KeyCode) {
    a.key(KeyEvent::new(code, KeyModifiers::NONE));
}

fn press_mod(a: &mut App, code: KeyCode, m: KeyModifiers) {
    a.key(KeyEvent::new(code, m));
}

/// Type characters as keys (each one a key press).
fn typ(a: &mut App, s: &str) {
    for c in s.chars() {
        let m = if c.is_ascii_uppercase() {
            KeyModifiers::SHIFT
        } else {
            KeyModifiers::NONE
        };
        a.key(KeyEvent::new(KeyCode::Char(c), m));
    }
}

fn status(a: &App) -> String {
    a.status.clone().map(|s| s.0).unwrap_or_default()
}

fn screen(a: &App, w: u16, h: u16) -> String {
    let mut t = Terminal::new(TestBackend::new(w, h)).unwrap();
    t.draw(|f| draw(f, a, Theme { color: false })).unwrap();
    t.backend().to_string()
}

/// The typed line and the reason, when a typed value was refused and the
/// line stays in the box.
fn refused(a: &App) -> (&str, &str) {
    match &a.mode {
        Mode::Input {
            buf,
            error: Some(e),
            ..
        } => (buf, e),
        m => panic!("expected a refused line that stays: {m:?}"),
    }
}

fn tmp() -> tempfile::TempDir {
    tempfile::tempdir().unwrap()
}

#[test]
fn stack_navigation_and_focus() {
    let mut a = app();
    // primitive, one rule, tiling, relief, print
    assert_eq!(a.entries().len(), 5);
    assert_eq!(a.entry(), Entry::Primitive);
    press(&mut a, KeyCode::Char('j'));
    assert_eq!(a.entry(), Entry::Rule(0));
    press(&mut a, KeyCode::Down);
    assert_eq!(a.entry(), Entry::Tiling);
    press(&mut a, KeyCode::Char('k'));
    press(&mut a, KeyCode::Up);
    assert_eq!(a.entry(), Entry::Primitive);
    press(&mut a, KeyCode::Up);
    assert_eq!(a.sel, 0, "stays at the top");
    press(&mut a, KeyCode::Char('G'));
    assert_eq!(a.entry(), Entry::Print);
    press(&mut a, KeyCode::Char('j'));
    assert_eq!(a.entry(), Entry::Print, "stays at the bottom");
    press(&mut a, KeyCode::Char('g'));
    assert_eq!(a.sel, 0);
    press(&mut a, KeyCode::End);
    assert_eq!(a.entry(), Entry::Print);
    press(&mut a, KeyCode::Home);
    assert_eq!(a.sel, 0);
    // focus: Enter / l / → go to the parameters, Esc comes back, Tab cycles
    press(&mut a, KeyCode::Enter);
    assert_eq!(a.focus, Focus::Params);
    press(&mut a, KeyCode::Esc);
    assert_eq!(a.focus, Focus::Stack);
    press(&mut a, KeyCode::Char('l'));
    assert_eq!(a.focus, Focus::Params);
    press(&mut a, KeyCode::Esc);
    press(&mut a, KeyCode::Right);
    assert_eq!(a.focus, Focus::Params);
    press(&mut a, KeyCode::Tab);
    assert_eq!(a.focus, Focus::Preview);
    press(&mut a, KeyCode::Tab);
    assert_eq!(a.focus, Focus::Stack);
    press(&mut a, KeyCode::BackTab);
    assert_eq!(a.focus, Focus::Preview);
    press(&mut a, KeyCode::Esc);
    assert_eq!(a.focus, Focus::Stack);
    assert!(!a.dirty(), "moving around changes nothing");
}

#[test]
fn add_rule_menu_adds_below_the_selection() {
    let mut a = app();
    press(&mut a, KeyCode::Char('j')); // rule 1 (repeat)
    press(&mut a, KeyCode::Char('a'));
    assert_eq!(a.mode, Mode::AddRule(0));
    for _ in 0..5 {
        press(&mut a, KeyCode::Char('j'));
    }
    assert_eq!(a.mode, Mode::AddRule(5));
    press(&mut a, KeyCode::Up);
    press(&mut a, KeyCode::Down);
    press(&mut a, KeyCode::Enter);
    assert_eq!(a.mode, Mode::Normal);
    assert_eq!(a.pattern().rules.len(), 2);
    assert!(matches!(a.pattern().rules[1], Rule::Rotate(_)));
    assert_eq!(a.entry(), Entry::Rule(1), "the new rule is selected");
    assert!(a.dirty());
    // the menu wraps, digits pick directly, Esc cancels
    press(&mut a, KeyCode::Char('a'));
    press(&mut a, KeyCode::Char('k'));
    assert_eq!(a.mode, Mode::AddRule(8));
    press(&mut a, KeyCode::Esc);
    assert_eq!(a.mode, Mode::Normal);
    assert_eq!(a.pattern().rules.len(), 2);
    press(&mut a, KeyCode::Insert);
    press(&mut a, KeyCode::Char('3'));
    assert!(matches!(a.pattern().rules[2], Rule::Scale(_)));
    // on the primitive, a new rule goes first
    press(&mut a, KeyCode::Char('g'));
    typ(&mut a, "a7");
    assert!(matches!(a.pattern().rules[0], Rule::Skew(_)));
}

#[test]
fn every_rule_of_table_1_can_be_added_and_builds() {
    for i in 0..9 {
        let mut a = app();
        press(&mut a, KeyCode::Char('j'));
        press(&mut a, KeyCode::Char('a'));
        press(&mut a, KeyCode::Char(char::from(b'1' + i as u8)));
        assert_eq!(
            a.pattern().rules.len(),
            2,
            "rule {} was refused: {}",
            i + 1,
            status(&a)
        );
        assert_eq!(
            a.pattern().rules[1].name(),
            tessera::pattern::spec::RULES[i].name
        );
        assert_eq!(a.last_stage, Some(Stage::Grammar));
        // what the editor holds is a valid file
        let text = tessera::pattern::load::to_toml(a.pattern()).unwrap();
        parse("x.toml", &text).unwrap();
    }
}

#[test]
fn delete_duplicate_move_and_switch_rules() {
    let mut a = app();
    press(&mut a, KeyCode::Char('j'));
    typ(&mut a, "a6"); // rule 2: rotate
    press(&mut a, KeyCode::Char('c')); // duplicate it
    assert_eq!(a.pattern().rules.len(), 3);
    assert_eq!(a.entry(), Entry::Rule(2));
    assert_eq!(a.pattern().rules[1], a.pattern().rules[2]);
    press(&mut a, KeyCode::Char('x'));
    assert_eq!(a.pattern().rules.len(), 2);
    // move the rotation above the repetition, and back
    press(&mut a, KeyCode::Char('j'));
    assert_eq!(a.entry(), Entry::Tiling);
    press(&mut a, KeyCode::Char('k'));
    assert_eq!(a.entry(), Entry::Rule(1));
    press(&mut a, KeyCode::Char('K'));
    assert!(matches!(a.pattern().rules[0], Rule::Rotate(_)));
    assert_eq!(a.entry(), Entry::Rule(0), "the selection follows the rule");
    press(&mut a, KeyCode::Char('K'));
    assert!(status(&a).contains("already"), "{}", status(&a));
    press_mod(&mut a, KeyCode::Down, KeyModifiers::SHIFT);
    assert!(matches!(a.pattern().rules[1], Rule::Rotate(_)));
    press_mod(&mut a, KeyCode::Up, KeyModifiers::SHIFT);
    press(&mut a, KeyCode::Char('J'));
    assert!(matches!(a.pattern().rules[1], Rule::Rotate(_)));
    // switch off: the rule stays, the motif loses it
    let before = a.built().motif.shapes.len();
    press(&mut a, KeyCode::Char('k')); // repeat
    press(&mut a, KeyCode::Char(' '));
    assert!(!a.pattern().rules[0].enabled());
    assert_eq!(a.pattern().rules.len(), 2);
    assert!(a.built().motif.shapes.len() < before);
    press(&mut a, KeyCode::Char(' '));
    assert!(a.pattern().rules[0].enabled());
    assert_eq!(a.built().motif.shapes.len(), before);
    // the primitive cannot be deleted
    press(&mut a, KeyCode::Char('g'));
    press(&mut a, KeyCode::Delete);
    assert_eq!(a.status.as_ref().unwrap().1, Level::Error);
    assert_eq!(a.pattern().rules.len(), 2);
}

fn select_field(a: &mut App, path: &str) {
    let i = a
        .fields()
        .iter()
        .position(|f| f.path == path)
        .unwrap_or_else(|| panic!("no field {path}"));
    a.field = i;
}

#[test]
fn nudges_coarse_and_fine_and_choices() {
    let mut a = app();
    press(&mut a, KeyCode::Char('j'));
    press(&mut a, KeyCode::Enter);
    // j/k move among the fields
    press(&mut a, KeyCode::Char('j'));
    assert_eq!(a.fields()[a.field].path, "count");
    press(&mut a, KeyCode::Char('l'));
    let Rule::Repeat(r) = &a.pattern().rules[0] else {
        panic!()
    };
    assert_eq!(r.count, 9);
    press(&mut a, KeyCode::Left);
    press(&mut a, KeyCode::Char('h'));
    let Rule::Repeat(r) = &a.pattern().rules[0] else {
        panic!()
    };
    assert_eq!(r.count, 7);
    select_field(&mut a, "rotate");
    press(&mut a, KeyCode::Right); // +5
    press(&mut a, KeyCode::Char('L')); // +1
    press_mod(&mut a, KeyCode::Right, KeyModifiers::SHIFT); // +1
    press(&mut a, KeyCode::Char('H')); // -1
    let Rule::Repeat(r) = &a.pattern().rules[0] else {
        panic!()
    };
    assert_eq!(r.rotate, Some(24.0));
    press_mod(&mut a, KeyCode::Left, KeyModifiers::SHIFT);
    let Rule::Repeat(r) = &a.pattern().rules[0] else {
        panic!()
    };
    assert_eq!(r.rotate, Some(23.0));
    // a choice cycles; `x` goes back to the default
    select_field(&mut a, "pivot");
    press(&mut a, KeyCode::Char('l'));
    let Rule::Repeat(r) = &a.pattern().rules[0] else {
        panic!()
    };
    assert_eq!(r.pivot, tessera::pattern::rule::Pivot::Origin);
    press(&mut a, KeyCode::Char('x'));
    let Rule::Repeat(r) = &a.pattern().rules[0] else {
        panic!()
    };
    assert_eq!(r.pivot, tessera::pattern::rule::Pivot::Center);
    // a switch flips with Space
    select_field(&mut a, "enabled");
    press(&mut a, KeyCode::Char(' '));
    assert!(!a.pattern().rules[0].enabled());
    // the k key moves up; at the top it stays
    press(&mut a, KeyCode::Char('k'));
    assert_eq!(a.field, 0);
}

/// Poll until the background build of an edit has ended.
fn settle(a: &mut App) {
    let t = std::time::Instant::now();
    while a.pending.is_some() {
        assert!(t.elapsed() < WAIT, "the build did not end");
        a.poll();
        std::thread::sleep(Duration::from_millis(5));
    }
}

#[test]
fn a_long_build_goes_on_in_the_background_and_esc_cancels_it() {
    // a zero wait sends every build to the background at once
    let mut a = app();
    a.build_wait = Some(Duration::ZERO);
    let before = a.pattern().clone();
    let built = a.built().clone();
    press(&mut a, KeyCode::Char('j'));
    press(&mut a, KeyCode::Enter);
    select_field(&mut a, "count");
    press(&mut a, KeyCode::Char('l'));
    assert!(a.pending.is_some(), "{}", status(&a));
    assert!(status(&a).contains("building"), "{}", status(&a));
    // the last design stays, and other keys wait
    assert_eq!(*a.pattern(), before);
    assert!(Arc::ptr_eq(a.built(), &built));
    press(&mut a, KeyCode::Char('l'));
    assert!(status(&a).contains("still building"), "{}", status(&a));
    settle(&mut a);
    let Rule::Repeat(r) = &a.pattern().rules[0] else {
        panic!()
    };
    assert_eq!(r.count, 9, "one nudge, taken when its build ended");
    assert!(!Arc::ptr_eq(a.built(), &built));
    // one undo step
    press(&mut a, KeyCode::Char('u'));
    assert_eq!(*a.pattern(), before);
    // Esc cancels: the design is as it was, and stays so
    press(&mut a, KeyCode::Char('l'));
    assert!(a.pending.is_some());
    press(&mut a, KeyCode::Esc);
    assert!(a.pending.is_none());
    assert!(status(&a).contains("cancelled"), "{}", status(&a));
    std::thread::sleep(Duration::from_millis(200));
    a.poll();
    assert_eq!(*a.pattern(), before);
}

#[test]
fn a_typed_value_whose_background_build_fails_comes_back_with_the_reason() {
    let mut a = app();
    a.build_wait = Some(Duration::ZERO);
    for _ in 0..2 {
        press(&mut a, KeyCode::Char('j'));
    }
    assert_eq!(a.entry(), Entry::Tiling);
    press(&mut a, KeyCode::Enter);
    select_field(&mut a, "fabric.size.0");
    press(&mut a, KeyCode::Enter);
    press_mod(&mut a, KeyCode::Char('u'), KeyModifiers::CONTROL);
    typ(&mut a, "5");
    press(&mut a, KeyCode::Enter);
    assert!(a.pending.is_some(), "{}", status(&a));
    settle(&mut a);
    // a 5 mm fabric holds no tile: refused, the typed line back with why
    let (buf, e) = refused(&a);
    assert_eq!(buf, "5");
    assert!(e.contains("no tile lies on the fabric"), "{e}");
    assert_eq!(*a.pattern(), default_pattern());
    // the refusal's problem is kept: it names the tiling section, and E
    // goes to the section's first field
    let fault = a.fault.clone().expect("the refusal is kept");
    assert_eq!(
        fault.problem.path,
        [tessera::error::Key::Field("tiling".into())],
        "{fault:?}"
    );
    press(&mut a, KeyCode::Esc);
    a.sel = 0;
    a.focus = Focus::Stack;
    press(&mut a, KeyCode::Char('E'));
    assert_eq!(a.entry(), Entry::Tiling);
    assert_eq!((a.focus, a.field), (Focus::Params, 0));
}

#[test]
fn typed_values_and_refusals_keep_what_was_typed() {
    let mut a = app();
    press(&mut a, KeyCode::Char('j'));
    press(&mut a, KeyCode::Enter);
    select_field(&mut a, "count");
    press(&mut a, KeyCode::Enter);
    assert_eq!(
        a.mode,
        Mode::Input {
            purpose: Purpose::Value,
            buf: "8".into(),
            error: None
        },
        "the line starts with the current value"
    );
    press_mod(&mut a, KeyCode::Char('u'), KeyModifiers::CONTROL);
    typ(&mut a, "12");
    press(&mut a, KeyCode::Enter);
    assert_eq!(a.mode, Mode::Normal);
    let Rule::Repeat(r) = &a.pattern().rules[0] else {
        panic!()
    };
    assert_eq!(r.count, 12);
    // out of range: refused, the line stays with the reason
    press(&mut a, KeyCode::Char('e'));
    press(&mut a, KeyCode::Backspace);
    press(&mut a, KeyCode::Backspace);
    typ(&mut a, "100000");
    press(&mut a, KeyCode::Enter);
    let (buf, e) = refused(&a);
    assert_eq!(buf, "100000");
    assert!(e.contains("1 to 500"), "{e}");
    let Rule::Repeat(r) = &a.pattern().rules[0] else {
        panic!()
    };
    assert_eq!(r.count, 12, "the pattern is unchanged");
    // Ctrl-c while typing does not throw the line away
    press_mod(&mut a, KeyCode::Char('c'), KeyModifiers::CONTROL);
    assert!(matches!(&a.mode, Mode::Input { buf, .. } if buf == "100000"));
    assert!(!a.quit);
    press(&mut a, KeyCode::Esc);
    assert_eq!(a.mode, Mode::Normal);
    // not a number
    press(&mut a, KeyCode::Enter);
    typ(&mut a, "x");
    press(&mut a, KeyCode::Enter);
    assert!(matches!(&a.mode, Mode::Input { error: Some(e), .. } if e.contains("not a number")));
    press(&mut a, KeyCode::Esc);
    // a value only the validator refuses names the rule: a target label
    // that `labels` does not declare
    select_field(&mut a, "target");
    press(&mut a, KeyCode::Enter);
    typ(&mut a, "nolabel");
    press(&mut a, KeyCode::Enter);
    let (buf, e) = refused(&a);
    assert_eq!(buf, "unitnolabel", "the line starts from the current value");
    assert!(e.starts_with("rule 1 (repeat):"), "{e}");
    let Rule::Repeat(r) = &a.pattern().rules[0] else {
        panic!()
    };
    assert_eq!(r.target.as_deref(), Some("unit"));
    // a pivot point can be typed
    press(&mut a, KeyCode::Esc);
    select_field(&mut a, "pivot");
    press(&mut a, KeyCode::Enter);
    press_mod(&mut a, KeyCode::Char('u'), KeyModifiers::CONTROL);
    typ(&mut a, "[1, 2]");
    press(&mut a, KeyCode::Enter);
    let Rule::Repeat(r) = &a.pattern().rules[0] else {
        panic!()
    };
    assert_eq!(r.pivot, tessera::pattern::rule::Pivot::Point([1.0, 2.0]));
}

#[test]
fn primitive_shape_switch_drops_and_adds_keys() {
    let mut a = app();
    press(&mut a, KeyCode::Enter);
    select_field(&mut a, "shape");
    // square → pentagon → hexagon → ngon (gets sides) → circle → star (points)
    for _ in 0..3 {
        press(&mut a, KeyCode::Char('l'));
    }
    assert_eq!(a.pattern().primitive.shape.name(), "ngon");
    assert_eq!(a.pattern().primitive.sides, Some(7));
    assert!(a.fields().iter().any(|f| f.path == "sides"));
    press(&mut a, KeyCode::Char('l'));
    press(&mut a, KeyCode::Char('l'));
    assert_eq!(a.pattern().primitive.shape.name(), "star");
    assert_eq!(a.pattern().primitive.sides, None);
    assert_eq!(a.pattern().primitive.points, Some(5));
    // tiling and relief are entries too
    press(&mut a, KeyCode::Esc);
    press(&mut a, KeyCode::Char('j'));
    press(&mut a, KeyCode::Char('j'));
    assert_eq!(a.entry(), Entry::Tiling);
    press(&mut a, KeyCode::Enter);
    select_field(&mut a, "gap");
    press(&mut a, KeyCode::Char('l'));
    assert_eq!(a.pattern().tiling.gap, 2.5);
    assert_eq!(a.last_stage, Some(Stage::Tiling));
    select_field(&mut a, "count.0");
    press(&mut a, KeyCode::Char('l'));
    assert_eq!(
        a.pattern().tiling.count,
        Some([4, 3]),
        "a missing pair is made from the defaults"
    );
    select_field(&mut a, "lattice");
    press(&mut a, KeyCode::Char('l'));
    assert_eq!(format!("{:?}", a.pattern().tiling.lattice), "Brick");
    press(&mut a, KeyCode::Esc);
    press(&mut a, KeyCode::Char('j'));
    press(&mut a, KeyCode::Enter);
    assert_eq!(a.entry(), Entry::Relief);
    select_field(&mut a, "kind");
    press(&mut a, KeyCode::Char('l'));
    assert_eq!(format!("{:?}", a.pattern().relief.kind), "Loft");
    assert!(a.fields().iter().any(|f| f.path == "top_scale"));
}

#[test]
fn only_the_stages_after_an_edit_are_recomputed() {
    let mut a = app();
    let b0 = a.built().clone();
    // relief: the 2-D stages are all reused
    a.sel = 3;
    a.focus = Focus::Params;
    select_field(&mut a, "height");
    press(&mut a, KeyCode::Char('l'));
    assert_eq!(a.pattern().relief.height, 2.5);
    assert_eq!(a.last_stage, Some(Stage::Relief));
    assert!(Arc::ptr_eq(a.built(), &b0));
    // tiling: the motif is reused, the layout is new
    a.sel = 2;
    select_field(&mut a, "gap");
    press(&mut a, KeyCode::Char('l'));
    assert_eq!(a.last_stage, Some(Stage::Tiling));
    assert!(!Arc::ptr_eq(a.built(), &b0));
    assert_eq!(a.built().motif.shapes.len(), b0.motif.shapes.len());
    // a rule: everything
    a.sel = 1;
    a.field = 1;
    press(&mut a, KeyCode::Char('l'));
    assert_eq!(a.last_stage, Some(Stage::Grammar));
    assert_eq!(a.built().motif.shapes.len(), 9);
    // the result equals a build from scratch
    let fresh = tessera::design::build_pattern(a.pattern()).unwrap();
    assert_eq!(a.built().layout.tiles.len(), fresh.layout.tiles.len());
    let area = |b: &tessera::design::Built| b.layout.polygons().map(|p| p.area_mm2()).sum::<f64>();
    assert!((area(a.built()) - area(&fresh)).abs() < 1e-6);
}

#[test]
fn undo_and_redo_every_change() {
    let mut a = app();
    let p0 = a.pattern().clone();
    press(&mut a, KeyCode::Char('j'));
    typ(&mut a, "a6");
    let p1 = a.pattern().clone();
    press(&mut a, KeyCode::Enter);
    select_field(&mut a, "angle");
    press(&mut a, KeyCode::Char('l'));
    let p2 = a.pattern().clone();
    assert!(a.can_undo() && !a.can_redo());
    press(&mut a, KeyCode::Char('u'));
    assert_eq!(*a.pattern(), p1);
    press(&mut a, KeyCode::Char('u'));
    assert_eq!(*a.pattern(), p0);
    assert!(!a.dirty(), "back to the file as opened");
    assert_eq!(a.entry(), Entry::Rule(0), "the selection comes back too");
    press(&mut a, KeyCode::Char('u'));
    assert_eq!(status(&a), "nothing to undo");
    press(&mut a, KeyCode::Char('U'));
    assert_eq!(*a.pattern(), p1);
    press_mod(&mut a, KeyCode::Char('r'), KeyModifiers::CONTROL);
    assert_eq!(*a.pattern(), p2);
    press(&mut a, KeyCode::Char('U'));
    assert_eq!(status(&a), "nothing to redo");
    // a new change after an undo drops the redo history
    press(&mut a, KeyCode::Char('u'));
    press(&mut a, KeyCode::Esc);
    press(&mut a, KeyCode::Char('c'));
    assert!(!a.can_redo());
    // the built design follows undo
    press(&mut a, KeyCode::Char('u'));
    press(&mut a, KeyCode::Char('u'));
    press(&mut a, KeyCode::Char('u'));
    assert_eq!(*a.pattern(), p0);
    assert_eq!(a.built().motif.shapes.len(), 8);
}

/// The preview panel's rows of a drawn screen (right of the stack).
fn preview_part(screen: &str) -> String {
    screen
        .lines()
        .map(|l| l.chars().skip(40).collect::<String>())
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn the_preview_is_drawn_again_only_when_what_it_shows_changes() {
    let mut a = app();
    let first = screen(&a, 100, 30);
    let r = a.rasters.get();
    assert!(r >= 1);
    // moving through the stack reuses the preview: the same braille, and
    // no raster made for it
    press(&mut a, KeyCode::Char('j'));
    let moved = screen(&a, 100, 30);
    assert_ne!(first, moved, "the selection moved");
    assert_eq!(preview_part(&first), preview_part(&moved));
    assert_eq!(a.rasters.get(), r, "moving the selection rastered again");
    // a zoom, a resize and an edit each draw it again
    press(&mut a, KeyCode::Char('+'));
    let zoomed = screen(&a, 100, 30);
    assert_ne!(preview_part(&moved), preview_part(&zoomed));
    assert_eq!(a.rasters.get(), r + 1);
    press(&mut a, KeyCode::Char('0'));
    assert_eq!(preview_part(&screen(&a, 100, 30)), preview_part(&first));
    assert_eq!(a.rasters.get(), r + 2);
    assert_ne!(screen(&a, 120, 30), first);
    assert_eq!(a.rasters.get(), r + 3);
    // the raster is capped at MAX_COLS × MAX_ROWS cells, however large
    // the terminal: a 1000 × 400 request gives the 400 × 200 one
    use tessera::render::preview::{MAX_COLS, MAX_ROWS};
    assert_eq!((MAX_COLS, MAX_ROWS), (400, 200));
    let huge = a.preview_lines(false, home(&a), &[], opts(1000, 400));
    assert_eq!(huge.len(), MAX_ROWS);
    assert!(huge.iter().all(|l| l.chars().count() == MAX_COLS));
    assert_eq!(
        huge,
        a.preview_lines(false, home(&a), &[], opts(MAX_COLS, MAX_ROWS))
    );
    let view = a.view;
    let before = a.preview_lines(false, home(&a), &[], opts(60, 20));
    assert_eq!(
        before,
        tessera::render::preview::of_built(a.built(), false, Some(home(&a)), &[], opts(60, 20))
    );
    // the first rule's count, one more
    press(&mut a, KeyCode::Enter);
    select_field(&mut a, "count");
    let g = a.generation;
    press(&mut a, KeyCode::Char('l'));
    assert_eq!(a.generation, g + 1);
    assert_eq!(a.view, view);
    let after = a.preview_lines(false, home(&a), &[], opts(60, 20));
    assert_ne!(before, after, "the edit shows");
    assert_eq!(
        after,
        tessera::render::preview::of_built(a.built(), false, Some(home(&a)), &[], opts(60, 20))
    );
}

fn home(a: &App) -> tessera::geom::poly::BBox {
    tessera::render::preview::home_view(a.built(), false)
}

fn opts(cols: usize, rows: usize) -> tessera::render::preview::Options {
    tessera::render::preview::Options {
        style: tessera::render::preview::Style::Braille,
        cols,
        rows,
    }
}

#[test]
fn view_keys_motif_zoom_pan_marks() {
    let mut a = app();
    assert!(!a.view.motif);
    press(&mut a, KeyCode::Char('v'));
    assert!(a.view.motif);
    press(&mut a, KeyCode::Char('v'));
    assert!(!a.view.motif);
    press(&mut a, KeyCode::Char('+'));
    press(&mut a, KeyCode::Char('='));
    assert!((a.view.framing.zoom - 2.0).abs() < 1e-9);
    for _ in 0..40 {
        press(&mut a, KeyCode::Char('+'));
    }
    assert_eq!(a.view.framing.zoom, 64.0, "zoom is capped");
    press(&mut a, KeyCode::Char('0'));
    assert_eq!(a.view.framing.zoom, 1.0);
    press(&mut a, KeyCode::Char('-'));
    assert_eq!(
        a.view.framing.zoom, 1.0,
        "cannot zoom out past the whole view"
    );
    press(&mut a, KeyCode::Char('+'));
    a.focus = Focus::Preview;
    press(&mut a, KeyCode::Char('l'));
    press(&mut a, KeyCode::Up);
    assert!(a.view.framing.pan.x > 0.0 && a.view.framing.pan.y > 0.0);
    press(&mut a, KeyCode::Char('h'));
    press(&mut a, KeyCode::Char('j'));
    assert!(a.view.framing.pan.length() < 1e-9);
    for _ in 0..100 {
        press(&mut a, KeyCode::Left);
    }
    assert!(a.view.framing.pan.x >= -0.5, "pan stays near the design");
    press(&mut a, KeyCode::Down);
    assert!(a.view.framing.pan.y < 0.0);
    let m = a.view.marks;
    press(&mut a, KeyCode::Char('m'));
    assert_eq!(a.view.marks, !m);
    press(&mut a, KeyCode::Char('0'));
    assert_eq!(a.view.framing.pan, glam::DVec2::ZERO);
    // help opens and any key closes it
    press(&mut a, KeyCode::Char('?'));
    assert_eq!(a.mode, Mode::Help);
    press(&mut a, KeyCode::Char('z'));
    assert_eq!(a.mode, Mode::Normal);
    press(&mut a, KeyCode::F(1));
    assert_eq!(a.mode, Mode::Help);
    assert!(!a.dirty());
}

#[test]
fn checks_run_in_the_background_and_match_tessera_check() {
    // an unrounded design of the paper, which breaks the limits
    let file =
        std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("fixtures/fig5a-units-8.toml");
    let l = load(Some(&file)).unwrap();
    let mut a = App::new(l.pattern.clone(), None, None).unwrap();
    assert!(a.settle(WAIT), "the check did not finish");
    let rep = a.report().unwrap().as_ref().unwrap().clone();
    let b = tessera::design::build(&l).unwrap();
    let lim = tessera::check::Limits::of(&l.pattern).unwrap();
    let direct = tessera::check::check(&l.pattern, &b, None, &lim);
    // the same violations, each the same kind at the same place and value
    assert_eq!(rep.violations, direct.violations);
    assert!(!rep.is_clean());
    let (line, _) = tessera::edit::view::check_line(&a);
    assert!(
        line.starts_with(&format!("{} violations", rep.violations.len())),
        "{line}"
    );
    // an edit makes the old result stale until the new one is in
    a.sel = 2;
    a.focus = Focus::Params;
    select_field(&mut a, "gap");
    press(&mut a, KeyCode::Char('l'));
    assert!(a.settle(WAIT));
    assert_eq!(a.checked.generation, a.generation);
}

#[test]
fn save_save_as_and_untitled() {
    let d = tmp();
    let file = d.path().join("mine.toml");
    let mut a = app();
    // untitled: s asks for a name
    press(&mut a, KeyCode::Char('j'));
    typ(&mut a, "a6");
    press(&mut a, KeyCode::Char('s'));
    assert!(matches!(
        &a.mode,
        Mode::Input {
            purpose: Purpose::SaveAs,
            ..
        }
    ));
    press_mod(&mut a, KeyCode::Char('u'), KeyModifiers::CONTROL);
    typ(&mut a, &file.display().to_string());
    press(&mut a, KeyCode::Enter);
    assert_eq!(a.mode, Mode::Normal);
    assert!(!a.dirty());
    assert_eq!(a.path.as_deref(), Some(file.as_path()));
    let back = load(Some(&file)).unwrap().pattern;
    assert_eq!(back, *a.pattern());
    // s saves to the same file
    press(&mut a, KeyCode::Char('c'));
    assert!(a.dirty());
    press(&mut a, KeyCode::Char('s'));
    assert!(!a.dirty());
    assert_eq!(load(Some(&file)).unwrap().pattern.rules.len(), 3);
    // S saves elsewhere, starting from the current name
    let other = d.path().join("other.toml");
    press(&mut a, KeyCode::Char('S'));
    match &a.mode {
        Mode::Input { buf, .. } => assert_eq!(buf, &file.display().to_string()),
        m => panic!("{m:?}"),
    }
    press_mod(&mut a, KeyCode::Char('u'), KeyModifiers::CONTROL);
    typ(&mut a, &other.display().to_string());
    press(&mut a, KeyCode::Enter);
    assert!(other.exists());
    assert_eq!(a.path.as_deref(), Some(other.as_path()));
    // a save that fails keeps the changes and the line
    press(&mut a, KeyCode::Char('c'));
    press(&mut a, KeyCode::Char('S'));
    press_mod(&mut a, KeyCode::Char('u'), KeyModifiers::CONTROL);
    typ(&mut a, "/nonexistent-dir/x.toml");
    press(&mut a, KeyCode::Enter);
    assert!(
        matches!(&a.mode, Mode::Input { error: Some(_), buf, .. } if buf == "/nonexistent-dir/x.toml")
    );
    assert!(a.dirty());
    // no temporary file is left beside the saved ones
    let names: Vec<String> = std::fs::read_dir(d.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".tmp"))
        .collect();
    assert!(names.is_empty(), "{names:?}");
}

/// The lines of `after` that are not in `before`, and those of `before`
/// that are gone, in order.
fn line_changes(before: &str, after: &str) -> (Vec<String>, Vec<String>) {
    let (b, a): (Vec<&str>, Vec<&str>) = (before.lines().collect(), after.lines().collect());
    let added = a
        .iter()
        .filter(|l| !b.contains(l))
        .map(|l| l.to_string())
        .collect();
    let gone = b
        .iter()
        .filter(|l| !a.contains(l))
        .map(|l| l.to_string())
        .collect();
    (added, gone)
}

#[test]
fn saving_rewrites_only_the_edited_values_and_keeps_every_comment() {
    let d = tmp();
    let file = d.path().join("commented.toml");
    // the default pattern, with a comment on a value and one in a rule
    let original = tessera::pattern::DEFAULT_SOURCE
        .replace("count = 8\n", "count = 8 # units in the swirl\n")
        .replace("rule = \"repeat\"\n", "# the swirl\nrule = \"repeat\"\n");
    assert_ne!(original, tessera::pattern::DEFAULT_SOURCE);
    std::fs::write(&file, &original).unwrap();
    let mut a = tessera::edit::term::open(Some(file.clone())).unwrap();
    // one value: one line changes, its comment stays
    press(&mut a, KeyCode::Char('j'));
    press(&mut a, KeyCode::Enter);
    select_field(&mut a, "count");
    press(&mut a, KeyCode::Char('l'));
    press(&mut a, KeyCode::Esc);
    press(&mut a, KeyCode::Char('s'));
    assert!(!a.dirty(), "{}", status(&a));
    let saved = std::fs::read_to_string(&file).unwrap();
    let (b, s): (Vec<&str>, Vec<&str>) = (original.lines().collect(), saved.lines().collect());
    assert_eq!(b.len(), s.len(), "{saved}");
    let diff: Vec<(&&str, &&str)> = b.iter().zip(&s).filter(|(x, y)| x != y).collect();
    assert_eq!(
        diff,
        vec![(
            &"count = 8 # units in the swirl",
            &"count = 9 # units in the swirl"
        )]
    );
    assert_eq!(load(Some(&file)).unwrap().pattern, *a.pattern());
    // a rule added after it: only its lines are new, nothing is lost
    press(&mut a, KeyCode::Char('a'));
    press(&mut a, KeyCode::Char('3'));
    press(&mut a, KeyCode::Char('s'));
    let again = std::fs::read_to_string(&file).unwrap();
    let (added, gone) = line_changes(&saved, &again);
    assert!(gone.is_empty(), "lost: {gone:?}\n{again}\n{}", status(&a));
    assert!(added.contains(&"rule = \"scale\"".to_string()), "{added:?}");
    assert_eq!(load(Some(&file)).unwrap().pattern, *a.pattern());
    // undone and saved: the file is as it was after the first save
    press(&mut a, KeyCode::Char('u'));
    press(&mut a, KeyCode::Char('s'));
    assert_eq!(std::fs::read_to_string(&file).unwrap(), saved);
    // saved as another file, the comments go with it
    let other = d.path().join("copy.toml");
    press(&mut a, KeyCode::Char('S'));
    press_mod(&mut a, KeyCode::Char('u'), KeyModifiers::CONTROL);
    typ(&mut a, &other.display().to_string());
    press(&mut a, KeyCode::Enter);
    assert_eq!(std::fs::read_to_string(&other).unwrap(), saved);
}

#[test]
fn quit_asks_when_there_are_unsaved_changes() {
    let mut a = app();
    press(&mut a, KeyCode::Char('q'));
    assert!(a.quit, "nothing to lose: quits at once");
    let mut a = app();
    press(&mut a, KeyCode::Char('j'));
    press(&mut a, KeyCode::Char(' '));
    press(&mut a, KeyCode::Char('q'));
    assert_eq!(a.mode, Mode::ConfirmQuit);
    assert!(!a.quit);
    press(&mut a, KeyCode::Char('z'));
    assert_eq!(a.mode, Mode::Normal, "any other key stays");
    assert!(!a.quit);
    // the prompt lists s and d only: y and n are other keys, and stay
    for k in ['y', 'n'] {
        press(&mut a, KeyCode::Char('q'));
        assert_eq!(a.mode, Mode::ConfirmQuit);
        press(&mut a, KeyCode::Char(k));
        assert_eq!(a.mode, Mode::Normal, "{k} stays, as the prompt promises");
        assert!(!a.quit && a.dirty(), "{k} neither saved nor discarded");
    }
    press_mod(&mut a, KeyCode::Char('c'), KeyModifiers::CONTROL);
    assert_eq!(a.mode, Mode::ConfirmQuit);
    press(&mut a, KeyCode::Char('d'));
    assert!(a.quit);
    // s saves, then quits
    let d = tmp();
    let file = d.path().join("q.toml");
    std::fs::write(&file, tessera::pattern::DEFAULT_SOURCE).unwrap();
    let mut a = App::new(default_pattern(), Some(file.clone()), None).unwrap();
    press(&mut a, KeyCode::Char('j'));
    press(&mut a, KeyCode::Char(' '));
    press(&mut a, KeyCode::Char('q'));
    press(&mut a, KeyCode::Char('s'));
    assert!(a.quit);
    assert!(!load(Some(&file)).unwrap().pattern.rules[0].enabled());
}

#[test]
fn recovery_file_after_every_change_offered_on_next_start() {
    let d = tmp();
    let file = d.path().join("r.toml");
    std::fs::write(&file, tessera::pattern::DEFAULT_SOURCE).unwrap();
    let rec = recovery::path_for(Some(&file));
    assert_eq!(rec, d.path().join(".r.toml.recover"));
    let mut a = App::new(default_pattern(), Some(file.clone()), Some(rec.clone())).unwrap();
    assert!(!rec.exists());
    press(&mut a, KeyCode::Char('j'));
    typ(&mut a, "a6");
    let edited = a.pattern().clone();
    let kept = recovery::read(&rec).unwrap().unwrap();
    assert_eq!(kept, edited, "the recovery file holds the change at once");
    // undo back to the file: nothing left to recover
    press(&mut a, KeyCode::Char('u'));
    assert!(!rec.exists());
    press(&mut a, KeyCode::Char('U'));
    assert!(rec.exists());
    drop(a); // as if killed: no save, no clean quit
    // the next start offers it
    let mut b = App::new(default_pattern(), Some(file.clone()), Some(rec.clone())).unwrap();
    assert_eq!(b.mode, Mode::Recover);
    assert!(screen(&b, 80, 24).contains("recover"));
    press(&mut b, KeyCode::Char('r'));
    assert_eq!(b.mode, Mode::Normal);
    assert_eq!(*b.pattern(), edited);
    assert!(b.dirty(), "recovered changes are not saved yet");
    press(&mut b, KeyCode::Char('s'));
    assert!(!rec.exists(), "saving removes the recovery file");
    // declining removes it
    let mut c = App::new(default_pattern(), Some(file.clone()), Some(rec.clone())).unwrap();
    press(&mut c, KeyCode::Char(' '));
    assert!(c.mode == Mode::Normal);
    press(&mut c, KeyCode::Char('g'));
    press(&mut c, KeyCode::Char('a'));
    press(&mut c, KeyCode::Char('3'));
    assert!(rec.exists());
    let mut e = App::new(
        load(Some(&file)).unwrap().pattern,
        Some(file.clone()),
        Some(rec.clone()),
    )
    .unwrap();
    assert_eq!(e.mode, Mode::Recover);
    press(&mut e, KeyCode::Char('d'));
    assert!(!rec.exists());
    assert_eq!(*e.pattern(), load(Some(&file)).unwrap().pattern);
    // a recovery file that cannot be read is kept, and said so
    std::fs::write(&rec, "not = [valid").unwrap();
    let f = App::new(default_pattern(), Some(file.clone()), Some(rec.clone())).unwrap();
    assert_eq!(f.mode, Mode::Normal);
    assert!(status(&f).contains("it is kept as"), "{}", status(&f));
    let old = PathBuf::from(format!("{}.old", rec.display()));
    assert_eq!(std::fs::read_to_string(&old).unwrap(), "not = [valid");
    assert!(
        !rec.exists(),
        "set aside, so the next change cannot overwrite it"
    );
    // untitled patterns keep theirs in the state folder
    assert!(recovery::path_for(None).ends_with("untitled.toml.recover"));
}

#[test]
fn slice_browse_layers_and_write_gcode() {
    let d = tmp();
    let file = d.path().join("s.toml");
    let mut a = App::new(one_tile(), Some(file.clone()), None).unwrap();
    press(&mut a, KeyCode::Char('p'));
    assert_eq!(a.mode, Mode::Slice);
    press(&mut a, KeyCode::Char('w'));
    assert_eq!(
        a.status.as_ref().unwrap().1,
        Level::Error,
        "nothing to write yet"
    );
    // material and printer cycle through the profiles
    let m0 = a.pattern().print.material.clone();
    press(&mut a, KeyCode::Char('m'));
    assert_ne!(a.pattern().print.material, m0);
    press(&mut a, KeyCode::Char('n'));
    assert!(a.pattern().print.printer.is_some());
    press(&mut a, KeyCode::Char('u'));
    press(&mut a, KeyCode::Char('u'));
    assert_eq!(a.pattern().print.material, m0);
    press(&mut a, KeyCode::Enter);
    assert!(a.slice.running.is_some());
    // the gauge, "done/total layers · seconds", until the result is taken
    // in (the idle view says "Enter slices the design" instead); its
    // counts come from the job as it goes
    let gauge = |a: &App| {
        let sc = screen(a, 80, 24);
        assert!(!sc.contains("Enter slices the design"), "{sc}");
        let line = sc
            .lines()
            .find(|l| l.contains(" layers · "))
            .unwrap_or_else(|| panic!("no progress gauge:\n{sc}"))
            .to_string();
        let counts = line.split(" layers · ").next().unwrap();
        let counts = counts
            .rsplit(|c: char| !(c.is_ascii_digit() || c == '/'))
            .next()
            .unwrap();
        let (done, total) = counts.split_once('/').unwrap();
        (
            done.parse::<usize>().unwrap(),
            total.parse::<usize>().unwrap(),
        )
    };
    let t0 = std::time::Instant::now();
    let (mut done, mut total) = gauge(&a);
    while total == 0 && t0.elapsed() < WAIT {
        std::thread::sleep(std::time::Duration::from_millis(2));
        (done, total) = gauge(&a);
    }
    assert!(total > 0 && done <= total, "{done}/{total}");
    assert!(a.settle(WAIT), "slicing did not finish");
    let s = a
        .slice
        .result
        .as_ref()
        .unwrap_or_else(|| panic!("{}", status(&a)));
    let n = s.paths.layers.len();
    assert!(n > 5);
    assert_eq!(s.paths.pauses_after.len(), 1);
    let pause = s.paths.pauses_after[0];
    assert_eq!(a.slice.layer, pause, "the browser opens at the pause");
    assert!(screen(&a, 80, 24).contains("PAUSE"));
    press(&mut a, KeyCode::Char('k'));
    assert_eq!(a.slice.layer, pause + 1);
    press(&mut a, KeyCode::Char('j'));
    press(&mut a, KeyCode::Down);
    assert_eq!(a.slice.layer, pause - 1);
    press(&mut a, KeyCode::Char('G'));
    assert_eq!(a.slice.layer, n - 1);
    press(&mut a, KeyCode::Up);
    assert_eq!(a.slice.layer, n - 1);
    press(&mut a, KeyCode::PageDown);
    assert_eq!(a.slice.layer, (n - 1).saturating_sub(10));
    press(&mut a, KeyCode::Char('g'));
    assert_eq!(a.slice.layer, 0);
    press(&mut a, KeyCode::PageUp);
    assert_eq!(a.slice.layer, 10.min(n - 1));
    press(&mut a, KeyCode::Char('P'));
    assert_eq!(a.slice.layer, pause);
    // write: the name is offered, the file is G-code the reader takes
    press(&mut a, KeyCode::Char('w'));
    match &a.mode {
        Mode::Input {
            purpose: Purpose::Gcode,
            buf,
            ..
        } => {
            assert_eq!(buf, &file.with_extension("gcode").display().to_string())
        }
        m => panic!("{m:?}"),
    }
    press(&mut a, KeyCode::Enter);
    assert_eq!(a.mode, Mode::Slice);
    let g = std::fs::read_to_string(file.with_extension("gcode")).unwrap();
    let t = tessera::slice::read::read(&g);
    assert_eq!(t.layers.len(), n);
    assert_eq!(t.pauses_after, vec![pause]);
    // the G-code never replaces the pattern it came from, nor another
    // kind of file; the pattern is not saved over a mesh either
    assert!(a.save(None));
    let saved = std::fs::read_to_string(&file).unwrap();
    assert!(!a.write_gcode(&file));
    assert!(
        status(&a).contains("the output is the input file"),
        "{}",
        status(&a)
    );
    assert_eq!(std::fs::read_to_string(&file).unwrap(), saved);
    let mesh = d.path().join("m.stl");
    std::fs::write(
        &mesh,
        "solid m\n facet normal 0 0 1\n endfacet\nendsolid m\n",
    )
    .unwrap();
    assert!(!a.write_gcode(&mesh));
    assert!(!a.save(Some(mesh.clone())));
    assert!(
        std::fs::read_to_string(&mesh)
            .unwrap()
            .starts_with("solid m")
    );
    press(&mut a, KeyCode::Esc);
    assert_eq!(a.mode, Mode::Normal);
}

#[test]
fn frames_draw_at_any_size() {
    let a = app();
    for (w, h) in [(20, 5), (40, 12), (80, 24), (160, 48), (1000, 400)] {
        let s = screen(&a, w, h);
        assert_eq!(s.lines().count(), h as usize, "{w}×{h}");
    }
    // a huge terminal: the preview is capped, the frame still draws
    let mut a = app();
    for _ in 0..12 {
        press(&mut a, KeyCode::Char('+'));
    }
    a.focus = Focus::Preview;
    press(&mut a, KeyCode::Char('l'));
    let _ = screen(&a, 2000, 1000);
}

#[test]
fn the_preview_changes_when_a_rule_is_added() {
    let mut a = app();
    let before = screen(&a, 80, 24);
    press(&mut a, KeyCode::Char('j'));
    typ(&mut a, "a6");
    let after = screen(&a, 80, 24);
    let braille = |s: &str| -> String {
        s.chars()
            .filter(|c| ('\u{2801}'..='\u{28ff}').contains(c))
            .collect()
    };
    assert_ne!(braille(&before), braille(&after));
}

/// The main screens as text (styles are not part of the snapshot).
fn settled(mut a: App) -> App {
    assert!(a.settle(WAIT));
    a
}

#[test]
fn snapshot_main_80x24() {
    let a = settled(app());
    insta::assert_snapshot!(screen(&a, 80, 24));
}

#[test]
fn snapshot_main_160x48() {
    let mut a = app();
    press(&mut a, KeyCode::Char('j'));
    press(&mut a, KeyCode::Enter);
    let a = settled(a);
    insta::assert_snapshot!(screen(&a, 160, 48));
}

#[test]
fn snapshot_help_80x24() {
    let mut a = settled(app());
    press(&mut a, KeyCode::Char('?'));
    insta::assert_snapshot!(screen(&a, 80, 24));
}

#[test]
fn snapshot_help_160x48() {
    let mut a = settled(app());
    press(&mut a, KeyCode::Char('?'));
    insta::assert_snapshot!(screen(&a, 160, 48));
}

#[test]
fn snapshot_add_menu_80x24() {
    let mut a = settled(app());
    press(&mut a, KeyCode::Char('j'));
    press(&mut a, KeyCode::Char('a'));
    insta::assert_snapshot!(screen(&a, 80, 24));
}

#[test]
fn snapshot_motif_with_marks_160x48() {
    let mut a = settled(app());
    press(&mut a, KeyCode::Char('m'));
    let tiled = screen(&a, 160, 48);
    assert!(
        tiled.contains(tessera::render::preview::MARK),
        "marks are drawn"
    );
    press(&mut a, KeyCode::Char('v'));
    insta::assert_snapshot!(screen(&a, 160, 48));
}

#[test]
fn snapshot_slice_80x24() {
    let mut a = App::new(one_tile(), Some(PathBuf::from("one.toml")), None).unwrap();
    press(&mut a, KeyCode::Char('p'));
    press(&mut a, KeyCode::Enter);
    let mut a = settled(a);
    // the timing varies from run to run
    a.status = None;
    if let Some(s) = a.slice.result.as_mut() {
        s.seconds = 0.0;
    }
    let sc = screen(&a, 80, 24);
    // the numbers are tessera slice's for the same design (the estimate
    // itself is held to hand-worked values in tests/slice_exact.rs and
    // src/slice/estimate.rs): the editor shows what the command line says
    let d = tmp();
    let file = d.path().join("one.toml");
    std::fs::write(&file, tessera::pattern::load::to_toml(&one_tile()).unwrap()).unwrap();
    let out = assert_cmd::Command::cargo_bin("tessera")
        .unwrap()
        .env("HOME", d.path())
        .env("XDG_CONFIG_HOME", d.path())
        .env_remove("TESSERA_PROFILES")
        .current_dir(d.path())
        .args(["slice", "one.toml", "-o", "one.gcode"])
        .output()
        .unwrap();
    let said = String::from_utf8_lossy(&out.stdout).into_owned();
    let first = said.lines().next().unwrap_or_default();
    let (time, filament) = first
        .split_once("estimated ")
        .and_then(|(_, r)| r.split_once(", "))
        .and_then(|(t, r)| Some((t.to_string(), r.split_once(" m of filament (")?)))
        .map(|(t, (m, g))| (t, format!("{m} m, {}", g.trim_end_matches(')'))))
        .unwrap_or_else(|| panic!("{said}"));
    assert!(
        sc.contains(&format!("time      {time} ")),
        "{time} not in\n{sc}"
    );
    assert!(
        sc.contains(&format!("filament  {filament} ")),
        "{filament} not in\n{sc}"
    );
    // the snapshot is of the layout: the numbers go
    let mut settings = insta::Settings::clone_current();
    settings.add_filter(r"\d+ m \d\d s", "[time]");
    settings.add_filter(r"\d+\.\d\d m, \d+\.\d g", "[filament]");
    settings.add_filter(r"\d+\.\d %", "[%]");
    settings.bind(|| insta::assert_snapshot!(sc));
}

#[test]
fn a_file_that_validates_but_does_not_build_opens_with_a_located_error() {
    // whole tiles on a fabric smaller than one tile: the layout is empty,
    // which the build refuses, located in the tiling (line 7 on)
    let d = tmp();
    let file = d.path().join("tiny.toml");
    std::fs::write(
        &file,
        "labels = [\"u\"]\n[primitive]\nshape = \"square\"\nsize = 20.0\nlabel = \"u\"\n\n[tiling]\ntrim = \"whole\"\n[tiling.fabric]\nshape = \"rect\"\nsize = [5.0, 5.0]\n",
    )
    .unwrap();
    let Err(tessera::Error::Input(ds)) = tessera::edit::term::open(Some(file.clone())) else {
        panic!("the empty layout was not refused as input");
    };
    assert_eq!(ds[0].file, file.display().to_string());
    assert!(ds[0].line >= 7, "{:?}", ds[0]);
    assert!(ds[0].help.is_some());
}

#[test]
fn one_key_fixes_the_open_design_as_one_undoable_step() {
    let file =
        std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("fixtures/fig5a-units-8.toml");
    let p = load(Some(&file)).unwrap().pattern;
    let mut a = App::new(p.clone(), None, None).unwrap();
    press(&mut a, KeyCode::Char('F'));
    assert!(a.pattern().paint.round.is_some(), "{:?}", a.status);
    let (status, _) = a.status.clone().unwrap();
    assert!(
        status.contains("paint.round = \"auto\"") && status.contains("1080 → 0 violations"),
        "{status}"
    );
    assert!(a.settle(WAIT));
    assert!(a.report().unwrap().as_ref().unwrap().is_clean());
    assert!(
        tessera::edit::view::check_line(&a)
            .0
            .starts_with("printable")
    );
    // one undo takes it back
    press(&mut a, KeyCode::Char('u'));
    assert_eq!(*a.pattern(), p);
    assert!(!a.can_undo());
    // a design that passes says so and changes nothing
    let mut d = app();
    press(&mut d, KeyCode::Char('F'));
    assert!(!d.dirty());
    assert!(d.status.unwrap().0.contains("nothing to fix"));
}

/// A pattern of 8 mm squares on the fixture `dxf`'s pieces (a copy, as
/// skirt.dxf, beside it) with the fabric keys `select`.
fn skirt_file(dxf: &str, select: &str) -> (tempfile::TempDir, std::path::PathBuf) {
    let d = tempfile::tempdir().unwrap();
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    std::fs::copy(
        root.join("fixtures/pieces").join(dxf),
        d.path().join("skirt.dxf"),
    )
    .unwrap();
    let file = common::skirt_pattern(d.path(), select);
    (d, file)
}

/// The editor on `file`, in the tiling entry's fields.
fn at_the_tiling(file: &std::path::Path) -> App {
    let l = tessera::pattern::load::load(Some(file)).unwrap();
    let mut a = App::new(l.pattern, Some(file.to_path_buf()), None).unwrap();
    for _ in 0..10 {
        if a.entry() == Entry::Tiling {
            break;
        }
        press(&mut a, KeyCode::Char('j'));
    }
    assert_eq!(a.entry(), Entry::Tiling);
    press(&mut a, KeyCode::Enter);
    a
}

#[test]
fn the_fabric_panel_steps_through_a_garment_file_s_pieces() {
    let (_d, file) = skirt_file("skirt.dxf", "piece = \"SKIRT-FRONT\"");
    let mut a = at_the_tiling(&file);
    select_field(&mut a, "fabric.piece");
    let size = |a: &App| {
        let s = a.pattern().tiling.fabric.parts()[0].region.size();
        (s.x.round(), s.y.round())
    };
    let tiles = |a: &App| tessera::measure::stats::stats(&a.built().layout, 1).tiles;
    assert_eq!(size(&a), (300.0, 500.0));
    assert_eq!(tiles(&a), 1500);
    // → the next piece, read from the file: the back, and its tiles
    press(&mut a, KeyCode::Char('l'));
    assert_eq!(
        a.pattern().tiling.fabric.piece_name.as_deref(),
        Some("SKIRT-BACK")
    );
    assert_eq!(size(&a), (320.0, 520.0));
    assert_eq!(tiles(&a), 1646);
    // round to the front again, and back
    press(&mut a, KeyCode::Char('l'));
    assert_eq!(
        a.pattern().tiling.fabric.piece_name.as_deref(),
        Some("SKIRT-FRONT")
    );
    press(&mut a, KeyCode::Char('h'));
    assert_eq!(
        a.pattern().tiling.fabric.piece_name.as_deref(),
        Some("SKIRT-BACK")
    );
    // a name typed that the file does not have: refused, the piece kept
    assert!(
        a.change_field(tessera::edit::fields::Change::Typed("SLEEVE".into()))
            .is_err()
    );
    assert_eq!(
        a.pattern().tiling.fabric.piece_name.as_deref(),
        Some("SKIRT-BACK")
    );
    // and undo goes back to the front, its outline with it
    press(&mut a, KeyCode::Char('u'));
    assert_eq!(size(&a), (300.0, 500.0));
}

#[test]
fn the_fabric_panel_steps_each_of_several_pieces_on_its_own() {
    let names = |a: &App| a.pattern().tiling.fabric.pieces.clone().unwrap();
    let tiles = |a: &App| a.built().layout.tiles.len();
    // one piece in the list: → steps it to the next of the file's, and
    // its tiles follow (the front, 90 × 150: 9 × 15; the back, 96 × 156,
    // less the four its dart takes: 9 × 15 − 4)
    let (_d, file) = skirt_file("mini-skirt.dxf", "pieces = [\"SKIRT-FRONT\"]");
    let mut a = at_the_tiling(&file);
    assert!(a.fields().iter().all(|f| f.path != "fabric.piece"));
    select_field(&mut a, "fabric.pieces.0");
    assert_eq!(tiles(&a), 135);
    press(&mut a, KeyCode::Char('l'));
    assert_eq!(names(&a), ["SKIRT-BACK"]);
    assert_eq!(tiles(&a), 131);
    // two: each shows, and one steps past the piece the other prints
    let (_d, file) = skirt_file(
        "mini-skirt.dxf",
        "pieces = [\"SKIRT-FRONT\", \"SKIRT-BACK\"]",
    );
    let mut a = at_the_tiling(&file);
    assert!(a.fields().iter().any(|f| f.path == "fabric.pieces.0"));
    select_field(&mut a, "fabric.pieces.1");
    assert_eq!(tiles(&a), 135 + 131);
    press(&mut a, KeyCode::Char('l'));
    assert_eq!(names(&a), ["SKIRT-FRONT", "SKIRT-BACK"]);
    assert!(status(&a).contains("no other piece"), "{}", status(&a));
}

/// `i` opens the metrics in the preview's place, measured in the
/// background: the default on denim shows how much it stiffens the
/// fabric, with the polar plot, in an 80 × 24 terminal. They stay open
/// while the keys edit, and follow each edit: a wider gap measures
/// softer. `i` or Esc closes them.
#[test]
fn the_metrics_view_shows_the_stiffening_measured_in_the_background() {
    let mut p = default_pattern();
    p.print.fabric = Some("denim".into());
    let mut a = App::new(p, None, None).unwrap();
    press(&mut a, KeyCode::Char('i'));
    assert!(a.settle(std::time::Duration::from_secs(20)));
    let stiffest = |a: &App| {
        let m = a.metrics().expect("measured").as_ref().expect("metrics");
        let flex = m.flex.as_ref().expect("the stiffening");
        assert!(flex.stiffest[1] >= flex.softest[1] && flex.softest[1] > 1.0);
        flex.stiffest[1]
    };
    let before = stiffest(&a);
    let s = screen(&a, 80, 24);
    assert!(s.contains("metrics (i closes)"), "{s}");
    assert!(s.contains("stiffening       ×"), "{s}");
    assert!(s.contains("lock-up radius"), "{s}");
    assert!(s.contains("stiffening by direction"), "{s}");
    // on a wide screen the rule stack stays in view beside them; on any,
    // its keys work
    let wide = screen(&a, 160, 48);
    assert!(
        wide.contains("rule stack") && wide.contains("metrics (i closes)"),
        "{wide}"
    );
    press(&mut a, KeyCode::Char('j'));
    press(&mut a, KeyCode::Char('j'));
    assert_eq!(a.entry(), Entry::Tiling);
    press(&mut a, KeyCode::Enter);
    select_field(&mut a, "gap");
    let gap = a.pattern().tiling.gap;
    for _ in 0..4 {
        press(&mut a, KeyCode::Char('l'));
    }
    assert!(a.pattern().tiling.gap > gap);
    assert_eq!(a.mode, Mode::Metrics, "an edit keeps the metrics open");
    assert!(a.settle(std::time::Duration::from_secs(20)));
    let after = stiffest(&a);
    assert!(after < before, "{after} !< {before}");
    assert!(screen(&a, 80, 24).contains("metrics (i closes)"));
    press(&mut a, KeyCode::Char('i'));
    assert_eq!(a.mode, Mode::Normal);
    assert!(!screen(&a, 80, 24).contains("metrics (i closes)"));
    press(&mut a, KeyCode::Char('i'));
    press(&mut a, KeyCode::Esc);
    assert_eq!(a.mode, Mode::Normal);
}

/// `n` on the repeat's count: the designs a step down and up beside the
/// current one (count 7, 8, 9 at 80 × 24; 6 to 10 at 160 × 48), each built
/// and checked in the background; → and Enter take 9 as one undoable step.
#[test]
fn the_neighbour_row_shows_a_step_down_and_up_and_enter_takes_one() {
    let mut a = app();
    press(&mut a, KeyCode::Char('j'));
    press(&mut a, KeyCode::Enter);
    select_field(&mut a, "count");
    press(&mut a, KeyCode::Char('n'));
    assert_eq!(a.mode, Mode::Neighbours);
    assert!(a.settle(WAIT), "the neighbours did not come in");
    let row = a.neighbours.as_ref().unwrap();
    let shown: Vec<&str> = row.cells.iter().map(|c| c.shown.as_str()).collect();
    assert_eq!(shown, ["6", "7", "8", "9", "10"]);
    for c in &row.cells {
        assert!(
            matches!(&c.built, Some(Ok(_))),
            "{}",
            c.verdict(a.pattern())
        );
    }
    // each one's own design: 9 copies of the unit for count = 9
    let motif = |c: &tessera::edit::app::neighbours::Neighbour| match &c.built {
        Some(Ok((b, _))) => b.motif.shapes.len(),
        _ => 0,
    };
    assert_eq!(motif(&row.cells[3]), 9 * motif(&row.cells[2]) / 8);
    let small = screen(&a, 80, 24);
    for want in [
        "▶ now ◀",
        "count = 7",
        "count = 8",
        "count = 9",
        "violations",
    ] {
        assert!(small.contains(want), "{want} not in\n{small}");
    }
    assert!(!small.contains("count = 6"), "three at 80 × 24\n{small}");
    let large = screen(&a, 160, 48);
    for want in ["count = 6", "count = 10", "+2"] {
        assert!(large.contains(want), "{want} not in\n{large}");
    }
    // → chooses 9 (and stops at the row's end), Enter takes it
    press(&mut a, KeyCode::Right);
    let _ = screen(&a, 80, 24);
    press(&mut a, KeyCode::Right);
    press(&mut a, KeyCode::Right);
    let row = a.neighbours.as_ref().unwrap();
    assert_eq!(
        row.cells[row.chosen].steps, 1,
        "three shown: no further than +1"
    );
    press(&mut a, KeyCode::Enter);
    assert_eq!(a.mode, Mode::Normal);
    let Rule::Repeat(r) = &a.pattern().rules[0] else {
        panic!()
    };
    assert_eq!(r.count, 9);
    // one step back to 8
    press(&mut a, KeyCode::Char('u'));
    let Rule::Repeat(r) = &a.pattern().rules[0] else {
        panic!()
    };
    assert_eq!(r.count, 8);
    assert!(!a.can_undo());
    // Esc leaves it changing nothing; a switch has no neighbours
    press(&mut a, KeyCode::Char('n'));
    press(&mut a, KeyCode::Left);
    press(&mut a, KeyCode::Esc);
    assert_eq!(a.mode, Mode::Normal);
    assert!(a.neighbours.is_none());
    let Rule::Repeat(r) = &a.pattern().rules[0] else {
        panic!()
    };
    assert_eq!(r.count, 8);
}

/// At a parameter's limit the row says so, and Enter on it changes
/// nothing.
#[test]
fn a_neighbour_past_the_limit_is_not_there() {
    let mut a = app();
    press(&mut a, KeyCode::Char('j'));
    press(&mut a, KeyCode::Enter);
    select_field(&mut a, "count");
    typ(&mut a, "e");
    for _ in 0..3 {
        press_mod(&mut a, KeyCode::Char('u'), KeyModifiers::CONTROL);
    }
    typ(&mut a, "1");
    press(&mut a, KeyCode::Enter);
    assert!(a.settle(WAIT));
    press(&mut a, KeyCode::Char('n'));
    assert!(a.settle(WAIT));
    let row = a.neighbours.as_ref().unwrap();
    let shown: Vec<&str> = row.cells.iter().map(|c| c.shown.as_str()).collect();
    assert_eq!(shown, ["—", "—", "1", "2", "3"]);
    assert_eq!(row.cells[1].verdict(a.pattern()), "at the limit");
    let before = a.pattern().clone();
    press(&mut a, KeyCode::Left);
    press(&mut a, KeyCode::Enter);
    assert_eq!(*a.pattern(), before);
    assert!(status(&a).contains("at the limit"), "{}", status(&a));
}

/// The tiling panel cycles the wallpaper groups, its help line naming
/// what the chosen one does, and the preview shows the group's copies.
#[test]
fn the_tiling_panel_offers_the_wallpaper_groups() {
    let mut a = app();
    press(&mut a, KeyCode::Char('j'));
    press(&mut a, KeyCode::Char('j'));
    assert_eq!(a.entry(), Entry::Tiling);
    press(&mut a, KeyCode::Enter);
    select_field(&mut a, "symmetry");
    let before = a.built().layout.tiles.len();
    // none → p1 → p2 → … → p4g, the twelfth
    for _ in 0..12 {
        press(&mut a, KeyCode::Char('l'));
        settle(&mut a);
    }
    assert_eq!(a.pattern().tiling.symmetry.name(), "p4g", "{}", status(&a));
    let s = screen(&a, 80, 24);
    assert!(
        s.contains("p4g: 90° turns, mirrors off the turn centres"),
        "{s}"
    );
    assert!(a.fields().iter().any(|f| f.path == "cell.0"));
    assert!(a.built().layout.symmetry.is_some());
    assert_ne!(a.built().layout.tiles.len(), before);
    // one undo step per nudge
    press(&mut a, KeyCode::Char('u'));
    assert_eq!(a.pattern().tiling.symmetry.name(), "p4m");
}

/// The tiling panel's first field is the kind: a lattice, Penrose's
/// rhombs or hats, the help line naming what each lays, and an aperiodic
/// kind's panel its own keys (the edge) and not the lattice's.
#[test]
fn the_tiling_panel_offers_the_aperiodic_tilings() {
    let mut a = app();
    press(&mut a, KeyCode::Char('j'));
    press(&mut a, KeyCode::Char('j'));
    assert_eq!(a.entry(), Entry::Tiling);
    press(&mut a, KeyCode::Enter);
    // the default's 48 mm motif needs rhombs of 85 mm: whole ones would
    // not fit its fabric, so the edge clips them
    select_field(&mut a, "trim");
    press(&mut a, KeyCode::Char('h'));
    settle(&mut a);
    assert_eq!(
        a.pattern().tiling.trim,
        tessera::pattern::sections::Trim::Clip
    );
    select_field(&mut a, "kind");
    press(&mut a, KeyCode::Char('l'));
    settle(&mut a);
    // an isohedral tiling starts from a type, whose parameters and bend
    // the panel then offers
    assert_eq!(
        a.pattern().tiling.kind.name(),
        "isohedral",
        "{}",
        status(&a)
    );
    assert_eq!(a.pattern().tiling.ih_type, Some(41));
    let s = screen(&a, 80, 24);
    assert!(s.contains("isohedral: copies of one tile"), "{s}");
    let fields: Vec<String> = a.fields().iter().map(|f| f.path.to_string()).collect();
    for f in ["type", "parameters.0", "parameters.1", "curve", "edge"] {
        assert!(fields.iter().any(|g| g == f), "{f} in {fields:?}");
    }
    assert!(!fields.iter().any(|f| f == "parameters.2"), "{fields:?}");
    let g = a
        .built()
        .layout
        .aperiodic
        .as_ref()
        .expect("an isohedral layout");
    assert_eq!(g.prototile.as_ref().map(|p| p.ty), Some(41));
    select_field(&mut a, "curve");
    press(&mut a, KeyCode::Char('l'));
    settle(&mut a);
    assert_eq!(a.pattern().tiling.curve, Some(0.05), "{}", status(&a));
    select_field(&mut a, "kind");
    press(&mut a, KeyCode::Char('l'));
    settle(&mut a);
    assert_eq!(a.pattern().tiling.kind.name(), "penrose", "{}", status(&a));
    // the isohedral keys went with the kind
    assert_eq!(a.pattern().tiling.ih_type, None);
    assert_eq!(a.pattern().tiling.curve, None);
    let s = screen(&a, 80, 24);
    assert!(s.contains("penrose: thick and thin rhombs"), "{s}");
    let fields: Vec<String> = a.fields().iter().map(|f| f.path.to_string()).collect();
    assert!(fields.iter().any(|f| f == "edge"), "{fields:?}");
    assert!(!fields.iter().any(|f| f == "symmetry"), "{fields:?}");
    let g = a
        .built()
        .layout
        .aperiodic
        .as_ref()
        .expect("a penrose layout");
    assert!(g.outlines.len() > 3);
    press(&mut a, KeyCode::Char('l'));
    settle(&mut a);
    assert_eq!(a.pattern().tiling.kind.name(), "hat", "{}", status(&a));
    assert!(a.built().layout.tiles.iter().all(|t| t.label.is_some()));
    // the rule stack names the kind
    assert!(screen(&a, 80, 24).contains("tiling  hat g 2"));
    // V draws each hat over the layout, and again hides them (the
    // screen less its two status lines)
    let shown = |a: &tessera::edit::app::App| {
        let s = screen(a, 80, 24);
        s.lines().take(22).collect::<Vec<_>>().join("\n")
    };
    let bare = shown(&a);
    press(&mut a, KeyCode::Char('V'));
    assert!(a.view.cells);
    let drawn = shown(&a);
    let lit = |s: &str| {
        s.chars()
            .filter(|c| ('\u{2800}'..='\u{28ff}').contains(c))
            .map(|c| (c as u32 - 0x2800).count_ones())
            .sum::<u32>()
    };
    assert!(lit(&drawn) > lit(&bare), "the cells add dots");
    press(&mut a, KeyCode::Char('V'));
    assert_eq!(shown(&a), bare);
    // one undo step per nudge
    press(&mut a, KeyCode::Char('u'));
    assert_eq!(a.pattern().tiling.kind.name(), "penrose");
}

/// A slice after an edit of the print section slices the last slice's
/// relief mesh again: a pause edit its layers too, a material edit (whose
/// profile may change the layer heights) cuts them again. One after a
/// relief edit builds the mesh anew. Each gives what a fresh editor
/// slices.
#[test]
fn a_print_only_edit_reuses_the_last_slices_mesh_and_layers() {
    let mut a = App::new(one_tile(), None, None).unwrap();
    press(&mut a, KeyCode::Char('p'));
    let slice = |a: &mut App| {
        press(a, KeyCode::Enter);
        assert!(a.settle(WAIT), "slicing did not finish");
        let s = a.slice.result.as_ref().expect("a slice");
        let text = s.gcode_text().expect("the slice's G-code file");
        assert!(text.contains(";LAYER:"), "no layers in the G-code");
        text
    };
    let strip = |g: String| -> String {
        // the header's clock differs from run to run
        g.lines()
            .filter(|l| !l.starts_with("; generated by"))
            .collect::<Vec<_>>()
            .join("\n")
    };
    let runs = |a: &App| {
        let r = *a.slice.runs.lock().unwrap();
        (r.relief, r.layers)
    };
    let same_as_fresh = |a: &App, text: String| {
        let mut fresh = App::new(a.pattern().clone(), None, None).unwrap();
        press(&mut fresh, KeyCode::Char('p'));
        assert_eq!(strip(slice(&mut fresh)), text);
    };
    let field = |a: &mut App, entry: Entry, name: &str| {
        press(a, KeyCode::Esc);
        a.sel = a.entries().iter().position(|e| *e == entry).unwrap();
        a.focus = Focus::Params;
        select_field(a, name);
        press(a, KeyCode::Char('l'));
        press(a, KeyCode::Char('p'));
    };
    slice(&mut a);
    assert_eq!(runs(&a), (1, 1));
    press(&mut a, KeyCode::Char('m'));
    let other_material = strip(slice(&mut a));
    assert_eq!(runs(&a), (1, 2), "the mesh was kept, the layers cut again");
    same_as_fresh(&a, other_material);
    // a pause edit keeps the layers too
    let adhesion = a.pattern().print.adhesion_height;
    field(&mut a, Entry::Print, "adhesion_height");
    assert!(a.pattern().print.adhesion_height > adhesion);
    let paused = strip(slice(&mut a));
    assert_eq!(runs(&a), (1, 2), "the mesh and the layers were kept");
    same_as_fresh(&a, paused);
    // a relief edit builds the mesh again
    field(&mut a, Entry::Relief, "height");
    slice(&mut a);
    assert_eq!(runs(&a), (2, 3));
}

/// The layers view zooms with the preview's keys (+ - 0) and pans with
/// the shifted ones (H J K L, Shift and an arrow), while the plain ones
/// still browse the layers. A layer is drawn again only when the layer,
/// the framing or the size changes, and a zoomed view, which draws only
/// the paths in it, draws what drawing every path would.
#[test]
fn the_layers_view_zooms_pans_and_draws_a_layer_once() {
    use tessera::render::preview::{Options, Style, render_beads};
    let mut a = App::new(one_tile(), None, None).unwrap();
    press(&mut a, KeyCode::Char('p'));
    press(&mut a, KeyCode::Enter);
    assert!(a.settle(WAIT), "slicing did not finish");
    let rasters = |a: &App| a.slice.layer_rasters.get();
    let whole = screen(&a, 80, 24);
    let n = rasters(&a);
    assert_eq!(screen(&a, 80, 24), whole);
    assert_eq!(rasters(&a), n, "an unchanged frame drew the layer again");
    for _ in 0..4 {
        press(&mut a, KeyCode::Char('+'));
    }
    assert!((a.slice.framing.zoom - 4.0).abs() < 1e-9);
    assert_eq!(a.view.framing.zoom, 1.0, "the preview zoomed too");
    let zoomed = screen(&a, 80, 24);
    // (the pause layer's title is cut at 80 columns before the zoom)
    assert!(screen(&a, 160, 48).contains("zoom 4×"), "{zoomed}");
    assert_ne!(zoomed, whole);
    assert_eq!(rasters(&a), n + 2, "one for each size");
    assert_eq!(screen(&a, 80, 24), zoomed);
    assert_eq!(rasters(&a), n + 3, "the other size was drawn last");
    press(&mut a, KeyCode::Char('L'));
    press_mod(&mut a, KeyCode::Up, KeyModifiers::SHIFT);
    let panned = screen(&a, 80, 24);
    assert_ne!(panned, zoomed);
    assert_eq!(rasters(&a), n + 4);
    // the plain keys still browse: the next layer, framed the same
    let layer = a.slice.layer;
    press(&mut a, KeyCode::Char('k'));
    assert_eq!(a.slice.layer, layer + 1);
    assert!(screen(&a, 80, 24).contains("zoom 4×"));
    // culled and whole, at every framing of a 3 x 3 walk at two zooms
    let s = a.slice.result.as_ref().unwrap();
    let i = a.slice.layer;
    let l = &s.paths.layers[i];
    let o = Options {
        style: Style::Braille,
        cols: 48,
        rows: 20,
    };
    let mut framing = a.slice.framing;
    for zoom in [4.0, 16.0] {
        framing.zoom = zoom;
        for x in [-0.4, 0.0, 0.4] {
            for y in [-0.4, 0.0, 0.4] {
                framing.pan = glam::DVec2::new(x, y);
                let view = framing.view(s.bounds);
                let culled = render_beads(&l.paths, &l.widths, Some(&s.boxes[i]), s.width, view, o);
                let all = render_beads(&l.paths, &l.widths, None, s.width, view, o);
                assert_eq!(culled, all, "zoom {zoom}, pan ({x}, {y})");
            }
        }
    }
    // 0 frames the whole bed again
    press(&mut a, KeyCode::Char('0'));
    press(&mut a, KeyCode::Char('j'));
    assert_eq!(screen(&a, 80, 24), whole);
    // a new slice is drawn afresh, at the same layer and framing
    let n = rasters(&a);
    press(&mut a, KeyCode::Char('m'));
    press(&mut a, KeyCode::Enter);
    assert!(a.settle(WAIT), "slicing did not finish");
    a.slice.layer = layer;
    screen(&a, 80, 24);
    assert_eq!(
        rasters(&a),
        n + 1,
        "the new slice was shown as the last one's drawing"
    );
}

/// Esc on the slicing screen stops a slice going on (a garment panel's
/// takes seconds): it ends after the batch of layers it is laying, far
/// short of the last, and its result never shows; a second Esc leaves
/// the screen. (Its G-code file goes as every Scratch does, when it is
/// dropped: see `files`' tests.)
#[test]
fn esc_stops_a_slice_going_on() {
    use std::sync::atomic::Ordering::Relaxed;
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("fixtures/swirl-20x20.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let mut pattern = parse("swirl-20x20.toml", &text).unwrap().pattern;
    // (660 mm of fabric: a large-format printer)
    pattern.print.printer = Some("large-format-klipper".into());
    let mut a = App::new(pattern, None, None).unwrap();
    press(&mut a, KeyCode::Char('p'));
    press(&mut a, KeyCode::Enter);
    let run = a.slice.running.as_ref().expect("slicing");
    let (done, total) = (run.done.clone(), run.total.clone());
    // once it is laying layers
    let t0 = std::time::Instant::now();
    while done.load(Relaxed) < 2 && t0.elapsed() < WAIT {
        std::thread::sleep(Duration::from_millis(2));
    }
    assert!(done.load(Relaxed) >= 2, "the slice never started");
    assert!(screen(&a, 80, 24).contains("Esc stops it"));
    press(&mut a, KeyCode::Esc);
    assert!(a.slice.running.is_none());
    assert_eq!(a.mode, Mode::Slice, "the first Esc left the screen");
    assert!(status(&a).contains("stopped"), "{}", status(&a));
    let t0 = std::time::Instant::now();
    while a.slice.slicing.load(Relaxed) > 0 && t0.elapsed() < WAIT {
        std::thread::sleep(Duration::from_millis(5));
    }
    assert_eq!(a.slice.slicing.load(Relaxed), 0, "the slice went on");
    let (done, total) = (done.load(Relaxed), total.load(Relaxed));
    assert!(done < total, "it laid every layer ({done} of {total})");
    a.poll();
    assert!(a.slice.result.is_none());
    press(&mut a, KeyCode::Esc);
    assert_eq!(a.mode, Mode::Normal);
}

/// The editor holds its slice's G-code in a file of the temporary folder,
/// not in memory (a garment panel's is hundreds of megabytes): the text
/// the command line writes for the same design, and the file goes once
/// the slice is let go.
#[test]
fn the_editor_s_gcode_is_a_file_and_the_command_line_s_text() {
    let d = tmp();
    let file = d.path().join("one.toml");
    std::fs::write(&file, tessera::pattern::load::to_toml(&one_tile()).unwrap()).unwrap();
    let mut a = App::new(one_tile(), Some(file.clone()), None).unwrap();
    press(&mut a, KeyCode::Char('p'));
    press(&mut a, KeyCode::Enter);
    assert!(a.settle(WAIT), "slicing did not finish");
    let s = a
        .slice
        .result
        .as_ref()
        .unwrap_or_else(|| panic!("{}", status(&a)));
    assert!(
        s.output.parts.is_empty(),
        "the editor holds the G-code's text"
    );
    let first = s.gcode.path().to_path_buf();
    let text = s.gcode_text().unwrap();
    let out = assert_cmd::Command::cargo_bin("tessera")
        .unwrap()
        .current_dir(d.path())
        .args(["slice", "one.toml", "-o", "one.gcode"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let cli = std::fs::read_to_string(d.path().join("one.gcode")).unwrap();
    // (the header's clock differs from run to run)
    let strip = |g: &str| -> Vec<String> {
        g.lines()
            .filter(|l| !l.starts_with("; generated by"))
            .map(str::to_string)
            .collect()
    };
    let (ours, theirs) = (strip(&text), strip(&cli));
    assert!(ours.len() > 1000, "{} lines", ours.len());
    if let Some(k) = (0..ours.len().min(theirs.len())).find(|&k| ours[k] != theirs[k]) {
        panic!(
            "line {}: editor {:?}, command line {:?}",
            k + 1,
            ours[k],
            theirs[k]
        );
    }
    assert_eq!(ours.len(), theirs.len());
    // a second slice takes the first's place, and its file goes
    press(&mut a, KeyCode::Char('m'));
    press(&mut a, KeyCode::Enter);
    assert!(a.settle(WAIT), "slicing did not finish");
    let second = a.slice.result.as_ref().unwrap().gcode.path().to_path_buf();
    assert_ne!(first, second);
    assert!(!first.exists(), "the first slice's G-code was left behind");
    assert!(second.exists());
    drop(a);
    assert!(!second.exists(), "the G-code outlived the editor");
}

#[test]
fn a_failed_slice_keeps_its_problem_and_e_goes_to_the_field_at_fault() {
    use tessera::error::Key;
    // the adhesion layer's pause above the relief's top: the slice fails
    // at print.adhesion_height
    let mut p = one_tile();
    p.print.adhesion_height = 40.0;
    let mut a = App::new(p, None, None).unwrap();
    press(&mut a, KeyCode::Char('p'));
    press(&mut a, KeyCode::Enter);
    assert!(a.settle(WAIT), "slicing did not finish");
    let e = a.slice.error.clone().expect("the slice fails");
    assert_eq!(
        e.path,
        vec![
            Key::Field("print".into()),
            Key::Field("adhesion_height".into())
        ]
    );
    // worded where it is drawn, with the way to the field
    let s = screen(&a, 80, 24);
    assert!(s.contains("E goes to the field at fault"), "{s}");
    assert!(s.contains("pause at 40 mm"), "{s}");
    // E leaves the slicing screen with the print section's field selected
    press(&mut a, KeyCode::Char('E'));
    assert_eq!(a.mode, Mode::Normal);
    assert_eq!(a.entry(), Entry::Print);
    assert_eq!(a.focus, Focus::Params);
    assert_eq!(a.fields()[a.field].path, "adhesion_height");
    // mended there (typed in) and sliced again: no problem left to go to
    press(&mut a, KeyCode::Enter);
    press_mod(&mut a, KeyCode::Char('u'), KeyModifiers::CONTROL);
    typ(&mut a, "0.2");
    press(&mut a, KeyCode::Enter);
    assert_eq!(a.pattern().print.adhesion_height, 0.2, "{:?}", a.status);
    press(&mut a, KeyCode::Char('p'));
    press(&mut a, KeyCode::Enter);
    assert!(a.settle(WAIT), "slicing did not finish");
    assert!(a.slice.error.is_none() && a.fault.is_none());
    press(&mut a, KeyCode::Char('E'));
    assert_eq!(a.mode, Mode::Slice, "E with no problem stays");
}

#[test]
fn a_problems_key_names_its_entry_and_field() {
    use tessera::edit::app::fault_place;
    use tessera::error::{Key, Problem};
    let p = default_pattern();
    let at = |path: Vec<Key>| fault_place(&Problem::new(path, "x"), &p);
    let field = |e: Entry, path: &str| {
        let fields = tessera::edit::fields::fields(e, &p);
        (e, fields.iter().position(|f| f.path == path).unwrap())
    };
    assert_eq!(
        at(vec![
            Key::Field("print".into()),
            Key::Field("adhesion_height".into())
        ]),
        Some(field(Entry::Print, "adhesion_height"))
    );
    // a rule's field, by its index in the stack
    let first = tessera::edit::fields::fields(Entry::Rule(0), &p)[1].path;
    let key: Vec<Key> = std::iter::once(Key::Field("rules".into()))
        .chain(std::iter::once(Key::Index(0)))
        .chain(first.split('.').map(|s| Key::Field(s.into())))
        .collect();
    assert_eq!(at(key), Some(field(Entry::Rule(0), first)));
    // a key under a field (an array's item) goes to the field; a whole
    // section to its first field; a rule past the stack, or no section,
    // nowhere
    assert_eq!(
        at(vec![
            Key::Field("tiling".into()),
            Key::Field("fabric".into()),
        ])
        .map(|x| x.0),
        Some(Entry::Tiling)
    );
    assert_eq!(
        at(vec![Key::Field("relief".into())]),
        Some((Entry::Relief, 0))
    );
    assert_eq!(at(vec![Key::Field("rules".into()), Key::Index(99)]), None);
    assert_eq!(at(vec![Key::Field("profiles".into())]), None);
}

/// An error too long for one row reads whole on an 80 × 24 terminal: the
/// status line takes the rows it needs (up to three), broken between
/// words, and the panels above give them up; past three rows it ends in
/// "…". A refused typed line's reason, under the line, does the same.
#[test]
fn a_long_error_reads_whole_at_80_columns() {
    let rows_of = |a: &App, from: usize, to: usize| -> Vec<String> {
        let s = screen(a, 80, 24);
        s.lines().collect::<Vec<_>>()[from..to]
            .iter()
            .map(|r| r.trim_matches('"').trim_end().to_string())
            .collect()
    };
    let mut a = app();
    let long = "rule 2 (repeat): this rule would make 22500 shapes (150 before it), more than \
                the limit of 20000 — lower the repetition counts, or keep fewer copies with \
                mirror keep = false (E goes to it)";
    a.status = Some((long.into(), Level::Error));
    let shown = rows_of(&a, 20, 23);
    assert!(shown.iter().all(|r| r.chars().count() <= 80), "{shown:#?}");
    assert_eq!(shown.join(" "), long, "{shown:#?}");
    // the hints keep the last row, and the panels close just above
    assert!(rows_of(&a, 23, 24)[0].starts_with("? help"));
    assert!(rows_of(&a, 19, 20)[0].starts_with('└'));
    // longer than three rows: the third ends in "…"
    a.status = Some((format!("{long} {long}"), Level::Error));
    let shown = rows_of(&a, 20, 23);
    assert!(shown[2].ends_with('…'), "{shown:#?}");
    assert!(long.starts_with(&shown[0]));
    // a short one keeps its row
    a.status = Some(("short".into(), Level::Error));
    assert_eq!(rows_of(&a, 22, 23), ["short"]);
    // a typed line's reason, under it
    a.status = None;
    a.mode = Mode::Input {
        purpose: Purpose::SaveAs,
        buf: "x".into(),
        error: Some(long.into()),
    };
    let shown = rows_of(&a, 21, 24);
    assert_eq!(shown.join(" "), long, "{shown:#?}");
    assert!(rows_of(&a, 20, 21)[0].starts_with("save as: x"));
}

/// How many random cases a property runs: `FUZZ_CASES`, else `default`.
fn fuzz_cases(default: u32) -> u32 {
    std::env::var("FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// One key pressed and what it started polled, then the screen drawn at
/// 80 × 24 and at the least size, 40 × 12 (a panic fails the test); none
/// of the random keys quits.
fn pressed_and_drawn(a: &mut App, (code, m): (KeyCode, KeyModifiers)) {
    a.key(KeyEvent::new(code, m));
    a.poll();
    let _ = screen(a, 80, 24);
    let _ = screen(a, 40, 12);
    assert!(!a.quit, "{code:?} quit");
}

/// The keys a designer may press at random, with nothing written to disk
/// (no save, no G-code) and no slice begun: moving, editing, typing,
/// undoing, the overlays.
const KEYS: &[(KeyCode, KeyModifiers)] = {
    use KeyCode::*;
    const N: KeyModifiers = KeyModifiers::NONE;
    const S: KeyModifiers = KeyModifiers::SHIFT;
    const C: KeyModifiers = KeyModifiers::CONTROL;
    &[
        (Char('j'), N),
        (Char('k'), N),
        (Char('h'), N),
        (Char('l'), N),
        (Char('H'), S),
        (Char('L'), S),
        (Char('g'), N),
        (Char('G'), S),
        (Enter, N),
        (Esc, N),
        (Tab, N),
        (BackTab, S),
        (Char('a'), N),
        (Char('x'), N),
        (Char('c'), N),
        (Char('J'), S),
        (Char('K'), S),
        (Char(' '), N),
        (Char('u'), N),
        (Char('U'), S),
        (Char('r'), C),
        (Char('e'), N),
        (Char('E'), S),
        (Char('F'), S),
        (Char('v'), N),
        (Char('V'), S),
        (Char('+'), N),
        (Char('-'), N),
        (Char('0'), N),
        (Char('m'), N),
        (Char('i'), N),
        (Char('n'), N),
        (Char('?'), N),
        (Char('1'), N),
        (Char('9'), N),
        (Char('.'), N),
        (Backspace, N),
        (Delete, N),
        (Char('u'), C),
        (Left, N),
        (Right, S),
        (Up, S),
        (Down, N),
    ]
};

/// The designs besides the one-tile default that random keys start from.
const KEY_FIXTURES: &[&str] = &[
    "piece-yoke.toml",
    "isohedral-u.toml",
    "wallpaper-p31m.toml",
    "hat.toml",
    "rule-r8-screen.toml",
    "variation-image.toml",
];

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig {
        cases: fuzz_cases(48),
        ..Default::default()
    })]

    /// Any run of keys, on the default or a design whose panels differ
    /// (a garment piece, an isohedral tiling, a wallpaper group, the hat,
    /// a screen of rules, a picture's variation), leaves a design on
    /// screen that validates, draws at 80 × 24 and 40 × 12 without a
    /// panic after every key, and undoes back to the design it started
    /// from.
    #[test]
    fn any_keys_keep_a_valid_design_that_undoes_to_the_start(
        from in 0..KEY_FIXTURES.len() + 1,
        keys in proptest::collection::vec(0..KEYS.len(), 1..40)
    ) {
        let (start, path) = match KEY_FIXTURES.get(from) {
            None => (one_tile(), None),
            Some(f) => {
                let path = PathBuf::from("fixtures").join(f);
                (load(Some(&path)).unwrap().pattern, Some(path))
            }
        };
        let mut a = App::new(start.clone(), path, None).unwrap();
        for &k in &keys {
            pressed_and_drawn(&mut a, KEYS[k]);
            let problems = tessera::pattern::validate::validate(a.pattern());
            proptest::prop_assert!(problems.is_empty(), "after {keys:?}: {problems:?}");
        }
        // out of any overlay or typed line, then every step undone
        for _ in 0..4 {
            press(&mut a, KeyCode::Esc);
        }
        a.mode = Mode::Normal;
        for _ in 0..=keys.len() {
            press(&mut a, KeyCode::Char('u'));
        }
        proptest::prop_assert!(!a.can_undo(), "{:?}", a.status);
        proptest::prop_assert_eq!(a.pattern(), &start, "after {:?}", keys);
    }
}

/// The slicing screen's keys, with nothing written or sent: browsing,
/// zooming and panning the layers, the pause, material and printer,
/// slicing again, and back.
const SLICING_KEYS: &[(KeyCode, KeyModifiers)] = {
    use KeyCode::*;
    const N: KeyModifiers = KeyModifiers::NONE;
    const S: KeyModifiers = KeyModifiers::SHIFT;
    &[
        (Char('j'), N),
        (Char('k'), N),
        (Char('h'), N),
        (Char('l'), N),
        (Up, N),
        (Down, N),
        (Left, N),
        (Right, N),
        (Char('+'), N),
        (Char('-'), N),
        (Char('0'), N),
        (Char('H'), S),
        (Char('J'), S),
        (Char('K'), S),
        (Char('L'), S),
        (Left, S),
        (Up, S),
        (Char('P'), S),
        (Char('m'), N),
        (Char('n'), N),
        (Char('E'), S),
        (Enter, N),
        (Esc, N),
        (Char('p'), N),
        (Char('?'), N),
    ]
};

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig {
        cases: fuzz_cases(12),
        ..Default::default()
    })]

    /// Any run of the slicing screen's keys, with a slice done or under
    /// way, draws at 80 × 24 and 40 × 12 without a panic after every key.
    #[test]
    fn any_slicing_keys_draw(keys in proptest::collection::vec(0..SLICING_KEYS.len(), 1..30)) {
        let mut a = App::new(one_tile(), None, None).unwrap();
        press(&mut a, KeyCode::Char('p'));
        press(&mut a, KeyCode::Enter);
        proptest::prop_assert!(a.settle(WAIT));
        proptest::prop_assert!(a.slice.result.is_some(), "{:?}", a.status);
        for &k in &keys {
            pressed_and_drawn(&mut a, SLICING_KEYS[k]);
        }
        proptest::prop_assert!(a.settle(WAIT));
    }
}

/// The designs without files of their own that the saving property edits.
const SAVED_FIXTURES: &[&str] = &[
    "default.toml",
    "isohedral-u.toml",
    "wallpaper-p31m.toml",
    "hat.toml",
    "rule-r8-screen.toml",
];

/// The comment lines a file opens with, before its first key or table.
fn opening_comments(text: &str) -> Vec<&str> {
    text.lines()
        .take_while(|l| l.trim().is_empty() || l.trim_start().starts_with('#'))
        .filter(|l| !l.trim().is_empty())
        .collect()
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig {
        cases: fuzz_cases(24),
        ..Default::default()
    })]

    /// Any run of keys, then `s`, on a commented file: the file reads
    /// back as the design on screen, the comments it opens with stay (or,
    /// where it had to be written afresh, the file as it was is kept
    /// beside it byte for byte), nothing is left unsaved, and saving again
    /// writes the same bytes.
    #[test]
    fn any_keys_then_save_lose_nothing(
        from in 0..SAVED_FIXTURES.len(),
        keys in proptest::collection::vec(0..KEYS.len(), 1..30)
    ) {
        let d = tmp();
        let file = d.path().join(SAVED_FIXTURES[from]);
        let original = std::fs::read_to_string(PathBuf::from("fixtures").join(SAVED_FIXTURES[from])).unwrap();
        proptest::prop_assert!(!opening_comments(&original).is_empty());
        std::fs::write(&file, &original).unwrap();
        let mut a = tessera::edit::term::open(Some(file.clone())).unwrap();
        a.build_wait = None;
        for &k in &keys {
            pressed_and_drawn(&mut a, KEYS[k]);
        }
        for _ in 0..4 {
            press(&mut a, KeyCode::Esc);
        }
        a.mode = Mode::Normal;
        press(&mut a, KeyCode::Char('s'));
        proptest::prop_assert!(!a.dirty(), "{}", status(&a));
        let saved = std::fs::read_to_string(&file).unwrap();
        proptest::prop_assert_eq!(&load(Some(&file)).unwrap().pattern, a.pattern(), "{}", saved);
        let old = d.path().join(format!("{}.old", SAVED_FIXTURES[from]));
        if old.exists() {
            proptest::prop_assert_eq!(std::fs::read_to_string(&old).unwrap(), original);
        } else {
            proptest::prop_assert_eq!(opening_comments(&saved), opening_comments(&original), "{}", saved);
        }
        press(&mut a, KeyCode::Char('s'));
        proptest::prop_assert_eq!(std::fs::read_to_string(&file).unwrap(), saved);
    }
}
