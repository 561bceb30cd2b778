//! Percepts as JSON, for the `/percepts` channel (ferret-core's percepts are
//! not serialisable themselves: they are the engine's input type).

use ferret_core::{Observed, Percept};
use serde_json::{Value, json};

fn xy(p: glam::Vec2) -> Value {
    json!([p.x, p.y])
}

/// One percept as a JSON object tagged by `kind`.
pub fn percept_json(p: &Percept) -> Value {
    match p {
        Percept::Robot { at } => json!({"kind": "robot", "at": xy(*at)}),
        Percept::Sector { name, at } => json!({"kind": "sector", "name": name, "at": xy(*at)}),
        Percept::Coverage { sector, coverage } => {
            json!({"kind": "coverage", "sector": sector, "coverage": coverage})
        }
        Percept::PathCosts(paths) => json!({
            "kind": "paths",
            "from": xy(paths.from),
            "to": paths.to.iter().map(|(to, cost)| {
                json!({to.kind(): to.name(), "cost": cost})
            }).collect::<Vec<_>>(),
        }),
        Percept::PlaceCosts(costs) => json!({
            "kind": "legs",
            "legs": costs.legs.iter().map(|(from, to, cost)| {
                json!({"from": {from.kind(): from.name()}, "to": {to.kind(): to.name()}, "cost": cost})
            }).collect::<Vec<_>>(),
        }),
        Percept::Object(o) => json!({
            "kind": "object",
            "id": o.id,
            "class": o.class,
            "at": o.at.map(xy),
            "properties": o.properties,
            "viewpoints": o.viewpoints.as_ref().map(|v| v.iter().map(|p| xy(*p)).collect::<Vec<_>>()),
        }),
        Percept::Observation(o) => json!({
            "kind": "observation",
            "feature": o.feature,
            "args": o.args,
            "value": match &o.value {
                Observed::Value(v) => Some(v.as_str()),
                Observed::Undecided => None,
            },
        }),
        Percept::Belief {
            feature,
            args,
            value,
            p,
        } => json!({"kind": "belief", "feature": feature, "args": args, "value": value, "p": p}),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ferret_core::{ObjectPercept, Observation, Vec2};

    /// Every kind of percept, written by hand.
    #[test]
    fn each_percept_as_json() {
        let cases: Vec<(Percept, Value)> = vec![
            (
                Percept::Robot {
                    at: Vec2::new(1.0, 2.0),
                },
                json!({"kind": "robot", "at": [1.0, 2.0]}),
            ),
            (
                Percept::Sector {
                    name: "hall".into(),
                    at: Vec2::new(0.5, 0.0),
                },
                json!({"kind": "sector", "name": "hall", "at": [0.5, 0.0]}),
            ),
            (
                Percept::Coverage {
                    sector: "hall".into(),
                    coverage: 0.5,
                },
                json!({"kind": "coverage", "sector": "hall", "coverage": 0.5}),
            ),
            (
                ferret_core::PathCosts::new(Vec2::new(1.0, 2.0))
                    .location("gb-1/l1", 2.5)
                    .object("gb-1", 3.0)
                    .sector("hall", 4.0)
                    .into(),
                json!({"kind": "paths", "from": [1.0, 2.0], "to": [
                    {"location": "gb-1/l1", "cost": 2.5},
                    {"object": "gb-1", "cost": 3.0},
                    {"sector": "hall", "cost": 4.0}]}),
            ),
            (
                ObjectPercept::new("gb-1", "gas-bottle")
                    .with("shape", "gas-bottle")
                    .into(),
                json!({"kind": "object", "id": "gb-1", "class": "gas-bottle", "at": null,
                       "properties": [["shape", "gas-bottle"]], "viewpoints": null}),
            ),
            (
                Observation::new("observed-mark", &["gb-1", "gb-1/l1"], Observed::Undecided).into(),
                json!({"kind": "observation", "feature": "observed-mark",
                       "args": ["gb-1", "gb-1/l1"], "value": null}),
            ),
            (
                Percept::Belief {
                    feature: "shape".into(),
                    args: vec!["gb-1".into()],
                    value: "cup".into(),
                    p: 0.25,
                },
                json!({"kind": "belief", "feature": "shape", "args": ["gb-1"], "value": "cup", "p": 0.25}),
            ),
        ];
        for (p, want) in cases {
            assert_eq!(percept_json(&p), want, "{p:?}");
        }
    }
}
