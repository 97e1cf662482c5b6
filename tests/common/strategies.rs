//! Proptest strategies shared by the tests.

use super::build::{t, Kind};
use orphanfree::{Distance, Tensor};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

/// A runner of `cases` cases from a fixed seed (every byte `seed`), for properties whose
/// cases a test counts or whose strategies it builds at run time.
pub fn runner(cases: u32, seed: u8) -> TestRunner {
    TestRunner::new_with_rng(
        Config {
            cases,
            ..Config::default()
        },
        TestRng::from_seed(RngAlgorithm::ChaCha, &[seed; 32]),
    )
}

/// Positive definite tensors `[a, b, c]` with `a, c` in `[lo, hi)` and
/// `b = r sqrt(a c) shrink`, `|r| < 1`: `shrink < 1` keeps them away from singular.
pub fn tensor(lo: f64, hi: f64, shrink: f64) -> impl Strategy<Value = Tensor> {
    (lo..hi, -1.0f64..1.0, lo..hi).prop_map(move |(a, r, c)| t(a, r * (a * c).sqrt() * shrink, c))
}

/// Any point of the half-open unit square.
pub fn unit_point() -> impl Strategy<Value = [f64; 2]> {
    (0.0f64..1.0, 0.0f64..1.0).prop_map(|(x, y)| [x, y])
}

/// Points of the closed unit square on a 1/16 lattice (ties and mesh-edge coincidences
/// are frequent) or anywhere.
pub fn site() -> impl Strategy<Value = [f64; 2]> {
    prop_oneof![
        ((0u32..=16), (0u32..=16)).prop_map(|(i, j)| [i as f64 / 16.0, j as f64 / 16.0]),
        (0.0f64..=1.0, 0.0f64..=1.0).prop_map(|(x, y)| [x, y]),
    ]
}

/// Between 1 and `n - 1` distinct [`site`]s.
pub fn sites(n: usize) -> impl Strategy<Value = Vec<[f64; 2]>> {
    proptest::collection::vec(site(), 1..n).prop_map(|mut s| {
        let mut seen = std::collections::HashSet::new();
        s.retain(|p| seen.insert((p[0].to_bits(), p[1].to_bits())));
        s
    })
}

/// Any metric kind.
pub fn kind() -> impl Strategy<Value = Kind> {
    prop_oneof![
        Just(Kind::Uniform),
        Just(Kind::PerSite),
        Just(Kind::Constant),
        Just(Kind::Linear)
    ]
}

/// Either distance.
pub fn distance() -> impl Strategy<Value = Distance> {
    prop_oneof![Just(Distance::LabelleShewchuk), Just(Distance::DuWang)]
}
