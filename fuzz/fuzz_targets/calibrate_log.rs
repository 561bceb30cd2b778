//! Calibration on arbitrary log text: read it as runs, calibrate the paper
//! domain from them every way (labelled; unlabelled with the holders
//! chosen, independent and given), write the fragment and patch the domain.
//!
//! Invariants: nothing panics; every rate written is a probability; a
//! patch that is returned checks.
#![no_main]

use ferret_calibrate::{Calibration, EmOptions, Holders, Method, episodes};
use ferret_fuzz::Tally;
use ferret_lang::Domain;
use libfuzzer_sys::fuzz_target;

static TALLY: Tally = Tally::new("calibrate_log", "read and calibrated");

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        TALLY.count(false);
        return;
    };
    let Ok(runs) = episodes("fuzz", text) else {
        TALLY.count(false);
        return;
    };
    let domain = Domain::parse(ferret_sim::PAPER_DOMAIN).expect("the paper domain checks");
    let methods = [
        Method::Labelled,
        // The default: each feature's holders chosen from the logs.
        Method::Unlabelled(EmOptions {
            bootstrap: 2,
            seed: 1,
            max_iterations: 100,
            holders: Holders::Chosen,
        }),
        // `--independent`.
        Method::Unlabelled(EmOptions {
            bootstrap: 3,
            seed: 1,
            max_iterations: 200,
            holders: Holders::Given(Vec::new()),
        }),
        // `--unique observed-mark`.
        Method::Unlabelled(EmOptions {
            bootstrap: 2,
            seed: 1,
            max_iterations: 100,
            holders: Holders::Given(vec!["observed-mark".to_owned()]),
        }),
    ];
    let mut any = false;
    for m in methods {
        let Ok(c) = Calibration::new(&domain, &runs, m) else {
            continue;
        };
        any = true;
        for e in c.estimates() {
            for r in [e.tpr, e.fpr, e.undecided] {
                assert!((0.0..=1.0).contains(&r.value), "{e:?}");
            }
        }
        let _ = c.report();
        let _ = c.fragment(&domain);
        if let Ok(p) = c.patch(&domain, ferret_sim::PAPER_DOMAIN) {
            Domain::parse(&p).expect("a returned patch checks");
        }
    }
    TALLY.count(any);
});
