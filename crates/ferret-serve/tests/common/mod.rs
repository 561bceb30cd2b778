//! What the serve tests share: a server on an ephemeral loopback port, a
//! line-by-line client that keeps every request and response it saw (for
//! the schema tests), and a simulated robot that runs a ferret-sim world
//! with the decisions that come over the wire.
// The load generator (examples/load.rs) includes this file too, by `#[path]`,
// and uses only part of it.
#![allow(dead_code)]

use std::io::{BufRead, BufReader, Write};
use std::net::{Shutdown, SocketAddr, TcpStream};
use std::sync::Arc;
use std::thread::JoinHandle;

use ferret_core::{ActionArg, ActionId, Check, Explore, Percept, RobotAction, Vec2};
use ferret_serve::Server;
use ferret_serve::wire::{DecisionWire, PerceptWire, Point};
use ferret_sim::{Scenario, World};
use serde_json::{Value, json};

/// A server serving TCP on 127.0.0.1, port chosen by the system.
pub struct TestServer {
    pub addr: SocketAddr,
    pub server: Arc<Server>,
    thread: Option<JoinHandle<()>>,
}

impl TestServer {
    pub fn start(server: Server) -> TestServer {
        let server = Arc::new(server);
        let listener =
            ferret_serve::tcp::bind(&server, "127.0.0.1:0".parse().unwrap()).expect("binds");
        let addr = listener.local_addr().unwrap();
        let s = server.clone();
        let thread = std::thread::spawn(move || ferret_serve::tcp::serve(&s, listener).unwrap());
        TestServer {
            addr,
            server,
            thread: Some(thread),
        }
    }

    pub fn client(&self) -> Client {
        Client::connect(self.addr)
    }

    /// Stops the server and waits for every connection to end.
    pub fn stop(&mut self) {
        self.server.shutdown();
        if let Some(t) = self.thread.take() {
            t.join().expect("the accept loop ends");
        }
    }

    /// Waits (a bounded number of short sleeps, no clock read) until
    /// `cond` holds of the server; false if it never did.
    pub fn eventually(&self, cond: impl Fn(&Server) -> bool) -> bool {
        for _ in 0..2000 {
            if cond(&self.server) {
                return true;
            }
            std::thread::sleep(std::time::Duration::from_millis(5));
        }
        false
    }
}

impl Drop for TestServer {
    fn drop(&mut self) {
        self.stop();
    }
}

/// One request sent and the response it got.
#[derive(Clone, Debug)]
pub struct Exchange {
    pub request: Value,
    pub response: Value,
}

/// A JSON-RPC client, one line per message.
pub struct Client {
    pub stream: TcpStream,
    reader: BufReader<TcpStream>,
    next_id: u64,
    pub log: Vec<Exchange>,
    /// Whether to keep `log` (a load generator does not).
    pub keep_log: bool,
    /// Called just before each request is sent and just after its response
    /// is read (a load generator times calls with it).
    pub hook: Option<Box<dyn FnMut(bool) + Send>>,
}

impl Client {
    pub fn connect(addr: SocketAddr) -> Client {
        let stream = TcpStream::connect(addr).expect("connects");
        stream.set_nodelay(true).unwrap();
        let reader = BufReader::new(stream.try_clone().unwrap());
        Client {
            stream,
            reader,
            next_id: 1,
            log: Vec::new(),
            keep_log: true,
            hook: None,
        }
    }

    /// Sends raw bytes.
    pub fn send(&mut self, bytes: &[u8]) {
        self.stream.write_all(bytes).expect("sends");
    }

    /// Reads one response line; `None` when the server closed the connection.
    pub fn read(&mut self) -> Option<Value> {
        let mut line = String::new();
        match self.reader.read_line(&mut line) {
            Ok(0) | Err(_) => None,
            Ok(_) => Some(serde_json::from_str(&line).expect("a response is JSON")),
        }
    }

    /// Sends `request` as one line and reads its response.
    pub fn exchange(&mut self, request: Value) -> Value {
        let mut line = request.to_string();
        line.push('\n');
        if let Some(h) = &mut self.hook {
            h(true);
        }
        self.send(line.as_bytes());
        let response = self.read().expect("a response");
        if let Some(h) = &mut self.hook {
            h(false);
        }
        if self.keep_log {
            self.log.push(Exchange {
                request,
                response: response.clone(),
            });
        }
        response
    }

    /// Calls `method`: its result, or its error object.
    pub fn call(&mut self, method: &str, params: Value) -> Result<Value, Value> {
        let id = self.next_id;
        self.next_id += 1;
        let r =
            self.exchange(json!({"jsonrpc": "2.0", "id": id, "method": method, "params": params}));
        assert_eq!(r["id"], json!(id), "the response answers the request");
        match r.get("result") {
            Some(v) => Ok(v.clone()),
            None => Err(r["error"].clone()),
        }
    }

    /// Calls `method` and expects a result.
    pub fn ok(&mut self, method: &str, params: Value) -> Value {
        self.call(method, params)
            .unwrap_or_else(|e| panic!("{method} failed: {e}"))
    }

    /// Calls `method` and expects an error: its code.
    pub fn code(&mut self, method: &str, params: Value) -> i64 {
        match self.call(method, params) {
            Ok(v) => panic!("{method} succeeded: {v}"),
            Err(e) => e["code"].as_i64().expect("a code"),
        }
    }

    /// Opens a session on the paper domain: its handle.
    pub fn open_paper(&mut self, query: &str) -> String {
        let r = self.ok(
            "open",
            json!({"domain": {"bundled": "paper"}, "query": query}),
        );
        r["session"].as_str().unwrap().to_owned()
    }

    /// Closes the connection both ways at once, as a killed client does.
    pub fn kill(self) {
        let _ = self.stream.shutdown(Shutdown::Both);
    }
}

/// The wire form of percepts.
pub fn wire(percepts: &[Percept]) -> Value {
    let w: Vec<PerceptWire> = percepts.iter().map(PerceptWire::from).collect();
    serde_json::to_value(w).unwrap()
}

fn vec2([x, y]: Point) -> Vec2 {
    Vec2::new(x as f32, y as f32)
}

/// The core check a wire check describes, for the simulated robot: an
/// argument naming a scenario object is that object, one with a position a
/// location, a number a number, anything else a symbol.
pub fn core_check(d: &DecisionWire, scenario: &Scenario) -> Option<Check> {
    let DecisionWire::Check {
        action,
        candidate,
        feature,
        path,
        leaf,
        simple_feature,
        args,
        template,
        robot_actions,
        cost,
        tried_from,
    } = d
    else {
        return None;
    };
    let robot_actions = robot_actions
        .iter()
        .map(|a| RobotAction {
            name: a.name.clone(),
            args: a
                .args
                .iter()
                .zip(&a.at)
                .map(|(name, at)| {
                    let at = at.map(vec2);
                    if scenario.object(name).is_some() {
                        ActionArg::Object {
                            id: name.clone(),
                            at,
                        }
                    } else if at.is_some() {
                        ActionArg::Location {
                            name: name.clone(),
                            at,
                        }
                    } else if let Ok(n) = name.parse::<f64>() {
                        ActionArg::Number(n)
                    } else {
                        ActionArg::Symbol(name.clone())
                    }
                })
                .collect(),
        })
        .collect();
    Some(Check {
        action: ActionId(*action),
        candidate: candidate.clone(),
        feature: feature.clone(),
        path: path.clone(),
        leaf: leaf.clone(),
        simple_feature: simple_feature.clone(),
        args: args.clone(),
        template: template.clone(),
        robot_actions,
        cost: *cost,
        tried_from: tried_from.iter().copied().map(vec2).collect(),
    })
}

/// How an episode over the wire ended.
#[derive(Clone, Debug, PartialEq)]
pub struct WireOutcome {
    /// The final decision's kind and object (or failure reason).
    pub end: (String, String),
    pub decisions: u32,
    pub observations: u32,
}

/// The `open` params that give the engine `scenario` runs with.
pub fn open_params(scenario: &Scenario, seed: u64) -> Value {
    let c = &scenario.engine_settings().config;
    json!({
        "domain": {"bundled": "paper"},
        "query": scenario.query().name(),
        "seed": seed,
        // As `run_episode` in-process: the paper's rule.
        "strategy": "paper",
        "checks": ferret_eval::harness::checks_name(c.check_mode),
        "target": c.target.map(|t| match t {
            ferret_lang::model::TargetModel::Independent => "independent",
            ferret_lang::model::TargetModel::Unique => "unique",
        }),
        "trace": false,
    })
}

/// One episode of a scenario with the engine in the server and the world
/// here, as `ferret_sim::drive` does in-process, advanced one decision at
/// a time (so that a client can interleave several sessions).
pub struct WireEpisode<'s> {
    scenario: &'s Scenario,
    session: String,
    world: World<'s>,
    decisions: u32,
    observations: u32,
}

impl<'s> WireEpisode<'s> {
    /// Opens the session and perceives the start.
    pub fn open(client: &mut Client, scenario: &'s Scenario, seed: u64) -> WireEpisode<'s> {
        let session = client.ok("open", open_params(scenario, seed))["session"]
            .as_str()
            .unwrap()
            .to_owned();
        let mut world = World::new(scenario, seed, false);
        let start = world.start();
        client.ok(
            "perceive",
            json!({"session": session, "percepts": wire(&start)}),
        );
        WireEpisode {
            scenario,
            session,
            world,
            decisions: 0,
            observations: 0,
        }
    }

    /// One decision and its report; at the end, closes the session and
    /// says how it ended.
    pub fn step(&mut self, client: &mut Client) -> Option<WireOutcome> {
        let scenario = self.scenario;
        assert!(
            self.decisions < scenario.engine_settings().max_decisions,
            "bounded"
        );
        let session = self.session.as_str();
        let d = client.ok("next_decision", json!({"session": session}));
        let d: DecisionWire = serde_json::from_value(d).expect("a decision");
        self.world.set_step(self.decisions + 1, self.observations);
        let (action, percepts) = match &d {
            DecisionWire::Check { action, .. } => {
                self.observations += 1;
                let check = core_check(&d, scenario).unwrap();
                (*action, self.world.execute_check(&check))
            }
            DecisionWire::Explore {
                action,
                sector,
                at,
                coverage,
                visits,
            } => {
                let e = Explore {
                    action: ActionId(*action),
                    sector: sector.clone(),
                    at: vec2(*at),
                    coverage: *coverage,
                    visits: *visits,
                };
                (*action, self.world.execute_explore(&e))
            }
            DecisionWire::Found { object, .. } => return self.end(client, "found", object),
            DecisionWire::Accepted { object, .. } => return self.end(client, "accepted", object),
            DecisionWire::Failed { reason, .. } => return self.end(client, "failed", reason),
        };
        self.decisions += 1;
        client.ok(
            "report",
            json!({"session": session, "action": action, "percepts": wire(&percepts)}),
        );
        None
    }

    fn end(&self, client: &mut Client, kind: &str, what: &str) -> Option<WireOutcome> {
        client.ok("close", json!({"session": self.session}));
        Some(WireOutcome {
            end: (kind.to_owned(), what.to_owned()),
            decisions: self.decisions,
            observations: self.observations,
        })
    }
}

/// Runs one episode of `scenario` (seed `seed`) with the engine in the
/// server and the world here, as `ferret_sim::drive` does in-process.
pub fn episode(client: &mut Client, scenario: &Scenario, seed: u64) -> WireOutcome {
    let mut e = WireEpisode::open(client, scenario, seed);
    loop {
        if let Some(outcome) = e.step(client) {
            return outcome;
        }
    }
}

/// The paper's Example 2: which object is more likely marked?
pub const EXAMPLE_2: &str = r#"
    look-for-mark(?o : object, ?l : location){ robot-actions: (move-to(?l);look-at(?o)) }
    feature observed-mark(?x : object, ?l : location) by look-for-mark(?x, ?l);
    prior observed-mark(?x, ?l) : 0.5;
    feature marked(?x : object) := (or for ?l in locations(?x) : <observed-mark(?x, ?l)>);
    query marked = find(object(?x)):(<marked(?x)>).
"#;

/// `n` observation locations.
pub fn around(n: usize) -> Vec<Value> {
    (0..n).map(|k| json!([k as f64, 1.0])).collect()
}

/// One session through every method (and a few refusals), for the
/// tests that look at the traffic. Returns the session's handle.
pub fn every_method(client: &mut Client) -> String {
    client.ok("status", json!({}));
    let s = client.ok(
        "open",
        json!({"domain": {"text": EXAMPLE_2}, "query": "marked", "seed": 42}),
    )["session"]
        .as_str()
        .unwrap()
        .to_owned();
    client.ok(
        "perceive",
        json!({"session": s, "percepts": [
            {"type": "robot", "at": [0.0, 0.0]},
            {"type": "sector", "name": "hall", "at": [5.0, 5.0]},
            {"type": "object", "id": "box-1", "cls": "box", "at": [0.0, 1.0], "viewpoints": around(4)},
            {"type": "object", "id": "gb-1", "cls": "gas-bottle", "viewpoints": around(2)},
            {"type": "paths", "from": [0.0, 0.0], "locations": {"gb-1/l2": 3.0},
             "objects": {"box-1": 2.5}, "sectors": {"hall": 9.0}},
            {"type": "legs", "legs": [
                {"from": {"location": "gb-1/l2"}, "to": {"object": "box-1"}, "cost": 6.0},
                {"from": {"sector": "hall"}, "to": {"location": "gb-1/l1"}, "cost": 4.5}]},
        ]}),
    );
    let d = client.ok("next_decision", json!({"session": s}));
    client.ok("explain", json!({"session": s}));
    let answer = json!({"type": "observation", "feature": d["simple_feature"], "args": d["args"], "value": false});
    client.ok(
        "report",
        json!({"session": s, "action": d["action"], "percepts": [answer]}),
    );
    // Refusals: a duplicate report, an unknown feature, a bad position type.
    client.code(
        "report",
        json!({"session": s, "action": d["action"], "percepts": [answer]}),
    );
    client.code(
        "perceive",
        json!({"session": s, "percepts": [{"type": "observation", "feature": "nope", "args": ["gb-1"], "value": null}]}),
    );
    client.code(
        "perceive",
        json!({"session": s, "percepts": [{"type": "robot", "at": "here"}]}),
    );
    client.ok("candidates", json!({"session": s}));
    client.ok("trace", json!({"session": s, "since": 0}));
    client.ok("explain", json!({"session": s}));
    client.code("no_such_method", json!({}));
    s
}
