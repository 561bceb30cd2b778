//! Every method's happy path over TCP, with values worked out by hand from
//! the paper's Example 2 (P(c) = 1 - 0.5^k for k observation locations).

use crate::common;

use common::{EXAMPLE_2, TestServer, around};
use ferret_serve::{Limits, Server};
use serde_json::{Value, json};

fn server() -> TestServer {
    TestServer::start(Server::new(Limits::default()))
}

fn ps(candidates: &Value) -> Vec<(String, f64)> {
    candidates
        .as_array()
        .unwrap()
        .iter()
        .map(|c| {
            (
                c["id"].as_str().unwrap().to_owned(),
                c["p"].as_f64().unwrap(),
            )
        })
        .collect()
}

#[test]
fn a_session_goes_through_every_method() {
    let server = server();
    let mut c = server.client();
    let status = c.ok("status", json!({}));
    assert_eq!(status["protocol"], 1);
    assert_eq!(status["sessions"], 0);
    assert_eq!(status["connections"], 1);
    assert_eq!(status["limits"]["max_message_bytes"], 1 << 20);

    let open = c.ok(
        "open",
        json!({"domain": {"text": EXAMPLE_2}, "query": "marked", "seed": 42}),
    );
    assert_eq!(open["query"], "marked");
    // No strategy named: the engine's default, and why.
    assert_eq!(open["strategy"], "lookahead");
    assert!(
        open["default_why"]
            .as_str()
            .is_some_and(|w| w.starts_with("the best measured criterion")),
        "{open}"
    );
    let s = open["session"].as_str().unwrap().to_owned();
    assert_eq!(c.ok("status", json!({}))["sessions"], 1);

    let perceived = c.ok(
        "perceive",
        json!({"session": s, "percepts": [
            {"type": "object", "id": "box-1", "cls": "box", "viewpoints": around(4)},
            {"type": "object", "id": "gb-1", "cls": "gas-bottle", "viewpoints": around(2)},
        ]}),
    );
    assert_eq!(perceived, json!({"candidates": 2}));
    assert_eq!(
        ps(&c.ok("candidates", json!({"session": s}))),
        [
            ("box-1".to_owned(), 15.0 / 16.0),
            ("gb-1".to_owned(), 3.0 / 4.0)
        ]
    );

    let d = c.ok("next_decision", json!({"session": s}));
    assert_eq!(d["kind"], "check");
    assert_eq!(d["candidate"], "box-1");
    assert_eq!(d["template"], "look-for-mark");
    assert_eq!(d["simple_feature"], "observed-mark");
    assert_eq!(d["robot_actions"][0]["name"], "move-to");
    // Asking again before the report gives the same decision.
    assert_eq!(c.ok("next_decision", json!({"session": s})), d);
    let explained = c.ok("explain", json!({"session": s}));
    assert_eq!(explained["pending"], d);
    assert_eq!(
        explained["query"],
        "marked = find(object(?x)):(<marked(?x)>)"
    );
    assert_eq!(explained["checks"], "bayes");
    assert_eq!(explained["target"], "independent");

    let answer = json!({"type": "observation", "feature": "observed-mark", "args": d["args"], "value": false});
    let reported = c.ok(
        "report",
        json!({"session": s, "action": d["action"], "percepts": [answer]}),
    );
    assert_eq!(reported, json!({"result": false}));
    // One of box-1's four locations is ruled out: 1 - 0.5^3.
    assert_eq!(
        ps(&c.ok("candidates", json!({"session": s})))[0].1,
        7.0 / 8.0
    );
    let explained = c.ok("explain", json!({"session": s}));
    assert_eq!(explained["pending"], Value::Null);
    assert_eq!(explained["observations"], 1);

    let trace = c.ok("trace", json!({"session": s}));
    let next = trace["next"].as_u64().unwrap();
    assert_eq!(trace["records"].as_array().unwrap().len() as u64, next);
    assert!(next >= 2, "a decision and a check at least: {trace}");
    let later = c.ok("trace", json!({"session": s, "since": next}));
    assert_eq!(later, json!({"records": [], "first": next, "next": next}));

    assert_eq!(
        c.ok("close", json!({"session": s})),
        json!({"closed": true})
    );
    assert_eq!(c.code("next_decision", json!({"session": s})), -32003);
    assert_eq!(c.ok("status", json!({}))["sessions"], 0);
}

/// Each kind of decision, from the percepts that lead to it.
#[test]
fn every_kind_of_decision_travels() {
    let server = server();
    let mut c = server.client();
    let cases: &[(Value, &str, &str, Value)] = &[
        // A candidate: check it.
        (
            json!([{"type": "object", "id": "gb-1", "cls": "gas-bottle"}]),
            "check",
            "candidate",
            json!("gb-1"),
        ),
        // No candidate, a sector: explore it.
        (
            json!([{"type": "sector", "name": "hall", "at": [2.0, 3.0]}]),
            "explore",
            "at",
            json!([2.0, 3.0]),
        ),
        // Nothing at all: fail.
        (json!([]), "failed", "reason", json!("no-candidate")),
        // A complete match perceived: found.
        (
            json!([{"type": "object", "id": "gb-1", "cls": "gas-bottle", "viewpoints": around(1)},
                   {"type": "observation", "feature": "observed-mark", "args": ["gb-1", "gb-1/l1"], "value": true}]),
            "found",
            "object",
            json!("gb-1"),
        ),
    ];
    for (percepts, kind, field, value) in cases {
        let s = c.ok(
            "open",
            json!({"domain": {"text": EXAMPLE_2}, "query": "marked"}),
        )["session"]
            .clone();
        c.ok("perceive", json!({"session": s, "percepts": percepts}));
        let d = c.ok("next_decision", json!({"session": s}));
        assert_eq!(d["kind"], *kind, "{percepts}");
        assert_eq!(&d[field], value, "{percepts}");
        c.ok("close", json!({"session": s}));
    }
}

/// `auth` on a server with a token; every other method waits for it.
#[test]
fn auth_opens_a_connection_of_a_server_with_a_token() {
    let server = TestServer::start(Server::new(Limits::default()).with_token("s3cret"));
    let mut c = server.client();
    assert_eq!(c.code("status", json!({})), -32005);
    assert_eq!(
        c.code(
            "open",
            json!({"domain": {"bundled": "paper"}, "query": "marked-gas-bottle"})
        ),
        -32005
    );
    assert_eq!(c.code("auth", json!({"token": "wrong"})), -32005);
    assert_eq!(
        c.ok("auth", json!({"token": "s3cret"})),
        json!({"authenticated": true})
    );
    assert_eq!(c.ok("status", json!({}))["protocol"], 1);
    // Another connection is not authenticated by this one.
    let mut other = server.client();
    assert_eq!(other.code("status", json!({})), -32005);
}

/// Each bad param or setting gets its own code, naming the field.
#[test]
fn bad_params_and_settings_are_refused_by_name() {
    let server = server();
    let mut c = server.client();
    let paper = json!({"bundled": "paper"});
    let cases: &[(&str, Value, i64, &str, &str)] = &[
        (
            "open",
            json!({"domain": paper, "query": "marked-gas-bottle", "sed": 1}),
            -32602,
            "field",
            "sed",
        ),
        ("open", json!({"domain": paper}), -32602, "field", "query"),
        (
            "open",
            json!({"domain": paper, "query": "marked-gas-bottle", "seed": -1}),
            -32602,
            "field",
            "seed",
        ),
        (
            "open",
            json!({"domain": paper, "query": "nope"}),
            -32006,
            "setting",
            "query",
        ),
        (
            "open",
            json!({"domain": {"bundled": "kitchen"}, "query": "x"}),
            -32006,
            "setting",
            "domain",
        ),
        (
            "open",
            json!({"domain": paper, "query": "marked-gas-bottle", "strategy": "magic"}),
            -32006,
            "setting",
            "strategy",
        ),
        (
            "open",
            json!({"domain": paper, "query": "marked-gas-bottle", "checks": "maybe"}),
            -32006,
            "setting",
            "checks",
        ),
        (
            "open",
            json!({"domain": paper, "query": "marked-gas-bottle", "target": "many"}),
            -32006,
            "setting",
            "target",
        ),
        (
            "open",
            json!({"domain": paper, "query": "marked-gas-bottle", "engine": {"accept-answr": 0.9}}),
            -32006,
            "setting",
            "engine",
        ),
        (
            "open",
            json!({"domain": paper, "query": "marked-gas-bottle", "engine": {"accept-answer": 7}}),
            -32006,
            "setting",
            "engine",
        ),
        (
            "open",
            json!({"domain": paper, "query": "marked-gas-bottle", "engine": {"max-decisions": 7}}),
            -32006,
            "setting",
            "engine",
        ),
        (
            "open",
            json!({"domain": paper, "query": "marked-gas-bottle", "log": true}),
            -32006,
            "setting",
            "log",
        ),
        (
            "open",
            json!({"domain": {"text": "feature f(?x : object) := ;"}, "query": "q"}),
            -32002,
            "kind",
            "domain",
        ),
        (
            "perceive",
            json!({"session": "s999", "percepts": []}),
            -32003,
            "session",
            "s999",
        ),
        (
            "perceive",
            json!({"percepts": []}),
            -32602,
            "field",
            "session",
        ),
        (
            "status",
            json!({"verbose": true}),
            -32602,
            "field",
            "verbose",
        ),
        ("frobnicate", json!({}), -32601, "method", "frobnicate"),
    ];
    for (method, params, code, key, value) in cases {
        let e = c.call(method, params.clone()).unwrap_err();
        assert_eq!(e["code"], *code, "{method} {params}: {e}");
        assert_eq!(e["data"][key], *value, "{method} {params}: {e}");
    }
    // A domain error carries the diagnostics and the rendered report.
    let e = c
        .call(
            "open",
            json!({"domain": {"text": "feature f(?x : object) := ;"}, "query": "q"}),
        )
        .unwrap_err();
    assert!(
        e["data"]["diagnostics"][0]["line"].as_u64() == Some(1),
        "{e}"
    );
    assert!(
        e["data"]["rendered"]
            .as_str()
            .unwrap()
            .contains("<domain text>"),
        "{e}"
    );
    // Engine settings that are right are taken.
    let ok = c.ok("open", json!({"domain": paper, "query": "marked-gas-bottle", "checks": "perfect", "engine": {"accept-answer": 0.99, "max-undecided": 2}}));
    assert_eq!(
        c.ok("explain", json!({"session": ok["session"]}))["checks"],
        "perfect"
    );
}

/// An engine refusal carries the engine's kind; the session goes on.
#[test]
fn engine_errors_carry_the_engine_kind_and_change_nothing() {
    let server = server();
    let mut c = server.client();
    let s = c.open_paper("marked-gas-bottle");
    c.ok(
        "perceive",
        json!({"session": s, "percepts": [{"type": "object", "id": "gb-1", "cls": "gas-bottle"}]}),
    );
    let before = c.ok("candidates", json!({"session": s}));
    let cases: &[(Value, &str)] = &[
        (
            json!({"type": "observation", "feature": "nope", "args": ["gb-1"], "value": true}),
            "unknown-feature",
        ),
        (
            json!({"type": "belief", "feature": "observed-mark", "args": ["gb-1", "gb-1/l1"], "value": true, "p": 2.0}),
            "probability-out-of-range",
        ),
        (
            json!({"type": "robot", "at": [1e300, 0.0]}),
            "invalid-position",
        ),
        (
            json!({"type": "coverage", "sector": "nowhere", "coverage": 0.5}),
            "invalid",
        ),
        (
            json!({"type": "paths", "from": [0.0, 0.0], "objects": {"gb-1": -1.0}}),
            "invalid-cost",
        ),
        (
            json!({"type": "paths", "from": [0.0, 0.0], "locations": {"gb-9/l1": 1.0}}),
            "unknown-object",
        ),
        (
            json!({"type": "paths", "from": [0.0, 0.0], "sectors": {"attic": 1.0}}),
            "invalid",
        ),
        (
            json!({"type": "legs", "legs": [{"from": {"object": "gb-1"}, "to": {"location": "gb-1/l1"}, "cost": f64::MAX}]}),
            "invalid-cost",
        ),
        (
            json!({"type": "legs", "legs": [{"from": {"object": "gb-1"}, "to": {"object": "gb-1"}, "cost": 1.0}]}),
            "invalid",
        ),
        (
            json!({"type": "legs", "legs": [{"from": {"object": "gb-1"}, "to": {"sector": "attic"}, "cost": 1.0}]}),
            "invalid",
        ),
        (
            json!({"type": "legs", "legs": [{"from": {"object": "gb-1"}, "to": {"location": "gb-9/l1"}, "cost": 2.0}]}),
            "unknown-object",
        ),
    ];
    for (percept, kind) in cases {
        let e = c
            .call("perceive", json!({"session": s, "percepts": [percept]}))
            .unwrap_err();
        assert_eq!(e["code"], -32001, "{percept}: {e}");
        assert_eq!(e["data"]["engine_kind"], *kind, "{percept}: {e}");
        assert_eq!(e["data"]["percept_index"], 0, "{percept}: {e}");
    }
    assert_eq!(c.ok("candidates", json!({"session": s})), before);
    let e = c
        .call("report", json!({"session": s, "action": 77}))
        .unwrap_err();
    assert_eq!(e["data"]["engine_kind"], "unknown-action");
    assert_eq!(e["data"]["action"], 77);
    assert_eq!(
        c.ok("next_decision", json!({"session": s}))["kind"],
        "check"
    );
}

/// The same calls on a server holding every record and on one holding
/// `max_trace_records` = 2: the second's `trace` from 0 is the first's last
/// two records, starting at `first` = n - 2 (the gap said, not hidden);
/// asked from `first`, the same; a session without `trace` holds none.
#[test]
fn a_session_holds_its_last_max_trace_records() {
    let run = |limits: Limits, trace: bool| -> Value {
        let server = TestServer::start(Server::new(limits));
        let mut c = server.client();
        let open = c.ok(
            "open",
            json!({"domain": {"text": EXAMPLE_2}, "query": "marked", "trace": trace}),
        );
        let s = open["session"].clone();
        c.ok(
            "perceive",
            json!({"session": s, "percepts": [
                {"type": "object", "id": "box-1", "cls": "box", "viewpoints": around(4)},
            ]}),
        );
        for _ in 0..3 {
            let d = c.ok("next_decision", json!({"session": s}));
            let answer = json!({"type": "observation", "feature": "observed-mark", "args": d["args"], "value": false});
            c.ok(
                "report",
                json!({"session": s, "action": d["action"], "percepts": [answer]}),
            );
        }
        c.ok("trace", json!({"session": s}))
    };
    let all = run(Limits::default(), true);
    let n = all["next"].as_u64().unwrap();
    let records = all["records"].as_array().unwrap();
    assert_eq!(records.len() as u64, n);
    assert!(
        n > 4,
        "a perceived record, and a decision and a check per round: {all}"
    );
    let held = run(
        Limits {
            max_trace_records: 2,
            ..Limits::default()
        },
        true,
    );
    assert_eq!(
        held,
        json!({"records": records[records.len() - 2..], "first": n - 2, "next": n})
    );
    assert_eq!(
        run(Limits::default(), false),
        json!({"records": [], "first": 0, "next": 0})
    );
}

/// A bad leg of a `legs` percept is refused naming its index (the percept
/// is read whole, by its `type`, so the path alone stops at the percept),
/// and the session goes on unchanged.
#[test]
fn a_bad_leg_is_refused_naming_its_index() {
    let server = server();
    let mut c = server.client();
    let s = c.open_paper("marked");
    c.ok(
        "perceive",
        json!({"session": s, "percepts": [{"type": "object", "id": "gb-1", "cls": "gas-bottle"}]}),
    );
    let before = c.ok("candidates", json!({"session": s}));
    let leg = json!({"from": {"object": "gb-1"}, "to": {"location": "gb-1/l1"}, "cost": 1.0});
    let cases = [
        (
            json!([leg, {"to": {"object": "gb-1"}, "cost": 2.0}]),
            "percepts[0]: legs[1]: missing field `from`",
        ),
        (
            json!([{"from": {"planet": "x"}, "to": {"object": "gb-1"}, "cost": 1.0}]),
            "percepts[0]: legs[0]: unknown variant `planet`",
        ),
        (
            json!([leg, leg, {"from": {"object": "gb-1"}, "to": {"object": "gb-1"}, "cost": "1"}]),
            "percepts[0]: legs[2]: invalid type: string \"1\", expected f64",
        ),
    ];
    for (legs, message) in cases {
        let e = c
            .call(
                "perceive",
                json!({"session": s, "percepts": [{"type": "legs", "legs": legs}]}),
            )
            .unwrap_err();
        assert_eq!(e["code"], -32602, "{e}");
        assert!(e["message"].as_str().unwrap().contains(message), "{e}");
    }
    assert_eq!(c.ok("candidates", json!({"session": s})), before);
}
