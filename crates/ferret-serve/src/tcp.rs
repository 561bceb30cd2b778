//! Serving over TCP: a thread per connection, at most
//! [`crate::Limits::max_connections`] at once; beyond loopback only with a
//! token.

use std::io::{BufWriter, Write};
use std::net::{SocketAddr, TcpListener, TcpStream};
use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::Duration;

use crate::connection::{Connection, LineReader};
use crate::error::{ServeError, ServeErrorKind};
use crate::rpc;
use crate::server::Server;

/// The address `ferret serve --listen` uses by default.
pub const DEFAULT_ADDR: &str = "127.0.0.1:7347";

/// How often a waiting connection looks at the shutdown flag and its
/// sessions' idle time: the longest a shutdown waits for an idle peer.
const TICK: Duration = Duration::from_millis(200);

/// How long a response may wait for a peer that does not read: past it the
/// connection ends (and its sessions close) rather than hold a thread.
const WRITE_TIMEOUT: Duration = Duration::from_secs(30);

/// Binds `addr` for `server`: refused beyond loopback without a token.
pub fn bind(server: &Server, addr: SocketAddr) -> Result<TcpListener, ServeError> {
    if !addr.ip().is_loopback() && server.token().is_none() {
        return Err(ServeError::needs_token(addr));
    }
    TcpListener::bind(addr)
        .map_err(|e| ServeError::io(ServeErrorKind::Bind, format!("cannot listen on {addr}"), e))
}

/// Accepts connections on `listener` until the server shuts down, then
/// waits for every connection to finish its message in hand and close its
/// sessions.
pub fn serve(server: &Arc<Server>, listener: TcpListener) -> Result<(), ServeError> {
    let io = |what: &str, e| ServeError::io(ServeErrorKind::Io, what.to_owned(), e);
    let _ = listener.set_nonblocking(false);
    let local = listener
        .local_addr()
        .map_err(|e| io("cannot read the listener's address", e))?;
    // Why a waker: accept blocks (a new connection waits for nothing), so
    // a shutdown, which only sets a flag (a signal handler can do no
    // more), is made visible to it by one connection of our own.
    let waker = {
        let server = server.clone();
        std::thread::Builder::new()
            .name("ferret-waker".to_owned())
            .spawn(move || {
                while !server.is_shutting_down() {
                    std::thread::sleep(TICK);
                }
                let _ = TcpStream::connect_timeout(&reachable(local), TICK);
            })
            .map_err(|e| io("cannot start the shutdown waker", e))?
    };
    let mut threads: Vec<JoinHandle<()>> = Vec::new();
    while !server.is_shutting_down() {
        match listener.accept() {
            Ok(_) if server.is_shutting_down() => break,
            Ok((stream, _)) => {
                threads.retain(|t| !t.is_finished());
                if let Some(t) = spawn(server, stream) {
                    threads.push(t);
                }
            }
            // Out of file descriptors, a connection reset before accept:
            // the listener itself is fine; wait a little and go on.
            Err(_) => std::thread::sleep(Duration::from_millis(20)),
        }
    }
    let _ = waker.join();
    for t in threads {
        let _ = t.join();
    }
    Ok(())
}

/// An address that reaches a listener bound to `local` from this host
/// (a listener on 0.0.0.0 or :: is reached on loopback).
fn reachable(local: SocketAddr) -> SocketAddr {
    let mut to = local;
    if to.ip().is_unspecified() {
        to.set_ip(match to {
            SocketAddr::V4(_) => std::net::Ipv4Addr::LOCALHOST.into(),
            SocketAddr::V6(_) => std::net::Ipv6Addr::LOCALHOST.into(),
        });
    }
    to
}

/// Serves one accepted connection on its own thread, or refuses it when
/// the server has `max_connections` already.
fn spawn(server: &Arc<Server>, stream: TcpStream) -> Option<JoinHandle<()>> {
    let _ = stream.set_nonblocking(false);
    let _ = stream.set_nodelay(true);
    let slot = match server.reserve_connection() {
        Ok(slot) => slot,
        Err(e) => {
            let mut s = stream;
            let _ = writeln!(s, "{}", rpc::error_line(&serde_json::Value::Null, &e));
            return None;
        }
    };
    let server = server.clone();
    std::thread::Builder::new()
        .name("ferret-conn".to_owned())
        .spawn(move || {
            let _slot = slot;
            let _ = serve_stream(&server, stream);
        })
        .ok()
}

fn serve_stream(server: &Server, stream: TcpStream) -> std::io::Result<()> {
    stream.set_read_timeout(Some(TICK))?;
    stream.set_write_timeout(Some(WRITE_TIMEOUT))?;
    let mut reader = LineReader::new(stream.try_clone()?, server.limits().max_message_bytes);
    let mut writer = BufWriter::new(stream);
    Connection::new(server).serve(&mut reader, &mut writer)
}
