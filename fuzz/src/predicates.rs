//! The `predicates` target: every cascade decision against exact-only evaluation and an
//! independent exact oracle, and every `Approx` bound against the exact value.

use crate::num::{ulps, Num, TensorRange, TensorSpec};
use crate::oracle::{assert_encloses, negative_at, rat, NegativeAt};
use crate::{lit, lit2, lit_tensor};
use arbitrary::Arbitrary;
use orphanfree::arith::{Approx, Exact, Scalar, Sign};
use orphanfree::internals::forms::{
    dip_polys, dw_along, edge_side_along, gap_per_site, gap_shared, ls_along, Param, Quadratic,
};
use orphanfree::internals::static_filter;
use orphanfree::internals::{param_exact, with_exact_only};
use orphanfree::metric::{interpolate, lift2, orient, LinearElement, ScaledTensor, TensorAt, TensorSource};
use orphanfree::predicates::{
    clip_to_triangle, dw_piece, edge_implication, gap_sign, gap_sign_shared, ls_segment, point_on_segment_in_triangle,
    Along, AlongSource, AlongTensor, DipAt, ParamSource, ParamValue,
};
use orphanfree::Tensor;
use rug::Rational;
use std::fmt;

/// How one point of the scene is made.
#[derive(Arbitrary, Clone, Copy, Debug)]
pub enum PointSpec {
    /// Two numbers.
    Free(Num, Num),
    /// `(i, j) 2^scale`: a lattice point at the scene's scale (exact mirror images).
    Lattice(i16, i16),
    /// An earlier point (the origin for the first) moved by `dx`, `dy` ulps.
    Ulps {
        /// Which earlier point (modulo how many there are).
        of: u8,
        /// Ulps in x.
        dx: i8,
        /// Ulps in y.
        dy: i8,
    },
    /// The mirror image `2 c - o` of an earlier point `o` about an earlier point `c`,
    /// rounded (exact on a lattice: then `c` is equidistant from `o` and the image
    /// under every shared tensor).
    Mirror {
        /// The centre.
        center: u8,
        /// The point mirrored.
        of: u8,
    },
}

/// The raw input of the `predicates` target.
#[derive(Arbitrary, Clone)]
pub struct PredicateInput {
    /// The exponent of [`PointSpec::Lattice`] points.
    pub scale: i16,
    /// `p, v, w, q, a, b, c`: a query point, two sites, a segment end, a triangle (whose
    /// first edge `a -> b` is also the edge of `edge_implication`).
    pub points: [PointSpec; 7],
    /// Three tensors: `tv`, `tw`, and the third corner tensor of the triangle (one that
    /// is not positive definite is replaced by the identity, after checking
    /// `Tensor::new` on it).
    pub tensors: [TensorSpec; 3],
}

/// A resolved case: finite points and positive definite tensors.
#[derive(Clone, Debug, PartialEq)]
pub struct PredicateCase {
    /// Query point.
    pub p: [f64; 2],
    /// First site.
    pub v: [f64; 2],
    /// Second site.
    pub w: [f64; 2],
    /// Segment end.
    pub q: [f64; 2],
    /// Triangle corners, as given (any orientation).
    pub corners: [[f64; 2]; 3],
    /// Tensors.
    pub tensors: [Tensor; 3],
}

const RANGE: TensorRange = TensorRange {
    shape_exp: 30,
    scale_exp: 1000,
};

impl PredicateInput {
    /// The points, resolved in order (references are to earlier points).
    pub fn points(&self) -> Vec<[f64; 2]> {
        let mut out: Vec<[f64; 2]> = Vec::new();
        let earlier = |out: &Vec<[f64; 2]>, k: u8| {
            if out.is_empty() {
                [0.0, 0.0]
            } else {
                out[k as usize % out.len()]
            }
        };
        let s = crate::num::pow2(self.scale as i32 % 1100);
        for spec in self.points {
            let p = match spec {
                PointSpec::Free(x, y) => [x.value(), y.value()],
                PointSpec::Lattice(i, j) => [i as f64 * s, j as f64 * s],
                PointSpec::Ulps { of, dx, dy } => {
                    let o = earlier(&out, of);
                    [ulps(o[0], dx as i32), ulps(o[1], dy as i32)]
                }
                PointSpec::Mirror { center, of } => {
                    let (c, o) = (earlier(&out, center), earlier(&out, of));
                    [2.0 * c[0] - o[0], 2.0 * c[1] - o[1]]
                }
            };
            out.push(p);
        }
        out
    }

    /// The case, or `None` when a coordinate is not finite.
    pub fn resolve(&self) -> Option<PredicateCase> {
        let pts = self.points();
        if pts.iter().flatten().any(|x| !x.is_finite()) {
            return None;
        }
        let t = self.tensors.map(|s| s.tensor(RANGE).unwrap_or(Tensor::identity()));
        Some(PredicateCase {
            p: pts[0],
            v: pts[1],
            w: pts[2],
            q: pts[3],
            corners: [pts[4], pts[5], pts[6]],
            tensors: t,
        })
    }
}

/// Prints the resolved case as Rust `let` statements (or why it is skipped).
impl fmt::Debug for PredicateInput {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.resolve() {
            Some(c) => {
                writeln!(f, "// orphanfree predicates fuzz case")?;
                for (name, p) in [("p", c.p), ("v", c.v), ("w", c.w), ("q", c.q)] {
                    writeln!(f, "let {name} = {};", lit2(p))?;
                }
                let [a, b, cc] = c.corners;
                writeln!(f, "let corners = [{}, {}, {}];", lit2(a), lit2(b), lit2(cc))?;
                let [t0, t1, t2] = &c.tensors;
                writeln!(
                    f,
                    "let tensors = [{}, {}, {}];",
                    lit_tensor(t0),
                    lit_tensor(t1),
                    lit_tensor(t2)
                )?;
                writeln!(
                    f,
                    "orphanfree_fuzz::predicates::check_case(&PredicateCase {{ p, v, w, q, corners, tensors }});"
                )
            }
            None => {
                let pts: Vec<String> = self.points().into_iter().map(lit2).collect();
                let entries: Vec<String> = self
                    .tensors
                    .iter()
                    .map(|t| {
                        let [a, b, c] = t.entries(RANGE);
                        format!("[{}, {}, {}]", lit(a), lit(b), lit(c))
                    })
                    .collect();
                write!(
                    f,
                    "// skipped (a non-finite coordinate): points [{}], tensor entries [{}]",
                    pts.join(", "),
                    entries.join(", ")
                )
            }
        }
    }
}

/// The fuzz target's body.
pub fn check(input: &PredicateInput) -> bool {
    // tensor validation itself: decided exactly, whatever the entries
    for spec in input.tensors {
        let [a, b, c] = spec.entries(RANGE);
        check_tensor_new(a, b, c);
    }
    let case = input.resolve();
    if let Some(case) = &case {
        check_case(case);
    }
    case.is_some()
}

/// `Tensor::new` accepts exactly the finite entries with `a > 0` and `a c - b^2 > 0`.
pub fn check_tensor_new(a: f64, b: f64, c: f64) {
    let ok = Tensor::new(a, b, c).is_ok();
    assert_eq!(
        ok,
        with_exact_only(|| Tensor::new(a, b, c).is_ok()),
        "Tensor::new({a:?}, {b:?}, {c:?})"
    );
    let expect = [a, b, c].iter().all(|x| x.is_finite()) && a > 0.0 && rat(a) * rat(c) > rat(b) * rat(b);
    assert_eq!(ok, expect, "Tensor::new({a:?}, {b:?}, {c:?}) decided {ok}");
}

fn plain(t: Tensor) -> TensorAt {
    TensorAt::new(TensorSource::Plain(t))
}

/// The triangle counter-clockwise, `None` when degenerate (decided exactly).
fn ccw(corners: [[f64; 2]; 3]) -> Option<[[f64; 2]; 3]> {
    let [a, b, c] = corners;
    match orient(&lift2::<Exact>(a), &lift2(b), &lift2(c)).sign() {
        Sign::Positive => Some([a, b, c]),
        Sign::Negative => Some([a, c, b]),
        Sign::Zero => None,
    }
}

/// Every check on a resolved case.
pub fn check_case(c: &PredicateCase) {
    let [t0, t1, t2] = c.tensors;
    let tri = ccw(c.corners);
    check_orient(c);
    // per-site tensor pairs (Labelle/Shewchuk): two plain, one plain twice, and the
    // piecewise-linear interpolation at each site
    let mut pairs = vec![(plain(t0), plain(t1)), (plain(t0), plain(t0))];
    if let Some(corners) = tri {
        let at = |x: [f64; 2]| {
            TensorAt::new(TensorSource::Interpolated {
                element: LinearElement {
                    corners,
                    tensors: [t0, t1, t2],
                },
                at: x,
            })
        };
        pairs.push((at(c.v), at(c.w)));
    }
    for (tv, tw) in &pairs {
        check_gap_per_site(c, tv, tw);
        check_ls_segment(c, tv, tw);
    }
    // shared tensors (Du/Wang): plain, and interpolated at the query point
    let mut shared = vec![plain(t0), plain(t1)];
    if let Some(corners) = tri {
        shared.push(TensorAt::new(TensorSource::Interpolated {
            element: LinearElement {
                corners,
                tensors: [t0, t1, t2],
            },
            at: c.p,
        }));
    }
    for t in &shared {
        check_gap_shared(c, t);
    }
    if let Some(corners) = tri {
        if c.v != c.q {
            let clip = check_clip(c.v, c.q, &corners);
            check_dw_piece(c, &corners, clip);
        }
    }
    check_edge_implication(c.corners[0], c.corners[1], c.v, c.w, &t0, &t1);
    check_edge_implication(c.corners[0], c.corners[1], c.v, c.w, &t1, &t1);
}

fn check_orient(c: &PredicateCase) {
    let [a, b, cc] = c.corners;
    let fa: Approx = orient(&lift2(a), &lift2(b), &lift2(cc));
    let fe: Exact = orient(&lift2(a), &lift2(b), &lift2(cc));
    assert_encloses("orient", &fa, &fe);
    let fa: [Approx; 2] = edge_side_along(&lift2(a), &lift2(b), &lift2(c.v), &lift2(c.q));
    let fe: [Exact; 2] = edge_side_along(&lift2(a), &lift2(b), &lift2(c.v), &lift2(c.q));
    assert_encloses("edge_side_along o_v", &fa[0], &fe[0]);
    assert_encloses("edge_side_along slope", &fa[1], &fe[1]);
}

/// `w` is the exact mirror image of `v` about `p`: then `p` is equidistant under any
/// shared tensor.
fn mirrored(p: [f64; 2], v: [f64; 2], w: [f64; 2]) -> bool {
    (0..2).all(|k| rat(v[k]) + rat(w[k]) == rat(p[k]) * 2u32)
}

fn same_plain(tv: &TensorAt, tw: &TensorAt) -> bool {
    matches!((&tv.source, &tw.source), (TensorSource::Plain(a), TensorSource::Plain(b)) if a == b)
}

fn check_gap_per_site(c: &PredicateCase, tv: &TensorAt, tw: &TensorAt) {
    let (p, v, w) = (c.p, c.v, c.w);
    let approx: Approx = gap_per_site(&lift2(p), &lift2(v), &tv.fast, &lift2(w), &tw.fast);
    let exact: Exact = gap_per_site(&lift2(p), &lift2(v), &tv.exact(), &lift2(w), &tw.exact());
    assert_encloses("gap_per_site", &approx, &exact);
    for (k, (fa, fe)) in tv.fast.n.iter().zip(tv.exact().n.iter()).enumerate() {
        assert_encloses(&format!("tensor entry {k}"), fa, fe);
    }
    if let (Some(fa), Some(fe)) = (&tv.fast.den, &tv.exact().den) {
        assert_encloses("tensor denominator", fa, fe);
    }
    let e = exact.sign();
    let cascade = gap_sign(p, v, tv, w, tw);
    assert_eq!(cascade, e, "gap_sign against the exact sign");
    assert_eq!(with_exact_only(|| gap_sign(p, v, tv, w, tw)), e, "gap_sign exact-only");
    assert_eq!(gap_sign(p, w, tw, v, tv), e.flip(), "gap_sign antisymmetry");
    if let (TensorSource::Plain(a), Some(ma), TensorSource::Plain(b), Some(mb)) =
        (&tv.source, tv.static_magnitude, &tw.source, tw.static_magnitude)
    {
        if let Some(s) = static_filter::gap_per_site(p, v, a, ma, w, b, mb) {
            assert_eq!(s, e, "static filter gap_per_site");
        }
    }
    if same_plain(tv, tw) && (v == w || mirrored(p, v, w)) {
        assert_eq!(e, Sign::Zero, "equidistant point under one tensor");
    }
    if v == p && matches!(tw.source, TensorSource::Plain(_)) {
        // d_v(p) = 0 <= d_w(p) (an interpolated tensor may be indefinite outside its
        // triangle)
        assert_ne!(e, Sign::Negative, "a site is nearest to itself");
    }
}

fn check_gap_shared(c: &PredicateCase, t: &TensorAt) {
    let (p, v, w) = (c.p, c.v, c.w);
    let approx: Approx = gap_shared(&lift2(p), &lift2(v), &lift2(w), &t.fast);
    let exact: Exact = gap_shared(&lift2(p), &lift2(v), &lift2(w), &t.exact());
    assert_encloses("gap_shared", &approx, &exact);
    let e = exact.sign();
    assert_eq!(gap_sign_shared(p, v, w, t), e, "gap_sign_shared against the exact sign");
    assert_eq!(
        with_exact_only(|| gap_sign_shared(p, v, w, t)),
        e,
        "gap_sign_shared exact-only"
    );
    assert_eq!(gap_sign_shared(p, w, v, t), e.flip(), "gap_sign_shared antisymmetry");
    if let (TensorSource::Plain(a), Some(m)) = (&t.source, t.static_magnitude) {
        if let Some(s) = static_filter::gap_shared(p, v, w, a, m) {
            assert_eq!(s, e, "static filter gap_shared");
        }
    }
    if v == w || mirrored(p, v, w) {
        assert_eq!(e, Sign::Zero, "equidistant point under a shared tensor");
    }
}

fn assert_quadratic_encloses(what: &str, ha: &Quadratic<Approx>, he: &Quadratic<Exact>) {
    assert_encloses(&format!("{what} a"), &ha.a, &he.a);
    assert_encloses(&format!("{what} b"), &ha.b, &he.b);
    assert_encloses(&format!("{what} c"), &ha.c, &he.c);
}

/// Checks an `Along` answer against the exact oracle on `[lo, hi]`.
fn assert_along(what: &str, got: Along, h: &Quadratic<Exact>, lo: &Rational, hi: &Rational) {
    let expect = match negative_at(h, lo, hi) {
        None => Along::Stays,
        Some(NegativeAt::Lower) => Along::Dips(DipAt::Lower),
        Some(NegativeAt::Upper) => Along::Dips(DipAt::Upper),
        Some(NegativeAt::Vertex(_)) => Along::Dips(DipAt::Vertex),
    };
    assert_eq!(got, expect, "{what} against the exact minimum on [{lo}, {hi}]");
}

fn check_ls_segment(c: &PredicateCase, tv: &TensorAt, tw: &TensorAt) {
    let (v, q, w) = (c.v, c.q, c.w);
    let same = same_plain(tv, tw);
    let ha: Quadratic<Approx> = ls_along(&lift2(v), &lift2(q), &tv.fast, &lift2(w), &tw.fast, same);
    let he: Quadratic<Exact> = ls_along(&lift2(v), &lift2(q), &tv.exact(), &lift2(w), &tw.exact(), same);
    assert_quadratic_encloses("ls_along", &ha, &he);
    let unit = |x: f64| Param {
        num: Approx::from_f64(x),
        den: Approx::from_f64(1.0),
    };
    let unit_e = |x: f64| Param {
        num: Exact::from_f64(x),
        den: Exact::from_f64(1.0),
    };
    let pa = dip_polys(&ha, &unit(0.0), &unit(1.0));
    let pe = dip_polys(&he, &unit_e(0.0), &unit_e(1.0));
    for (k, (a, e)) in pa.iter().zip(pe.iter()).enumerate() {
        assert_encloses(&format!("ls dip polynomial {k}"), a, e);
    }
    let got = ls_segment(v, q, tv, w, tw);
    assert_eq!(
        got,
        with_exact_only(|| ls_segment(v, q, tv, w, tw)),
        "ls_segment exact-only"
    );
    assert_along("ls_segment", got, &he, &Rational::new(), &Rational::from(1));
    // the exact h is the difference of the two exact distances along the segment
    if same {
        assert_eq!(he.a.sign(), Sign::Zero, "same tensor: h is affine");
    }
}

/// The exact clip of `[v, q]` to the closed triangle, as parameters `[lo, hi]` and
/// whether an edge line contains the segment.
fn clip_oracle(v: [f64; 2], q: [f64; 2], corners: &[[f64; 2]; 3]) -> Option<(Rational, Rational, bool)> {
    let (mut lo, mut hi) = (Rational::new(), Rational::from(1));
    let mut on_edge = false;
    for k in 0..3 {
        let [ov, slope]: [Exact; 2] =
            edge_side_along(&lift2(corners[k]), &lift2(corners[(k + 1) % 3]), &lift2(v), &lift2(q));
        // o(t) = ov + t slope >= 0
        match slope.sign() {
            Sign::Zero => match ov.sign() {
                Sign::Negative => return None,
                Sign::Zero => on_edge = true,
                Sign::Positive => {}
            },
            s => {
                let root = Rational::from(-&ov.0) / &slope.0;
                if s == Sign::Positive {
                    lo = lo.max(root);
                } else {
                    hi = hi.min(root);
                }
            }
        }
    }
    (lo < hi).then_some((lo, hi, on_edge))
}

/// `clip_to_triangle` against exact-only evaluation and the exact oracle; returns the
/// clip.
fn check_clip(v: [f64; 2], q: [f64; 2], corners: &[[f64; 2]; 3]) -> Option<orphanfree::predicates::Clip> {
    let clip = clip_to_triangle(v, q, corners);
    assert_eq!(
        clip,
        with_exact_only(|| clip_to_triangle(v, q, corners)),
        "clip_to_triangle exact-only"
    );
    let oracle = clip_oracle(v, q, corners);
    match (&clip, &oracle) {
        (None, None) => {}
        (Some(c), Some((lo, hi, on_edge))) => {
            assert_eq!(param_exact(v, q, &c.lo), *lo, "clip lower end");
            assert_eq!(param_exact(v, q, &c.hi), *hi, "clip upper end");
            assert_eq!(c.on_edge, *on_edge, "clip on_edge");
            let mid = Rational::from(lo + hi) / 2u32;
            for t in [lo.clone(), hi.clone(), mid] {
                assert!(
                    point_on_segment_in_triangle(v, q, &ParamValue::Rational(t.clone()), corners),
                    "clip point {t} not in the triangle"
                );
            }
        }
        _ => panic!("clip_to_triangle {clip:?}, exact oracle {oracle:?}"),
    }
    // f64 parameters: inside the triangle exactly when inside the clip
    let mut inside_count = 0;
    for k in 0..=8 {
        let t = k as f64 / 8.0;
        let inside = point_on_segment_in_triangle(v, q, &ParamValue::Float(t), corners);
        assert_eq!(
            inside,
            with_exact_only(|| point_on_segment_in_triangle(v, q, &ParamValue::Float(t), corners)),
            "point_on_segment_in_triangle exact-only at t = {t}"
        );
        inside_count += inside as u32;
        if let Some((lo, hi, _)) = &oracle {
            let expect = *lo <= rat(t) && rat(t) <= *hi;
            assert_eq!(
                inside, expect,
                "point_on_segment_in_triangle at t = {t}, clip [{lo}, {hi}]"
            );
        }
    }
    // empty or a single point: at most that point is inside
    assert!(
        oracle.is_some() || inside_count <= 1,
        "no clip but {inside_count} parameters inside"
    );
    clip
}

/// `dw_piece` on the whole segment and on the clip, with a constant and an interpolated
/// tensor, against exact-only evaluation and the exact oracle.
fn check_dw_piece(c: &PredicateCase, corners: &[[f64; 2]; 3], clip: Option<orphanfree::predicates::Clip>) {
    let (v, q, w) = (c.v, c.q, c.w);
    let [t0, t1, t2] = c.tensors;
    let sources = [
        (AlongSource::Constant(t0), false),
        (
            AlongSource::Linear {
                element: LinearElement {
                    corners: *corners,
                    tensors: [t0, t1, t2],
                },
                v,
                q,
            },
            true,
        ),
    ];
    let mut ranges = vec![(ParamSource::Zero, ParamSource::One)];
    if let Some(clip) = clip {
        ranges.push((clip.lo, clip.hi));
    }
    for (source, linear) in sources {
        let (ha, he) = dw_quadratics(v, q, w, corners, &[t0, t1, t2], linear);
        assert_quadratic_encloses("dw_along", &ha, &he);
        let tensor = AlongTensor::new(source);
        let library = orphanfree::internals::dw_quadratic_exact(v, q, w, &tensor);
        assert_eq!(
            (&library.a, &library.b, &library.c),
            (&he.a, &he.b, &he.c),
            "dw_quadratic_exact"
        );
        for (lo, hi) in &ranges {
            let got = dw_piece(v, q, w, &tensor, lo, hi);
            assert_eq!(
                got,
                with_exact_only(|| dw_piece(v, q, w, &tensor, lo, hi)),
                "dw_piece exact-only"
            );
            assert_along("dw_piece", got, &he, &param_exact(v, q, lo), &param_exact(v, q, hi));
        }
    }
}

/// The Du/Wang quadratic along `[v, q]`, built here from the definitions (constant
/// tensor `t0`, or the interpolation `n0 = N(v)`, `n1 = N(q) - N(v)`).
fn dw_quadratics(
    v: [f64; 2],
    q: [f64; 2],
    w: [f64; 2],
    corners: &[[f64; 2]; 3],
    tensors: &[Tensor; 3],
    linear: bool,
) -> (Quadratic<Approx>, Quadratic<Exact>) {
    fn build<T: Scalar>(
        v: [f64; 2],
        q: [f64; 2],
        w: [f64; 2],
        corners: &[[f64; 2]; 3],
        tensors: &[Tensor; 3],
        linear: bool,
    ) -> Quadratic<T> {
        let (lv, lq, lw) = (lift2::<T>(v), lift2::<T>(q), lift2::<T>(w));
        if linear {
            let n0 = interpolate(corners, tensors, &lv).n;
            let nq = interpolate(corners, tensors, &lq).n;
            let n1 = [nq[0].sub(&n0[0]), nq[1].sub(&n0[1]), nq[2].sub(&n0[2])];
            dw_along(&lv, &lq, &lw, &n0, Some(&n1))
        } else {
            dw_along(&lv, &lq, &lw, &ScaledTensor::<T>::plain(&tensors[0]).n, None)
        }
    }
    (
        build(v, q, w, corners, tensors, linear),
        build(v, q, w, corners, tensors, linear),
    )
}

/// `edge_implication` against exact-only evaluation and the exact oracle: along the
/// edge `g_vw` is affine under a constant tensor, so the implication "`g >= 0` under
/// `far` implies `g >= 0` under `near`" holds iff it holds at the ends of the interval
/// where `g_far >= 0`.
pub fn check_edge_implication(x: [f64; 2], y: [f64; 2], v: [f64; 2], w: [f64; 2], far: &Tensor, near: &Tensor) {
    let holds = edge_implication(x, y, v, w, far, near);
    assert_eq!(
        holds,
        with_exact_only(|| edge_implication(x, y, v, w, far, near)),
        "edge_implication exact-only"
    );
    let g = |t: &Tensor, p: [f64; 2]| -> Rational {
        gap_shared::<Exact>(&lift2(p), &lift2(v), &lift2(w), &ScaledTensor::plain(t)).0
    };
    let (f0, f1, n0, n1) = (g(far, x), g(far, y), g(near, x), g(near, y));
    // g_near at the root s0 = f0 / (f0 - f1) of g_far: n0 + s0 (n1 - n0)
    let near_at_root = || {
        let s0 = Rational::from(&f0 - &f1);
        let s0 = Rational::from(&f0 / &s0);
        s0 * Rational::from(&n1 - &n0) + &n0
    };
    let expect = match (f0 >= 0, f1 >= 0) {
        (true, true) => n0 >= 0 && n1 >= 0,
        (false, false) => true,
        (true, false) => n0 >= 0 && near_at_root() >= 0,
        (false, true) => near_at_root() >= 0 && n1 >= 0,
    };
    assert_eq!(holds, expect, "edge_implication against the exact affine oracle");
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clip_oracle_known_answers() {
        let tri = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]];
        // from (-1, 1/4) to (1, 1/4): inside for x in [0, 3/4], t in [1/2, 7/8]
        let (lo, hi, on_edge) = clip_oracle([-1.0, 0.25], [1.0, 0.25], &tri).unwrap();
        assert_eq!(
            (lo, hi, on_edge),
            (Rational::from((1, 2)), Rational::from((7, 8)), false)
        );
        // along the edge y = 0
        assert!(clip_oracle([-1.0, 0.0], [2.0, 0.0], &tri).unwrap().2);
        // touching the corner (1, 0) only
        assert!(clip_oracle([1.0, -1.0], [1.0, 1.0], &tri).is_none());
    }

    #[test]
    fn a_lattice_mirror_is_an_exact_tie() {
        let c = PredicateCase {
            p: [0.25, 0.5],
            v: [0.75, 0.0],
            w: [-0.25, 1.0],
            q: [1.0, 1.0],
            corners: [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]],
            tensors: [
                Tensor::new(2.0, 0.5, 1.0).unwrap(),
                Tensor::identity(),
                Tensor::identity(),
            ],
        };
        assert!(mirrored(c.p, c.v, c.w));
        check_case(&c);
    }
}
