//! The binary reader (libMeshb's `.meshb`/`.solb` layout): an `int32` code word 1 that
//! tells the byte order, an `int32` version 1 to 4 that sets the widths, then keyword
//! records `code, next-keyword position, payload`.
//!
//! | version | reals   | integers | positions |
//! |---------|---------|----------|-----------|
//! | 1       | float32 | int32    | int32     |
//! | 2       | float64 | int32    | int32     |
//! | 3       | float64 | int32    | int64     |
//! | 4       | float64 | int64    | int64     |
//!
//! Keyword codes, the dimension, and a solution's field count and types are `int32` in
//! every version; record counts are integers of the version's width. A position is the
//! byte offset of the next keyword from the start of the file, 0 for none.

use super::error::{MeditError, MeditProblem, Place};
use super::keywords::{self, Role};
use super::records::{Contents, Source};

/// The byte order of a binary file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ByteOrder {
    /// Least significant byte first (what x86 and ARM machines write).
    Little,
    /// Most significant byte first.
    Big,
}

/// The version of a binary file, which sets the widths of its numbers.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BinaryVersion {
    /// `float32` reals, `int32` integers and positions.
    V1,
    /// `float64` reals, `int32` integers and positions.
    V2,
    /// `float64` reals, `int32` integers, `int64` positions.
    V3,
    /// `float64` reals, `int64` integers and positions.
    V4,
}

impl BinaryVersion {
    /// The version number written in the file.
    pub fn number(self) -> i32 {
        match self {
            BinaryVersion::V1 => 1,
            BinaryVersion::V2 => 2,
            BinaryVersion::V3 => 3,
            BinaryVersion::V4 => 4,
        }
    }

    /// The version with this number.
    pub fn from_number(n: i64) -> Option<BinaryVersion> {
        [
            BinaryVersion::V1,
            BinaryVersion::V2,
            BinaryVersion::V3,
            BinaryVersion::V4,
        ]
        .into_iter()
        .find(|v| i64::from(v.number()) == n)
    }

    /// Bytes per real.
    pub fn real_bytes(self) -> usize {
        if self == BinaryVersion::V1 {
            4
        } else {
            8
        }
    }

    /// Bytes per integer (indices, references, counts).
    pub fn int_bytes(self) -> usize {
        if self == BinaryVersion::V4 {
            8
        } else {
            4
        }
    }

    /// Bytes per next-keyword position.
    pub fn position_bytes(self) -> usize {
        if matches!(self, BinaryVersion::V1 | BinaryVersion::V2) {
            4
        } else {
            8
        }
    }
}

/// A binary file being read.
pub(super) struct Binary<'a> {
    bytes: &'a [u8],
    pos: usize,
    order: ByteOrder,
    version: BinaryVersion,
    /// The end of the current keyword: the next keyword's position, or the file's end.
    end: usize,
    keyword: Option<&'static str>,
}

impl<'a> Binary<'a> {
    /// `n` bytes in file order, or "the file ends where `what` was expected".
    fn take<const N: usize>(&mut self, what: &dyn Fn() -> String) -> Result<[u8; N], MeditError> {
        let place = self.place();
        match self.bytes.get(self.pos..self.pos + N) {
            Some(b) => {
                self.pos += N;
                let mut a: [u8; N] = b.try_into().expect("a slice of length N: this is a bug in orphanfree");
                if self.order == ByteOrder::Big {
                    a.reverse();
                }
                Ok(a)
            }
            None => Err(self.error(place, MeditProblem::Truncated { expected: what() })),
        }
    }

    fn i32(&mut self, what: &dyn Fn() -> String) -> Result<i32, MeditError> {
        self.take::<4>(what).map(i32::from_le_bytes)
    }

    fn i64(&mut self, what: &dyn Fn() -> String) -> Result<i64, MeditError> {
        self.take::<8>(what).map(i64::from_le_bytes)
    }

    /// An integer of the version's width.
    fn wide(&mut self, width: usize, what: &dyn Fn() -> String) -> Result<i64, MeditError> {
        if width == 8 {
            self.i64(what)
        } else {
            self.i32(what).map(i64::from)
        }
    }
}

impl Source for Binary<'_> {
    fn place(&self) -> Place {
        Place::Byte(self.pos as u64)
    }

    fn keyword(&self) -> Option<&'static str> {
        self.keyword
    }

    fn count(&mut self, what: &dyn Fn() -> String) -> Result<u64, MeditError> {
        let place = self.place();
        let n = self.wide(self.version.int_bytes(), what)?;
        u64::try_from(n).map_err(|_| {
            let problem = MeditProblem::Unexpected {
                expected: format!("a non-negative integer ({})", what()),
                found: n.to_string(),
            };
            self.error(place, problem)
        })
    }

    fn header_int(&mut self, what: &dyn Fn() -> String) -> Result<i64, MeditError> {
        self.i32(what).map(i64::from)
    }

    fn int(&mut self, what: &dyn Fn() -> String) -> Result<i64, MeditError> {
        self.wide(self.version.int_bytes(), what)
    }

    fn real(&mut self, what: &dyn Fn() -> String) -> Result<f64, MeditError> {
        if self.version == BinaryVersion::V1 {
            // widening is exact
            self.take::<4>(what).map(|b| f64::from(f32::from_le_bytes(b)))
        } else {
            self.take::<8>(what).map(f64::from_le_bytes)
        }
    }

    fn room(&self, ints: usize, reals: usize) -> u64 {
        let record = ints * self.version.int_bytes() + reals * self.version.real_bytes();
        (self.end.saturating_sub(self.pos) / record) as u64
    }
}

/// The byte order told by the code word, if it is 1 in either order.
pub(super) fn byte_order(bytes: &[u8]) -> Option<ByteOrder> {
    match bytes.get(..4)? {
        [1, 0, 0, 0] => Some(ByteOrder::Little),
        [0, 0, 0, 1] => Some(ByteOrder::Big),
        _ => None,
    }
}

/// Reads the header and every keyword of a binary file of byte order `order` (told by
/// [`byte_order`]) into `contents`, up to `End`, a zero next-keyword position, or the end
/// of the file.
pub(super) fn parse(bytes: &[u8], order: ByteOrder, contents: &mut Contents<'_>) -> Result<(), MeditError> {
    let mut src = Binary {
        bytes,
        pos: 4,
        order,
        version: BinaryVersion::V1,
        end: bytes.len(),
        keyword: None,
    };
    let v = src.i32(&|| "the version (an int32 from 1 to 4)".into())?;
    let Some(version) = BinaryVersion::from_number(v.into()) else {
        let problem = MeditProblem::Unexpected {
            expected: "a version from 1 to 4".into(),
            found: v.to_string(),
        };
        return Err(MeditError::new(Some(Place::Byte(4)), None, problem));
    };
    src.version = version;
    while src.pos < bytes.len() {
        let at = src.place();
        src.keyword = None;
        src.end = bytes.len();
        let code = src.i32(&|| "a keyword code".into())?;
        let keyword = keywords::by_code(code);
        src.keyword = keyword.map(|k| k.name);
        let next = next_position(&mut src)?;
        let Some(keyword) = keyword else {
            let problem = MeditProblem::UnknownKeyword {
                keyword: format!("code {code}"),
            };
            return Err(src.error(at, problem));
        };
        src.end = next.unwrap_or(bytes.len());
        let more = match keyword.role {
            // the position steps over payloads that need not be read
            Role::Skip { .. } | Role::Version => true,
            _ => contents.read(&mut src, keyword, at)?,
        };
        let Some(next) = next else {
            return Ok(());
        };
        if !more {
            return Ok(());
        }
        if src.pos > next {
            let problem = MeditProblem::Unexpected {
                expected: format!("the next keyword after the payload, which ends at byte {}", src.pos),
                found: format!("next-keyword position {next}"),
            };
            return Err(src.error(at, problem));
        }
        src.pos = next;
    }
    Ok(())
}

/// The next-keyword position: `None` for 0 (no next keyword); otherwise it must lie
/// after the position itself and within the file.
fn next_position(src: &mut Binary<'_>) -> Result<Option<usize>, MeditError> {
    let place = src.place();
    let width = src.version.position_bytes();
    let next = src.wide(width, &|| "the next-keyword position".into())?;
    if next == 0 {
        return Ok(None);
    }
    let (after, len) = (src.pos, src.bytes.len());
    let problem = match usize::try_from(next) {
        Ok(n) if after <= n && n <= len => return Ok(Some(n)),
        Ok(n) if n > len => MeditProblem::Truncated {
            expected: format!(
                "the rest of the keyword, up to its next-keyword position {n} (the file has {len} bytes)"
            ),
        },
        _ => MeditProblem::Unexpected {
            expected: format!("a next-keyword position after the position field (at least {after}), or 0"),
            found: next.to_string(),
        },
    };
    Err(src.error(place, problem))
}
