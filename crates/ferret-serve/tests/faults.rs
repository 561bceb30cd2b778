//! Each fault of issue 12 as its own test. After each, a session opened
//! before the fault on another connection (the witness) still works, and a
//! new connection can still open one.

use crate::common;

use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

use common::{Client, TestServer};
use ferret_serve::{Limits, ManualClock, OpenInfo, Server, SessionLogs, SessionRecorder};
use serde_json::{Value, json};

/// A connection with a session that has a candidate to check.
struct Witness {
    client: Client,
    session: String,
}

fn witness(server: &TestServer) -> Witness {
    let mut client = server.client();
    if server.server.token().is_some() {
        client.ok("auth", json!({"token": server.server.token()}));
    }
    let session = client.open_paper("marked-gas-bottle");
    client.ok(
        "perceive",
        json!({"session": session, "percepts": [{"type": "object", "id": "gb-1", "cls": "gas-bottle", "at": [1.0, 1.0]}]}),
    );
    Witness { client, session }
}

/// The witness still gets its check, and a new connection opens a session.
fn still_serving(server: &TestServer, w: &mut Witness) {
    let d = w.client.ok("next_decision", json!({"session": w.session}));
    assert_eq!(d["kind"], "check", "{d}");
    assert_eq!(d["candidate"], "gb-1");
    let mut fresh = server.client();
    if let Some(t) = server.server.token() {
        fresh.ok("auth", json!({"token": t}));
    }
    let s = fresh.open_paper("marked-gas-bottle");
    fresh.ok("close", json!({"session": s}));
}

fn start(limits: Limits) -> TestServer {
    TestServer::start(Server::new(limits))
}

fn limits() -> Limits {
    Limits::default()
}

#[test]
fn a_client_killed_mid_session_loses_its_sessions_and_nothing_else() {
    let server = start(limits());
    let mut w = witness(&server);
    let mut victim = server.client();
    for _ in 0..3 {
        let s = victim.open_paper("marked-gas-bottle");
        victim.ok("perceive", json!({"session": s, "percepts": [{"type": "object", "id": "gb-2", "cls": "gas-bottle"}]}));
        victim.ok("next_decision", json!({"session": s}));
    }
    assert_eq!(server.server.sessions(), 4);
    victim.kill();
    assert!(server.eventually(|s| s.sessions() == 1 && s.connections() == 1));
    still_serving(&server, &mut w);
}

#[test]
fn a_half_written_line_then_a_disconnect_is_dropped() {
    let server = start(limits());
    let mut w = witness(&server);
    let mut victim = server.client();
    victim.open_paper("marked-gas-bottle");
    victim.send(br#"{"jsonrpc":"2.0","id":7,"method":"open","params":{"domain":{"bundl"#);
    victim.kill();
    assert!(server.eventually(|s| s.sessions() == 1 && s.connections() == 1));
    still_serving(&server, &mut w);
}

#[test]
fn a_10_mb_line_is_refused_and_skipped_and_the_connection_goes_on() {
    let server = start(limits());
    let mut w = witness(&server);
    let mut c = server.client();
    let mut line = vec![b'x'; 10 << 20];
    line.push(b'\n');
    c.send(&line);
    let e = c.read().unwrap();
    assert_eq!(e["id"], Value::Null);
    assert_eq!(e["error"]["code"], -32004);
    assert_eq!(e["error"]["data"]["limit"], "message_bytes");
    assert_eq!(e["error"]["data"]["max"], 1 << 20);
    // The same connection goes on with the next line.
    assert_eq!(c.ok("status", json!({}))["protocol"], 1);
    still_serving(&server, &mut w);
}

#[test]
fn invalid_utf8_is_a_parse_error_and_the_connection_goes_on() {
    let server = start(limits());
    let mut w = witness(&server);
    let mut c = server.client();
    for bad in [
        &b"\xff\xfe\n"[..],
        b"{\"jsonrpc\":\"2.0\",\"id\":1,\"method\":\"st\xc3\x28tus\"}\n",
    ] {
        c.send(bad);
        let e = c.read().unwrap();
        assert_eq!(e["error"]["code"], -32700, "{e}");
        assert_eq!(e["error"]["data"]["kind"], "parse");
    }
    assert_eq!(c.ok("status", json!({}))["protocol"], 1);
    still_serving(&server, &mut w);
}

#[test]
fn wrong_jsonrpc_versions_are_invalid_requests_answered_by_id() {
    let server = start(limits());
    let mut w = witness(&server);
    let mut c = server.client();
    let cases = [
        json!({"jsonrpc": "1.0", "id": 1, "method": "status"}),
        json!({"jsonrpc": 2, "id": "two", "method": "status"}),
        json!({"id": 3, "method": "status"}),
        json!([{"jsonrpc": "2.0", "id": 4, "method": "status"}]),
    ];
    let ids = [json!(1), json!("two"), json!(3), Value::Null];
    for (request, id) in cases.iter().zip(ids) {
        let r = c.exchange(request.clone());
        assert_eq!(r["error"]["code"], -32600, "{request}: {r}");
        assert_eq!(r["id"], id, "{request}");
    }
    still_serving(&server, &mut w);
}

#[test]
fn out_of_order_and_duplicate_reports_are_refused_and_change_nothing() {
    let server = start(limits());
    let mut w = witness(&server);
    let mut c = server.client();
    let s = c.open_paper("marked-gas-bottle");
    let report = |c: &mut Client, action: u64| {
        c.call(
            "report",
            json!({"session": s, "action": action, "percepts": []}),
        )
    };
    // Before any decision.
    let e = report(&mut c, 1).unwrap_err();
    assert_eq!(e["data"]["engine_kind"], "unknown-action");
    c.ok(
        "perceive",
        json!({"session": s, "percepts": [{"type": "object", "id": "gb-1", "cls": "gas-bottle"}]}),
    );
    let d = c.ok("next_decision", json!({"session": s}));
    let action = d["action"].as_u64().unwrap();
    // A later action, out of order.
    let e = report(&mut c, action + 1).unwrap_err();
    assert_eq!(e["data"]["engine_kind"], "unknown-action", "{e}");
    // The right action without its observation.
    let e = report(&mut c, action).unwrap_err();
    assert_eq!(e["data"]["engine_kind"], "unanswered", "{e}");
    assert_eq!(
        c.ok("next_decision", json!({"session": s})),
        d,
        "nothing changed"
    );
    let answer = json!({"type": "observation", "feature": d["simple_feature"], "args": d["args"], "value": null});
    let ok = c.ok(
        "report",
        json!({"session": s, "action": action, "percepts": [answer]}),
    );
    assert_eq!(ok["result"], Value::Null, "undecided");
    // The same report again: a duplicate.
    let e = c
        .call(
            "report",
            json!({"session": s, "action": action, "percepts": [answer]}),
        )
        .unwrap_err();
    assert_eq!(e["data"]["engine_kind"], "unknown-action", "{e}");
    let next = c.ok("next_decision", json!({"session": s}));
    assert!(next["action"].as_u64().unwrap() > action, "{next}");
    still_serving(&server, &mut w);
}

/// 1000 connections (the soak in the load generator does 10 000): each
/// opened and dropped, some mid-line, some with a session.
#[test]
fn a_thousand_connections_opened_and_dropped_leave_nothing_behind() {
    let server = start(limits());
    let mut w = witness(&server);
    for i in 0..1000 {
        let mut c = server.client();
        match i % 4 {
            0 => {}
            1 => c.send(b"{\"jsonrpc\":\"2.0\",\"id\":1,"),
            2 => {
                c.open_paper("marked-gas-bottle");
            }
            _ => {
                c.ok("status", json!({}));
            }
        }
        c.kill();
        if i % 100 == 99 {
            assert!(
                server.eventually(|s| s.connections() < 64),
                "connections are let go"
            );
        }
    }
    assert!(server.eventually(|s| s.sessions() == 1 && s.connections() == 1));
    still_serving(&server, &mut w);
}

#[test]
fn sessions_are_limited_per_connection_and_per_server() {
    let server = start(Limits {
        max_sessions_per_connection: 2,
        max_sessions: 3,
        ..limits()
    });
    let mut a = server.client();
    let open = json!({"domain": {"bundled": "paper"}, "query": "marked-gas-bottle"});
    let first = a.open_paper("marked-gas-bottle");
    a.open_paper("marked-gas-bottle");
    let e = a.call("open", open.clone()).unwrap_err();
    assert_eq!(e["code"], -32004);
    assert_eq!(e["data"]["limit"], "sessions_per_connection");
    assert_eq!(e["data"]["max"], 2);
    let mut b = server.client();
    b.open_paper("marked-gas-bottle");
    let e = b.call("open", open.clone()).unwrap_err();
    assert_eq!(e["data"]["limit"], "sessions", "{e}");
    assert_eq!(e["data"]["max"], 3);
    assert_eq!(server.server.sessions(), 3, "a refused open counts nothing");
    a.ok("close", json!({"session": first}));
    b.open_paper("marked-gas-bottle");
}

#[test]
fn a_session_idle_too_long_is_closed_and_says_so() {
    let clock = Arc::new(ManualClock::default());
    let server = TestServer::start(
        Server::new(Limits {
            idle_timeout_s: 10,
            ..limits()
        })
        .with_clock(clock.clone()),
    );
    let mut c = server.client();
    let idle = c.open_paper("marked-gas-bottle");
    let busy = c.open_paper("marked-gas-bottle");
    clock.advance_s(6);
    c.ok("candidates", json!({"session": busy}));
    clock.advance_s(6); // idle: 12 s untouched; busy: 6 s
    let e = c.call("candidates", json!({"session": idle})).unwrap_err();
    assert_eq!(e["code"], -32003);
    assert!(
        e["message"]
            .as_str()
            .unwrap()
            .contains("closed after 10 s idle"),
        "{e}"
    );
    c.ok("candidates", json!({"session": busy}));
    assert_eq!(server.server.sessions(), 1);
    let mut w = witness(&server);
    still_serving(&server, &mut w);
}

#[test]
fn an_unauthenticated_call_to_a_server_with_a_token_is_refused() {
    let server = TestServer::start(Server::new(limits()).with_token("t0ken"));
    let mut w = witness(&server);
    let mut c = server.client();
    for method in ferret_serve::METHODS.iter().filter(|m| **m != "auth") {
        let e = c.call(method, json!({"session": w.session})).unwrap_err();
        assert_eq!(e["code"], -32005, "{method}: {e}");
    }
    still_serving(&server, &mut w);
}

#[test]
fn too_many_objects_in_a_session_are_refused_whole() {
    let server = start(Limits {
        max_candidates: 2,
        ..limits()
    });
    let mut c = server.client();
    let s = c.open_paper("marked-gas-bottle");
    let object = |id: &str| json!({"type": "object", "id": id, "cls": "gas-bottle"});
    let e = c
        .call(
            "perceive",
            json!({"session": s, "percepts": [object("a"), object("b"), object("c")]}),
        )
        .unwrap_err();
    assert_eq!(e["data"]["limit"], "candidates", "{e}");
    assert_eq!(e["data"]["max"], 2);
    assert_eq!(
        c.ok("candidates", json!({"session": s})),
        json!([]),
        "nothing applied"
    );
    c.ok(
        "perceive",
        json!({"session": s, "percepts": [object("a"), object("b")]}),
    );
    // Seeing a known object again is no new object.
    c.ok("perceive", json!({"session": s, "percepts": [object("a")]}));
}

#[test]
fn connections_over_the_limit_are_told_why_and_closed() {
    let server = start(Limits {
        max_connections: 2,
        ..limits()
    });
    let mut w = witness(&server);
    let mut second = server.client();
    second.ok("status", json!({}));
    let mut third = server.client();
    let e = third.read().unwrap();
    assert_eq!(e["error"]["data"]["limit"], "connections", "{e}");
    assert_eq!(third.read(), None, "closed");
    drop(second);
    assert!(server.eventually(|s| s.connections() == 1));
    still_serving(&server, &mut w);
}

#[test]
fn notifications_get_no_response() {
    let server = start(limits());
    let mut c = server.client();
    c.send(b"{\"jsonrpc\":\"2.0\",\"method\":\"status\"}\n");
    c.send(b"{\"jsonrpc\":\"2.0\",\"method\":\"nope\"}\n\n");
    let r = c.exchange(json!({"jsonrpc": "2.0", "id": 9, "method": "status"}));
    assert_eq!(r["id"], 9, "the first response is the request's");
}

/// A recorder that panics on a decision, or counts what it is told.
struct Logs {
    panic: bool,
    closed: Arc<AtomicUsize>,
}

struct Recorder {
    panic: bool,
    closed: Arc<AtomicUsize>,
}

impl SessionRecorder for Recorder {
    fn on_decision(&mut self, _: &ferret_core::Decision) {
        assert!(!self.panic, "a recorder bug");
    }
    fn on_close(&mut self) {
        self.closed.fetch_add(1, Ordering::SeqCst);
    }
}

impl SessionLogs for Logs {
    fn recorder(&self, _: &OpenInfo) -> Result<Box<dyn SessionRecorder>, String> {
        Ok(Box::new(Recorder {
            panic: self.panic,
            closed: self.closed.clone(),
        }))
    }
}

#[test]
fn a_panic_in_a_request_answers_internal_and_drops_only_its_session() {
    let closed = Arc::new(AtomicUsize::new(0));
    let logs = Arc::new(Logs {
        panic: true,
        closed: closed.clone(),
    });
    let server = TestServer::start(Server::new(limits()).with_logs(logs));
    let mut w = witness(&server);
    let mut c = server.client();
    let logged = json!({"domain": {"bundled": "paper"}, "query": "marked-gas-bottle", "log": true});
    let s = c.ok("open", logged)["session"].clone();
    let other = c.open_paper("marked-gas-bottle");
    let e = c.call("next_decision", json!({"session": s})).unwrap_err();
    assert_eq!(e["code"], -32603, "{e}");
    assert!(
        e["message"].as_str().unwrap().contains("a recorder bug"),
        "{e}"
    );
    assert_eq!(c.code("next_decision", json!({"session": s})), -32003);
    // The same connection's other session goes on.
    c.ok("next_decision", json!({"session": other}));
    assert_eq!(server.server.sessions(), 2);
    still_serving(&server, &mut w);
}

#[test]
fn shutdown_closes_every_session_and_tells_its_recorder() {
    let closed = Arc::new(AtomicUsize::new(0));
    let logs = Arc::new(Logs {
        panic: false,
        closed: closed.clone(),
    });
    let mut server = TestServer::start(Server::new(limits()).with_logs(logs));
    let logged = json!({"domain": {"bundled": "paper"}, "query": "marked-gas-bottle", "log": true});
    let mut a = server.client();
    let mut b = server.client();
    a.ok("open", logged.clone());
    a.ok("open", logged.clone());
    b.ok("open", logged);
    // A close by the client tells the recorder too.
    let s = b.open_paper("marked-gas-bottle");
    b.ok("close", json!({"session": s}));
    server.stop();
    assert_eq!(closed.load(Ordering::SeqCst), 3);
    assert_eq!(server.server.sessions(), 0);
    assert_eq!(a.read(), None, "the connection was closed");
}
