//! The whole-domain certificate on small diagrams: witnesses re-verify, orphans are
//! owned, `Certified` admits no walk violation (see `orphanfree_fuzz::certify`).
#![no_main]

use libfuzzer_sys::fuzz_target;
use orphanfree_fuzz::certify::{check, CertifyInput};

fuzz_target!(
    init: {
        // certify runs on rayon; one worker keeps a run on one of the two cores and
        // makes executions reproducible in their scheduling
        if std::env::var_os("RAYON_NUM_THREADS").is_none() {
            std::env::set_var("RAYON_NUM_THREADS", "1");
        }
    },
    |input: CertifyInput| {
        check(&input);
    }
);
