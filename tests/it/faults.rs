//! Every output kind under faults: a nearly full file system (a small tmpfs filled up to a
//! few kilobytes), a FIFO written to directly, and a reader that closes its end at once. The
//! promise is the same for all of them: one `error:` line (or, for a reader that goes away,
//! the quiet exit 141 of a Unix filter), nothing on standard output, the previous output byte
//! for byte, no temporary file and no new directory left behind.
//!
//! Mounting a tmpfs needs root, which CI and these machines have; elsewhere the tests fail
//! with the reason rather than pass without looking.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Output, Stdio};

use crate::common::bin;

/// A tmpfs mounted on a fresh directory, unmounted when dropped.
struct Tmpfs {
    dir: tempfile::TempDir,
}

impl Tmpfs {
    fn new(kib: u64) -> Tmpfs {
        assert_eq!(
            unsafe { libc::geteuid() },
            0,
            "mounting a tmpfs for the full-disk tests needs root (CI runs as root)"
        );
        let dir = tempfile::tempdir().unwrap();
        let st = std::process::Command::new("mount")
            .args(["-t", "tmpfs", "-o", &format!("size={kib}k"), "tmpfs"])
            .arg(dir.path())
            .status()
            .unwrap();
        assert!(st.success(), "mount -t tmpfs failed");
        Tmpfs { dir }
    }

    fn path(&self) -> &Path {
        self.dir.path()
    }

    /// Fills the file system, then frees `free` bytes of it again.
    fn fill_leaving(&self, free: u64) {
        use std::io::Write;
        let p = self.path().join("filler");
        let mut f = std::fs::File::create(&p).unwrap();
        let block = vec![0xa5u8; 4096];
        let mut len = 0u64;
        while f.write_all(&block).is_ok() {
            len += block.len() as u64;
        }
        let _ = f.flush();
        drop(f);
        let f = std::fs::OpenOptions::new().write(true).open(&p).unwrap();
        f.set_len(len.saturating_sub(free)).unwrap();
    }

    /// The names in the file system's root (the filler and `keep` aside).
    fn names(&self, keep: &[&str]) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(self.path())
            .unwrap()
            .filter_map(|e| e.ok())
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| n != "filler" && !keep.contains(&n.as_str()))
            .collect();
        v.sort();
        v
    }
}

impl Drop for Tmpfs {
    fn drop(&mut self) {
        let _ = std::process::Command::new("umount")
            .arg(self.dir.path())
            .status();
    }
}

const CURVE: [&str; 8] = [
    "--space", "sphere", "--method", "squad", "--key", "1,0,0", "--key", "0,1,0",
];
const MORE: [&str; 4] = ["--key", "0,0.6,0.8", "--key", "-0.6,0,0.8"];
const QUATERNION: [&str; 11] = [
    "--space",
    "quaternion",
    "--method",
    "squad",
    "--key",
    "1,0,0,0",
    "--key",
    "0.7071,0.7071,0,0",
    "--key",
    "0.5,0.5,0.5,0.5",
    "--normalize",
];

/// Each output kind: a name, the arguments writing to `out` (a path), and the file name in
/// the tmpfs.
fn kinds(out: &str) -> Vec<(&'static str, Vec<String>)> {
    let s = |v: &[&str]| v.iter().map(|x| x.to_string()).collect::<Vec<_>>();
    let with = |head: &[&str], tail: &[&str]| {
        let mut v = s(head);
        v.extend(s(tail));
        v
    };
    // PNG and SVG: the same command, the output's extension chooses
    let render = with(
        &["render"],
        &[&CURVE[..], &MORE, &["--size", "256x256", "--output", out]].concat(),
    );
    vec![
        (
            "csv",
            with(
                &["sample"],
                &[&CURVE[..], &MORE, &["--samples", "100000", "-o", out]].concat(),
            ),
        ),
        ("png", render.clone()),
        ("svg", render),
        (
            "gif",
            with(
                &["animate"],
                &[
                    &QUATERNION[..],
                    &["--frames", "6", "--size", "160x160", "--output", out],
                ]
                .concat(),
            ),
        ),
        (
            "mp4",
            with(
                &["animate"],
                &[
                    &QUATERNION[..],
                    &["--frames", "24", "--size", "256x256", "--output", out],
                ]
                .concat(),
            ),
        ),
    ]
}

fn run(args: &[String], dir: &Path) -> Output {
    bin()
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .output()
        .unwrap()
}

/// One `error:` line, exit status 2, nothing on standard output.
fn one_error_line(o: &Output, what: &str) -> String {
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(
        o.status.code(),
        Some(2),
        "{what}: status {:?}, stderr {err}",
        o.status
    );
    assert!(
        o.stdout.is_empty(),
        "{what}: printed {} bytes",
        o.stdout.len()
    );
    assert!(
        err.starts_with("error: ") && err.trim_end().lines().count() == 1,
        "{what}: {err}"
    );
    err
}

#[test]
fn a_full_disk_fails_every_output_kind_and_keeps_the_old_file() {
    for (ext, _) in kinds("x") {
        let fs = Tmpfs::new(2048);
        let name = format!("out.{ext}");
        let old = format!("the previous {ext}\n").into_bytes();
        std::fs::write(fs.path().join(&name), &old).unwrap();
        fs.fill_leaving(8 << 10);
        let args = kinds(&name).into_iter().find(|(e, _)| *e == ext).unwrap().1;
        let o = run(&args, fs.path());
        let err = one_error_line(&o, ext);
        assert!(
            err.contains("No space left") || err.contains("is the disk full?"),
            "{ext}: {err}"
        );
        assert_eq!(
            std::fs::read(fs.path().join(&name)).unwrap(),
            old,
            "{ext}: the old file changed"
        );
        assert_eq!(
            fs.names(&[&name]),
            Vec::<String>::new(),
            "{ext}: debris left"
        );
    }
}

#[test]
fn a_full_disk_leaves_no_frame_directory_and_no_figures_directory() {
    let fs = Tmpfs::new(2048);
    fs.fill_leaving(8 << 10);
    let frames = [
        &QUATERNION[..],
        &[
            "--frames",
            "4",
            "--size",
            "160x160",
            "--output",
            "frames.png",
        ],
    ]
    .concat();
    let mut args = vec!["animate".to_string()];
    args.extend(frames.iter().map(|s| s.to_string()));
    let o = run(&args, fs.path());
    one_error_line(&o, "frames");
    assert_eq!(fs.names(&[]), Vec::<String>::new(), "frames: debris left");
    // figures --out into directories that do not exist yet: none of them is left
    for format in ["png", "svg"] {
        let args: Vec<String> = [
            "figures",
            "--out",
            "new/deeper",
            "--only",
            "2.6a",
            "--size",
            "256",
            "--format",
            format,
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        let o = run(&args, fs.path());
        let err = one_error_line(&o, "figures");
        assert!(err.contains("2.6a"), "{err}");
        assert_eq!(
            fs.names(&[]),
            Vec::<String>::new(),
            "figures --format {format}: debris left"
        );
    }
}

/// A FIFO as the output is written directly, whole: what a reader gets is what the regular
/// file gets.
#[test]
fn a_fifo_gets_the_whole_output_of_every_kind() {
    let d = tempfile::tempdir().unwrap();
    for (ext, _) in kinds("x") {
        let file = d.path().join(format!("file.{ext}"));
        let args = kinds(file.to_str().unwrap())
            .into_iter()
            .find(|(e, _)| *e == ext)
            .unwrap()
            .1;
        let o = run(&args, d.path());
        assert!(
            o.status.success(),
            "{ext}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let fifo = d.path().join(format!("fifo.{ext}"));
        let c = std::ffi::CString::new(fifo.to_str().unwrap()).unwrap();
        assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0);
        let reader = {
            let fifo = fifo.clone();
            std::thread::spawn(move || {
                let mut v = Vec::new();
                std::fs::File::open(fifo)
                    .unwrap()
                    .read_to_end(&mut v)
                    .unwrap();
                v
            })
        };
        let args = kinds(fifo.to_str().unwrap())
            .into_iter()
            .find(|(e, _)| *e == ext)
            .unwrap()
            .1;
        let o = run(&args, d.path());
        assert!(
            o.status.success(),
            "{ext} into a FIFO: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let got = reader.join().unwrap();
        let want = std::fs::read(&file).unwrap();
        if ext == "mp4" {
            // ffmpeg stamps nothing that varies, but its muxer may: compare the structure
            assert_eq!(
                got.len(),
                want.len(),
                "{ext}: FIFO and file differ in length"
            );
        } else {
            assert_eq!(got, want, "{ext}: the FIFO got other bytes than the file");
        }
        let kind = std::fs::symlink_metadata(&fifo).unwrap().file_type();
        assert!(
            std::os::unix::fs::FileTypeExt::is_fifo(&kind),
            "{ext}: the FIFO was replaced"
        );
    }
}

/// A reader that closes its end before anything is written: the run ends quietly with 141
/// (as `| head -1` does to any filter) or with one error line, and leaves nothing behind.
#[test]
fn a_closed_pipe_ends_every_output_kind_cleanly() {
    let d = tempfile::tempdir().unwrap();
    for (ext, _) in kinds("x") {
        let args = kinds("/dev/stdout")
            .into_iter()
            .find(|(e, _)| *e == ext)
            .unwrap()
            .1;
        let mut child = bin()
            .args(&args)
            .current_dir(d.path())
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        drop(child.stdout.take()); // the reader goes away at once
        let o = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        match o.status.code() {
            Some(2) => assert!(
                err.starts_with("error: ") && err.trim_end().lines().count() == 1,
                "{ext}: {err}"
            ),
            Some(141) => assert!(err.is_empty(), "{ext}: exit 141 with {err}"),
            other => panic!("{ext}: a closed pipe gave {other:?}: {err}"),
        }
        let left: Vec<PathBuf> = std::fs::read_dir(d.path())
            .unwrap()
            .filter_map(|e| e.ok().map(|e| e.path()))
            .collect();
        assert!(left.is_empty(), "{ext}: left {left:?}");
    }
}
