//! The subcommands of the `orphanfree` binary, one module each, and what they share.

pub mod certify;
pub mod check_net;
pub mod dual;
pub mod mesh;
pub mod net;
pub mod render;
pub mod source;
pub mod theorem;
pub mod triangulation;
pub mod walk;

use orphanfree::certify::{certify, Certificate, CertifyOptions};
use orphanfree::io::IoError;
use orphanfree::Diagram;
use serde::Serialize;
use std::io::{IsTerminal, Write};
use std::path::Path;

/// A failure to report as `error: <message>` (exit 2).
pub struct Failure(pub String);

/// The certificate without a progress bar (the commands built on it print their own
/// result only).
pub fn certify_quietly(diagram: &Diagram, max_depth: u32) -> Certificate {
    certify(diagram, &CertifyOptions::default().max_depth(max_depth))
}

/// A number for text output in shortest round-trip form: Rust's `{:?}`, which switches
/// to an exponent for very large and very small magnitudes (`1e-170`, not 170 digits),
/// so the printed value reads back as the same `f64`.
pub fn number(x: f64) -> String {
    format!("{x:?}")
}

/// A witness's competitors for text output: `competitor 1`, followed, when it names
/// other sites for some triangles' tensors, by `(under triangle 3: site 2)`.
pub fn competitors_text(w: &orphanfree::Witness) -> String {
    let mut text = format!("competitor {}", w.competitor);
    if !w.per_triangle.is_empty() {
        let under: Vec<String> = w
            .per_triangle
            .iter()
            .map(|c| format!("under triangle {}: site {}", c.triangle, c.competitor))
            .collect();
        text.push_str(&format!(" ({})", under.join(", ")));
    }
    text
}

/// A rigorous upper bound for text output: [`number`], or `unbounded` with the reason
/// when the bound overflowed the `f64` range (written `null` in JSON).
pub fn bound(x: f64) -> String {
    if x.is_finite() {
        number(x)
    } else {
        "unbounded (the rigorous bound overflows f64: coordinates or tensors too large for a finite bound)".into()
    }
}

/// Prints `value` as one line of JSON on stdout (field order is key order).
pub fn print_json<T: Serialize>(value: &T) -> Result<(), Failure> {
    let text = serde_json::to_string(value).expect("plain structs serialize: this is a bug in orphanfree");
    print_text(&format!("{text}\n"))
}

/// Prints `text` on stdout ([`stdout_written`]).
pub fn print_text(text: &str) -> Result<(), Failure> {
    let mut stdout = std::io::stdout().lock();
    stdout_written(stdout.write_all(text.as_bytes()).and_then(|()| stdout.flush()))
}

/// The outcome of writing to stdout: a closed pipe (`| head`) is the reader's choice,
/// not an error.
pub fn stdout_written(written: std::io::Result<()>) -> Result<(), Failure> {
    match written {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        Err(e) => Err(Failure(format!("cannot write to stdout: {e}"))),
    }
}

/// The message for a file error; library errors get the file name in front.
pub fn io_failure(path: &Path, e: IoError) -> Failure {
    match e {
        IoError::Input(e) => Failure(format!("{}: {e}", path.display())),
        other => Failure(other.to_string()),
    }
}

/// The one progress display of every long subcommand (walk, certify, net, dual, mesh):
/// a status line on stderr, rewritten in place, shown only when stderr is a terminal
/// (nothing at all otherwise) and erased when done (or dropped). Counted work
/// ([`Progress::count`]) shows `what: done/total (p%)` and, once at least 5% is done
/// and 2 seconds have passed, an estimate of the time left; updates are limited to ten
/// a second.
pub struct Progress {
    enabled: bool,
    shown: bool,
    started: std::time::Instant,
    last: Option<std::time::Instant>,
}

/// Width the status line is padded to, so a shorter line hides a longer one.
const STATUS_WIDTH: usize = 100;

impl Progress {
    /// Enabled when stderr is a terminal.
    pub fn on_terminal() -> Progress {
        Progress::on_terminal_if(true)
    }

    /// Enabled when `wanted` and stderr is a terminal.
    pub fn on_terminal_if(wanted: bool) -> Progress {
        Progress {
            enabled: wanted && std::io::stderr().is_terminal(),
            shown: false,
            started: std::time::Instant::now(),
            last: None,
        }
    }

    /// Replaces the status line (a courtesy: a failed write is ignored).
    pub fn show(&mut self, message: &str) {
        if self.enabled {
            let mut stderr = std::io::stderr();
            let _ = write!(stderr, "\r{message:STATUS_WIDTH$}");
            let _ = stderr.flush();
            self.shown = true;
        }
    }

    /// Shows counted work: `what: done/total (p%)`, with the time left once it means
    /// something (see the type's docs); `total` may be unknown.
    pub fn count(&mut self, what: &str, done: u64, total: Option<u64>) {
        if !self.enabled {
            return;
        }
        let now = std::time::Instant::now();
        let finished = total.is_some_and(|t| done >= t);
        if !finished && self.last.is_some_and(|l| now.duration_since(l).as_millis() < 100) {
            return;
        }
        self.last = Some(now);
        let line = status_line(what, done, total, now.duration_since(self.started).as_secs_f64());
        self.show(&line);
    }

    /// Erases the status line.
    pub fn clear(&mut self) {
        if self.shown {
            let mut stderr = std::io::stderr();
            let _ = write!(stderr, "\r{:STATUS_WIDTH$}\r", "");
            let _ = stderr.flush();
            self.shown = false;
        }
    }
}

/// The text of [`Progress::count`] after `elapsed` seconds.
fn status_line(what: &str, done: u64, total: Option<u64>, elapsed: f64) -> String {
    match total {
        Some(total) if total > 0 => {
            let fraction = done as f64 / total as f64;
            let eta = if fraction >= 0.05 && elapsed >= 2.0 && fraction < 1.0 {
                format!(", about {:.0} s left", (elapsed * (1.0 - fraction) / fraction).ceil())
            } else {
                String::new()
            };
            format!("{what}: {done}/{total} ({:.0}%{eta})", 100.0 * fraction)
        }
        _ => format!("{what}: {done}"),
    }
}

impl Drop for Progress {
    fn drop(&mut self) {
        self.clear();
    }
}

#[cfg(test)]
mod tests {
    use super::status_line;

    #[test]
    fn the_time_left_shows_only_once_it_means_something() {
        assert_eq!(status_line("walking", 10, Some(1000), 5.0), "walking: 10/1000 (1%)");
        assert_eq!(status_line("walking", 500, Some(1000), 1.0), "walking: 500/1000 (50%)");
        assert_eq!(
            status_line("walking", 500, Some(1000), 4.0),
            "walking: 500/1000 (50%, about 4 s left)"
        );
        assert_eq!(
            status_line("walking", 1000, Some(1000), 9.0),
            "walking: 1000/1000 (100%)"
        );
        assert_eq!(status_line("net", 7, None, 9.0), "net: 7");
    }
}
