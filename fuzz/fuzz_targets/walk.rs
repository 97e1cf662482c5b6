//! The segment walk on small diagrams: witnesses re-verify, fast equals exact-only,
//! nearest sites equal brute force (see `orphanfree_fuzz::walk`).
#![no_main]

use libfuzzer_sys::fuzz_target;
use orphanfree_fuzz::walk::{check, WalkInput};

fuzz_target!(|input: WalkInput| {
    check(&input);
});
