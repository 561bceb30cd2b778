//! The params and results of each method (docs/protocol.md), as they
//! travel. Params refuse unknown fields so that a misspelt option is an
//! error, not a silent default.

use std::collections::BTreeMap;

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::wire::{CandidateWire, DecisionWire, PerceptWire, Value};

/// `auth`: the token of a server listening beyond loopback.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct AuthParams {
    /// The contents of the server's `--token-file` (trimmed).
    pub token: String,
}

/// `auth`'s result.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct AuthResult {
    /// Always `true`: a wrong token is an error.
    pub authenticated: bool,
}

/// `status` takes no params.
#[derive(Clone, Debug, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct StatusParams {}

/// The limits a server enforces, as `status` states them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LimitsWire {
    /// The longest request line, in bytes (newline excluded).
    pub max_message_bytes: u64,
    /// Sessions open at once on one connection.
    pub max_sessions_per_connection: u64,
    /// Sessions open at once on the server.
    pub max_sessions: u64,
    /// Seconds a session may stay untouched before it is closed.
    pub idle_timeout_s: u64,
    /// Objects one session may know (each may become a candidate).
    pub max_candidates: u64,
    /// TCP connections open at once.
    pub max_connections: u64,
    /// Trace records a session holds for `trace` (the last ones).
    pub max_trace_records: u64,
}

/// `status`'s result.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct StatusResult {
    /// The server's version (the ferret workspace's).
    pub version: String,
    /// The protocol's version: 1.
    pub protocol: u32,
    /// Sessions open on this server.
    pub sessions: u64,
    /// Connections open on this server.
    pub connections: u64,
    /// Seconds since the server started.
    pub uptime_s: f64,
    /// The limits.
    pub limits: LimitsWire,
}

/// Where a session's domain comes from.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(untagged, deny_unknown_fields)]
pub enum DomainSource {
    /// A domain text, parsed and checked.
    Text {
        /// The text (as in a `.fer` file).
        text: String,
    },
    /// A domain bundled with ferret.
    Bundled {
        /// `paper`: the paper's domain.
        bundled: String,
    },
}

fn yes() -> bool {
    true
}

/// `open`: one search.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct OpenParams {
    /// The domain.
    pub domain: DomainSource,
    /// The name of one of the domain's queries.
    pub query: String,
    /// The seed of the engine's tie-breaks.
    #[serde(default)]
    pub seed: u64,
    /// A ferret strategy name (`paper`, `ratio`, ...); `null` or left out:
    /// the engine's default, the best measured one (`default_why` in the
    /// result says which and why).
    #[serde(default)]
    pub strategy: Option<String>,
    /// `bayes` (default) or `perfect`.
    #[serde(default)]
    pub checks: Option<String>,
    /// `independent`, `unique`, or `null`: the domain's own.
    #[serde(default)]
    pub target: Option<String>,
    /// Engine settings by the keys of `ferret run --engine`
    /// (`accept-answer`, `max-undecided`, ...).
    #[serde(default)]
    pub engine: BTreeMap<String, serde_json::Number>,
    /// Whether the engine records its trace (for `trace`).
    #[serde(default = "yes")]
    pub trace: bool,
    /// Whether the session is logged (needs a server with `--log-dir`).
    #[serde(default)]
    pub log: bool,
}

/// `open`'s result.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct OpenResult {
    /// The session's handle, opaque (e.g. `s1`).
    pub session: String,
    /// The query's name.
    pub query: String,
    /// The strategy's name.
    pub strategy: String,
    /// Why the strategy is the engine's default, when `open` named none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub default_why: Option<String>,
}

/// The params of `next_decision`, `candidates`, `explain` and `close`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SessionParams {
    /// The session's handle.
    pub session: String,
}

/// `perceive`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PerceiveParams {
    /// The session's handle.
    pub session: String,
    /// The percepts, validated together: on error none is applied.
    pub percepts: Vec<PerceptWire>,
}

/// `perceive`'s result.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PerceiveResult {
    /// Candidates after the percepts.
    pub candidates: u64,
}

/// `report`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ReportParams {
    /// The session's handle.
    pub session: String,
    /// The pending action's id.
    pub action: u32,
    /// What executing it produced (a check needs its observation).
    #[serde(default)]
    pub percepts: Vec<PerceptWire>,
}

/// `report`'s result.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ReportResult {
    /// The checked simple feature's truth: `true`, `false`, or `null`
    /// (undecided, or after an exploration).
    pub result: Option<Value>,
}

/// `explain`'s result.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ExplainResult {
    /// The query, printed as in the domain (`marked = find(...)`).
    pub query: String,
    /// The strategy's name.
    pub strategy: String,
    /// `bayes` or `perfect`.
    pub checks: String,
    /// `independent` or `unique`.
    pub target: String,
    /// The decision awaiting its report, if any.
    pub pending: Option<DecisionWire>,
    /// Every candidate, in perception order.
    pub candidates: Vec<CandidateWire>,
    /// Checks reported so far.
    pub observations: u64,
    /// Node evaluations so far.
    pub evaluations: u64,
}

/// `trace`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TraceParams {
    /// The session's handle.
    pub session: String,
    /// The index of the first record wanted.
    #[serde(default)]
    pub since: u64,
}

/// `trace`'s result.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TraceResult {
    /// The engine's JSON-lines records from `first`, as objects.
    pub records: Vec<serde_json::Map<String, serde_json::Value>>,
    /// The index of the first record returned: `since`, or more when the
    /// records from `since` were dropped (past `max_trace_records`).
    pub first: u64,
    /// The index to ask from next time.
    pub next: u64,
}

/// `close`'s result.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CloseResult {
    /// Always `true`.
    pub closed: bool,
}
