//! `ferret serve`: the search as a service for robot stacks.
//!
//! JSON-RPC 2.0, one message per line, over stdio ([`stdio::serve`]) or
//! TCP ([`tcp::serve`], loopback unless a token is set). The principal
//! type is [`Server`]: the limits, the session and connection counts, the
//! start time, the token and the shutdown flag that every connection
//! shares. Each [`Connection`] owns its sessions (one
//! [`ferret_core::Engine`] each, built by [`session::Session::open`]) and
//! closes them when it ends. The protocol is docs/protocol.md; its message
//! types are [`wire`] and [`messages`], their JSON Schemas [`schema`].
//!
//! ```
//! use ferret_serve::{Connection, Limits, Server};
//!
//! let server = Server::new(Limits::default());
//! let mut conn = Connection::new(&server);
//! let open = r#"{"jsonrpc":"2.0","id":1,"method":"open","params":{"domain":{"bundled":"paper"},"query":"marked-gas-bottle"}}"#;
//! let reply: serde_json::Value = serde_json::from_str(&conn.handle(open.as_bytes()).unwrap())?;
//! assert_eq!(reply["result"]["session"], "s1");
//! let bad = r#"{"jsonrpc":"2.0","id":2,"method":"next_decision","params":{"session":"s9"}}"#;
//! let reply: serde_json::Value = serde_json::from_str(&conn.handle(bad.as_bytes()).unwrap())?;
//! assert_eq!(reply["error"]["code"], -32003);
//! # Ok::<(), serde_json::Error>(())
//! ```
//!
//! **Reliability.** A bad message gets an error reply and changes nothing;
//! a line over [`Limits::max_message_bytes`] is skipped without being
//! held whole; each request runs under `catch_unwind` (a panic answers
//! -32603 and drops only the session involved); a connection that ends,
//! however it ends, loses its sessions and nothing else.
#![deny(missing_docs)]

pub mod clock;
mod connection;
mod domains;
mod error;
mod limits;
pub mod messages;
mod methods;
pub mod recorder;
pub mod records;
pub mod rpc;
pub mod schema;
mod server;
pub mod session;
pub mod stdio;
mod table;
pub mod tcp;
pub mod wire;

pub use clock::{Clock, ManualClock, SystemClock};
pub use connection::{Connection, Line, LineReader, LineSource};
pub use error::{ServeError, ServeErrorKind};
pub use limits::Limits;
pub use methods::METHODS;
pub use recorder::{OpenInfo, SessionLogs, SessionRecorder};
pub use rpc::{ErrorKind, RpcError};
pub use server::Server;
