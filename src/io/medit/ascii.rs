//! The ASCII reader: a stream of whitespace-separated tokens (numbers may span lines),
//! `#` comments to the end of the line, keywords compared case-insensitively.

use super::error::{MeditError, MeditProblem, Place};
use super::keywords;
use super::records::{Contents, Source};

/// Tokens of an ASCII Medit file, each with its line.
pub(super) struct Ascii<'a> {
    bytes: &'a [u8],
    /// The start of the next token (or the end): blanks and comments are skipped eagerly.
    pos: usize,
    /// The line of `pos`, from 1.
    line: usize,
    /// The line of the last token read (where the file ends, for errors at the end).
    last_line: usize,
    keyword: Option<&'static str>,
}

impl<'a> Ascii<'a> {
    fn new(bytes: &'a [u8]) -> Self {
        let mut s = Ascii {
            bytes,
            pos: 0,
            line: 1,
            last_line: 1,
            keyword: None,
        };
        s.skip_blanks();
        s
    }

    /// Moves past whitespace and comments.
    fn skip_blanks(&mut self) {
        while let Some(&b) = self.bytes.get(self.pos) {
            if b == b'#' {
                while self.bytes.get(self.pos).is_some_and(|&b| b != b'\n') {
                    self.pos += 1;
                }
            } else if b.is_ascii_whitespace() {
                if b == b'\n' {
                    self.line += 1;
                }
                self.pos += 1;
            } else {
                break;
            }
        }
    }

    /// The next token, `None` at the end of the file.
    fn token(&mut self) -> Option<&'a [u8]> {
        let start = self.pos;
        while self
            .bytes
            .get(self.pos)
            .is_some_and(|&b| !b.is_ascii_whitespace() && b != b'#')
        {
            self.pos += 1;
        }
        let token = &self.bytes[start..self.pos];
        if !token.is_empty() {
            self.last_line = self.line;
        }
        self.skip_blanks();
        (!token.is_empty()).then_some(token)
    }

    /// The next token as text, or the error for `what` at the end of the file.
    fn expect(&mut self, what: &dyn Fn() -> String) -> Result<(Place, String), MeditError> {
        let place = self.place();
        match self.token() {
            Some(token) => Ok((place, shown(token))),
            None => {
                let end = Place::Line(self.last_line);
                Err(self.error(end, MeditProblem::Truncated { expected: what() }))
            }
        }
    }

    /// A parsed token, or "expected `kind` (`what`), found ..." at its line.
    fn number<T: std::str::FromStr>(&mut self, kind: &str, what: &dyn Fn() -> String) -> Result<T, MeditError> {
        let (place, text) = self.expect(what)?;
        text.parse().map_err(|_| {
            let problem = MeditProblem::Unexpected {
                expected: format!("{kind} ({})", what()),
                found: quoted(&text),
            };
            self.error(place, problem)
        })
    }
}

/// A token for messages: lossy UTF-8, at most 40 characters.
fn shown(token: &[u8]) -> String {
    let text = String::from_utf8_lossy(token);
    match text.char_indices().nth(40) {
        Some((cut, _)) => format!("{}...", &text[..cut]),
        None => text.into_owned(),
    }
}

fn quoted(text: &str) -> String {
    format!("'{text}'")
}

impl Source for Ascii<'_> {
    fn place(&self) -> Place {
        Place::Line(self.line)
    }

    fn keyword(&self) -> Option<&'static str> {
        self.keyword
    }

    fn count(&mut self, what: &dyn Fn() -> String) -> Result<u64, MeditError> {
        self.number("a non-negative integer", what)
    }

    fn header_int(&mut self, what: &dyn Fn() -> String) -> Result<i64, MeditError> {
        self.number("an integer", what)
    }

    fn int(&mut self, what: &dyn Fn() -> String) -> Result<i64, MeditError> {
        self.number("an integer", what)
    }

    fn real(&mut self, what: &dyn Fn() -> String) -> Result<f64, MeditError> {
        let (place, text) = self.expect(what)?;
        // Fortran writes exponents as `1.5D+03`
        let numeric = text.starts_with(|c: char| c.is_ascii_digit() || "+-.".contains(c));
        let parsed = if numeric {
            text.replace(['d', 'D'], "e").parse()
        } else {
            text.parse()
        };
        parsed.map_err(|_| {
            let problem = MeditProblem::Unexpected {
                expected: format!("a real number ({})", what()),
                found: quoted(&text),
            };
            self.error(place, problem)
        })
    }

    /// Each token takes at least one byte and one separator.
    fn room(&self, ints: usize, reals: usize) -> u64 {
        let left = (self.bytes.len() - self.pos) as u64;
        (left + 1) / (2 * (ints + reals) as u64)
    }
}

/// Reads every keyword of an ASCII file into `contents`, up to `End` or the end of the
/// file (`End` may be missing).
pub(super) fn parse(bytes: &[u8], contents: &mut Contents<'_>) -> Result<(), MeditError> {
    let mut src = Ascii::new(bytes);
    loop {
        let place = src.place();
        let Some(token) = src.token() else {
            return Ok(());
        };
        let text = shown(token);
        let Some(keyword) = keywords::by_name(&text) else {
            let problem = if token[0].is_ascii_alphabetic() {
                MeditProblem::UnknownKeyword { keyword: text }
            } else {
                let found = match src.keyword {
                    Some(k) => format!("{} (does the count of {k} match its records?)", quoted(&text)),
                    None => quoted(&text),
                };
                MeditProblem::Unexpected {
                    expected: "a keyword".into(),
                    found,
                }
            };
            return Err(MeditError::new(Some(place), None, problem));
        };
        src.keyword = Some(keyword.name);
        if !contents.read(&mut src, keyword, place)? {
            return Ok(());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tokens_skip_comments_and_count_lines() {
        let mut s = Ascii::new(b"# header\n  Vertices# trailing\n\n 2 1.5e3\t#x\n-4 ");
        let mut seen = Vec::new();
        while s.bytes.get(s.pos).is_some() {
            let line = s.line;
            let token = s.token().unwrap();
            seen.push((line, shown(token)));
        }
        let expected = [(2, "Vertices"), (4, "2"), (4, "1.5e3"), (5, "-4")];
        assert_eq!(seen, expected.map(|(l, t)| (l, t.to_string())));
        assert_eq!(s.token(), None);
    }

    #[test]
    fn room_bounds_the_records_by_the_bytes_left() {
        let s = Ascii::new(b"1 2 3");
        assert_eq!(s.room(3, 0), 1);
        assert_eq!(s.room(1, 0), 3);
        assert_eq!(s.room(2, 2), 0);
    }

    #[test]
    fn numbers_name_what_was_expected() {
        let mut s = Ascii::new(b"1.5D2 x");
        assert_eq!(s.real(&|| "x of vertex 1".into()).unwrap(), 150.0);
        let e = s.int(&|| "corner 1 of triangle 2".into()).unwrap_err();
        assert_eq!(
            e.to_string(),
            "line 1: expected an integer (corner 1 of triangle 2), found 'x'"
        );
        let e = s.real(&|| "y of vertex 1".into()).unwrap_err();
        assert_eq!(e.to_string(), "line 1: the file ends where y of vertex 1 was expected");
        assert!(shown(&[b'a'; 50]).ends_with("a..."));
    }
}
