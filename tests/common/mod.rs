//! Helpers shared by the integration tests: run the binary, make temporary files
//! (here); build tensors, meshes and diagrams ([`build`]); proptest strategies
//! ([`strategies`]); the walk without pruning, as an oracle ([`brute`]).

#![allow(dead_code)] // each test file uses a different subset

pub mod brute;
pub mod build;
pub mod checker;
pub mod strategies;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::atomic::{AtomicUsize, Ordering};

/// One step of a linear congruential generator (Knuth's MMIX constants): a uniform value
/// in `[0, 1)` from the top 53 bits of the new `state`.
pub fn lcg(state: &mut u64) -> f64 {
    *state = state
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    (*state >> 11) as f64 / (1u64 << 53) as f64
}

/// A xorshift generator of numbers in `[0, 1)`, fixed by its seed.
pub fn uniform(seed: u64) -> impl FnMut() -> f64 {
    let mut state = seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1;
    move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// What a run of the binary produced.
pub struct Run {
    pub code: i32,
    pub stdout: String,
    pub stderr: String,
}

/// Runs the `orphanfree` binary from the repository root.
pub fn run(args: &[&str]) -> Run {
    let out = Command::new(env!("CARGO_BIN_EXE_orphanfree"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("the binary runs");
    Run {
        code: out.status.code().expect("exited normally, not by a signal"),
        stdout: String::from_utf8(out.stdout).expect("utf-8 stdout"),
        stderr: String::from_utf8(out.stderr).expect("utf-8 stderr"),
    }
}

/// A path as the `&str` argument the binary takes.
pub fn s(path: &Path) -> &str {
    path.to_str().expect("a UTF-8 path")
}

/// Checks the bad-input contract of one run: exit 2, nothing on stdout, one line on
/// stderr starting `error: ` that contains every `needle`, and no panic.
pub fn assert_rejected(args: &[&str], needles: &[&str]) {
    let r = run(args);
    assert_eq!(r.code, 2, "{args:?}: {}", r.stderr);
    assert!(r.stdout.is_empty(), "stdout: {}", r.stdout);
    assert_eq!(r.stderr.lines().count(), 1, "one line: {}", r.stderr);
    assert!(r.stderr.starts_with("error: "), "{}", r.stderr);
    for needle in needles {
        assert!(r.stderr.contains(needle), "{needle:?} not in {}", r.stderr);
    }
    assert!(!r.stderr.contains("panicked"), "{}", r.stderr);
}

/// A shipped example.
pub fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("examples").join(name)
}

/// A fresh directory in the temp directory.
pub fn temp_dir() -> PathBuf {
    static COUNTER: AtomicUsize = AtomicUsize::new(0);
    let dir = std::env::temp_dir().join(format!(
        "orphanfree-cli-{}-{}",
        std::process::id(),
        COUNTER.fetch_add(1, Ordering::Relaxed)
    ));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Writes `text` to a fresh file in the temp directory.
pub fn temp_file(name: &str, text: &str) -> PathBuf {
    let path = temp_dir().join(name);
    std::fs::write(&path, text).unwrap();
    path
}

/// What a run under [`run_bounded`] produced, and what it cost.
pub struct Bounded {
    pub code: i32,
    pub stdout: String,
    pub stderr: String,
    /// The largest resident set seen while polling, in KiB (Linux; 0 elsewhere).
    pub peak_kib: u64,
    pub seconds: f64,
}

/// The resident set size of a running process in KiB, from `/proc` (Linux only).
fn rss_kib(pid: u32) -> Option<u64> {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).ok()?;
    let line = status.lines().find(|l| l.starts_with("VmRSS:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

/// Runs the binary like [`run`], polling its memory every few milliseconds; kills it
/// and panics (naming `args`) when it holds more than `max_mib` MiB or runs longer
/// than `max_seconds`. So a test of a resource bound fails instead of exhausting the
/// machine.
pub fn run_bounded(args: &[&str], max_mib: u64, max_seconds: f64) -> Bounded {
    use std::io::Read;
    use std::process::Stdio;
    let start = std::time::Instant::now();
    let mut child = Command::new(env!("CARGO_BIN_EXE_orphanfree"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary runs");
    let drain = |mut pipe: Box<dyn Read + Send>| {
        std::thread::spawn(move || {
            let mut bytes = Vec::new();
            pipe.read_to_end(&mut bytes).expect("the pipe reads");
            String::from_utf8(bytes).expect("utf-8 output")
        })
    };
    let stdout = drain(Box::new(child.stdout.take().expect("piped stdout")));
    let stderr = drain(Box::new(child.stderr.take().expect("piped stderr")));
    let mut peak_kib = 0;
    let status = loop {
        if let Some(status) = child.try_wait().expect("the child can be waited for") {
            break status;
        }
        peak_kib = peak_kib.max(rss_kib(child.id()).unwrap_or(0));
        let seconds = start.elapsed().as_secs_f64();
        if peak_kib > max_mib * 1024 || seconds > max_seconds {
            child.kill().expect("the child can be killed");
            let _ = child.wait();
            panic!(
                "{args:?}: over its bound ({} MiB after {seconds:.1} s; bound {max_mib} MiB, {max_seconds} s)",
                peak_kib / 1024
            );
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    };
    Bounded {
        code: status
            .code()
            .unwrap_or_else(|| panic!("{args:?}: killed by a signal ({status})")),
        stdout: stdout.join().expect("stdout thread"),
        stderr: stderr.join().expect("stderr thread"),
        peak_kib,
        seconds: start.elapsed().as_secs_f64(),
    }
}
