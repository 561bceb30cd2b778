//! The limits a server enforces, their defaults, and the error each one
//! is refused with (its own `data.limit` name and its value as `data.max`).

use crate::messages::LimitsWire;
use crate::rpc::RpcError;

/// What one server allows. Every limit bounds the memory or the work a
/// client can make the server spend; each has its own error.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Limits {
    /// The longest request line, in bytes, newline excluded (default
    /// 1 MiB). A longer line is skipped unread to its newline and refused
    /// as `message_bytes`.
    pub max_message_bytes: usize,
    /// Sessions open at once on one connection (default 16): `sessions_per_connection`.
    pub max_sessions_per_connection: usize,
    /// Sessions open at once on the server (default 256): `sessions`.
    pub max_sessions: usize,
    /// Seconds a session may stay untouched before it is closed (default 600).
    pub idle_timeout_s: u64,
    /// Objects one session may know, each a candidate or not (default
    /// 10 000): `candidates`. It bounds a session's memory.
    pub max_candidates: usize,
    /// TCP connections open at once (default 128): `connections`.
    pub max_connections: usize,
    /// Trace records a session opened with `trace: true` holds for
    /// `trace` (default 10 000): the oldest go first, and `trace` says
    /// where the held ones start. It bounds a long search's memory.
    pub max_trace_records: usize,
}

impl Default for Limits {
    fn default() -> Limits {
        Limits {
            max_message_bytes: 1 << 20,
            max_sessions_per_connection: 16,
            max_sessions: 256,
            idle_timeout_s: 600,
            max_candidates: 10_000,
            max_connections: 128,
            max_trace_records: 10_000,
        }
    }
}

impl Limits {
    /// The limits as `status` states them.
    pub fn to_wire(&self) -> LimitsWire {
        LimitsWire {
            max_message_bytes: self.max_message_bytes as u64,
            max_sessions_per_connection: self.max_sessions_per_connection as u64,
            max_sessions: self.max_sessions as u64,
            idle_timeout_s: self.idle_timeout_s,
            max_candidates: self.max_candidates as u64,
            max_connections: self.max_connections as u64,
            max_trace_records: self.max_trace_records as u64,
        }
    }

    /// A line of `bytes` bytes (at least) is over `max_message_bytes`.
    pub fn message_too_long(&self, bytes: usize) -> RpcError {
        let max = self.max_message_bytes;
        RpcError::limit(
            "message_bytes",
            max as u64,
            format!(
                "the message is longer than max_message_bytes = {max} bytes (at least {bytes} bytes); it was skipped"
            ),
        )
    }

    /// Opening one more session on a connection that has `open`.
    pub fn sessions_per_connection(&self) -> RpcError {
        let max = self.max_sessions_per_connection;
        RpcError::limit(
            "sessions_per_connection",
            max as u64,
            format!(
                "this connection already has max_sessions_per_connection = {max} sessions open: close one first"
            ),
        )
    }

    /// Opening one more session on a full server.
    pub fn sessions(&self) -> RpcError {
        let max = self.max_sessions;
        RpcError::limit(
            "sessions",
            max as u64,
            format!("the server already has max_sessions = {max} sessions open"),
        )
    }

    /// Percepts that would make a session know more than `max_candidates` objects.
    pub fn candidates(&self, known: usize, new: usize) -> RpcError {
        let max = self.max_candidates;
        RpcError::limit(
            "candidates",
            max as u64,
            format!(
                "the session knows {known} objects and the percepts name {new} new ones: more than max_candidates = {max}; nothing was applied"
            ),
        )
    }

    /// A connection over `max_connections`.
    pub fn connections(&self) -> RpcError {
        let max = self.max_connections;
        RpcError::limit(
            "connections",
            max as u64,
            format!("the server already has max_connections = {max} connections open"),
        )
    }
}
