//! The keys as data: each row binds keys to an [`Action`] in one place of
//! the editor, with the words `?` shows for it. The handlers look keys up
//! here and the help screen draws these rows, so the two cannot drift.
//! The prompts (the add-rule menu, a typed line, quit and recovery
//! questions) name their own few keys where they are drawn.

use crossterm::event::{KeyCode, KeyEvent, KeyModifiers};

/// Where the keys act: the focused panel, or the slicing screen.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Place {
    /// Every panel; tried after the focused panel's own keys.
    Anywhere,
    Stack,
    Params,
    Preview,
    /// The slicing screen, which takes no keys of `Anywhere`.
    Slicing,
}

impl Place {
    /// The heading of its keys in the help.
    pub fn name(self) -> &'static str {
        match self {
            Place::Anywhere => "anywhere",
            Place::Stack => "rule stack",
            Place::Params => "parameters",
            Place::Preview => "preview",
            Place::Slicing => "slicing",
        }
    }
}

/// Everything a key can do outside the prompts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Action {
    Help,
    /// The texture metrics and the stiffening, measured in the
    /// background.
    Metrics,
    FocusNext,
    FocusBack,
    Undo,
    Redo,
    Save,
    SaveAs,
    ToggleMotif,
    ToggleCells,
    ZoomIn,
    ZoomOut,
    ZoomReset,
    ToggleMarks,
    OpenSlicing,
    /// `check --fix` on the open design, as one undoable step.
    FixPrintability,
    /// The rule and field of the last problem reported.
    GoToFault,
    Quit,
    /// Move the selection in the stack: -1 up, +1 down.
    Select(i32),
    SelectFirst,
    SelectLast,
    AddRule,
    DeleteRule,
    DuplicateRule,
    /// Move the selected rule: -1 up, +1 down.
    MoveRule(i32),
    ToggleRule,
    EditParams,
    /// Move between parameters: -1 up, +1 down.
    Field(i32),
    /// Step the parameter (a choice cycles, a switch flips).
    Nudge {
        steps: i32,
        fine: bool,
    },
    TypeValue,
    /// The parameter's neighbours side by side: a step down and up.
    Neighbours,
    ClearField,
    /// Back to the rule stack.
    Back,
    /// Pan the preview by a fraction of its width and height.
    Pan(f64, f64),
    Slice,
    NextMaterial,
    NextPrinter,
    /// Browse the layers: up or down by this many.
    Layer(i32),
    FirstLayer,
    LastLayer,
    NextPause,
    WriteGcode,
    /// Send the written G-code to a printer host.
    SendGcode,
    LeaveSlicing,
}

/// A key as the map matches it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Key {
    /// This key, whatever modifiers come with it.
    Any(KeyCode),
    /// A character typed without Ctrl.
    Plain(char),
    /// Ctrl and a character.
    Ctrl(char),
    /// Shift and a key (the arrows).
    Shift(KeyCode),
}

impl Key {
    fn matches(self, k: &KeyEvent) -> bool {
        let ctrl = k.modifiers.contains(KeyModifiers::CONTROL);
        let shift = k.modifiers.contains(KeyModifiers::SHIFT);
        match self {
            Key::Any(c) => k.code == c,
            Key::Plain(c) => k.code == KeyCode::Char(c) && !ctrl,
            Key::Ctrl(c) => k.code == KeyCode::Char(c) && ctrl,
            Key::Shift(c) => k.code == c && shift,
        }
    }

    /// Keys that ask for a modifier come before the same key without one.
    fn specific(self) -> bool {
        matches!(self, Key::Ctrl(_) | Key::Shift(_))
    }
}

/// One line of the help and the keys behind it. A row with no `keys` text
/// binds alternatives the help does not list.
pub struct Row {
    pub place: Place,
    /// The keys as the help shows them.
    pub keys: &'static str,
    pub help: &'static str,
    pub binds: &'static [(Key, Action)],
}

use Action as A;
use Key::{Any, Ctrl, Plain, Shift};
use KeyCode as C;

const fn row(
    place: Place,
    keys: &'static str,
    help: &'static str,
    binds: &'static [(Key, Action)],
) -> Row {
    Row {
        place,
        keys,
        help,
        binds,
    }
}

/// Every key outside the prompts, in the order the help lists them.
pub const KEYMAP: &[Row] = &[
    row(
        Place::Anywhere,
        "?  F1",
        "this help",
        &[(Plain('?'), A::Help), (Any(C::F(1)), A::Help)],
    ),
    row(
        Place::Anywhere,
        "Tab  S-Tab",
        "cycle the focus",
        &[(Any(C::Tab), A::FocusNext), (Any(C::BackTab), A::FocusBack)],
    ),
    row(
        Place::Anywhere,
        "u  U  C-r",
        "undo, redo",
        &[
            (Plain('u'), A::Undo),
            (Any(C::Char('U')), A::Redo),
            (Ctrl('r'), A::Redo),
        ],
    ),
    row(
        Place::Anywhere,
        "s  S",
        "save, save as",
        &[(Plain('s'), A::Save), (Any(C::Char('S')), A::SaveAs)],
    ),
    row(
        Place::Anywhere,
        "v  V",
        "motif / layout, cells",
        &[
            (Any(C::Char('v')), A::ToggleMotif),
            (Any(C::Char('V')), A::ToggleCells),
        ],
    ),
    row(
        Place::Anywhere,
        "+  -  0",
        "zoom in, out, reset",
        &[
            (Any(C::Char('+')), A::ZoomIn),
            (Any(C::Char('=')), A::ZoomIn),
            (Any(C::Char('-')), A::ZoomOut),
            (Any(C::Char('_')), A::ZoomOut),
            (Any(C::Char('0')), A::ZoomReset),
        ],
    ),
    row(
        Place::Anywhere,
        "m  i",
        "marks on/off, metrics",
        &[
            (Any(C::Char('m')), A::ToggleMarks),
            (Any(C::Char('i')), A::Metrics),
        ],
    ),
    row(
        Place::Anywhere,
        "p",
        "slice, browse layers",
        &[(Any(C::Char('p')), A::OpenSlicing)],
    ),
    row(
        Place::Anywhere,
        "F  E",
        "fix; go to the problem",
        &[
            (Any(C::Char('F')), A::FixPrintability),
            (Any(C::Char('E')), A::GoToFault),
        ],
    ),
    row(
        Place::Anywhere,
        "q  C-c",
        "quit (asks if unsaved)",
        &[(Any(C::Char('q')), A::Quit), (Ctrl('c'), A::Quit)],
    ),
    row(
        Place::Stack,
        "j k  ↓ ↑  g G",
        "select an entry",
        &[
            (Any(C::Up), A::Select(-1)),
            (Any(C::Char('k')), A::Select(-1)),
            (Any(C::Down), A::Select(1)),
            (Any(C::Char('j')), A::Select(1)),
            (Any(C::Home), A::SelectFirst),
            (Any(C::Char('g')), A::SelectFirst),
            (Any(C::End), A::SelectLast),
            (Any(C::Char('G')), A::SelectLast),
        ],
    ),
    row(
        Place::Stack,
        "a",
        "add a rule (the nine)",
        &[
            (Any(C::Char('a')), A::AddRule),
            (Any(C::Insert), A::AddRule),
        ],
    ),
    row(
        Place::Stack,
        "x  Del",
        "delete the rule",
        &[
            (Any(C::Char('x')), A::DeleteRule),
            (Any(C::Delete), A::DeleteRule),
        ],
    ),
    row(
        Place::Stack,
        "c",
        "duplicate the rule",
        &[(Any(C::Char('c')), A::DuplicateRule)],
    ),
    row(
        Place::Stack,
        "J K  S-↓ S-↑",
        "move the rule down, up",
        &[
            (Any(C::Char('J')), A::MoveRule(1)),
            (Any(C::Char('K')), A::MoveRule(-1)),
            (Shift(C::Down), A::MoveRule(1)),
            (Shift(C::Up), A::MoveRule(-1)),
        ],
    ),
    row(
        Place::Stack,
        "Space",
        "rule on / off",
        &[(Any(C::Char(' ')), A::ToggleRule)],
    ),
    row(
        Place::Stack,
        "Enter  l  →",
        "edit its parameters",
        &[
            (Any(C::Enter), A::EditParams),
            (Any(C::Char('l')), A::EditParams),
            (Any(C::Right), A::EditParams),
        ],
    ),
    row(
        Place::Params,
        "j k  ↓ ↑",
        "select a parameter",
        &[
            (Any(C::Up), A::Field(-1)),
            (Any(C::Char('k')), A::Field(-1)),
            (Any(C::Down), A::Field(1)),
            (Any(C::Char('j')), A::Field(1)),
        ],
    ),
    row(
        Place::Params,
        "h l  ← →",
        "nudge; cycle a choice",
        &[
            (
                Any(C::Left),
                A::Nudge {
                    steps: -1,
                    fine: false,
                },
            ),
            (
                Any(C::Char('h')),
                A::Nudge {
                    steps: -1,
                    fine: false,
                },
            ),
            (
                Any(C::Right),
                A::Nudge {
                    steps: 1,
                    fine: false,
                },
            ),
            (
                Any(C::Char('l')),
                A::Nudge {
                    steps: 1,
                    fine: false,
                },
            ),
        ],
    ),
    row(
        Place::Params,
        "H L  S-← S-→",
        "nudge in fine steps",
        &[
            (
                Any(C::Char('H')),
                A::Nudge {
                    steps: -1,
                    fine: true,
                },
            ),
            (
                Any(C::Char('L')),
                A::Nudge {
                    steps: 1,
                    fine: true,
                },
            ),
            (
                Shift(C::Left),
                A::Nudge {
                    steps: -1,
                    fine: true,
                },
            ),
            (
                Shift(C::Right),
                A::Nudge {
                    steps: 1,
                    fine: true,
                },
            ),
        ],
    ),
    row(
        Place::Params,
        "Enter  e",
        "type an exact value",
        &[
            (Any(C::Enter), A::TypeValue),
            (Any(C::Char('e')), A::TypeValue),
        ],
    ),
    row(
        Place::Params,
        "n",
        "neighbours side by side",
        &[(Any(C::Char('n')), A::Neighbours)],
    ),
    row(
        Place::Params,
        "x  Del",
        "back to the default",
        &[
            (Any(C::Char('x')), A::ClearField),
            (Any(C::Delete), A::ClearField),
            (Any(C::Backspace), A::ClearField),
        ],
    ),
    row(
        Place::Params,
        "Space",
        "flip, or next choice",
        &[(
            Any(C::Char(' ')),
            A::Nudge {
                steps: 1,
                fine: false,
            },
        )],
    ),
    row(
        Place::Params,
        "Esc",
        "back to the stack",
        &[(Any(C::Esc), A::Back)],
    ),
    row(
        Place::Preview,
        "hjkl  arrows",
        "pan (layers: H J K L)",
        &[
            (Any(C::Left), A::Pan(-1.0, 0.0)),
            (Any(C::Char('h')), A::Pan(-1.0, 0.0)),
            (Any(C::Right), A::Pan(1.0, 0.0)),
            (Any(C::Char('l')), A::Pan(1.0, 0.0)),
            (Any(C::Up), A::Pan(0.0, 1.0)),
            (Any(C::Char('k')), A::Pan(0.0, 1.0)),
            (Any(C::Down), A::Pan(0.0, -1.0)),
            (Any(C::Char('j')), A::Pan(0.0, -1.0)),
        ],
    ),
    row(Place::Preview, "", "", &[(Any(C::Esc), A::Back)]),
    row(
        Place::Slicing,
        "Enter  r",
        "slice the design",
        &[(Any(C::Enter), A::Slice), (Any(C::Char('r')), A::Slice)],
    ),
    row(
        Place::Slicing,
        "m  n",
        "next material, printer",
        &[
            (Any(C::Char('m')), A::NextMaterial),
            (Any(C::Char('n')), A::NextPrinter),
        ],
    ),
    row(
        Place::Slicing,
        "j k  PgUp PgDn",
        "layer down, up, by 10",
        &[
            (Any(C::Up), A::Layer(1)),
            (Any(C::Char('k')), A::Layer(1)),
            (Any(C::Right), A::Layer(1)),
            (Any(C::Char('l')), A::Layer(1)),
            (Any(C::Down), A::Layer(-1)),
            (Any(C::Char('j')), A::Layer(-1)),
            (Any(C::Left), A::Layer(-1)),
            (Any(C::Char('h')), A::Layer(-1)),
            (Any(C::PageUp), A::Layer(10)),
            (Any(C::PageDown), A::Layer(-10)),
        ],
    ),
    row(
        Place::Slicing,
        "g  G  P",
        "first, last, pause",
        &[
            (Any(C::Char('g')), A::FirstLayer),
            (Any(C::Home), A::FirstLayer),
            (Any(C::Char('G')), A::LastLayer),
            (Any(C::End), A::LastLayer),
            (Any(C::Char('P')), A::NextPause),
        ],
    ),
    row(
        Place::Slicing,
        "w",
        "write the G-code",
        &[(Any(C::Char('w')), A::WriteGcode)],
    ),
    row(
        Place::Slicing,
        "s",
        "send to a printer host",
        &[(Any(C::Char('s')), A::SendGcode)],
    ),
    // the layers view zooms with the keys that zoom the preview, and
    // pans with the shifted ones that pan it (the plain ones browse the
    // layers), as the help's "anywhere" and "preview" rows say
    row(
        Place::Slicing,
        "",
        "",
        &[
            (Any(C::Char('+')), A::ZoomIn),
            (Any(C::Char('=')), A::ZoomIn),
            (Any(C::Char('-')), A::ZoomOut),
            (Any(C::Char('_')), A::ZoomOut),
            (Any(C::Char('0')), A::ZoomReset),
            (Shift(C::Left), A::Pan(-1.0, 0.0)),
            (Any(C::Char('H')), A::Pan(-1.0, 0.0)),
            (Shift(C::Right), A::Pan(1.0, 0.0)),
            (Any(C::Char('L')), A::Pan(1.0, 0.0)),
            (Shift(C::Up), A::Pan(0.0, 1.0)),
            (Any(C::Char('K')), A::Pan(0.0, 1.0)),
            (Shift(C::Down), A::Pan(0.0, -1.0)),
            (Any(C::Char('J')), A::Pan(0.0, -1.0)),
        ],
    ),
    // (drawn on the slicing screen under a failed slice's problem)
    row(Place::Slicing, "", "", &[(Any(C::Char('E')), A::GoToFault)]),
    row(
        Place::Slicing,
        "Esc  q",
        "back to the editor",
        &[
            (Any(C::Esc), A::LeaveSlicing),
            (Any(C::Char('q')), A::LeaveSlicing),
        ],
    ),
    row(
        Place::Slicing,
        "",
        "",
        &[(Plain('?'), A::Help), (Any(C::Char('u')), A::Undo)],
    ),
];

/// The action a key does in `place`, if any: keys with a modifier first,
/// then the plain ones, each in the map's order.
pub fn lookup(place: Place, k: &KeyEvent) -> Option<Action> {
    let binds = || {
        KEYMAP
            .iter()
            .filter(move |r| r.place == place)
            .flat_map(|r| r.binds.iter())
    };
    binds()
        .find(|(key, _)| key.specific() && key.matches(k))
        .or_else(|| binds().find(|(key, _)| !key.specific() && key.matches(k)))
        .map(|(_, a)| *a)
}

/// The rows the help lists, in order.
pub fn help_rows() -> impl Iterator<Item = &'static Row> {
    KEYMAP.iter().filter(|r| !r.keys.is_empty())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn key(code: KeyCode, m: KeyModifiers) -> KeyEvent {
        KeyEvent::new(code, m)
    }

    #[test]
    fn a_shifted_arrow_moves_the_rule_and_a_plain_one_selects() {
        let up = |m| lookup(Place::Stack, &key(C::Up, m));
        assert_eq!(up(KeyModifiers::SHIFT), Some(A::MoveRule(-1)));
        assert_eq!(up(KeyModifiers::NONE), Some(A::Select(-1)));
        // Ctrl-r redoes, r alone does nothing anywhere
        let r = |m| lookup(Place::Anywhere, &key(C::Char('r'), m));
        assert_eq!(r(KeyModifiers::CONTROL), Some(A::Redo));
        assert_eq!(r(KeyModifiers::NONE), None);
        // Ctrl-u is not undo
        assert_eq!(
            lookup(Place::Anywhere, &key(C::Char('u'), KeyModifiers::CONTROL)),
            None
        );
    }

    #[test]
    fn no_key_is_bound_twice_in_one_place() {
        for (i, a) in KEYMAP.iter().enumerate() {
            for (ka, _) in a.binds {
                for b in &KEYMAP[i..] {
                    if b.place != a.place {
                        continue;
                    }
                    let same = b.binds.iter().filter(|(kb, _)| kb == ka).count();
                    let limit = if std::ptr::eq(a, b) { 1 } else { 0 };
                    assert!(same <= limit, "{ka:?} twice in {}", a.place.name());
                }
            }
        }
    }
}
