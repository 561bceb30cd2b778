//! The methods: each reads its params, acts on the connection's sessions
//! and returns its result. A refused call changes nothing.

use ferret_core::{ActionId, Percept};
use serde::Serialize;
use serde::de::DeserializeOwned;
use serde_json::Value;

use crate::messages::{
    AuthParams, AuthResult, CloseResult, ExplainResult, OpenParams, OpenResult, PerceiveParams,
    PerceiveResult, ReportParams, ReportResult, SessionParams, StatusParams, StatusResult,
    TraceParams, TraceResult,
};
use crate::rpc::{ErrorKind, RpcError};
use crate::server::Server;
use crate::session::{OpenContext, Session, engine_error};
use crate::table::SessionTable;
use crate::wire::{CandidateWire, DecisionWire, reading};

/// The method names, in the order docs/protocol.md lists them.
pub const METHODS: &[&str] = &[
    "auth",
    "status",
    "open",
    "perceive",
    "next_decision",
    "report",
    "candidates",
    "explain",
    "trace",
    "close",
];

/// What one connection holds.
#[derive(Default)]
pub struct ConnectionState {
    /// Its sessions.
    pub table: SessionTable,
    /// Whether it sent the server's token.
    pub authenticated: bool,
}

/// `params` as `T`, or -32602 naming the field at fault.
fn params<T: DeserializeOwned>(params: Value) -> Result<T, RpcError> {
    serde_path_to_error::deserialize(params).map_err(|e| {
        let path = e.path().to_string();
        let message = e.into_inner().to_string();
        // serde names an unknown or missing field in its message only.
        let named = ["unknown field `", "missing field `"]
            .iter()
            .find_map(|p| message.strip_prefix(p))
            .and_then(|rest| rest.split('`').next());
        // The path ends at an unknown field, before a missing one.
        let field = match (path.as_str(), named) {
            (".", Some(n)) => n.to_owned(),
            (".", None) => "params".to_owned(),
            (p, Some(n)) if !p.ends_with(n) => format!("{p}.{n}"),
            (p, _) => p.to_owned(),
        };
        RpcError::params(&field, format!("params.{field}: {message}"))
    })
}

fn to_value(v: impl Serialize) -> Result<Value, RpcError> {
    serde_json::to_value(v).map_err(|e| {
        RpcError::new(
            ErrorKind::Internal,
            format!("a result could not be written: {e}"),
        )
    })
}

/// The session handle named in `params`, if any (to drop it after a panic).
pub fn session_of(params: &Value) -> Option<String> {
    params.get("session")?.as_str().map(str::to_owned)
}

/// Runs `method` with `params` for a connection.
pub fn call(
    server: &Server,
    conn: &mut ConnectionState,
    method: &str,
    raw: Value,
) -> Result<Value, RpcError> {
    if method == "auth" {
        let p: AuthParams = params(raw)?;
        return match server.token() {
            Some(t) if !same(t.as_bytes(), p.token.as_bytes()) => Err(RpcError::new(
                ErrorKind::Auth,
                "wrong token (the contents of the server's --token-file)",
            )),
            _ => {
                conn.authenticated = true;
                to_value(AuthResult {
                    authenticated: true,
                })
            }
        };
    }
    if server.token().is_some() && !conn.authenticated {
        return Err(RpcError::new(
            ErrorKind::Auth,
            "this server needs a token: send `auth` {token} first",
        ));
    }
    let table = &mut conn.table;
    match method {
        "status" => {
            let _: StatusParams = params(raw)?;
            to_value(StatusResult {
                version: env!("CARGO_PKG_VERSION").to_owned(),
                protocol: 1,
                sessions: server.sessions() as u64,
                connections: server.connections() as u64,
                uptime_s: server.uptime_s(),
                limits: server.limits().to_wire(),
            })
        }
        "open" => open(server, table, params(raw)?),
        "perceive" => {
            let p: PerceiveParams = params(raw)?;
            let s = table.get(server, &p.session)?;
            let percepts: Vec<Percept> = p.percepts.into_iter().map(Percept::from).collect();
            admit(server, s, &percepts)?;
            s.engine
                .perceive(percepts.iter().cloned())
                .map_err(|e| engine_error(&e))?;
            s.learn(&percepts);
            if let Some(r) = &mut s.recorder {
                r.on_perceive(&percepts);
            }
            s.take_records();
            to_value(PerceiveResult {
                candidates: s.engine.candidates().len() as u64,
            })
        }
        "next_decision" => {
            let p: SessionParams = params(raw)?;
            let s = table.get(server, &p.session)?;
            let d = s.engine.next_decision();
            if let Some(r) = &mut s.recorder {
                r.on_decision(&d);
            }
            s.take_records();
            to_value(DecisionWire::from(&d))
        }
        "report" => {
            let p: ReportParams = params(raw)?;
            let s = table.get(server, &p.session)?;
            let percepts: Vec<Percept> = p.percepts.into_iter().map(Percept::from).collect();
            admit(server, s, &percepts)?;
            let action = ActionId(p.action);
            let result = s
                .engine
                .report(action, percepts.iter().cloned())
                .map_err(|e| engine_error(&e))?;
            s.learn(&percepts);
            if let Some(r) = &mut s.recorder {
                r.on_report(action, &percepts, result);
            }
            s.take_records();
            to_value(ReportResult {
                result: reading(result),
            })
        }
        "candidates" => {
            let p: SessionParams = params(raw)?;
            let s = table.get(server, &p.session)?;
            let list: Vec<CandidateWire> = s.engine.candidates().map(CandidateWire::from).collect();
            to_value(list)
        }
        "explain" => {
            let p: SessionParams = params(raw)?;
            let s = table.get(server, &p.session)?;
            let e = &s.engine;
            to_value(ExplainResult {
                query: s.query_text.clone(),
                strategy: e.strategy_name().to_owned(),
                checks: s.checks.to_owned(),
                target: s.target.to_owned(),
                pending: e.pending().map(DecisionWire::from),
                candidates: e.candidates().map(CandidateWire::from).collect(),
                observations: u64::from(e.observations()),
                evaluations: e.evaluations(),
            })
        }
        "trace" => {
            let p: TraceParams = params(raw)?;
            let s = table.get(server, &p.session)?;
            let Some(kept) = &s.records else {
                return to_value(TraceResult {
                    records: Vec::new(),
                    first: 0,
                    next: 0,
                });
            };
            let (first, held) = kept.since(p.since);
            let records = held
                .map(|t| match serde_json::from_str::<Value>(&t.to_json_line()) {
                    Ok(Value::Object(m)) => Ok(m),
                    _ => Err(RpcError::new(
                        ErrorKind::Internal,
                        "a trace record is not a JSON object",
                    )),
                })
                .collect::<Result<_, _>>()?;
            to_value(TraceResult {
                records,
                first,
                next: kept.next(),
            })
        }
        "close" => {
            let p: SessionParams = params(raw)?;
            table.get(server, &p.session)?;
            table.close(server, &p.session);
            to_value(CloseResult { closed: true })
        }
        other => Err(RpcError::new(
            ErrorKind::Method,
            format!("no method `{other}`; methods: {}", METHODS.join(", ")),
        )
        .with("method", other)),
    }
}

fn open(server: &Server, table: &mut SessionTable, p: OpenParams) -> Result<Value, RpcError> {
    table.sweep(server);
    if table.len() >= server.limits().max_sessions_per_connection {
        return Err(server.limits().sessions_per_connection());
    }
    let id = server.reserve_session()?;
    let cx = OpenContext {
        id: id.clone(),
        logs: server.logs(),
        now_ms: server.now_ms(),
        max_trace_records: server.limits().max_trace_records,
        domains: server.domains(),
    };
    match Session::open(&p, cx) {
        Ok(s) => {
            let result = OpenResult {
                session: id.clone(),
                query: p.query.clone(),
                strategy: s.engine.strategy_name().to_owned(),
                default_why: s.engine.default_choice().map(|c| c.why.clone()),
            };
            table.insert(id, s);
            to_value(result)
        }
        Err(e) => {
            server.release_session();
            Err(e)
        }
    }
}

/// Refuses percepts that would make the session know more objects than
/// [`crate::Limits::max_candidates`].
fn admit(server: &Server, s: &Session, percepts: &[Percept]) -> Result<(), RpcError> {
    let new = s.new_objects(percepts).len();
    let known = s.known.len();
    if known + new > server.limits().max_candidates {
        return Err(server.limits().candidates(known, new));
    }
    Ok(())
}

/// Whether two tokens are equal, in time that does not depend on where
/// they differ.
fn same(a: &[u8], b: &[u8]) -> bool {
    a.len() == b.len() && a.iter().zip(b).fold(0u8, |acc, (x, y)| acc | (x ^ y)) == 0
}
