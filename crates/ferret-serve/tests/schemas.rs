//! The JSON Schemas in schemas/ are the ones the wire types generate, and
//! real traffic (requests a client sent, responses a test server gave)
//! validates against them.

use crate::common;

use std::path::Path;

use common::{TestServer, episode, every_method};
use ferret_serve::{Limits, Server, schema};
use serde_json::{Value, json};

fn root() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

#[test]
fn the_committed_schemas_are_the_generated_ones() {
    let dir = root().join("schemas");
    let mut names = Vec::new();
    for (name, schema) in schema::files() {
        let committed = std::fs::read_to_string(dir.join(&name)).unwrap_or_default();
        assert!(
            committed == schema::text(&schema),
            "schemas/{name} differs from the wire types: regenerate with `cargo run -p ferret-serve --example schemas`"
        );
        names.push(name);
    }
    // No stale file either.
    let mut on_disk: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    on_disk.sort();
    names.sort();
    assert_eq!(on_disk, names, "schemas/ has files no wire type generates");
}

fn validator(schema: &Value) -> jsonschema::Validator {
    jsonschema::validator_for(schema).expect("a valid schema")
}

fn assert_valid(v: &jsonschema::Validator, instance: &Value, what: &str) {
    let errors: Vec<String> = v.iter_errors(instance).map(|e| e.to_string()).collect();
    assert!(errors.is_empty(), "{what}: {instance}\n{errors:#?}");
}

/// Every exchange of a session that goes through every method, of a full
/// simulated search and of a few malformed requests.
#[test]
fn real_traffic_validates_against_the_schemas() {
    let server = TestServer::start(Server::new(Limits::default()));
    let mut c = server.client();
    every_method(&mut c);
    let scenario = ferret_eval::harness::named_scenario("gen:3").unwrap();
    episode(&mut c, &scenario, 1);
    let mut log = c.log.clone();
    // `auth`, on a server with a token: refused, then accepted.
    let guarded = TestServer::start(Server::new(Limits::default()).with_token("t"));
    let mut g = guarded.client();
    let _ = g.call("status", json!({}));
    let _ = g.call("auth", json!({"token": "wrong"}));
    g.ok("auth", json!({"token": "t"}));
    log.extend(g.log.iter().cloned());
    // Malformed lines get responses that fit the envelope too.
    for line in ["{", "[]", r#"{"jsonrpc":"1.0","id":1,"method":"status"}"#] {
        c.send(format!("{line}\n").as_bytes());
        log.push(common::Exchange {
            request: json!(null),
            response: c.read().unwrap(),
        });
    }
    let request = validator(&schema::files()[0].1);
    let response = validator(&schema::files()[1].1);
    let (mut results, mut errors) = (0, 0);
    let mut methods = std::collections::BTreeSet::new();
    for ex in &log {
        assert_valid(&response, &ex.response, "a response");
        if ex.request.is_null() {
            errors += 1;
            continue;
        }
        let method = ex.request["method"].as_str().unwrap();
        let Some((params, result)) = schema::method(method) else {
            // An unknown method: the request envelope refuses it.
            assert!(!request.is_valid(&ex.request), "{}", ex.request);
            errors += 1;
            continue;
        };
        assert_valid(&request, &ex.request, "a request");
        methods.insert(method.to_owned());
        match ex.response.get("result") {
            Some(r) => {
                assert_valid(&validator(&params), &ex.request["params"], method);
                assert_valid(&validator(&result), r, method);
                results += 1;
            }
            None => errors += 1,
        }
    }
    assert!(
        results > 20 && errors >= 7,
        "{results} results, {errors} errors"
    );
    let all: std::collections::BTreeSet<String> = ferret_serve::METHODS
        .iter()
        .map(|m| (*m).to_owned())
        .collect();
    assert_eq!(methods, all, "every method was exercised");
}

/// A params schema refuses what the server refuses: unknown fields.
#[test]
fn the_params_schemas_refuse_unknown_fields() {
    let (params, _) = schema::method("open").unwrap();
    let v = validator(&params);
    assert!(v.is_valid(&json!({"domain": {"bundled": "paper"}, "query": "q"})));
    assert!(!v.is_valid(&json!({"domain": {"bundled": "paper"}, "query": "q", "sed": 1})));
    let percept = validator(&schema::files()[2].1);
    assert!(percept.is_valid(&json!({"type": "robot", "at": [1.0, 2.0]})));
    assert!(!percept.is_valid(&json!({"type": "robot", "at": [1.0, 2.0], "z": 0})));
    assert!(!percept.is_valid(&json!({"type": "teleport"})));
}
