//! `ferret solve`: exact expected costs of an abstract instance.

use std::path::PathBuf;
use std::process::Command;

fn scratch(name: &str, text: &str) -> PathBuf {
    let path = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    std::fs::write(&path, text).unwrap();
    path
}

/// The issue's vector: K1 = f0(.6, 1) AND f1(.7, 2), K2 = f2(.9, 4) AND
/// f3(.8, 3), K3 = f4(.5, 1): optimum 3.898, paper 7.358, bound 3.046.
const K123: &str = r#"{"tests": {"f0": {"p": 0.6, "cost": 1}, "f1": {"p": 0.7, "cost": 2},
  "f2": {"p": 0.9, "cost": 4}, "f3": {"p": 0.8, "cost": 3}, "f4": {"p": 0.5, "cost": 1}},
 "candidates": [{"name": "K1", "feature": {"and": [{"test": "f0"}, {"test": "f1"}]}},
                {"name": "K2", "feature": {"and": [{"test": "f2"}, {"test": "f3"}]}},
                {"name": "K3", "feature": {"test": "f4"}}]}"#;

#[test]
fn solve_json_reports_optimum_bound_and_strategies() {
    let path = scratch("k123.json", K123);
    let o = Command::new(env!("CARGO_BIN_EXE_ferret"))
        .args(["solve", "--json"])
        .arg(&path)
        .output()
        .unwrap();
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let close = |x: &serde_json::Value, y: f64| (x.as_f64().unwrap() - y).abs() < 1e-9;
    assert!(close(&v["opt"], 3.898), "{v}");
    assert!(close(&v["lower_bound"], 3.046), "{v}");
    assert!(close(&v["strategies"]["paper"], 7.358), "{v}");
    assert!(close(&v["strategies"]["ratio"], 3.898), "{v}");
}

#[test]
fn solve_refuses_a_bad_instance_with_the_reason() {
    let path = scratch(
        "bad.json",
        r#"{"tests": {"a": {"p": 1.5, "cost": 1}}, "candidates": [{"name": "K", "feature": {"test": "a"}}]}"#,
    );
    let o = Command::new(env!("CARGO_BIN_EXE_ferret"))
        .arg("solve")
        .arg(&path)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("is not a valid instance") && err.contains("1.5"),
        "{err}"
    );
}
