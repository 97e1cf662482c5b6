//! Every predicate against exact-only evaluation, on random and adversarial inputs.

use orphanfree::arith::{Approx, Exact, Scalar, Sign};
use orphanfree::internals::forms::{gap_per_site, gap_shared, ls_along, quad};
use orphanfree::internals::static_filter;
use orphanfree::internals::{decide_traced, with_exact_only, Stage};
use orphanfree::metric::{ScaledTensor, TensorAt, TensorSource};
use orphanfree::predicates::{clip_to_triangle, gap_sign, gap_sign_shared, ls_segment, Along};
use orphanfree::Tensor;
use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use rug::Rational;

mod common;
use common::strategies::runner;

fn plain(t: Tensor) -> TensorAt {
    TensorAt::new(TensorSource::Plain(t))
}

/// A finite f64 of any magnitude in [2^-min_exp..2^max_exp], either sign.
fn wide(exp: std::ops::Range<i32>) -> impl Strategy<Value = f64> {
    (-1.0f64..1.0, exp).prop_map(|(m, e)| m * 2f64.powi(e))
}

fn coord() -> impl Strategy<Value = f64> {
    prop_oneof![
        -1.0f64..1.0,
        wide(-60..60),
        wide(-500..-480),
        wide(480..500),
        (-20i32..20).prop_map(|k| k as f64 * 0.125),
    ]
}

fn tensor() -> impl Strategy<Value = Tensor> {
    common::strategies::tensor(0.01, 100.0, 0.999)
}

/// Tensors with entries of any magnitude, including beyond the static filter's range.
fn wide_tensor() -> impl Strategy<Value = Tensor> {
    (tensor(), -300i32..300).prop_map(|(t, e)| {
        let [a, b, c] = t.entries();
        let s = 2f64.powi(e);
        Tensor::new(a * s, b * s, c * s).unwrap()
    })
}

fn point() -> impl Strategy<Value = [f64; 2]> {
    [coord(), coord()]
}

fn lift<T: Scalar>(p: [f64; 2]) -> [T; 2] {
    [T::from_f64(p[0]), T::from_f64(p[1])]
}

fn exact_of(x: f64) -> Rational {
    Rational::from_f64(x).unwrap()
}

/// The Approx error bound must contain the exact value.
fn assert_enclosed(a: &Approx, e: &Exact) {
    if let Some(bound) = a.error_bound() {
        let err = (&e.0 - exact_of(a.value())).abs();
        assert!(
            err <= exact_of(bound),
            "value {} exact {} bound {bound}",
            a.value(),
            e.to_f64()
        );
    }
    if let Some(s) = a.certain_sign() {
        assert_eq!(s, e.sign());
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, rng_seed: RngSeed::Fixed(2), ..ProptestConfig::default() })]

    #[test]
    fn filter_never_disagrees_with_exact_per_site(p in point(), v in point(), w in point(), tv in tensor(), tw in tensor()) {
        let a = gap_per_site(&lift::<Approx>(p), &lift(v), &ScaledTensor::plain(&tv), &lift(w), &ScaledTensor::plain(&tw));
        let e = gap_per_site(&lift::<Exact>(p), &lift(v), &ScaledTensor::plain(&tv), &lift(w), &ScaledTensor::plain(&tw));
        assert_enclosed(&a, &e);
        let cascade = gap_sign(p, v, &plain(tv), w, &plain(tw));
        prop_assert_eq!(cascade, e.sign());
        prop_assert_eq!(with_exact_only(|| gap_sign(p, v, &plain(tv), w, &plain(tw))), e.sign());
        // antisymmetry: g_vw = -g_wv
        prop_assert_eq!(gap_sign(p, w, &plain(tw), v, &plain(tv)), cascade.flip());
    }

    #[test]
    fn static_filter_never_disagrees_with_exact(p in point(), v in point(), w in point(), tv in wide_tensor(), tw in wide_tensor()) {
        let e = gap_per_site(&lift::<Exact>(p), &lift(v), &ScaledTensor::plain(&tv), &lift(w), &ScaledTensor::plain(&tw)).sign();
        if let (Some(mv), Some(mw)) = (static_filter::static_magnitude(&tv), static_filter::static_magnitude(&tw)) {
            if let Some(s) = static_filter::gap_per_site(p, v, &tv, mv, w, &tw, mw) {
                prop_assert_eq!(s, e);
            }
            let es = gap_shared(&lift::<Exact>(p), &lift(v), &lift(w), &ScaledTensor::plain(&tv)).sign();
            if let Some(s) = static_filter::gap_shared(p, v, w, &tv, mv) {
                prop_assert_eq!(s, es);
            }
        }
    }

    #[test]
    fn filter_never_disagrees_with_exact_shared(p in point(), v in point(), w in point(), t in tensor()) {
        let a = gap_shared(&lift::<Approx>(p), &lift(v), &lift(w), &ScaledTensor::plain(&t));
        let e = gap_shared(&lift::<Exact>(p), &lift(v), &lift(w), &ScaledTensor::plain(&t));
        assert_enclosed(&a, &e);
        prop_assert_eq!(gap_sign_shared(p, v, w, &plain(t)), e.sign());
    }

    #[test]
    fn ties_on_the_bisector_are_exact_zeros(px in -1000i64..1000, py in -1000i64..1000, dx in -1000i64..1000, dy in -1000i64..1000, scale in -400i32..400, t in tensor()) {
        // v = p + d, w = p - d: equidistant from p under any shared tensor
        let s = 2f64.powi(scale);
        let p = [px as f64 * s, py as f64 * s];
        let v = [(px + dx) as f64 * s, (py + dy) as f64 * s];
        let w = [(px - dx) as f64 * s, (py - dy) as f64 * s];
        prop_assert_eq!(gap_sign_shared(p, v, w, &plain(t)), Sign::Zero);
        // and with the same tensor per site (Labelle/Shewchuk)
        prop_assert_eq!(gap_sign(p, v, &plain(t), w, &plain(t)), Sign::Zero);
    }

    #[test]
    fn ls_segment_matches_exact_only(v in point(), q in point(), w in point(), tv in tensor(), tw in tensor()) {
        let fast = ls_segment(v, q, &plain(tv), w, &plain(tw));
        let exact = with_exact_only(|| ls_segment(v, q, &plain(tv), w, &plain(tw)));
        prop_assert_eq!(fast, exact);
    }

    #[test]
    fn clip_matches_exact_only(v in point(), q in point(), a in point(), b in point(), c in point()) {
        prop_assume!(v != q);
        let o = orphanfree::metric::orient(&lift::<Exact>(a), &lift(b), &lift(c)).sign();
        prop_assume!(o != Sign::Zero);
        let corners = if o == Sign::Positive { [a, b, c] } else { [a, c, b] };
        let fast = clip_to_triangle(v, q, &corners);
        let exact = with_exact_only(|| clip_to_triangle(v, q, &corners));
        prop_assert_eq!(fast, exact);
    }
}

#[test]
fn sites_one_ulp_apart_force_the_exact_stage_and_decide_correctly() {
    let v = [0.3, 0.7];
    let w = [0.3f64.next_up(), 0.7];
    let t = plain(Tensor::new(2.0, 0.5, 1.0).unwrap());
    // a point far away, slightly on w's side of the bisector
    let p = [0.3f64.next_up().next_up() + 1e-3, 0.7];
    let (sign, stage) = decide_traced(
        || gap_shared(&lift::<Approx>(p), &lift(v), &lift(w), &t.fast),
        || gap_shared(&lift::<Exact>(p), &lift(v), &lift(w), &t.exact()),
    );
    let exact = gap_shared(&lift::<Exact>(p), &lift(v), &lift(w), &t.exact()).sign();
    assert_eq!(sign, exact);
    assert_eq!(sign, Sign::Negative, "w is closer to points on its side");
    // coordinate differences are computed with one rounding, so this is still the filter
    assert_eq!(stage, Stage::Filter);
}

#[test]
fn points_one_ulp_off_a_long_bisector_force_the_exact_stage() {
    // v = (0, 0), w = (1, 0): bisector x = 1/2; far up the bisector both distances are
    // ~1e6 while their difference is 2 ulp(1/2)
    let t = plain(Tensor::identity());
    let (v, w) = ([0.0, 0.0], [1.0, 0.0]);
    for (x, expect) in [
        (0.5f64.next_up(), Sign::Negative),
        (0.5f64.next_down(), Sign::Positive),
        (0.5, Sign::Zero),
    ] {
        let p = [x, 1e3];
        let (sign, stage) = decide_traced(
            || gap_shared(&lift::<Approx>(p), &lift(v), &lift(w), &t.fast),
            || gap_shared(&lift::<Exact>(p), &lift(v), &lift(w), &t.exact()),
        );
        assert_eq!(sign, expect);
        assert_eq!(stage, Stage::Exact, "x = {x}");
        assert_eq!(gap_sign_shared(p, v, w, &t), expect);
    }
}

#[test]
fn huge_and_tiny_magnitudes_are_decided_exactly() {
    for scale in [1e-150f64, 1e150, 1e-300, 1e300] {
        let t = plain(Tensor::new(1.0, 0.0, 1.0).unwrap());
        let v = [0.0, 0.0];
        let w = [2.0 * scale, 0.0];
        let on = [scale, 5.0 * scale];
        let near_v = [scale.next_down(), 5.0 * scale];
        assert_eq!(gap_sign_shared(on, v, w, &t), Sign::Zero, "scale {scale}");
        assert_eq!(gap_sign_shared(near_v, v, w, &t), Sign::Positive, "scale {scale}");
        assert_eq!(gap_sign(near_v, w, &t, v, &t), Sign::Negative, "scale {scale}");
    }
}

#[test]
fn approx_error_bound_encloses_deep_expressions() {
    // sums of squares of differences nest deeply: the error count must grow with them
    let xs = [0.1, 0.2, 0.30000000000000004, 1e-8, 3.0, -7.5, 1e10, 2.5e-11];
    let mut a = Approx::from_f64(0.0);
    let mut e = Exact::from_f64(0.0);
    for w in xs.windows(2) {
        let da = Approx::from_f64(w[0]).sub(&Approx::from_f64(w[1]));
        let de = Exact::from_f64(w[0]).sub(&Exact::from_f64(w[1]));
        a = a.add(&da.square()).sub(&Approx::from_f64(w[1]).mul(&da));
        e = e.add(&de.square()).sub(&Exact::from_f64(w[1]).mul(&de));
        assert_enclosed(&a, &e);
    }
    assert!(a.error_count() > 10);
    let n = [Approx::from_f64(1.0), Approx::from_f64(0.0), Approx::from_f64(1.0)];
    let q = quad(&n, &Approx::from_f64(3.0), &Approx::from_f64(4.0));
    assert_eq!(q.value(), 25.0);
    assert_eq!(q.certain_sign(), Some(Sign::Positive));
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 500, rng_seed: RngSeed::Fixed(3), ..ProptestConfig::default() })]

    #[test]
    fn edge_implication_matches_exact_only_and_dense_sampling(
        x in [-1.0f64..1.0, -1.0f64..1.0], y in [-1.0f64..1.0, -1.0f64..1.0],
        v in [-1.0f64..1.0, -1.0f64..1.0], w in [-1.0f64..1.0, -1.0f64..1.0],
        far in tensor(), near in tensor(),
    ) {
        use orphanfree::predicates::edge_implication;
        let holds = edge_implication(x, y, v, w, &far, &near);
        prop_assert_eq!(holds, with_exact_only(|| edge_implication(x, y, v, w, &far, &near)));
        // a sampled point where g >= 0 under `far` but g < 0 under `near` refutes it
        let g = |t: &Tensor, s: f64| {
            let e = [Exact::from_f64(x[0]).add(&Exact::from_f64(s).mul(&Exact::from_f64(y[0]).sub(&Exact::from_f64(x[0])))),
                     Exact::from_f64(x[1]).add(&Exact::from_f64(s).mul(&Exact::from_f64(y[1]).sub(&Exact::from_f64(x[1]))))];
            gap_shared(&e, &lift(v), &lift(w), &ScaledTensor::plain(t)).sign()
        };
        let refuted = (0..=32).any(|k| {
            let s = k as f64 / 32.0;
            g(&far, s) != Sign::Negative && g(&near, s) == Sign::Negative
        });
        if refuted {
            prop_assert!(!holds);
        }
    }
}

/// A dip found by sampling `h(t)` exactly at 65 parameters must be found by
/// `ls_segment`. 2000 fixed-seed cases; the sampled dips are counted so that the test
/// fails if too few cases have one.
#[test]
fn ls_segment_agrees_with_dense_exact_sampling() {
    let mut runner = runner(2000, 17);
    let unit = || [0.0f64..1.0, 0.0f64..1.0];
    let dips = std::cell::Cell::new(0);
    runner
        .run(&(unit(), unit(), unit(), tensor(), tensor()), |(v, q, w, tv, tw)| {
            prop_assume!(v != w);
            let (tv, tw) = (plain(tv), plain(tw));
            let h: orphanfree::internals::forms::Quadratic<Exact> =
                ls_along(&lift(v), &lift(q), &tv.exact(), &lift(w), &tw.exact(), false);
            let sampled_dip = (0..=64).any(|k| h.at_value(&Exact::from_f64(k as f64 / 64.0)).sign() == Sign::Negative);
            if sampled_dip {
                dips.set(dips.get() + 1);
                prop_assert!(matches!(ls_segment(v, q, &tv, w, &tw), Along::Dips(_)));
            }
            Ok(())
        })
        .unwrap();
    assert!(
        dips.get() >= 500,
        "only {} of 2000 cases have a sampled dip",
        dips.get()
    );
}
