//! The keyword payloads, read the same way from ASCII and binary files: a [`Source`]
//! yields numbers (tokens or bytes), and [`Contents`] collects and validates what the
//! keywords hold, naming the entity (1-based) and the place of each problem.

use super::error::{MeditError, MeditProblem, Place};
use super::keywords::{Keyword, Role, SolLocation};
use super::model::{check_size, MeditMesh, MeditSol, SolValues};
use crate::Tensor;

/// Numbers read one at a time from a file, ASCII or binary. Every method names what it
/// reads (`what`) for the error, and fails with the place of the item.
pub(super) trait Source {
    /// Where the next item starts.
    fn place(&self) -> Place;
    /// The keyword being read, for errors.
    fn keyword(&self) -> Option<&'static str>;
    /// A record count (`Vertices n`): ASCII, a non-negative integer; binary, an integer of
    /// the version's width.
    fn count(&mut self, what: &dyn Fn() -> String) -> Result<u64, MeditError>;
    /// A small header integer (`Dimension`, the field count and types): ASCII, an
    /// integer; binary, always 32 bits.
    fn header_int(&mut self, what: &dyn Fn() -> String) -> Result<i64, MeditError>;
    /// An integer of a record (an index, a reference).
    fn int(&mut self, what: &dyn Fn() -> String) -> Result<i64, MeditError>;
    /// A real of a record.
    fn real(&mut self, what: &dyn Fn() -> String) -> Result<f64, MeditError>;
    /// The most records of `ints` integers and `reals` reals the rest of the keyword
    /// (binary) or of the file (ASCII) can hold.
    fn room(&self, ints: usize, reals: usize) -> u64;

    /// An error at `place` in the current keyword.
    fn error(&self, place: Place, problem: MeditProblem) -> MeditError {
        MeditError::new(Some(place), self.keyword(), problem)
    }
}

/// A count, checked against the room left for records of this shape.
fn records<S: Source>(src: &mut S, ints: usize, reals: usize) -> Result<usize, MeditError> {
    let place = src.place();
    let count = src.count(&|| "a record count".into())?;
    let at_most = src.room(ints, reals);
    if count > at_most {
        return Err(src.error(place, MeditProblem::CountTooLarge { count, at_most }));
    }
    usize::try_from(count).map_err(|_| src.error(place, MeditProblem::CountTooLarge { count, at_most }))
}

/// Triangles read before the vertices they index (allowed, if unusual): their indices
/// are checked once the vertices are known, at the keyword's place.
#[derive(Default)]
struct Pending {
    place: Option<Place>,
    corners: Vec<[i64; 3]>,
}

/// What the keywords of one file hold, validated as they are read.
pub(super) struct Contents<'m> {
    /// The mesh a solution must match (reading a `.sol`), `None` reading a `.mesh`.
    expected: Option<&'m MeditMesh>,
    dimension: bool,
    vertices: Option<(Vec<[f64; 2]>, Vec<i64>)>,
    triangles: Option<(Pending, Vec<i64>)>,
    sol: Option<MeditSol>,
}

impl<'m> Contents<'m> {
    /// Empty contents; `expected` is the mesh a solution must match.
    pub fn new(expected: Option<&'m MeditMesh>) -> Self {
        Contents {
            expected,
            dimension: false,
            vertices: None,
            triangles: None,
            sol: None,
        }
    }

    /// Reads the payload of `keyword` (its header is consumed). Returns `false` at `End`.
    pub fn read<S: Source>(&mut self, src: &mut S, keyword: &Keyword, at: Place) -> Result<bool, MeditError> {
        let fail = |problem| Err(src.error(at, problem));
        let needs_dimension = matches!(keyword.role, Role::Vertices | Role::Triangles | Role::Sol(_));
        if needs_dimension && !self.dimension {
            return fail(MeditProblem::Unexpected {
                expected: "Dimension 2 before any data".into(),
                found: keyword.name.into(),
            });
        }
        match keyword.role {
            Role::Version => version(src)?,
            Role::Dimension => self.dimension = dimension(src)?,
            Role::Vertices if self.vertices.is_some() => return fail(MeditProblem::Repeated { keyword: keyword.name }),
            Role::Vertices => self.vertices = Some(vertices(src)?),
            Role::Triangles if self.triangles.is_some() => {
                return fail(MeditProblem::Repeated { keyword: keyword.name })
            }
            Role::Triangles => {
                let known = self.vertices.as_ref().map(|(v, _)| v.len());
                let (mut pending, refs) = triangles(src, known)?;
                pending.place = Some(at);
                self.triangles = Some((pending, refs));
            }
            Role::Sol(_) if self.sol.is_some() => {
                return fail(MeditProblem::Unsupported {
                    what: "a second solution keyword: orphanfree reads one metric field per file".into(),
                })
            }
            Role::Sol(location) => self.sol = Some(sol(src, location, self.expected)?),
            Role::End => return Ok(false),
            Role::Skip { counted, ints, reals } => skip(src, counted, ints, reals)?,
            Role::Reject(why) => {
                return fail(MeditProblem::Unsupported {
                    what: format!("keyword {}: {why}", keyword.name),
                })
            }
        }
        Ok(true)
    }

    /// The mesh: `Dimension` and `Vertices` are required, `Triangles` optional.
    pub fn into_mesh(self) -> Result<MeditMesh, MeditError> {
        let missing = |keyword| Err(MeditError::new(None, None, MeditProblem::Missing { keyword }));
        if !self.dimension {
            return missing("Dimension");
        }
        let Some((vertices, vertex_refs)) = self.vertices else {
            return missing("Vertices");
        };
        let (pending, triangle_refs) = self.triangles.unwrap_or_default();
        let mut triangles = Vec::with_capacity(pending.corners.len());
        for (t, corners) in pending.corners.iter().enumerate() {
            let index = |k: usize| checked_index(corners[k], vertices.len(), t + 1);
            match [index(0), index(1), index(2)] {
                [Ok(a), Ok(b), Ok(c)] => triangles.push([a, b, c]),
                [Err(problem), ..] | [_, Err(problem), _] | [.., Err(problem)] => {
                    return Err(MeditError::new(pending.place, Some("Triangles"), problem))
                }
            }
        }
        MeditMesh::with_references(vertices, vertex_refs, triangles, triangle_refs)
    }

    /// The solution: `Dimension` and one solution keyword are required.
    pub fn into_sol(self) -> Result<MeditSol, MeditError> {
        let missing = |keyword| Err(MeditError::new(None, None, MeditProblem::Missing { keyword }));
        if !self.dimension {
            return missing("Dimension");
        }
        match self.sol {
            Some(sol) => Ok(sol),
            None => missing("SolAtVertices or SolAtTriangles"),
        }
    }
}

/// `MeshVersionFormatted v`, `v` in 1 to 4.
fn version<S: Source>(src: &mut S) -> Result<(), MeditError> {
    let place = src.place();
    let v = src.header_int(&|| "the version (1 to 4)".into())?;
    if (1..=4).contains(&v) {
        Ok(())
    } else {
        Err(src.error(place, unexpected("a version from 1 to 4", v)))
    }
}

/// `Dimension d`, only `d = 2`.
fn dimension<S: Source>(src: &mut S) -> Result<bool, MeditError> {
    let place = src.place();
    match src.header_int(&|| "the dimension".into())? {
        2 => Ok(true),
        3 => Err(src.error(
            place,
            MeditProblem::Unsupported {
                what: "Dimension 3: orphanfree reads two-dimensional files only (Dimension 2)".into(),
            },
        )),
        d => Err(src.error(place, unexpected("Dimension 2", d))),
    }
}

fn unexpected(expected: &str, found: impl std::fmt::Display) -> MeditProblem {
    MeditProblem::Unexpected {
        expected: expected.into(),
        found: found.to_string(),
    }
}

/// `n`, then `x y ref` n times.
fn vertices<S: Source>(src: &mut S) -> Result<(Vec<[f64; 2]>, Vec<i64>), MeditError> {
    let n = records(src, 1, 2)?;
    let (mut points, mut refs) = (Vec::with_capacity(n), Vec::with_capacity(n));
    for i in 1..=n {
        let mut p = [0.0; 2];
        for (k, axis) in ["x", "y"].into_iter().enumerate() {
            let what = || format!("{axis} of vertex {i}");
            let place = src.place();
            p[k] = src.real(&what)?;
            if !p[k].is_finite() {
                return Err(src.error(place, MeditProblem::NonFinite { item: what() }));
            }
        }
        points.push(p);
        refs.push(src.int(&|| format!("the reference of vertex {i}"))?);
    }
    Ok((points, refs))
}

/// `n`, then `i j k ref` n times; indices checked now if the vertex count is `known`.
fn triangles<S: Source>(src: &mut S, known: Option<usize>) -> Result<(Pending, Vec<i64>), MeditError> {
    let n = records(src, 4, 0)?;
    let (mut corners, mut refs) = (Vec::with_capacity(n), Vec::with_capacity(n));
    for t in 1..=n {
        let mut c = [0i64; 3];
        for (k, slot) in c.iter_mut().enumerate() {
            let place = src.place();
            *slot = src.int(&|| format!("corner {} of triangle {t}", k + 1))?;
            if let Some(nv) = known {
                checked_index(*slot, nv, t).map_err(|problem| src.error(place, problem))?;
            }
        }
        corners.push(c);
        refs.push(src.int(&|| format!("the reference of triangle {t}"))?);
    }
    Ok((Pending { place: None, corners }, refs))
}

/// A 1-based index as a 0-based one.
fn checked_index(index: i64, vertices: usize, triangle: usize) -> Result<usize, MeditProblem> {
    match usize::try_from(index) {
        Ok(i) if (1..=vertices).contains(&i) => Ok(i - 1),
        _ => Err(MeditProblem::IndexOutOfRange {
            triangle,
            index,
            vertices,
        }),
    }
}

/// The solution types of the format: 1 scalar, 3 symmetric matrix.
const SCALAR: i64 = 1;
const SYMMETRIC: i64 = 3;

/// `n`, the field count (1), the type (1 or 3), then the values.
fn sol<S: Source>(src: &mut S, location: SolLocation, expected: Option<&MeditMesh>) -> Result<MeditSol, MeditError> {
    let count_place = src.place();
    let n = src.count(&|| "the number of values".into())?;
    if let Some(mesh) = expected {
        let entities = match location {
            SolLocation::Vertices => mesh.vertices().len(),
            SolLocation::Triangles => mesh.triangles().len(),
        };
        if n != entities as u64 {
            let problem = MeditProblem::CountMismatch {
                keyword: location.keyword(),
                found: n,
                expected: entities,
                entities: location.entities(),
            };
            return Err(src.error(count_place, problem));
        }
    }
    let kind = field_type(src)?;
    let reals = if kind == SCALAR { 1 } else { 3 };
    let at_most = src.room(0, reals);
    if n > at_most {
        return Err(src.error(count_place, MeditProblem::CountTooLarge { count: n, at_most }));
    }
    let n = n as usize; // at most the file's size
    let values = if kind == SCALAR {
        SolValues::Sizes(sizes(src, n, location.entity())?)
    } else {
        SolValues::Tensors(tensors(src, n, location.entity())?)
    };
    MeditSol::new(location, values)
}

/// The field count, which must be 1, and the field's type: [`SCALAR`] or [`SYMMETRIC`].
fn field_type<S: Source>(src: &mut S) -> Result<i64, MeditError> {
    let place = src.place();
    let fields = src.header_int(&|| "the number of fields".into())?;
    if fields != 1 {
        let what = format!("{fields} fields: orphanfree reads exactly one field (the metric), of type 1 or 3");
        return Err(src.error(place, MeditProblem::Unsupported { what }));
    }
    let place = src.place();
    let kind = src.header_int(&|| "the field type (1 or 3)".into())?;
    match kind {
        SCALAR | SYMMETRIC => Ok(kind),
        2 | 4 => {
            let what = format!(
                "field type {kind} ({}): a metric is type 1 (a size h) or 3 (a symmetric tensor m11 m12 m22)",
                if kind == 2 { "a vector" } else { "a full matrix" }
            );
            Err(src.error(place, MeditProblem::Unsupported { what }))
        }
        _ => Err(src.error(place, unexpected("field type 1 (size) or 3 (symmetric tensor)", kind))),
    }
}

/// `n` sizes `h`, each checked.
fn sizes<S: Source>(src: &mut S, n: usize, entity: &str) -> Result<Vec<f64>, MeditError> {
    let mut sizes = Vec::with_capacity(n);
    for i in 1..=n {
        let what = || format!("size at {entity} {i}");
        let place = src.place();
        let h = src.real(&what)?;
        check_size(h, what).map_err(|problem| src.error(place, problem))?;
        sizes.push(h);
    }
    Ok(sizes)
}

/// `n` tensors `m11 m12 m22`, each checked positive definite.
fn tensors<S: Source>(src: &mut S, n: usize, entity: &str) -> Result<Vec<Tensor>, MeditError> {
    let mut tensors = Vec::with_capacity(n);
    for i in 1..=n {
        let place = src.place();
        let mut m = [0.0; 3];
        for (k, name) in ["m11", "m12", "m22"].into_iter().enumerate() {
            m[k] = src.real(&|| format!("{name} of the tensor at {entity} {i}"))?;
        }
        let item = || format!("tensor at {entity} {i}");
        let tensor = Tensor::named(m[0], m[1], m[2], item).map_err(|e| {
            let problem = match e {
                crate::InputError::NonFinite { item } => MeditProblem::NonFinite { item },
                _ => MeditProblem::NotPositiveDefinite {
                    item: item(),
                    entries: m,
                },
            };
            src.error(place, problem)
        })?;
        tensors.push(tensor);
    }
    Ok(tensors)
}

/// Reads and discards a skipped keyword's payload, checking that it holds numbers.
fn skip<S: Source>(src: &mut S, counted: bool, ints: usize, reals: usize) -> Result<(), MeditError> {
    let n = if counted { records(src, ints, reals)? } else { 1 };
    for r in 1..=n {
        for k in 1..=ints {
            src.int(&|| format!("integer {k} of record {r}"))?;
        }
        for k in 1..=reals {
            src.real(&|| format!("real {k} of record {r}"))?;
        }
    }
    Ok(())
}
