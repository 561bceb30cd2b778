//! [`Server`]: what every connection shares (limits, the session and
//! connection counts, the start time, the token, the shutdown flag).

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};

use crate::clock::{Clock, SystemClock};
use crate::domains::DomainCache;
use crate::limits::Limits;
use crate::recorder::SessionLogs;
use crate::rpc::RpcError;

/// A ferret server: the state its connections share. Sessions themselves
/// belong to their connection ([`crate::Connection`]) and end with it; the
/// server only counts them, to enforce [`Limits::max_sessions`].
pub struct Server {
    limits: Limits,
    token: Option<String>,
    clock: Arc<dyn Clock>,
    start_ms: u64,
    sessions: AtomicUsize,
    connections: AtomicUsize,
    next_session: AtomicU64,
    logs: Option<Arc<dyn SessionLogs>>,
    shutdown: Arc<AtomicBool>,
    domains: DomainCache,
}

impl Server {
    /// A server with these limits, no token, no session logs, the system clock.
    pub fn new(limits: Limits) -> Server {
        let clock: Arc<dyn Clock> = Arc::new(SystemClock::default());
        Server {
            limits,
            token: None,
            start_ms: clock.now_ms(),
            clock,
            sessions: AtomicUsize::new(0),
            connections: AtomicUsize::new(0),
            next_session: AtomicU64::new(1),
            logs: None,
            shutdown: Arc::new(AtomicBool::new(false)),
            domains: DomainCache::default(),
        }
    }

    /// Every connection must first `auth` with `token`.
    pub fn with_token(mut self, token: impl Into<String>) -> Server {
        self.token = Some(token.into());
        self
    }

    /// Another clock (a [`crate::ManualClock`] in tests).
    pub fn with_clock(mut self, clock: Arc<dyn Clock>) -> Server {
        self.start_ms = clock.now_ms();
        self.clock = clock;
        self
    }

    /// Sessions opened with `log: true` are recorded by `logs`.
    pub fn with_logs(mut self, logs: Arc<dyn SessionLogs>) -> Server {
        self.logs = Some(logs);
        self
    }

    /// The limits.
    pub fn limits(&self) -> &Limits {
        &self.limits
    }

    /// The token connections must send, if any.
    pub fn token(&self) -> Option<&str> {
        self.token.as_deref()
    }

    /// The recorder factory, if any.
    pub fn logs(&self) -> Option<&dyn SessionLogs> {
        self.logs.as_deref()
    }

    /// The domains its sessions opened, kept checked.
    pub(crate) fn domains(&self) -> &DomainCache {
        &self.domains
    }

    /// Now, by the server's clock, in ms.
    pub fn now_ms(&self) -> u64 {
        self.clock.now_ms()
    }

    /// Seconds since the server was made.
    pub fn uptime_s(&self) -> f64 {
        self.now_ms().saturating_sub(self.start_ms) as f64 / 1000.0
    }

    /// Sessions open on the server.
    pub fn sessions(&self) -> usize {
        self.sessions.load(Ordering::SeqCst)
    }

    /// Connections open on the server.
    pub fn connections(&self) -> usize {
        self.connections.load(Ordering::SeqCst)
    }

    /// Asks every connection to stop after the message in hand (SIGTERM).
    pub fn shutdown(&self) {
        self.shutdown.store(true, Ordering::SeqCst);
    }

    /// Whether [`Server::shutdown`] was called.
    pub fn is_shutting_down(&self) -> bool {
        self.shutdown.load(Ordering::SeqCst)
    }

    /// The shutdown flag, for a signal handler to set.
    pub fn shutdown_flag(&self) -> Arc<AtomicBool> {
        self.shutdown.clone()
    }

    /// Counts one more session, or refuses it ([`Limits::max_sessions`]).
    pub(crate) fn reserve_session(&self) -> Result<String, RpcError> {
        let max = self.limits.max_sessions;
        self.sessions
            .fetch_update(Ordering::SeqCst, Ordering::SeqCst, |n| {
                (n < max).then(|| n + 1)
            })
            .map_err(|_| self.limits.sessions())?;
        let n = self.next_session.fetch_add(1, Ordering::SeqCst);
        Ok(format!("s{n}"))
    }

    /// Counts one session less.
    pub(crate) fn release_session(&self) {
        self.sessions.fetch_sub(1, Ordering::SeqCst);
    }

    /// Counts one more connection, or refuses it ([`Limits::max_connections`]).
    pub(crate) fn reserve_connection(self: &Arc<Server>) -> Result<ConnectionSlot, RpcError> {
        let max = self.limits.max_connections;
        self.connections
            .fetch_update(Ordering::SeqCst, Ordering::SeqCst, |n| {
                (n < max).then(|| n + 1)
            })
            .map_err(|_| self.limits.connections())?;
        Ok(ConnectionSlot(self.clone()))
    }
}

/// A counted connection; counted out when dropped (a panic included).
pub(crate) struct ConnectionSlot(Arc<Server>);

impl Drop for ConnectionSlot {
    fn drop(&mut self) {
        self.0.connections.fetch_sub(1, Ordering::SeqCst);
    }
}
