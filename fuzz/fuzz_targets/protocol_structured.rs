//! `ferret serve`'s methods on one connection, driven by an `Arbitrary`
//! sequence of up to 64 well-formed requests: `open` (the paper domain or
//! a small text domain, any query name, strategy, checks, target, engine
//! keys, trace), `perceive` and `report` (with wire percepts of every type,
//! known names or any, small or any numbers), `next_decision`,
//! `candidates`, `explain`, `trace`, `close`, `status`, to sessions that
//! exist or not, with the pending action id, a nearby one or any; some as
//! notifications, some with another `jsonrpc` version.
//!
//! Invariants: every reply is a well-formed JSON-RPC response, never
//! -32603 (see `check_reply`); a notification gets no reply; a refused
//! call leaves its session as it was (`explain`, `candidates` and the
//! trace's `next`, asked before and after); the server's session count is
//! the connection's, and 0 once the connection ends.
#![no_main]

use arbitrary::Arbitrary;
use ferret_fuzz::{Tally, check_reply};
use ferret_serve::{Connection, Limits, Server};
use libfuzzer_sys::fuzz_target;
use serde_json::{Value, json};

static TALLY: Tally = Tally::new("protocol_structured", "got a decision to check");

const QUERIES: &[&str] = &[
    "marked",
    "marked-gas-bottle",
    "ethanol-container",
    "tea-cup",
    "nope",
];
const STRATEGIES: &[&str] = &["paper", "ratio", "nearest", "infogain", "blackwell", "x"];
const FEATURES: &[&str] = &["shape", "observed-mark", "smell", "empty", "content", "x"];
const VALUES: &[&str] = &["gas-bottle", "box", "cup", "ethanol", "tea", "none", "x"];
const CLASSES: &[&str] = &["gas-bottle", "box", "cup", "garbage-can", "thing"];
const ENGINE_KEYS: &[&str] = &[
    "accept-answer",
    "sensor-margin",
    "max-undecided",
    "max-readings",
    "explore-below",
    "max-decisions",
    "nope",
];

/// The paper's Example 2 as a text domain (the `text` form of `open`).
const EXAMPLE_2: &str = r#"
    look-for-mark(?o : object, ?l : location){ robot-actions: (move-to(?l);look-at(?o)) }
    feature observed-mark(?x : object, ?l : location) by look-for-mark(?x, ?l);
    prior observed-mark(?x, ?l) : 0.5;
    feature marked(?x : object) := (or for ?l in locations(?x) : <observed-mark(?x, ?l)>);
    query marked = find(object(?x)):(<marked(?x)>).
"#;

#[derive(Arbitrary, Debug)]
struct Input {
    /// A session opened first that always opens, with two objects
    /// perceived (so the calls after it have a search to act on): its
    /// query and checks.
    first: (u8, bool),
    calls: Vec<Call>,
}

#[derive(Arbitrary, Debug)]
struct Call {
    method: Method,
    /// 1: sent without an id (a notification: no reply); 2: sent as
    /// `"jsonrpc": "1.0"`; else a plain request. Why a byte: most calls
    /// must be plain for a search to get anywhere (and an exhausted input
    /// reads as 0).
    form: u8,
}

#[derive(Arbitrary, Debug)]
enum Method {
    Open {
        text_domain: bool,
        query: u8,
        seed: u64,
        strategy: Option<u8>,
        checks: Option<bool>,
        target: Option<u8>,
        engine: Vec<(u8, Num)>,
        trace: bool,
        /// `log: true` (refused: this server has no session logs) when 1.
        log: u8,
    },
    Perceive(Sess, Vec<P>),
    Next(Sess),
    Report(Sess, Act, Vec<P>),
    Candidates(Sess),
    Explain(Sess),
    Trace(Sess, u64),
    Close(Sess),
    Status,
}

/// The k-th session opened on this connection, or (k = 255) the string,
/// which names none or one by chance.
#[derive(Arbitrary, Debug)]
struct Sess(u8, String);

#[derive(Arbitrary, Debug)]
enum Act {
    Pending,
    Near(i8),
    Raw(u64),
}

#[derive(Arbitrary, Debug)]
enum Num {
    Small(i8),
    Raw(f64),
}

#[derive(Arbitrary, Debug)]
enum Name {
    Known(u8),
    Raw(String),
}

#[derive(Arbitrary, Debug)]
enum Val {
    Known(u8),
    Bool(bool),
    Undecided,
    Raw(String),
}

#[derive(Arbitrary, Debug)]
enum P {
    Robot(Num, Num),
    Sector(Name, Option<(Num, Num)>),
    Coverage(Name, Num),
    Paths((Num, Num), Vec<(u8, Name, Num)>),
    Legs(Vec<((u8, Name), (u8, Name), Num)>),
    Object {
        id: Name,
        class: u8,
        at: Option<(Num, Num)>,
        properties: Vec<(u8, Val)>,
        viewpoints: Option<Vec<(Num, Num)>>,
    },
    Observation {
        feature: u8,
        object: Name,
        location: Option<u8>,
        value: Val,
    },
    Belief {
        feature: u8,
        object: Name,
        location: Option<u8>,
        value: Val,
        p: Num,
    },
    /// A percept of an unknown type.
    Other(String),
}

fn pick<'a>(list: &[&'a str], k: u8) -> &'a str {
    list[usize::from(k) % list.len()]
}

impl Num {
    fn json(&self) -> Value {
        match *self {
            Num::Small(n) => json!(f64::from(n) / 4.0),
            // JSON has no NaN or infinity: serde_json writes them as null.
            Num::Raw(x) => json!(x),
        }
    }
}

impl Name {
    fn text(&self, prefix: &str, n: u8) -> String {
        match self {
            Name::Known(k) => format!("{prefix}{}", k % n),
            Name::Raw(s) => s.clone(),
        }
    }
}

impl Val {
    fn json(&self) -> Value {
        match self {
            Val::Known(k) => json!(pick(VALUES, *k)),
            Val::Bool(b) => json!(b),
            Val::Undecided => Value::Null,
            Val::Raw(s) => json!(s),
        }
    }
}

fn point((x, y): &(Num, Num)) -> Value {
    json!([x.json(), y.json()])
}

fn args(object: &Name, location: Option<u8>) -> Value {
    let id = object.text("o-", 4);
    match location {
        Some(l) => json!([id.clone(), format!("{id}/l{}", l % 6)]),
        None => json!([id]),
    }
}

fn percept(p: &P) -> Value {
    match p {
        P::Robot(x, y) => json!({"type": "robot", "at": [x.json(), y.json()]}),
        P::Sector(name, at) => {
            let mut s = json!({"type": "sector", "name": name.text("s", 3)});
            if let Some(at) = at {
                s["at"] = point(at);
            }
            s
        }
        P::Coverage(name, c) => {
            json!({"type": "coverage", "sector": name.text("s", 3), "coverage": c.json()})
        }
        P::Paths(from, to) => {
            let mut p = json!({"type": "paths", "from": point(from)});
            for (what, name, cost) in to {
                let (field, place) = match what % 3 {
                    0 => ("locations", format!("{}/l{}", name.text("o-", 4), what % 8)),
                    1 => ("objects", name.text("o-", 4)),
                    _ => ("sectors", name.text("s", 3)),
                };
                p[field][place] = cost.json();
            }
            p
        }
        P::Legs(legs) => {
            let place = |(what, name): &(u8, Name)| match what % 4 {
                0 => json!({"location": format!("{}/l{}", name.text("o-", 4), what % 8)}),
                1 => json!({"object": name.text("o-", 4)}),
                2 => json!({"sector": name.text("s", 3)}),
                // Not a place: two kinds in one, which the wire refuses.
                _ => json!({"object": name.text("o-", 4), "sector": name.text("s", 3)}),
            };
            let legs: Vec<_> = legs
                .iter()
                .map(|(from, to, cost)| json!({"from": place(from), "to": place(to), "cost": cost.json()}))
                .collect();
            json!({"type": "legs", "legs": legs})
        }
        P::Object {
            id,
            class,
            at,
            properties,
            viewpoints,
        } => {
            let mut o =
                json!({"type": "object", "id": id.text("o-", 4), "cls": pick(CLASSES, *class)});
            if let Some(at) = at {
                o["at"] = point(at);
            }
            if !properties.is_empty() {
                let props: serde_json::Map<String, Value> = properties
                    .iter()
                    .map(|(f, v)| (pick(FEATURES, *f).to_owned(), v.json()))
                    .collect();
                o["properties"] = Value::Object(props);
            }
            if let Some(vs) = viewpoints {
                o["viewpoints"] = vs.iter().take(8).map(point).collect();
            }
            o
        }
        P::Observation {
            feature,
            object,
            location,
            value,
        } => json!({"type": "observation", "feature": pick(FEATURES, *feature),
            "args": args(object, *location), "value": value.json()}),
        P::Belief {
            feature,
            object,
            location,
            value,
            p,
        } => json!({"type": "belief", "feature": pick(FEATURES, *feature),
            "args": args(object, *location), "value": value.json(), "p": p.json()}),
        P::Other(t) => json!({"type": t}),
    }
}

/// What the harness knows of the connection: the sessions opened and the
/// action each was last asked to do.
#[derive(Default)]
struct Known {
    sessions: Vec<String>,
    pending: std::collections::HashMap<String, u64>,
}

impl Known {
    fn session(&self, s: &Sess) -> String {
        match s {
            Sess(255, raw) => raw.clone(),
            Sess(k, _) if !self.sessions.is_empty() => {
                self.sessions[usize::from(*k) % self.sessions.len()].clone()
            }
            Sess(k, _) => format!("s{k}"),
        }
    }
}

fn params(m: &Method, known: &Known) -> (&'static str, Value, Option<String>) {
    let percepts = |ps: &[P]| -> Value { ps.iter().take(12).map(percept).collect() };
    match m {
        Method::Open {
            text_domain,
            query,
            seed,
            strategy,
            checks,
            target,
            engine,
            trace,
            log,
        } => {
            let domain = if *text_domain {
                json!({"text": EXAMPLE_2})
            } else {
                json!({"bundled": "paper"})
            };
            let mut p = json!({"domain": domain, "query": pick(QUERIES, *query), "seed": seed,
                "trace": trace, "log": *log == 1});
            if let Some(s) = strategy {
                p["strategy"] = json!(pick(STRATEGIES, *s));
            }
            if let Some(c) = checks {
                p["checks"] = json!(if *c { "bayes" } else { "perfect" });
            }
            if let Some(t) = target {
                p["target"] = json!(pick(&["independent", "unique", "domain", "x"], *t));
            }
            if !engine.is_empty() {
                let keys: serde_json::Map<String, Value> = engine
                    .iter()
                    .take(4)
                    .map(|(k, v)| {
                        // Small: an integer, as most engine keys want.
                        let v = match v {
                            Num::Small(n) => json!(n),
                            raw => raw.json(),
                        };
                        (pick(ENGINE_KEYS, *k).to_owned(), v)
                    })
                    .collect();
                p["engine"] = Value::Object(keys);
            }
            ("open", p, None)
        }
        Method::Perceive(s, ps) => {
            let s = known.session(s);
            (
                "perceive",
                json!({"session": s, "percepts": percepts(ps)}),
                Some(s),
            )
        }
        Method::Next(s) => {
            let s = known.session(s);
            ("next_decision", json!({"session": s}), Some(s))
        }
        Method::Report(s, act, ps) => {
            let s = known.session(s);
            let pending = known.pending.get(&s).copied().unwrap_or(1);
            let action = match act {
                Act::Pending => pending,
                Act::Near(d) => pending.wrapping_add_signed(i64::from(*d)),
                Act::Raw(a) => *a,
            };
            (
                "report",
                json!({"session": s, "action": action, "percepts": percepts(ps)}),
                Some(s),
            )
        }
        Method::Candidates(s) => {
            let s = known.session(s);
            ("candidates", json!({"session": s}), Some(s))
        }
        Method::Explain(s) => {
            let s = known.session(s);
            ("explain", json!({"session": s}), Some(s))
        }
        Method::Trace(s, since) => {
            let s = known.session(s);
            ("trace", json!({"session": s, "since": since}), Some(s))
        }
        Method::Close(s) => {
            let s = known.session(s);
            ("close", json!({"session": s}), Some(s))
        }
        Method::Status => ("status", json!({}), None),
    }
}

/// Calls `method` on `conn` as a well-formed request: its reply, checked.
fn call(conn: &mut Connection<'_>, id: u64, method: &str, params: Value) -> Result<Value, Value> {
    let line = json!({"jsonrpc": "2.0", "id": id, "method": method, "params": params});
    let reply = conn
        .handle(line.to_string().as_bytes())
        .expect("a request with an id gets a reply");
    let r = check_reply(&reply);
    let v: Value = serde_json::from_str(&reply).unwrap();
    assert_eq!(v["id"], json!(id), "the reply answers the request");
    r
}

/// What a refused call must leave as it was.
fn state(conn: &mut Connection<'_>, session: &str) -> Option<(Value, Value, Value)> {
    let explain = call(conn, 0, "explain", json!({"session": session})).ok()?;
    let candidates = call(conn, 0, "candidates", json!({"session": session})).ok()?;
    let trace = call(
        conn,
        0,
        "trace",
        json!({"session": session, "since": u64::MAX}),
    )
    .ok()?;
    Some((explain, candidates, trace["next"].clone()))
}

fuzz_target!(|input: Input| {
    let server = Server::new(Limits::default());
    let mut conn = Connection::new(&server);
    let mut known = Known::default();
    let mut checks = false;
    let (query, bayes) = input.first;
    let opened = call(
        &mut conn,
        0,
        "open",
        json!({"domain": {"bundled": "paper"}, "query": pick(&QUERIES[..4], query),
            "checks": if bayes { "bayes" } else { "perfect" }}),
    )
    .expect("the first session opens");
    let first = opened["session"].as_str().unwrap().to_owned();
    call(
        &mut conn,
        0,
        "perceive",
        json!({"session": first, "percepts": [
            {"type": "object", "id": "o-0", "cls": "gas-bottle"},
            {"type": "object", "id": "o-1", "cls": "cup", "at": [1.0, 2.0]},
        ]}),
    )
    .expect("two objects are perceived");
    known.sessions.push(first);
    for (n, c) in input.calls.iter().take(64).enumerate() {
        let (method, params, session) = params(&c.method, &known);
        let id = n as u64 + 1;
        let (notification, old_version) = (c.form == 1, c.form == 2);
        if notification || old_version {
            let mut line = json!({"jsonrpc": if old_version { "1.0" } else { "2.0" },
                "method": method, "params": params});
            if !notification {
                line["id"] = json!(id);
            }
            let reply = conn.handle(line.to_string().as_bytes());
            match (notification, old_version) {
                // A notification gets no reply, even one that fails;
                // one with another version is not a request at all.
                (true, false) => assert!(reply.is_none(), "{reply:?}"),
                _ => {
                    if let Some(r) = reply {
                        assert!(check_reply(&r).is_err(), "jsonrpc 1.0 refused: {r}");
                    }
                }
            }
            // A session opened by a notification is not known by name here
            // (handles are numbered over the server); it still counts.
            continue;
        }
        let before = session.as_deref().and_then(|s| state(&mut conn, s));
        match call(&mut conn, id, method, params) {
            Ok(result) => {
                if method == "open" {
                    known
                        .sessions
                        .push(result["session"].as_str().unwrap().to_owned());
                }
                if let (Some(s), Some(a)) = (&session, result.get("action")) {
                    known.pending.insert(s.clone(), a.as_u64().unwrap());
                    checks |= result["kind"] == "check";
                }
            }
            Err(_) => {
                if let (Some(s), Some(before)) = (session.as_deref(), before) {
                    assert_eq!(
                        state(&mut conn, s),
                        Some(before),
                        "a refused {method} changed {s}"
                    );
                }
            }
        }
        assert_eq!(
            server.sessions(),
            conn.sessions(),
            "the server counts this connection's"
        );
    }
    TALLY.count(checks);
    let mut out = Vec::new();
    conn.serve(&mut ferret_serve::LineReader::new(&[][..], 1024), &mut out)
        .unwrap();
    assert_eq!(
        server.sessions(),
        0,
        "the connection's sessions closed at its end"
    );
});
