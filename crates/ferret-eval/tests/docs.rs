//! Every ```json block of docs/instances.md is a valid instance, and the
//! figures the document quotes are what the solver computes.

use ferret_eval::{Instance, solve};

const DOC: &str = include_str!("../../../docs/instances.md");

fn json_blocks() -> Vec<String> {
    let mut blocks = vec![];
    let mut current: Option<String> = None;
    for line in DOC.lines() {
        match (&mut current, line.trim_start()) {
            (None, l) if l.starts_with("```json") => current = Some(String::new()),
            (Some(b), l) if l.starts_with("```") => {
                blocks.push(std::mem::take(b));
                current = None;
            }
            (Some(b), _) => {
                b.push_str(line);
                b.push('\n');
            }
            _ => {}
        }
    }
    assert!(current.is_none(), "an unclosed ```json block");
    blocks
}

#[test]
fn every_json_block_parses() {
    let blocks = json_blocks();
    assert_eq!(blocks.len(), 6);
    for b in &blocks {
        Instance::from_json(b).unwrap_or_else(|e| panic!("{e}\n{b}"));
    }
}

#[test]
fn quoted_figures_hold() {
    let close = |a: f64, b: f64| (a - b).abs() < 1e-9;
    let r: Vec<_> = json_blocks()
        .iter()
        .map(|b| solve(&Instance::from_json(b).unwrap()).unwrap())
        .collect();
    assert!(close(r[0].opt, 2.86), "{}", r[0].opt);
    assert!(close(r[2].opt, 3.5) && close(r[2].strategy("paper").unwrap(), 4.15));
    assert!(close(r[3].opt, 3.898) && close(r[3].strategy("paper").unwrap(), 7.358));
    assert!(close(r[3].lower_bound, 3.046));
    assert!(close(r[4].opt, 6.776) && close(r[4].strategy("static-ratio").unwrap(), 8.288));
    assert!(close(r[4].lower_bound, 6.172));
    // Shared tests: K1 = x0, K2 = and(x0, x1).
    assert!(close(r[1].opt, 2.0) && close(r[1].lower_bound, 2.0));
    assert!(close(r[1].strategy("nearest").unwrap(), 3.0));
    assert!(close(r[1].strategy("paper").unwrap(), 2.0) && !r[1].engine);
    // Travel costs instead of coordinates: the wall example.
    assert!(close(r[5].opt, 8.5) && close(r[5].lower_bound, 8.0));
    assert!(close(r[5].strategy("nearest").unwrap(), 8.5));
    assert!(close(r[5].strategy("ratio").unwrap(), 8.5));
    assert!(close(r[5].strategy("paper").unwrap(), 13.5) && r[5].engine);
}
