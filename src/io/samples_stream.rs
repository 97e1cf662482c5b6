//! Reading a `SAMPLES.json`, `{"samples": [[x, y], ...]}`, in batches and in bounded
//! memory: [`SampleStream`].
//!
//! The stream accepts exactly the files [`super::parse_samples`] accepts, with the same
//! numbers (each decimal becomes the nearest `f64`, as `str::parse` and serde_json's
//! `float_roundtrip` both round correctly), and rejects the rest: unknown or repeated
//! keys, a missing `samples`, a number beyond the `f64` range, a point without exactly
//! two coordinates, anything after the object. Its syntax errors ([`SamplesSyntax`])
//! carry the line and column (in bytes, from 1) and say what was expected there.
//!
//! The bytes are checked as [`super::Reader`] checks them, and the errors come in the
//! same order as when the whole file is read first: the size limit and the bytes no
//! JSON text has, then invalid UTF-8, then syntax. To keep that order, a stream that
//! meets a syntax error reads (and discards) the rest of its input before reporting it.
//!
//! Memory: a 64 KiB read buffer, one batch of points ([`SampleStream::BATCH`] by
//! default, 1 MiB), and the current number's text.

use super::read::{Scan, Stop, NOT_UTF8};
use super::IoError;
use std::fmt;
use std::io::Read;
use std::path::{Path, PathBuf};

/// What is wrong at a line and column of a samples file ([`IoError::Samples`]).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum SamplesSyntax {
    /// A byte (`None`: the end of the input) where `expected` must be.
    Expected {
        /// What may come here, in words.
        expected: &'static str,
        /// What came instead.
        found: Option<u8>,
    },
    /// A key other than `samples` (its decoded text, at most 64 bytes of its source).
    UnknownKey(String),
    /// A second `samples` key.
    DuplicateSamples,
    /// The object ends without a `samples` key.
    MissingSamples,
    /// A key that is not a valid JSON string (a bad escape, a lone surrogate, a raw
    /// control character).
    InvalidKey,
    /// A token that starts like a number but is not a JSON number.
    InvalidNumber(String),
    /// A JSON number whose magnitude rounds beyond the largest `f64`.
    OutOfRange(String),
    /// A point with a number of coordinates other than two (`found` is 3 for "more").
    Coordinates {
        /// The sample's index.
        sample: usize,
        /// How many coordinates it has (3 meaning three or more).
        found: usize,
    },
}

impl fmt::Display for SamplesSyntax {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SamplesSyntax::Expected { expected, found } => {
                write!(f, "expected {expected}, found ")?;
                match found {
                    None => write!(f, "the end of the input"),
                    Some(b) if b.is_ascii_graphic() => write!(f, "`{}`", *b as char),
                    Some(b) => write!(f, "byte {b:#04x}"),
                }
            }
            SamplesSyntax::UnknownKey(k) => write!(f, "unknown field `{k}`, expected `samples`"),
            SamplesSyntax::DuplicateSamples => write!(f, "duplicate field `samples`"),
            SamplesSyntax::MissingSamples => write!(f, "missing field `samples`"),
            SamplesSyntax::InvalidKey => write!(f, "invalid string as a key (bad escape or control character)"),
            SamplesSyntax::InvalidNumber(s) => write!(f, "invalid number `{s}`"),
            SamplesSyntax::OutOfRange(s) => write!(f, "number out of the f64 range: `{s}`"),
            SamplesSyntax::Coordinates { sample, found: 3 } => {
                write!(f, "sample {sample} has more than 2 coordinates, expected [x, y]")
            }
            SamplesSyntax::Coordinates { sample, found } => {
                write!(f, "sample {sample} has {found} coordinates, expected [x, y]")
            }
        }
    }
}

/// Where the parser is.
#[derive(Clone, Copy, PartialEq, Eq)]
enum State {
    /// Before the opening `{`.
    Start,
    /// Inside the samples array, before the first point.
    First,
    /// Inside the samples array, after a point.
    Next,
    /// Finished (or failed): nothing more to yield.
    Done,
}

/// The samples of a `SAMPLES.json`, read from `R` in batches of at most
/// [`SampleStream::BATCH`] points (see the module docs of `io::samples_stream`). Yields `Ok(batch)` for
/// each non-empty batch in file order, or one `Err` and then nothing. Feed it to
/// [`crate::walk_stream`].
///
/// ```
/// use orphanfree::io::SampleStream;
/// let text = br#"{"samples": [[0.1, 0.2], [0.3, 4e-1]]}"#;
/// let batches: Result<Vec<_>, _> = SampleStream::new(&text[..], "s.json", u64::MAX).collect();
/// assert_eq!(batches?, vec![vec![[0.1, 0.2], [0.3, 0.4]]]);
/// let bad = br#"{"samples": [[0.1, 0.2, 0.3]]}"#;
/// let e = SampleStream::new(&bad[..], "s.json", u64::MAX).next().unwrap().unwrap_err();
/// assert!(e.to_string().contains("line 1 column 23"), "{e}");
/// # Ok::<(), orphanfree::io::IoError>(())
/// ```
pub struct SampleStream<R> {
    input: R,
    path: PathBuf,
    max_bytes: u64,
    batch: usize,
    buf: Box<[u8]>,
    pos: usize,
    len: usize,
    /// Bytes read before `buf[0]`.
    offset: u64,
    line: usize,
    /// The offset of the current line's first byte.
    line_start: u64,
    eof: bool,
    /// The byte check of everything read, and its position.
    scan: Scan,
    /// An incomplete UTF-8 sequence at the end of the bytes read, and where it starts.
    utf8_carry: Vec<u8>,
    utf8_carry_at: Scan,
    /// The first invalid UTF-8 sequence, reported once the input is read.
    utf8_error: Option<Stop>,
    state: State,
    samples: usize,
    token: Vec<u8>,
}

/// Bytes per read (as [`super::Reader`] reads).
const READ: usize = 1 << 16;

impl<R: Read> SampleStream<R> {
    /// Points per batch by default.
    pub const BATCH: usize = 1 << 16;

    /// A stream over `input`, named `path` in errors, refusing ([`IoError::TooLarge`])
    /// more than `max_bytes` bytes.
    pub fn new(input: R, path: impl AsRef<Path>, max_bytes: u64) -> SampleStream<R> {
        SampleStream {
            input,
            path: path.as_ref().to_path_buf(),
            max_bytes,
            batch: Self::BATCH,
            buf: vec![0u8; READ].into_boxed_slice(),
            pos: 0,
            len: 0,
            offset: 0,
            line: 1,
            line_start: 0,
            eof: false,
            scan: Scan::default(),
            utf8_carry: Vec::new(),
            utf8_carry_at: Scan::default(),
            utf8_error: None,
            state: State::Start,
            samples: 0,
            token: Vec::new(),
        }
    }

    /// Yields batches of at most `n` points (at least 1).
    pub fn batch_size(mut self, n: usize) -> SampleStream<R> {
        self.batch = n.max(1);
        self
    }

    /// Reads the next bytes into the buffer (all of it has been consumed); `false` at
    /// the end of the input. Errors: the size limit, a byte no JSON text has, a read
    /// failure.
    fn fill(&mut self) -> Result<bool, IoError> {
        if self.eof {
            return Ok(false);
        }
        self.offset += self.len as u64;
        self.pos = 0;
        self.len = 0;
        let n = loop {
            match self.input.read(&mut self.buf) {
                Ok(n) => break n,
                Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
                Err(source) => {
                    return Err(IoError::Read {
                        path: self.path.clone(),
                        source,
                    })
                }
            }
        };
        if n == 0 {
            self.eof = true;
            if let (Some(&byte), None) = (self.utf8_carry.first(), &self.utf8_error) {
                self.utf8_error = Some(stop_at(self.utf8_carry_at, byte));
            }
            return Ok(false);
        }
        if self.offset + n as u64 > self.max_bytes {
            return Err(IoError::TooLarge {
                path: self.path.clone(),
                limit: self.max_bytes,
            });
        }
        let start = self.scan;
        self.scan.check(&self.buf[..n]).map_err(|stop| stop.error(&self.path))?;
        self.utf8(start, n);
        self.len = n;
        Ok(true)
    }

    /// Validates the `n` bytes just read as UTF-8, continuing the carried sequence;
    /// `start` is their position.
    fn utf8(&mut self, start: Scan, n: usize) {
        if self.utf8_error.is_some() {
            return;
        }
        let (data, at): (Vec<u8>, Scan) = if self.utf8_carry.is_empty() {
            match std::str::from_utf8(&self.buf[..n]) {
                Ok(_) => return,
                Err(_) => (self.buf[..n].to_vec(), start),
            }
        } else {
            let mut data = std::mem::take(&mut self.utf8_carry);
            data.extend_from_slice(&self.buf[..n]);
            (data, self.utf8_carry_at)
        };
        if let Err(e) = std::str::from_utf8(&data) {
            let (valid, rest) = data.split_at(e.valid_up_to());
            let mut here = at;
            here.advance(valid);
            match e.error_len() {
                None => {
                    self.utf8_carry = rest.to_vec();
                    self.utf8_carry_at = here;
                }
                Some(_) => self.utf8_error = Some(stop_at(here, rest[0])),
            }
        }
    }

    /// The next byte, not consumed; `None` at the end of the input.
    fn peek(&mut self) -> Result<Option<u8>, IoError> {
        if self.pos == self.len && !self.fill()? {
            return Ok(None);
        }
        Ok(Some(self.buf[self.pos]))
    }

    /// The next byte after whitespace, not consumed.
    fn peek_token(&mut self) -> Result<Option<u8>, IoError> {
        loop {
            match self.peek()? {
                Some(b'\n') => {
                    self.pos += 1;
                    self.line += 1;
                    self.line_start = self.offset + self.pos as u64;
                }
                Some(b' ' | b'\t' | b'\r') => self.pos += 1,
                other => return Ok(other),
            }
        }
    }

    /// The error `what` at the current byte.
    fn syntax(&self, what: SamplesSyntax) -> IoError {
        let at = self.offset + self.pos as u64;
        IoError::Samples {
            path: self.path.clone(),
            line: self.line,
            column: (at - self.line_start + 1) as usize,
            syntax: what,
        }
    }

    /// Consumes the byte `want` after whitespace, or fails saying `expected`.
    fn expect(&mut self, want: u8, expected: &'static str) -> Result<(), IoError> {
        match self.peek_token()? {
            Some(b) if b == want => {
                self.pos += 1;
                Ok(())
            }
            found => Err(self.syntax(SamplesSyntax::Expected { expected, found })),
        }
    }

    /// Reads a key (after whitespace), which must be `samples`. Errors: another key, or
    /// one that is not a JSON string (decoded by serde_json, as the whole-file reader).
    fn key(&mut self, expected: &'static str) -> Result<(), IoError> {
        if self.peek_token()? != Some(b'"') {
            let found = self.peek()?;
            return Err(self.syntax(SamplesSyntax::Expected { expected, found }));
        }
        let (line, line_start, at) = (self.line, self.line_start, self.pos);
        let here = |s: &Self, what| IoError::Samples {
            path: s.path.clone(),
            line,
            column: (s.offset + at as u64 - line_start + 1) as usize,
            syntax: what,
        };
        let mut raw = vec![b'"'];
        self.pos += 1;
        let mut escaped = false;
        let mut long = false;
        loop {
            let Some(b) = self.peek()? else {
                return Err(self.syntax(SamplesSyntax::Expected {
                    expected: "the end of the key `\"`",
                    found: None,
                }));
            };
            self.pos += 1;
            if raw.len() < 64 {
                raw.push(b);
            } else {
                long = true;
            }
            if escaped {
                escaped = false;
            } else if b == b'\\' {
                escaped = true;
            } else if b == b'"' {
                break;
            }
        }
        if long {
            let shown = String::from_utf8_lossy(&raw[1..]).into_owned();
            return Err(here(self, SamplesSyntax::UnknownKey(format!("{shown}..."))));
        }
        match serde_json::from_slice::<String>(&raw) {
            Ok(k) if k == "samples" => Ok(()),
            Ok(k) => Err(here(self, SamplesSyntax::UnknownKey(k))),
            Err(_) => Err(here(self, SamplesSyntax::InvalidKey)),
        }
    }

    /// `{"samples": [` up to the first point.
    fn header(&mut self) -> Result<(), IoError> {
        self.expect(b'{', "`{` (the file must be one JSON object)")?;
        if self.peek_token()? == Some(b'}') {
            return Err(self.syntax(SamplesSyntax::MissingSamples));
        }
        self.key("the key \"samples\" or `}`")?;
        self.expect(b':', "`:` after the key")?;
        self.expect(b'[', "`[` (samples are an array of points [x, y])")
    }

    /// After the samples array: `}` and the end of the input.
    fn tail(&mut self) -> Result<(), IoError> {
        match self.peek_token()? {
            Some(b'}') => self.pos += 1,
            Some(b',') => {
                self.pos += 1;
                let at_key = self.peek_token()?;
                if at_key == Some(b'"') {
                    let (line, line_start, pos) = (self.line, self.line_start, self.pos);
                    self.key("a key")?;
                    (self.line, self.line_start, self.pos) = (line, line_start, pos);
                    return Err(self.syntax(SamplesSyntax::DuplicateSamples));
                }
                return Err(self.syntax(SamplesSyntax::Expected {
                    expected: "a key after `,`",
                    found: at_key,
                }));
            }
            found => {
                return Err(self.syntax(SamplesSyntax::Expected {
                    expected: "`,` or `}` after the samples",
                    found,
                }))
            }
        }
        match self.peek_token()? {
            None => Ok(()),
            found => Err(self.syntax(SamplesSyntax::Expected {
                expected: "the end of the input after the object",
                found,
            })),
        }
    }

    /// One coordinate (after whitespace).
    fn number(&mut self) -> Result<f64, IoError> {
        let start = self.peek_token()?;
        if !matches!(start, Some(b'-' | b'0'..=b'9')) {
            return Err(self.syntax(SamplesSyntax::Expected {
                expected: "a number",
                found: start,
            }));
        }
        let (line, line_start, at) = (self.line, self.line_start, self.offset + self.pos as u64);
        let here = |s: &Self, what| IoError::Samples {
            path: s.path.clone(),
            line,
            column: (at - line_start + 1) as usize,
            syntax: what,
        };
        self.token.clear();
        while let Some(b) = self.peek()? {
            if !matches!(b, b'0'..=b'9' | b'-' | b'+' | b'.' | b'e' | b'E') {
                break;
            }
            self.token.push(b);
            self.pos += 1;
        }
        let text = std::str::from_utf8(&self.token).expect("ASCII digits and signs: this is a bug in orphanfree");
        if !is_json_number(&self.token) {
            return Err(here(self, SamplesSyntax::InvalidNumber(text.to_string())));
        }
        let x: f64 = text
            .parse()
            .expect("a JSON number is a Rust float literal: this is a bug in orphanfree");
        if !x.is_finite() {
            return Err(here(self, SamplesSyntax::OutOfRange(text.to_string())));
        }
        Ok(x)
    }

    /// One point `[x, y]` (its `[` is next after whitespace).
    fn point(&mut self) -> Result<[f64; 2], IoError> {
        self.expect(b'[', "`[` (a point [x, y])")?;
        let sample = self.samples;
        let mut xy = [0.0; 2];
        for (k, slot) in xy.iter_mut().enumerate() {
            if self.peek_token()? == Some(b']') {
                return Err(self.syntax(SamplesSyntax::Coordinates { sample, found: k }));
            }
            *slot = self.number()?;
            if k == 0 {
                if self.peek_token()? == Some(b']') {
                    return Err(self.syntax(SamplesSyntax::Coordinates { sample, found: 1 }));
                }
                self.expect(b',', "`,` between the coordinates")?;
            }
        }
        match self.peek_token()? {
            Some(b']') => {
                self.pos += 1;
                Ok(xy)
            }
            Some(b',') => Err(self.syntax(SamplesSyntax::Coordinates { sample, found: 3 })),
            found => Err(self.syntax(SamplesSyntax::Expected {
                expected: "`]` after the coordinates",
                found,
            })),
        }
    }

    /// The next batch: up to `batch` points, `None` after the last.
    fn next_batch(&mut self) -> Result<Option<Vec<[f64; 2]>>, IoError> {
        if self.state == State::Start {
            self.header()?;
            self.state = State::First;
        }
        let mut out = Vec::new();
        while self.state != State::Done && out.len() < self.batch {
            let b = self.peek_token()?;
            match (self.state, b) {
                (State::First, Some(b']')) | (State::Next, Some(b']')) => {
                    self.pos += 1;
                    self.tail()?;
                    self.state = State::Done;
                }
                (State::First, _) => {}
                (State::Next, Some(b',')) => {
                    self.pos += 1;
                    if self.peek_token()? == Some(b']') {
                        return Err(self.syntax(SamplesSyntax::Expected {
                            expected: "a point after `,`",
                            found: Some(b']'),
                        }));
                    }
                }
                (_, found) => {
                    return Err(self.syntax(SamplesSyntax::Expected {
                        expected: "`,` or `]` after a point",
                        found,
                    }))
                }
            }
            if self.state != State::Done {
                out.push(self.point()?);
                self.samples += 1;
                self.state = State::Next;
            }
        }
        if self.state == State::Done {
            if let Some(stop) = self.utf8_error.take() {
                return Err(stop.error(&self.path));
            }
        }
        Ok((!out.is_empty()).then_some(out))
    }

    /// The error to report for `e`: reads the rest of the input, whose byte errors
    /// (then invalid UTF-8) come first, as when the whole file is read before parsing.
    fn fail(&mut self, e: IoError) -> IoError {
        let byte_level = matches!(
            e,
            IoError::TooLarge { .. } | IoError::NotJson { .. } | IoError::Read { .. }
        );
        if !byte_level {
            loop {
                match self.fill() {
                    Ok(true) => self.pos = self.len,
                    Ok(false) => break,
                    Err(first) => return first,
                }
            }
            if let Some(stop) = self.utf8_error.take() {
                return stop.error(&self.path);
            }
        }
        e
    }
}

impl<R: Read> Iterator for SampleStream<R> {
    type Item = Result<Vec<[f64; 2]>, IoError>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.state == State::Done {
            return None;
        }
        match self.next_batch() {
            Ok(batch) => batch.map(Ok),
            Err(e) => {
                self.state = State::Done;
                Some(Err(self.fail(e)))
            }
        }
    }
}

/// Where an invalid UTF-8 sequence starts.
fn stop_at(at: Scan, byte: u8) -> Stop {
    Stop {
        line: at.line,
        column: at.column,
        byte,
        reason: NOT_UTF8,
    }
}

/// Whether `s` is a JSON number: `-? (0 | [1-9][0-9]*) (. [0-9]+)? ([eE] [+-]? [0-9]+)?`.
fn is_json_number(s: &[u8]) -> bool {
    let digits = |s: &[u8], i: &mut usize| {
        let from = *i;
        while *i < s.len() && s[*i].is_ascii_digit() {
            *i += 1;
        }
        *i > from
    };
    let mut i = 0;
    if s.first() == Some(&b'-') {
        i += 1;
    }
    match s.get(i) {
        Some(b'0') => i += 1,
        Some(b'1'..=b'9') => {
            digits(s, &mut i);
        }
        _ => return false,
    }
    if s.get(i) == Some(&b'.') {
        i += 1;
        if !digits(s, &mut i) {
            return false;
        }
    }
    if matches!(s.get(i), Some(b'e' | b'E')) {
        i += 1;
        if matches!(s.get(i), Some(b'+' | b'-')) {
            i += 1;
        }
        if !digits(s, &mut i) {
            return false;
        }
    }
    i == s.len()
}
