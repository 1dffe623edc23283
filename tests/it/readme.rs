//! The README's command-line examples run as written, and where the README shows their
//! output, they print exactly that.

use std::process::Command;

/// Splits a shell line into words (double quotes and backslash-free).
fn words(line: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut cur = String::new();
    let mut quoted = false;
    for ch in line.chars() {
        match ch {
            '"' => quoted = !quoted,
            ' ' if !quoted => {
                if !cur.is_empty() {
                    out.push(std::mem::take(&mut cur));
                }
            }
            c => cur.push(c),
        }
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out
}

#[test]
fn readme_examples_run_and_print_what_is_shown() {
    let readme =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    let lines: Vec<&str> = readme.lines().collect();
    let dir = tempfile::tempdir().unwrap();
    let mut ran = 0;
    let mut i = 0;
    while i < lines.len() {
        if let Some(cmd) = lines[i].strip_prefix("$ slerpscope ") {
            let mut expected = Vec::new();
            let mut j = i + 1;
            while j < lines.len()
                && !lines[j].is_empty()
                && !lines[j].starts_with("```")
                && !lines[j].starts_with('$')
                && !lines[j].starts_with('#')
            {
                expected.push(lines[j]);
                j += 1;
            }
            let out = Command::new(env!("CARGO_BIN_EXE_slerpscope"))
                .args(words(cmd))
                .current_dir(dir.path())
                .output()
                .unwrap();
            assert!(
                out.status.success(),
                "README example failed: {cmd}\n{}",
                String::from_utf8_lossy(&out.stderr)
            );
            if !expected.is_empty() {
                let got = String::from_utf8(out.stdout).unwrap();
                let got: Vec<&str> = got.lines().collect();
                assert_eq!(got, expected, "README output differs for: {cmd}");
            }
            ran += 1;
            i = j;
        } else {
            i += 1;
        }
    }
    assert!(ran >= 5, "found only {ran} examples");
}
