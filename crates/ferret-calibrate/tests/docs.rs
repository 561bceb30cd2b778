//! docs/calibrate.md's worked example: its log calibrates to its fragment
//! (the figures of the doc were worked out by hand there).

use ferret_calibrate::{Calibration, Method, episodes};
use ferret_lang::Domain;

const DOC: &str = include_str!("../../../docs/calibrate.md");

fn block(kind: &str) -> String {
    let open = format!("```{kind}\n");
    let start = DOC.find(&open).expect("the block") + open.len();
    let end = start + DOC[start..].find("```").expect("its end");
    DOC[start..end].to_owned()
}

#[test]
fn the_worked_example_calibrates_as_the_doc_says() {
    let domain = Domain::parse(ferret_sim::PAPER_DOMAIN).unwrap();
    let log = episodes("docs/calibrate.md", &block("jsonl")).unwrap();
    let c = Calibration::new(&domain, &log, Method::Labelled).unwrap();
    assert_eq!(c.fragment(&domain), block("fer"));
}
