//! The hook for session logs: a [`SessionLogs`] makes one
//! [`SessionRecorder`] per session opened with `log: true`, and the
//! session tells it everything that happens (an MCAP writer plugs in here).
//! Every method has a no-op default, so a recorder implements only what it
//! writes.

use ferret_core::{ActionId, Decision, Percept, TraceEvent, Truth};

/// What a session was opened with, for its log's header.
#[derive(Clone, Debug, PartialEq)]
pub struct OpenInfo {
    /// The session's handle (`s1`).
    pub session: String,
    /// The domain's text.
    pub domain_text: String,
    /// The query's name.
    pub query: String,
    /// The strategy's name.
    pub strategy: String,
    /// The engine's seed.
    pub seed: u64,
}

/// Receives one session's events, in order. Called on the connection's
/// thread while the request is handled: a slow recorder slows only its
/// own connection, and one that panics loses only its session (-32603).
pub trait SessionRecorder: Send {
    /// The session was opened.
    fn on_open(&mut self, _info: &OpenInfo) {}
    /// Percepts were accepted by `perceive`.
    fn on_perceive(&mut self, _percepts: &[Percept]) {}
    /// `next_decision` answered this.
    fn on_decision(&mut self, _decision: &Decision) {}
    /// A report was accepted; the engine made `result` of it.
    fn on_report(&mut self, _action: ActionId, _percepts: &[Percept], _result: Option<Truth>) {}
    /// The engine's trace records of the call just made (after the
    /// `on_perceive`, `on_decision` or `on_report` of the same call): the
    /// candidates' P over time and the strategy's reasons.
    fn on_records(&mut self, _records: &[TraceEvent]) {}
    /// The session is closed (by `close`, the idle timeout, its connection
    /// ending, or the server shutting down): flush here.
    fn on_close(&mut self) {}
}

/// Makes the recorder of each logged session (e.g. one file per session
/// under `--log-dir`).
pub trait SessionLogs: Send + Sync {
    /// A recorder for the session described by `info`, or why none can be
    /// made (refused as a config error).
    fn recorder(&self, info: &OpenInfo) -> Result<Box<dyn SessionRecorder>, String>;
}
