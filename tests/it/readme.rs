//! What a new user reads and pastes runs as printed: every example of every `--help` and
//! every command of README's shell blocks (with outputs in a temporary directory), where
//! README shows their output printing exactly that; every path README names exists; every
//! picture README shows is what the command README gives for it renders.

use crate::common;
use std::path::{Path, PathBuf};
use std::process::Stdio;
use std::time::{Duration, Instant};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// One command line of a shell example.
#[derive(Debug)]
struct Line {
    env: Vec<(String, String)>,
    args: Vec<String>,
    stdout_to: Option<String>,
}

/// Splits a shell command into words: single and double quotes, a trailing `# comment`
/// (after white space, outside quotes), `VAR=value` prefixes and one `> file`.
fn parse(cmd: &str) -> Line {
    let mut words: Vec<String> = Vec::new();
    let mut cur = String::new();
    let mut started = false;
    let mut quote: Option<char> = None;
    let chars: Vec<char> = cmd.chars().collect();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        match quote {
            Some(q) if c == q => quote = None,
            Some(_) => cur.push(c),
            None if c == '"' || c == '\'' => {
                quote = Some(c);
                started = true;
            }
            None if c == '#' && !started => break,
            None if c.is_whitespace() => {
                if started {
                    words.push(std::mem::take(&mut cur));
                    started = false;
                }
            }
            None => {
                cur.push(c);
                started = true;
            }
        }
        i += 1;
    }
    assert!(quote.is_none(), "unbalanced quotes in {cmd:?}");
    if started {
        words.push(cur);
    }
    let mut env = Vec::new();
    while let Some(w) = words.first() {
        match w.split_once('=') {
            Some((k, v))
                if !k.is_empty() && k.chars().all(|c| c.is_ascii_uppercase() || c == '_') =>
            {
                env.push((k.to_string(), v.to_string()));
                words.remove(0);
            }
            _ => break,
        }
    }
    let mut stdout_to = None;
    if let Some(p) = words.iter().position(|w| w == ">") {
        assert_eq!(p + 2, words.len(), "one file after `>`, at the end: {cmd}");
        stdout_to = Some(words[p + 1].clone());
        words.truncate(p);
    }
    Line {
        env,
        args: words,
        stdout_to,
    }
}

/// The commands of a block of shell text: lines joined across ` \` continuations, a `$ `
/// prompt dropped, comments and blank lines left out. Each comes with the lines printed
/// under it (README's shown output: up to a blank line, a comment or the next command).
fn commands(text: &str) -> Vec<(String, Vec<String>)> {
    let lines: Vec<&str> = text.lines().collect();
    let mut out: Vec<(String, Vec<String>)> = Vec::new();
    let mut i = 0;
    while i < lines.len() {
        let l = lines[i].trim();
        i += 1;
        if l.is_empty() || l.starts_with('#') {
            continue;
        }
        let prompt = l.starts_with("$ ");
        let mut cmd = l.strip_prefix("$ ").unwrap_or(l).to_string();
        while cmd.ends_with('\\') {
            cmd.pop();
            cmd.push(' ');
            let next = lines
                .get(i)
                .unwrap_or_else(|| panic!("a continuation with no next line: {cmd}"));
            cmd.push_str(next.trim());
            i += 1;
        }
        let mut shown = Vec::new();
        if prompt {
            while i < lines.len()
                && !lines[i].trim().is_empty()
                && !lines[i].trim_start().starts_with('#')
                && !lines[i].starts_with("$ ")
            {
                shown.push(lines[i].to_string());
                i += 1;
            }
        }
        out.push((cmd, shown));
    }
    out
}

/// A directory to run examples in: a copy of `examples/`, as a user's checkout has it.
fn workdir() -> tempfile::TempDir {
    let d = tempfile::tempdir().unwrap();
    let ex = d.path().join("examples");
    std::fs::create_dir(&ex).unwrap();
    for e in std::fs::read_dir(Path::new(ROOT).join("examples")).unwrap() {
        let e = e.unwrap();
        std::fs::copy(e.path(), ex.join(e.file_name())).unwrap();
    }
    d
}

/// Runs one example in `dir` as a shell would; returns its standard output. `view` runs on a
/// display: with `--frames` it must exit by itself, without it (an interactive window) it must
/// still be running, without an error, after three seconds.
fn run(cmd: &str, dir: &Path, display: &mut Option<crate::window::Display>) -> String {
    let line = parse(cmd);
    assert_eq!(
        line.args.first().map(String::as_str),
        Some("slerpscope"),
        "not a slerpscope command: {cmd}"
    );
    let mut c = common::bin();
    c.args(&line.args[1..]).current_dir(dir);
    for (k, v) in &line.env {
        c.env(k, v);
    }
    let view = line.args.get(1).map(String::as_str) == Some("view");
    if view {
        let d = display.get_or_insert_with(crate::window::display);
        c.env("DISPLAY", &d.name).env_remove("WAYLAND_DISPLAY");
    }
    c.stdout(Stdio::piped()).stderr(Stdio::piped());
    let mut child = c.spawn().unwrap();
    // the pipes are drained while the command runs, so that a long output cannot block it
    let drain = |r: Option<Box<dyn std::io::Read + Send>>| {
        std::thread::spawn(move || {
            let mut v = Vec::new();
            if let Some(mut r) = r {
                let _ = r.read_to_end(&mut v);
            }
            v
        })
    };
    let out_reader = drain(child.stdout.take().map(|r| Box::new(r) as _));
    let err_reader = drain(child.stderr.take().map(|r| Box::new(r) as _));
    let interactive = view && !line.args.iter().any(|a| a == "--frames");
    let start = Instant::now();
    let limit = if interactive { 3 } else { 300 };
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break Some(s);
        }
        if start.elapsed() > Duration::from_secs(limit) {
            break None;
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    if status.is_none() {
        let _ = child.kill();
    }
    let _ = child.wait();
    let (stdout, stderr) = (out_reader.join().unwrap(), err_reader.join().unwrap());
    let stderr = String::from_utf8_lossy(&stderr);
    match status {
        None if interactive => assert!(
            !stderr.contains("error:"),
            "the viewer failed: {cmd}\n{stderr}"
        ),
        None => panic!("did not finish in {limit} s: {cmd}"),
        Some(s) => assert!(s.success(), "failed: {cmd}\n{stderr}"),
    }
    let stdout = String::from_utf8(stdout).unwrap();
    if let Some(f) = line.stdout_to {
        std::fs::write(dir.join(f), &stdout).unwrap();
    }
    stdout
}

/// The subcommands and the examples their `--help` ends with (after "Examples:" or
/// "Example:", up to a blank line).
fn help_examples() -> Vec<(String, String)> {
    let mut out = Vec::new();
    for sub in [
        "", "sample", "velocity", "render", "plot", "animate", "view", "figures", "bench",
    ] {
        let mut c = common::bin();
        if !sub.is_empty() {
            c.arg(sub);
        }
        let o = c.arg("--help").output().unwrap();
        assert!(o.status.success());
        let text = String::from_utf8(o.stdout).unwrap();
        let at = text
            .find("\nExamples:\n")
            .or_else(|| text.find("\nExample:\n"))
            .unwrap_or_else(|| panic!("`{sub} --help` has no examples"));
        let block: String = text[at + 1..]
            .lines()
            .skip(1)
            .take_while(|l| !l.trim().is_empty())
            .map(|l| format!("{l}\n"))
            .collect();
        out.push((sub.to_string(), block));
    }
    out
}

#[test]
fn every_help_example_runs_as_printed() {
    let dir = workdir();
    let mut display = None;
    let mut ran = 0;
    for (sub, block) in help_examples() {
        // printed as they are typed: a terminal of 80 columns does not wrap them
        for l in block.lines() {
            assert!(
                l.chars().count() <= 80,
                "`{sub} --help`: an example line of {} columns: {l}",
                l.chars().count()
            );
        }
        let cmds = commands(&block);
        assert!(!cmds.is_empty(), "`{sub} --help` shows no command");
        for (cmd, _) in cmds {
            run(&cmd, dir.path(), &mut display);
            ran += 1;
        }
    }
    assert!(ran >= 30, "only {ran} help examples");
}

/// README's shell blocks (```sh … ```) with the line each starts at.
fn readme_blocks() -> Vec<(usize, String)> {
    let readme = std::fs::read_to_string(Path::new(ROOT).join("README.md")).unwrap();
    let mut out = Vec::new();
    let mut cur: Option<(usize, String)> = None;
    for (n, l) in readme.lines().enumerate() {
        match &mut cur {
            None if l.trim_start().starts_with("```sh") => cur = Some((n + 1, String::new())),
            Some(_) if l.trim_start().starts_with("```") => out.extend(cur.take()),
            Some((_, s)) => {
                s.push_str(l);
                s.push('\n');
            }
            None => {}
        }
    }
    out
}

#[test]
fn readme_shell_blocks_run_and_print_what_is_shown() {
    let dir = workdir();
    let mut display = None;
    let mut ran = 0;
    for (at, block) in readme_blocks() {
        for (cmd, shown) in commands(&block) {
            // the set-up block's two commands are what CI itself runs, from a clean clone
            if cmd.starts_with("cargo ") || cmd.starts_with(".ci/install") {
                continue;
            }
            let got = run(&cmd, dir.path(), &mut display);
            if !shown.is_empty() {
                let got: Vec<&str> = got.lines().collect();
                assert_eq!(got, shown, "README line {at}: output differs for {cmd}");
            }
            ran += 1;
        }
    }
    assert!(ran >= 15, "only {ran} README commands");
}

/// The paths README, python/README.md and ARCHITECTURE.md name in backquotes: words with a
/// slash or a file extension, relative to the repository (or to `python/`).
#[test]
fn every_path_the_docs_name_exists() {
    let exts = [
        ".rs", ".toml", ".wgsl", ".py", ".pyi", ".md", ".png", ".csv", ".ttf", ".json",
    ];
    let mut checked = 0;
    for doc in ["README.md", "python/README.md", "ARCHITECTURE.md"] {
        let text = std::fs::read_to_string(Path::new(ROOT).join(doc)).unwrap();
        let mut names: Vec<String> = text
            .split('`')
            .skip(1)
            .step_by(2)
            .map(|s| s.split(':').next().unwrap_or(s).trim().to_string())
            .collect();
        // and the pictures it shows
        for part in text.split("src=\"").skip(1) {
            names.push(part.split('"').next().unwrap().to_string());
        }
        for name in names {
            // build outputs (`target/…`, the web bundle) exist only once something is built
            let pathlike = !name.starts_with("target/")
                && !name.starts_with("web/dist")
                && !name.contains(' ')
                && !name.starts_with('-')
                && !name.contains("://")
                && !name.contains('*')
                && (name.contains('/') || exts.iter().any(|e| name.ends_with(e)))
                && name
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || "/._-".contains(c));
            if !pathlike {
                continue;
            }
            let base = Path::new(ROOT);
            let candidates: Vec<PathBuf> = vec![
                base.join(&name),
                base.join("python").join(&name),
                base.join("crates").join(&name),
                base.join("crates/slerpscope-core").join(&name),
                base.join("crates/slerpscope-render").join(&name),
                base.join("crates/slerpscope-core/src").join(&name),
                base.join("crates/slerpscope-render/src").join(&name),
            ];
            // a bare file name (`squad.rs`) is looked for among the sources
            let bare = !name.contains('/');
            let found = candidates.iter().any(|p| p.exists()) || bare && find_file(base, &name);
            // outputs of the examples (squad.png, plane.gif, …) are not in the tree
            let output = bare
                && [".png", ".svg", ".json", ".csv"]
                    .iter()
                    .any(|e| name.ends_with(e))
                && !name.starts_with("fig-")
                && !name.starts_with("times-");
            assert!(
                found || output,
                "{doc} names `{name}`, which does not exist"
            );
            checked += 1;
        }
    }
    assert!(checked >= 30, "only {checked} paths");
}

fn find_file(dir: &Path, name: &str) -> bool {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return false;
    };
    for e in rd.flatten() {
        let p = e.path();
        let n = e.file_name();
        let n = n.to_string_lossy();
        if n == "target" || n.starts_with('.') {
            continue;
        }
        if n == name || p.is_dir() && find_file(&p, name) {
            return true;
        }
    }
    false
}

/// Every picture README shows is what README's command for it renders today, within the
/// golden threshold after the ±2-level shading noise of this machine's lavapipe
/// ([`common::without_shading_noise`]): the gallery from `slerpscope figures`, the key-times
/// picture from `slerpscope render examples/times-squad-spline.toml`.
#[test]
fn readme_pictures_are_what_their_commands_render() {
    let readme = std::fs::read_to_string(Path::new(ROOT).join("README.md")).unwrap();
    let shown: Vec<String> = readme
        .split("src=\"")
        .skip(1)
        .map(|p| p.split('"').next().unwrap().to_string())
        .collect();
    assert!(shown.len() >= 38, "README shows {} pictures", shown.len());
    let dir = workdir();
    // the commands README gives for them
    assert!(readme.contains("\nslerpscope figures "));
    assert!(readme.contains("\nslerpscope render examples/times-squad-spline.toml \\\n"));
    let o = common::run_in_dir(&["figures", "--out", "figs"], dir.path());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let o = common::run_in_dir(
        &[
            "render",
            "examples/times-squad-spline.toml",
            "--output",
            "figs/times-squad-spline.png",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut worst = (0.0f32, String::new());
    for s in &shown {
        let name = Path::new(s).file_name().unwrap();
        let made = dir.path().join("figs").join(name);
        assert!(
            made.exists(),
            "README shows {s}, which no command of README renders"
        );
        let a = image::open(Path::new(ROOT).join(s)).unwrap().to_rgba8();
        let b = image::open(&made).unwrap().to_rgba8();
        assert_eq!(a.dimensions(), b.dimensions(), "{s}: size");
        let (w, h) = a.dimensions();
        let cleaned = common::without_shading_noise(a.as_raw(), b.as_raw());
        let m = common::flip_mean(a.as_raw(), &cleaned, w, h);
        if m > worst.0 {
            worst = (m, s.clone());
        }
        assert!(
            m < common::FLIP_THRESHOLD,
            "{s} differs from what its command renders today (mean FLIP {m}); look at both, then copy the new one over it"
        );
    }
    eprintln!("worst picture: {} (mean FLIP {})", worst.1, worst.0);
}
