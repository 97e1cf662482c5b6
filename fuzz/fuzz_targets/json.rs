//! Arbitrary bytes to `orphanfree::io::parse_input`: never panics, and a parsed diagram
//! finds each site nearest to itself (see `orphanfree_fuzz::json`).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    orphanfree_fuzz::json::check(data);
});
