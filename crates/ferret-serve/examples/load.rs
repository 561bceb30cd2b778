//! Load generator: N client threads, each on its own loopback connection
//! with K sessions at once (K = 1 by default), run simulated episodes (the
//! world here, the engine in the server, in this process) until the calls
//! add up to the target; then a churn of connections opened and dropped.
//! A thread with K sessions interleaves them one decision at a time, as a
//! fleet manager or a multi-robot client would, so N x K sessions are open
//! and searching at once while N calls are in flight. Prints decisions/s,
//! p50/p99 round trip per call, errors, lost sessions, and the process's
//! RSS before and after.
//!
//! With RATE > 0 the load is paced (open loop): each thread starts its
//! decisions on a fixed schedule of RATE per second (the threads' phases
//! spread evenly), as robots that drive and look between calls do, rather
//! than back to back. Unpaced, every thread always has a call in flight, so
//! by Little's law a call's round trip is the calls in flight over the
//! calls per second the 2 cores can make, whatever the server does; paced,
//! the round trip measures the server at that offered load. A decision
//! started more than 1 ms behind its schedule counts as late: many late
//! ones mean the offered load was not carried. Round trips are timed from
//! each call's send, so where decisions start late they understate the
//! wait; paced runs also time each decision from its due time to the
//! reply that ends it (its two calls and the client's world simulation
//! between them), which does not.
//!
//! `cargo run --release -p ferret-serve --example load -- [THREADS] [CALLS] [CHURN] [K] [RATE]`
//! (defaults 64, 200000, 10000, 1, 0 = unpaced).

#[path = "../tests/common/mod.rs"]
mod common;

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use common::{TestServer, WireEpisode};
use ferret_serve::{Limits, Server};

fn rss_kib() -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmRSS:"))
                .and_then(|l| l.split_whitespace().nth(1)?.parse().ok())
        })
        .unwrap_or(0)
}

/// The `p` quantile of `sorted` (0 when empty).
fn quantile(sorted: &[u32], p: f64) -> u32 {
    sorted
        .get(((sorted.len() as f64 - 1.0) * p) as usize)
        .copied()
        .unwrap_or(0)
}

fn arg(i: usize, default: u64) -> u64 {
    std::env::args()
        .nth(i)
        .and_then(|a| a.parse().ok())
        .unwrap_or(default)
}

fn main() {
    let threads = arg(1, 64);
    let target = arg(2, 200_000);
    let churn = arg(3, 10_000);
    let per_connection = arg(4, 1).max(1);
    let rate = arg(5, 0);
    let server = TestServer::start(Server::new(Limits {
        max_connections: 1024,
        ..Limits::default()
    }));
    let scenarios: Arc<Vec<_>> = Arc::new(
        ["gas-bottles", "ethanol", "gen:3", "gen-noise:15"]
            .iter()
            .map(|n| ferret_eval::harness::named_scenario(n).expect("a scenario"))
            .collect(),
    );
    let rss_start = rss_kib();
    let calls = Arc::new(AtomicU64::new(0));
    let decisions = Arc::new(AtomicU64::new(0));
    let latencies = Arc::new(Mutex::new(Vec::<u32>::new()));
    let late = Arc::new(AtomicU64::new(0));
    // Paced decisions from their due time to the reply that ends them.
    let from_due = Arc::new(Mutex::new(Vec::<u32>::new()));
    let started = Instant::now();
    // One schedule for every thread, begun once they have all had time to
    // connect and open, so that the phases spread as said.
    let epoch = started + Duration::from_millis(500);
    let mut handles = Vec::new();
    for t in 0..threads {
        let (calls, decisions, latencies, scenarios, late, from_due) = (
            calls.clone(),
            decisions.clone(),
            latencies.clone(),
            scenarios.clone(),
            late.clone(),
            from_due.clone(),
        );
        let addr = server.addr;
        handles.push(std::thread::spawn(move || {
            let mut client = common::Client::connect(addr);
            client.keep_log = false;
            let mine = Arc::new(Mutex::new(Vec::<u32>::with_capacity(1 << 16)));
            let sink = mine.clone();
            let mut sent = None;
            client.hook = Some(Box::new(move |before| {
                if before {
                    sent = Some(Instant::now());
                } else if let Some(s) = sent.take() {
                    let us = s.elapsed().as_micros().min(u128::from(u32::MAX)) as u32;
                    sink.lock().unwrap().push(us);
                }
            }));
            // Session k of thread t runs seeds t*K + k, then + N*K, ...
            let stride = threads * per_connection;
            let pick = |seed: u64| &scenarios[(seed % scenarios.len() as u64) as usize];
            let mut running: Vec<(u64, WireEpisode)> = (0..per_connection)
                .map(|k| {
                    let seed = t * per_connection + k;
                    (seed, WireEpisode::open(&mut client, pick(seed), seed))
                })
                .collect();
            // Paced: decision i of this thread is due at phase + i / rate.
            let period = (rate > 0).then(|| Duration::from_secs_f64(1.0 / rate as f64));
            let phase = period.map(|p| p.mul_f64(t as f64 / threads as f64));
            let mut due = epoch + phase.unwrap_or_default();
            let mut waited = Vec::<u32>::new();
            'load: loop {
                for (seed, e) in running.iter_mut() {
                    if calls.load(Ordering::Relaxed) >= target {
                        break 'load;
                    }
                    let this_due = due;
                    if let Some(period) = period {
                        let now = Instant::now();
                        if now < due {
                            std::thread::sleep(due - now);
                        } else if now - due > Duration::from_millis(1) {
                            late.fetch_add(1, Ordering::Relaxed);
                        }
                        due += period;
                    }
                    let before = mine.lock().unwrap().len() as u64;
                    // Each step is one decision (its last one the answer).
                    decisions.fetch_add(1, Ordering::Relaxed);
                    if e.step(&mut client).is_some() {
                        *seed += stride;
                        *e = WireEpisode::open(&mut client, pick(*seed), *seed);
                    }
                    let made = mine.lock().unwrap().len() as u64 - before;
                    calls.fetch_add(made, Ordering::Relaxed);
                    if period.is_some() {
                        let us = this_due.elapsed().as_micros().min(u128::from(u32::MAX)) as u32;
                        waited.push(us);
                    }
                }
            }
            // Episodes cut short by the target: their sessions close here.
            drop(running);
            client.kill();
            latencies
                .lock()
                .unwrap()
                .extend(mine.lock().unwrap().iter());
            from_due.lock().unwrap().extend(waited);
        }));
    }
    let mut errors = 0;
    for h in handles {
        if h.join().is_err() {
            errors += 1;
        }
    }
    let seconds = started.elapsed().as_secs_f64();
    // Sessions of the cut-short episodes end with their connections.
    server.eventually(|s| s.connections() == 0);
    let lost = server.server.sessions();
    let rss_load = rss_kib();
    let churn_started = Instant::now();
    for i in 0..churn {
        let mut c = server.client();
        if i % 2 == 0 {
            c.send(b"{\"jsonrpc\":\"2.0\",\"id\":1,\"method\":\"sta");
        }
        c.kill();
        if i % 500 == 499 {
            server.eventually(|s| s.connections() < 256);
        }
    }
    let settled = server.eventually(|s| s.connections() == 0 && s.sessions() == 0);
    let churn_s = churn_started.elapsed().as_secs_f64();
    let rss_end = rss_kib();
    let mut l = latencies.lock().unwrap();
    l.sort_unstable();
    let q = |p: f64| quantile(&l, p);
    let n = calls.load(Ordering::Relaxed);
    let d = decisions.load(Ordering::Relaxed);
    println!(
        "threads {threads} x {per_connection} sessions each, calls {n}, decisions {d} in {seconds:.2} s"
    );
    if rate > 0 {
        println!(
            "paced: {rate} decisions/s per thread ({} offered), {} started over 1 ms late",
            rate.saturating_mul(threads),
            late.load(Ordering::Relaxed)
        );
        let mut w = from_due.lock().unwrap();
        w.sort_unstable();
        let q = |p: f64| quantile(&w, p);
        println!(
            "decision from its due time to its last reply (the world's simulation included): p50 {} us, p99 {} us",
            q(0.5),
            q(0.99)
        );
    }
    println!(
        "decisions/s {:.0}, calls/s {:.0}",
        d as f64 / seconds,
        n as f64 / seconds
    );
    println!(
        "round trip per call: p50 {} us, p99 {} us, max {} us",
        q(0.5),
        q(0.99),
        l.last().copied().unwrap_or(0)
    );
    println!("errors {errors}, lost sessions {lost}");
    println!(
        "churn: {churn} connections opened and dropped in {churn_s:.2} s; all let go: {settled}"
    );
    println!("RSS KiB: start {rss_start}, after load {rss_load}, after churn {rss_end}");
}
