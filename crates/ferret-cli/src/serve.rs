//! `ferret serve`: the search as a JSON-RPC 2.0 service, over stdio or
//! TCP (docs/protocol.md); SIGTERM and SIGINT stop it gracefully.

use std::net::SocketAddr;
use std::path::PathBuf;
use std::sync::Arc;

use anyhow::{Context, bail};
use ferret_serve::{Limits, Server};

use crate::Outcome;

/// The options of `ferret serve`.
#[derive(clap::Args, Debug)]
#[command(group(clap::ArgGroup::new("transport").required(true).args(["stdio", "listen"])))]
pub struct Args {
    /// Serve one connection on stdin / stdout (for a process that spawns ferret).
    #[arg(long)]
    stdio: bool,
    /// Listen on ADDR (e.g. 127.0.0.1:7347); an address beyond loopback
    /// needs --token-file.
    #[arg(long, value_name = "ADDR", num_args = 0..=1, default_missing_value = ferret_serve::tcp::DEFAULT_ADDR)]
    listen: Option<SocketAddr>,
    /// A file holding the token every connection must send first (`auth`).
    #[arg(long, value_name = "FILE")]
    token_file: Option<PathBuf>,
    /// Sessions open at once on the server.
    #[arg(long, value_name = "N", default_value_t = Limits::default().max_sessions)]
    max_sessions: usize,
    /// Sessions open at once on one connection.
    #[arg(long, value_name = "N", default_value_t = Limits::default().max_sessions_per_connection)]
    max_sessions_per_connection: usize,
    /// The longest request line, in bytes.
    #[arg(long, value_name = "BYTES", default_value_t = Limits::default().max_message_bytes)]
    max_message_bytes: usize,
    /// Seconds a session may stay untouched before it is closed.
    #[arg(long, value_name = "SECONDS", default_value_t = Limits::default().idle_timeout_s)]
    idle_timeout: u64,
    /// Objects one session may know (each may become a candidate).
    #[arg(long, value_name = "N", default_value_t = Limits::default().max_candidates)]
    max_candidates: usize,
    /// TCP connections open at once.
    #[arg(long, value_name = "N", default_value_t = Limits::default().max_connections)]
    max_connections: usize,
    /// Trace records a session opened with `"trace": true` holds (its last).
    #[arg(long, value_name = "N", default_value_t = Limits::default().max_trace_records)]
    max_trace_records: usize,
    /// Write each session opened with `"log": true` as an MCAP file here
    /// (docs/logs.md); without it, such an open is refused.
    #[arg(long, value_name = "DIR")]
    log_dir: Option<PathBuf>,
}

/// Serves until the input ends (stdio) or a signal arrives.
pub fn run(args: &Args) -> anyhow::Result<Outcome> {
    let limits = Limits {
        max_message_bytes: args.max_message_bytes,
        max_sessions_per_connection: args.max_sessions_per_connection,
        max_sessions: args.max_sessions,
        idle_timeout_s: args.idle_timeout,
        max_candidates: args.max_candidates,
        max_connections: args.max_connections,
        max_trace_records: args.max_trace_records,
    };
    let mut server = Server::new(limits);
    if let Some(path) = &args.token_file {
        let token = std::fs::read_to_string(path)
            .with_context(|| format!("cannot read the token file {}", path.display()))?;
        let token = token.trim();
        if token.is_empty() {
            bail!("the token file {} is empty", path.display());
        }
        server = server.with_token(token);
    }
    if let Some(dir) = &args.log_dir {
        server = server.with_logs(Arc::new(crate::serve_log::McapLogs::new(dir)?));
    }
    let server = Arc::new(server);
    for signal in [signal_hook::consts::SIGTERM, signal_hook::consts::SIGINT] {
        signal_hook::flag::register(signal, server.shutdown_flag())
            .context("cannot install the signal handlers")?;
    }
    if args.stdio {
        let mut out = std::io::BufWriter::new(std::io::stdout().lock());
        ferret_serve::stdio::serve(&server, std::io::stdin(), &mut out)?;
    } else if let Some(addr) = args.listen {
        let listener = ferret_serve::tcp::bind(&server, addr)?;
        let local = listener
            .local_addr()
            .context("the listener has no address")?;
        // On stderr: stdout may be a pipe a supervisor reads.
        eprintln!("ferret serve: listening on {local}");
        ferret_serve::tcp::serve(&server, listener)?;
    }
    Ok(Outcome::Clean)
}
