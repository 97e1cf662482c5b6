//! Every cascade decision against exact-only evaluation and exact oracles, and every
//! `Approx` bound against the exact value (see `orphanfree_fuzz::predicates`).
#![no_main]

use libfuzzer_sys::fuzz_target;
use orphanfree_fuzz::predicates::{check, PredicateInput};

fuzz_target!(|input: PredicateInput| {
    check(&input);
});
