//! The default preview at 80 × 24, held as a snapshot.

mod common;

#[test]
fn default_preview_80x24() {
    let out = common::tessera()
        .args(["preview", "--width", "80", "--height", "24"])
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    insta::assert_snapshot!(String::from_utf8(out).unwrap());
}

#[test]
fn default_preview_80x24_ascii() {
    let out = common::tessera()
        .args(["preview", "--ascii", "--width", "80", "--height", "24"])
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    insta::assert_snapshot!(String::from_utf8(out).unwrap());
}
