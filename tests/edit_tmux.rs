//! The real editor binary driven through tmux (send-keys, capture-pane):
//! open, add a rotation rule, see the preview change, save, quit; and
//! kill -9 after an edit, then find the edit in the recovery file and the
//! offer on the next start.
//!
//! Needs tmux. Without it these tests say so and pass, unless
//! `TESSERA_REQUIRE_TMUX=1` (set by `.ci/run`, which installs tmux).

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

/// Whether tmux is here for `test`; where it is not, the test skips and
/// says so, unless `TESSERA_REQUIRE_TMUX=1`.
fn have_tmux(test: &str) -> bool {
    common::have(
        "tmux",
        "-V",
        "TESSERA_REQUIRE_TMUX",
        test,
        "tmux not found; install it to run the editor end-to-end tests",
    )
}

/// A tmux server of our own (its own socket), killed when dropped.
struct Tmux {
    socket: String,
    dir: tempfile::TempDir,
}

impl Tmux {
    fn new(tag: &str) -> Tmux {
        Tmux {
            socket: format!("tessera-test-{tag}-{}", std::process::id()),
            dir: tempfile::tempdir().unwrap(),
        }
    }

    fn cmd(&self, args: &[&str]) -> std::process::Output {
        Command::new("tmux")
            .args(["-L", &self.socket, "-f", "/dev/null"])
            .args(args)
            .output()
            .expect("tmux runs")
    }

    /// Start the editor on `file` in an 80 × 24 window, without colour.
    fn start(&self, file: &Path) {
        self.start_with(file, "NO_COLOR=1");
    }

    /// [`Tmux::start`] with `env` (`NAME=value …`) set for the editor.
    fn start_with(&self, file: &Path, env: &str) {
        let exe = env!("CARGO_BIN_EXE_tessera");
        let line = format!(
            "exec env -u NO_COLOR TERM=xterm-256color {env} TESSERA_STATE_DIR='{}' '{exe}' edit '{}'",
            self.dir.path().display(),
            file.display()
        );
        let o = self.cmd(&[
            "new-session",
            "-d",
            "-s",
            "e",
            "-x",
            "80",
            "-y",
            "24",
            &line,
            // the server outlives the editor: a second start on the same
            // socket would otherwise race the server's own exit ("server
            // exited unexpectedly"); the drop kills it
            ";",
            "set-option",
            "-g",
            "exit-empty",
            "off",
        ]);
        assert!(
            o.status.success(),
            "tmux: {}",
            String::from_utf8_lossy(&o.stderr)
        );
    }

    fn keys(&self, keys: &[&str]) {
        let mut args = vec!["send-keys", "-t", "e"];
        args.extend_from_slice(keys);
        assert!(self.cmd(&args).status.success());
    }

    fn screen(&self) -> String {
        String::from_utf8_lossy(&self.cmd(&["capture-pane", "-p", "-t", "e"]).stdout).into_owned()
    }

    /// The screen with its attributes, as SGR escapes.
    fn screen_sgr(&self) -> String {
        String::from_utf8_lossy(&self.cmd(&["capture-pane", "-p", "-e", "-t", "e"]).stdout)
            .into_owned()
    }

    /// A format of the pane (`#{…}`), as tmux expands it.
    fn pane(&self, format: &str) -> String {
        let o = self.cmd(&["display-message", "-p", "-t", "e", format]);
        String::from_utf8_lossy(&o.stdout).trim().to_string()
    }

    fn alive(&self) -> bool {
        self.cmd(&["has-session", "-t", "e"]).status.success()
    }

    /// Wait until the screen satisfies `f`; the screen on failure.
    fn wait_for(&self, what: &str, f: impl Fn(&str) -> bool) -> String {
        let end = Instant::now() + Duration::from_secs(60);
        loop {
            let s = self.screen();
            if f(&s) {
                return s;
            }
            if Instant::now() > end {
                panic!("timed out waiting for {what}; the screen:\n{s}");
            }
            std::thread::sleep(Duration::from_millis(50));
        }
    }

    fn wait_gone(&self) {
        let end = Instant::now() + Duration::from_secs(20);
        while self.alive() {
            if Instant::now() > end {
                panic!("the editor did not exit; the screen:\n{}", self.screen());
            }
            std::thread::sleep(Duration::from_millis(50));
        }
    }

    fn pane_pid(&self) -> i32 {
        let o = self.cmd(&["display-message", "-p", "-t", "e", "#{pane_pid}"]);
        String::from_utf8_lossy(&o.stdout)
            .trim()
            .parse()
            .expect("a pid")
    }
}

impl Drop for Tmux {
    fn drop(&mut self) {
        let _ = self.cmd(&["kill-server"]);
    }
}

/// The braille cells of a screen (the preview).
fn braille(s: &str) -> String {
    s.chars()
        .filter(|c| ('\u{2801}'..='\u{28ff}').contains(c))
        .collect()
}

fn pattern_file(dir: &Path) -> PathBuf {
    let f = dir.join("mine.toml");
    std::fs::write(&f, tessera::pattern::DEFAULT_SOURCE).unwrap();
    f
}

#[test]
fn open_add_rotation_see_preview_change_save_quit() {
    if !have_tmux("open_add_rotation_see_preview_change_save_quit") {
        return;
    }
    let t = Tmux::new("e2e");
    let file = pattern_file(t.dir.path());
    t.start(&file);
    let before = t.wait_for("the editor", |s| {
        s.contains("rule stack") && s.contains("violations")
    });
    assert!(before.contains("repeat"), "{before}");
    // select rule 1, open the menu, pick R6 rotate
    t.keys(&["j", "a"]);
    t.wait_for("the add menu", |s| s.contains("add a rule"));
    t.keys(&["6"]);
    let after = t.wait_for("the new rule", |s| {
        s.contains("2  rotate") && !s.contains("add a rule")
    });
    assert_ne!(
        braille(&before),
        braille(&after),
        "the preview did not change"
    );
    assert!(after.contains("[modified]"));
    // nudge the angle: Enter to the parameters, down to angle, l
    t.keys(&["Enter", "j", "l"]);
    t.wait_for("the nudged angle", |s| s.contains("angle = 20"));
    t.keys(&["s"]);
    t.wait_for("the save", |s| s.contains("saved"));
    t.keys(&["q"]);
    t.wait_gone();
    let saved = tessera::pattern::load::load(Some(&file)).unwrap().pattern;
    assert_eq!(saved.rules.len(), 2);
    match &saved.rules[1] {
        tessera::pattern::Rule::Rotate(r) => assert_eq!(r.angle, 20.0),
        r => panic!("rule 2 is {r:?}"),
    }
    assert!(
        !tessera::edit::recovery::path_for(Some(&file)).exists(),
        "a clean quit leaves no recovery file"
    );
}

/// Start the editor on `file` and raise rule 1's (repeat's) count from 8
/// to 9.
fn start_and_count_to_9(t: &Tmux, file: &Path) {
    t.start(file);
    t.wait_for("the editor", |s| s.contains("rule stack"));
    t.keys(&["j", "Enter", "j", "l"]);
    t.wait_for("the edit", |s| s.contains("count = 9"));
}

/// The recovery file of `file` holds rule 1 with a count of 9; its path.
fn recovered_count_of_9(file: &Path) -> PathBuf {
    let rec = tessera::edit::recovery::path_for(Some(file));
    let kept = tessera::edit::recovery::read(&rec)
        .expect("a recovery file")
        .expect("a readable recovery file");
    match &kept.rules[0] {
        tessera::pattern::Rule::Repeat(r) => assert_eq!(r.count, 9),
        r => panic!("{r:?}"),
    }
    rec
}

#[test]
fn kill_9_after_an_edit_loses_nothing() {
    if !have_tmux("kill_9_after_an_edit_loses_nothing") {
        return;
    }
    let t = Tmux::new("crash");
    let file = pattern_file(t.dir.path());
    let original = std::fs::read_to_string(&file).unwrap();
    start_and_count_to_9(&t, &file);
    let pid = t.pane_pid();
    let killed = Command::new("kill")
        .args(["-9", &pid.to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    t.wait_gone();
    // the file is untouched, the recovery file holds the edit
    assert_eq!(std::fs::read_to_string(&file).unwrap(), original);
    let rec = recovered_count_of_9(&file);
    // the next start offers it; taking it brings the edit back
    t.start(&file);
    t.wait_for("the offer", |s| s.contains("recover unsaved changes?"));
    t.keys(&["r"]);
    // (the status line says "recovered" with the stack, and may say
    // something else a moment later: both are waited for together)
    t.wait_for("the recovered stack", |s| {
        s.contains("×9") && s.contains("[modified]") && s.contains("recovered")
    });
    // SIGTERM (as from a closing SSH session): a clean exit, the edit kept
    let pid = t.pane_pid();
    let term = Command::new("kill")
        .args(["-TERM", &pid.to_string()])
        .status()
        .unwrap();
    assert!(term.success());
    t.wait_gone();
    assert!(
        rec.exists(),
        "unsaved changes stay recoverable after SIGTERM"
    );
}

/// Every SGR parameter on a screen captured with `-e`, escape by escape.
fn sgr_params(s: &str) -> Vec<Vec<u32>> {
    let mut out = Vec::new();
    let mut rest = s;
    while let Some(k) = rest.find("\x1b[") {
        rest = &rest[k + 2..];
        let end = rest
            .find(|c: char| !(c.is_ascii_digit() || c == ';' || c == ':'))
            .unwrap_or(rest.len());
        if rest[end..].starts_with('m') {
            out.push(
                rest[..end]
                    .split([';', ':'])
                    .map(|p| p.parse().unwrap_or(0))
                    .collect(),
            );
        }
        rest = &rest[end..];
    }
    out
}

/// How many colours set are of the 16 basic ones, and how many are not.
/// A basic one is 30–37 or 40–47, their bright 90–97 or 100–107, or the
/// same sixteen by palette index, 38;5;n or 48;5;n with n < 16 (what
/// crossterm writes for its named colours: the user's theme maps them as
/// it maps 30–37). Any other 38;5;n, and 38;2;r;g;b, is not basic.
fn colours(params: &[Vec<u32>]) -> (usize, usize) {
    let (mut basic, mut other) = (0, 0);
    for p in params {
        let mut i = 0;
        while i < p.len() {
            match p[i] {
                30..=37 | 40..=47 | 90..=97 | 100..=107 => basic += 1,
                38 | 48 if p.get(i + 1) == Some(&5) => {
                    if p.get(i + 2).is_some_and(|&n| n < 16) {
                        basic += 1;
                    } else {
                        other += 1;
                    }
                    i += 2;
                }
                38 | 48 => {
                    other += 1;
                    i += 4;
                }
                _ => {}
            }
            i += 1;
        }
    }
    (basic, other)
}

/// With colour, only the 16 basic colours (which every terminal and a
/// user's theme map); with NO_COLOR, none at all, and the selection still
/// shows, in reverse video.
#[test]
fn colours_are_the_basic_sixteen_and_no_color_turns_them_off() {
    if !have_tmux("colours_are_the_basic_sixteen_and_no_color_turns_them_off") {
        return;
    }
    for no_color in [false, true] {
        let t = Tmux::new(if no_color { "nocolor" } else { "color" });
        let file = pattern_file(t.dir.path());
        t.start_with(&file, if no_color { "NO_COLOR=1" } else { "" });
        t.wait_for("the editor's frame", |s| s.contains("rule stack"));
        let sgr = t.screen_sgr();
        let params = sgr_params(&sgr);
        let (basic, other) = colours(&params);
        assert_eq!(other, 0, "a colour outside the basic sixteen:\n{sgr:?}");
        let reverse = params.iter().any(|p| p.contains(&7));
        assert!(reverse, "no reverse video for the selection");
        if no_color {
            assert_eq!(basic, 0, "a colour under NO_COLOR:\n{sgr:?}");
        } else {
            assert!(basic > 0, "no colour at all without NO_COLOR");
        }
        t.keys(&["q"]);
        t.wait_gone();
    }
}

/// A resize redraws the frame at the new size with no key pressed; a
/// SIGHUP (the SSH link dropped) leaves the alternate screen.
#[test]
fn a_resize_redraws_and_a_hangup_restores_the_terminal() {
    if !have_tmux("a_resize_redraws_and_a_hangup_restores_the_terminal") {
        return;
    }
    let t = Tmux::new("resize");
    let file = pattern_file(t.dir.path());
    t.start(&file);
    t.wait_for("the editor's frame", |s| s.contains("rule stack"));
    let width = |s: &str| {
        s.lines()
            .map(|l| l.trim_end().chars().count())
            .max()
            .unwrap_or(0)
    };
    assert_eq!(width(&t.screen()), 80);
    assert!(
        t.cmd(&["resize-window", "-t", "e", "-x", "110", "-y", "30"])
            .status
            .success()
    );
    let s = t.wait_for("the frame at 110 columns", |s| width(s) == 110);
    assert!(s.lines().count() >= 30, "{s}");
    assert_eq!(t.pane("#{alternate_on}"), "1");
    // keep the pane after the editor goes, to see what it left
    assert!(
        t.cmd(&["set-option", "-t", "e", "remain-on-exit", "on"])
            .status
            .success()
    );
    let pid = t.pane_pid();
    assert!(
        Command::new("kill")
            .args(["-HUP", &pid.to_string()])
            .status()
            .unwrap()
            .success()
    );
    let end = Instant::now() + Duration::from_secs(20);
    while t.pane("#{pane_dead}") != "1" {
        assert!(Instant::now() < end, "the editor did not exit on SIGHUP");
        std::thread::sleep(Duration::from_millis(50));
    }
    assert_eq!(
        t.pane("#{alternate_on}"),
        "0",
        "the alternate screen is still on"
    );
}

/// Whether process `pid` has ended: gone, or a zombie nobody reaped yet.
fn ended(pid: i32) -> bool {
    match std::fs::read_to_string(format!("/proc/{pid}/stat")) {
        Err(_) => true,
        // the state follows the command's closing parenthesis
        Ok(s) => s
            .rsplit_once(')')
            .is_some_and(|(_, rest)| rest.trim_start().starts_with(['Z', 'X'])),
    }
}

/// The tmux server killed under the editor, as an SSH link dropping
/// without a hangup signal does; returns once the editor has ended, and
/// fails if it outlives its terminal by 10 s.
fn vanish(t: &Tmux) {
    let pid = t.pane_pid();
    assert!(t.cmd(&["kill-server"]).status.success());
    let end = Instant::now() + Duration::from_secs(10);
    while !ended(pid) {
        if Instant::now() > end {
            // do not leave it spinning behind the test
            let _ = Command::new("kill").args(["-9", &pid.to_string()]).status();
            panic!("the editor ({pid}) outlived its terminal by 10 s");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
}

/// The terminal vanishing under the editor (the tmux server killed, as an
/// SSH link dropping without a hangup signal does) ends the editor within
/// seconds, and the edit stays in the recovery file.
#[test]
fn the_terminal_going_away_ends_the_editor_and_keeps_the_edit() {
    if !have_tmux("the_terminal_going_away_ends_the_editor_and_keeps_the_edit") {
        return;
    }
    let t = Tmux::new("vanish");
    let file = pattern_file(t.dir.path());
    start_and_count_to_9(&t, &file);
    vanish(&t);
    recovered_count_of_9(&file);
}

/// A slice's G-code, in a file of the temporary folder while the editor
/// holds it, goes when the editor does, even when its terminal vanishes
/// under it (no destructor runs on that way out).
#[test]
fn the_terminal_going_away_takes_the_slice_s_gcode_file_too() {
    if !have_tmux("the_terminal_going_away_takes_the_slice_s_gcode_file_too") {
        return;
    }
    let t = Tmux::new("scratch");
    let file = pattern_file(t.dir.path());
    let tmp = t.dir.path().join("tmp");
    std::fs::create_dir(&tmp).unwrap();
    t.start_with(&file, &format!("TMPDIR='{}'", tmp.display()));
    t.wait_for("the editor", |s| s.contains("rule stack"));
    t.keys(&["p"]);
    t.wait_for("the slicing screen", |s| s.contains("Enter slices"));
    t.keys(&["Enter"]);
    t.wait_for("the summary", |s| {
        s.contains("layers    10") && s.contains("sliced in")
    });
    let scratch = || {
        std::fs::read_dir(&tmp)
            .unwrap()
            .filter_map(|e| e.ok())
            .filter(|e| e.file_name().to_string_lossy().starts_with(".tessera-"))
            .count()
    };
    assert_eq!(
        scratch(),
        1,
        "the slice's G-code is not in the temporary folder"
    );
    vanish(&t);
    assert_eq!(scratch(), 0, "the slice's G-code outlived the editor");
}

#[test]
fn a_slice_shows_its_summary_before_its_fill_measure() {
    if !have_tmux("a_slice_shows_its_summary_before_its_fill_measure") {
        return;
    }
    let t = Tmux::new("slice");
    let file = pattern_file(t.dir.path());
    t.start(&file);
    t.wait_for("the editor", |s| s.contains("rule stack"));
    t.keys(&["p"]);
    t.wait_for("the slicing screen", |s| s.contains("Enter slices"));
    t.keys(&["Enter"]);
    let pressed = Instant::now();
    // every screen from Enter on, until the fill measure is in: the
    // summary comes first, with the measure still being worked out, and
    // the over-fill and voids take its place later
    let measured =
        |s: &str| s.contains("overfill  ") && s.contains(" %") && !s.contains("measuring");
    let end = Instant::now() + Duration::from_secs(60);
    let mut first_summary: Option<String> = None;
    let last = loop {
        let s = t.screen();
        // (a whole summary: a capture may catch a frame half drawn)
        if first_summary.is_none() && s.contains("layers    10") && s.contains("sliced in") {
            first_summary = Some(s.clone());
            eprintln!(
                "summary on screen {:.2} s after Enter",
                pressed.elapsed().as_secs_f64()
            );
        }
        if measured(&s) {
            eprintln!(
                "fill measure on screen {:.2} s after Enter",
                pressed.elapsed().as_secs_f64()
            );
            break s;
        }
        assert!(Instant::now() < end, "no fill measure; the screen:\n{s}");
        std::thread::sleep(Duration::from_millis(5));
    };
    let first = first_summary.expect("the summary was never on screen");
    assert!(
        first.contains("measuring ..."),
        "the summary came with the measure already in, or after it:\n{first}"
    );
    assert!(
        first.contains("time      ") && first.contains("filament  "),
        "{first}"
    );
    assert!(
        last.contains("layers    10") && last.contains("voids     "),
        "{last}"
    );
    // and the keys were never held: the screen leaves at once
    t.keys(&["Escape"]);
    t.wait_for("the editor again", |s| s.contains("rule stack"));
}

#[test]
fn the_slicing_screen_sends_the_written_gcode_to_a_host_and_esc_stops_it() {
    let test = "the_slicing_screen_sends_the_written_gcode_to_a_host_and_esc_stops_it";
    if !have_tmux(test) {
        return;
    }
    let Some(py) = common::moonraker::python(test) else {
        return;
    };
    let t = Tmux::new("send");
    let m = common::moonraker::Moonraker::start(
        &py,
        &t.dir.path().join("printer_data"),
        common::moonraker::Setup {
            trusted: true,
            ..Default::default()
        },
    )
    .unwrap();
    let hosts = common::moonraker::hosts_file(
        t.dir.path(),
        &[("workshop", "moonraker", &m.url, "timeout = 5")],
    );
    let file = pattern_file(t.dir.path());
    t.start_with(
        &file,
        &format!("NO_COLOR=1 TESSERA_HOSTS='{}'", hosts.display()),
    );
    t.wait_for("the editor", |s| s.contains("rule stack"));
    t.keys(&["p"]);
    t.wait_for("the slicing screen", |s| s.contains("Enter slices"));
    // nothing written yet: nothing to send
    t.keys(&["s"]);
    t.wait_for("the refusal", |s| s.contains("write the G-code first (w)"));
    t.keys(&["Enter"]);
    t.wait_for("the slice", |s| s.contains("sliced in"));
    t.keys(&["w"]);
    t.wait_for("the G-code prompt", |s| s.contains("write G-code to: "));
    t.keys(&["Enter"]);
    t.wait_for("the file written", |s| {
        s.contains("(s sends it to a printer host)")
    });
    let gcode = t.dir.path().join("mine.gcode");
    let size = std::fs::metadata(&gcode).unwrap().len();
    // the host stops answering: the upload waits on it, the keys do not,
    // and Esc stops it with nothing sent
    unsafe {
        libc::kill(m.pid(), libc::SIGSTOP);
    }
    t.keys(&["s"]);
    t.wait_for("the host prompt", |s| {
        s.contains("send to host (workshop): workshop")
    });
    t.keys(&["Enter"]);
    t.wait_for("the upload under way", |s| {
        s.contains("sending to workshop")
    });
    let layer = |s: &str| {
        s.lines()
            .find_map(|l| l.split("layer ").nth(1).and_then(|r| r.split('/').next()))
            .and_then(|n| n.trim().parse::<usize>().ok())
    };
    let before = layer(&t.screen()).expect("a layer on screen");
    t.keys(&["k"]);
    t.wait_for("a layer up while it waits", |s| {
        layer(s) == Some(before + 1) && s.contains("sending to workshop")
    });
    t.keys(&["Escape"]);
    t.wait_for("the upload stopped", |s| {
        s.contains("upload to workshop stopped") && s.contains("w write")
    });
    unsafe {
        libc::kill(m.pid(), libc::SIGCONT);
    }
    // the stopped upload's thread gives up on its own: nothing lands
    std::thread::sleep(Duration::from_secs(6));
    assert!(m.files().is_empty(), "{:?}", m.files());
    // and sent again, through to the host's check of its SHA-256
    t.keys(&["s"]);
    t.wait_for("the host prompt", |s| s.contains("send to host (workshop)"));
    t.keys(&["Enter"]);
    let done = t.wait_for("the host's answer", |s| {
        s.contains("sent ") || s.contains("not sent")
    });
    assert!(
        done.contains("sent mine.gcode to workshop") && done.contains("SHA-256 checked"),
        "{done}"
    );
    assert_eq!(m.files(), vec![("mine.gcode".to_string(), size)]);
    t.keys(&["Escape"]);
    t.wait_for("the editor again", |s| s.contains("rule stack"));
}

/// The neighbour row at 80 × 24 without colour: three previews, counts 7,
/// 8 and 9 one step apart, each drawn; → Enter takes 9, `u` undoes it in
/// one step, and the saved file has what was taken.
#[test]
fn the_neighbour_row_shows_three_previews_and_enter_takes_one() {
    if !have_tmux("the_neighbour_row_shows_three_previews_and_enter_takes_one") {
        return;
    }
    let t = Tmux::new("neighbours");
    let file = pattern_file(t.dir.path());
    t.start(&file);
    t.wait_for("the editor", |s| s.contains("rule stack"));
    t.keys(&["j", "Enter", "j", "n"]);
    let row = t.wait_for("the three neighbours", |s| {
        s.contains("count = 7")
            && s.contains("count = 8")
            && s.contains("count = 9")
            && !s.contains("building")
            && !s.contains("checking")
    });
    assert!(!row.contains("count = 6"), "three at 80 × 24:\n{row}");
    assert!(row.contains("▶ now ◀"), "{row}");
    // three previews side by side: braille in each third of the screen
    let lines: Vec<&str> = row.lines().collect();
    for third in 0..3 {
        let drawn = lines.iter().any(|l| {
            let c: Vec<char> = l.chars().collect();
            let (a, b) = (third * c.len() / 3, (third + 1) * c.len() / 3);
            c[a..b.min(c.len())]
                .iter()
                .any(|&ch| ('\u{2801}'..='\u{28FF}').contains(&ch))
        });
        assert!(drawn, "no preview in third {third}:\n{row}");
    }
    t.keys(&["Right"]);
    t.wait_for("the choice moved", |s| s.contains("▶ +1 ◀"));
    t.keys(&["Enter"]);
    t.wait_for("count 9 taken", |s| {
        s.contains("×9") && !s.contains("▶") && s.contains("[modified]")
    });
    t.keys(&["u"]);
    t.wait_for("one undo back to 8", |s| {
        s.contains("×8") && !s.contains("[modified]")
    });
    t.keys(&["U", "s"]);
    t.wait_for("the save", |s| s.contains("saved"));
    t.keys(&["q"]);
    t.wait_gone();
    let saved = tessera::pattern::load::load(Some(&file)).unwrap().pattern;
    match &saved.rules[0] {
        tessera::pattern::Rule::Repeat(r) => assert_eq!(r.count, 9),
        r => panic!("{r:?}"),
    }
}
