//! A full search over TCP on 127.0.0.1: the engine in the server, the
//! simulated world in the client. The same scenario and seed run
//! in-process (`ferret_sim::run_episode`, a second method) must end the
//! same way after the same number of decisions and checks.

use crate::common;

use common::{TestServer, episode};
use ferret_core::EngineConfig;
use ferret_eval::harness::named_scenario;
use ferret_serve::{Limits, Server};
use ferret_sim::{EpisodeOptions, Outcome, run_episode};

fn in_process(name: &str, seed: u64) -> common::WireOutcome {
    let scenario = named_scenario(name).unwrap();
    // Why no path costs: the client here sends the world's percepts only
    // (it cannot place the engine's observation locations to give their
    // path lengths), so the in-process run is given the same.
    let options = EpisodeOptions {
        path_costs: false,
        ..EpisodeOptions::fast()
    };
    let r = run_episode(&scenario, seed, &options);
    let end = match &r.outcome {
        Outcome::Found { object, .. } => ("found".to_owned(), object.clone()),
        Outcome::Accepted { object, .. } => ("accepted".to_owned(), object.clone()),
        Outcome::Failed(f) => ("failed".to_owned(), f.kind.name().to_owned()),
        other => panic!("{name}/{seed}: {other:?}"),
    };
    common::WireOutcome {
        end,
        decisions: r.decisions,
        observations: r.observations,
    }
}

#[test]
fn a_search_over_tcp_ends_as_the_same_search_in_process() {
    let server = TestServer::start(Server::new(Limits::default()));
    let mut client = server.client();
    let mut found = 0;
    for name in ["gas-bottles", "ethanol", "gen:3", "gen-noise:15"] {
        let scenario = named_scenario(name).unwrap();
        // The wire gives checks and target; every other setting must be
        // the default for the two runs to be the same search.
        let c = &scenario.engine_settings().config;
        let expected = EngineConfig {
            check_mode: c.check_mode,
            target: c.target,
            record_trace: c.record_trace,
            trace_all_candidates: c.trace_all_candidates,
            // Both runs name the paper's rule.
            default_strategy: c.default_strategy,
            ..EngineConfig::default()
        };
        assert_eq!(c, &expected, "{name} has other engine settings");
        for seed in 0..4 {
            let wire = episode(&mut client, &scenario, seed);
            assert_eq!(wire, in_process(name, seed), "{name} seed {seed}");
            assert!(wire.decisions > 0, "{name} seed {seed}");
            found += usize::from(wire.end.0 == "found");
        }
    }
    assert!(found > 0, "at least one search found its object");
    // Every session was closed by its episode.
    let mut c2 = server.client();
    assert_eq!(c2.ok("status", serde_json::json!({}))["sessions"], 0);
}
