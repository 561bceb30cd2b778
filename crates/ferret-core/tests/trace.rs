//! The default trace lists, at each decision, only the candidates whose
//! record changed; carried forward it gives the full list that
//! `trace_all_candidates` records, decision for decision.

use crate::common;

use common::{domain, drive};
use ferret_core::trace::CandidateRecord;
use ferret_core::{Engine, EngineConfig, ObjectPercept, Observation, Observed, TraceEvent, Vec2};
use ferret_lang::model::TargetModel;

/// Twelve objects with 1 to 4 observation locations; every third object
/// shows its mark from its last location, the others show none.
fn searched(config: EngineConfig, seed: u64) -> Vec<TraceEvent> {
    let d = domain();
    let q = d.query("marked").unwrap().clone();
    let mut e = Engine::builder(d, q).seed(seed).config(config).build();
    let objects = (0..12).map(|i| {
        let ring = (0..1 + i % 4)
            .map(|k| Vec2::new(i as f32, k as f32))
            .collect();
        ObjectPercept::new(format!("o{i}"), "thing")
            .viewpoints(ring)
            .into()
    });
    e.perceive(objects).unwrap();
    drive(
        &mut e,
        |c| {
            let i: usize = c.args[0][1..].parse().unwrap();
            let last = format!("o{i}/l{}", i % 4 + 1);
            let seen = i % 3 == 2 && c.args[1] == last;
            let args = [c.args[0].as_str(), c.args[1].as_str()];
            vec![Observation::new("observed-mark", &args, Observed::bool(seen)).into()]
        },
        |_| vec![],
        200,
    );
    e.take_trace()
}

/// The `Decided` events' candidate lists and decisions.
fn decided(trace: &[TraceEvent]) -> Vec<(Vec<CandidateRecord>, String)> {
    trace
        .iter()
        .filter_map(|ev| match ev {
            TraceEvent::Decided {
                candidates,
                decision,
                ..
            } => Some((candidates.clone(), format!("{decision:?}"))),
            _ => None,
        })
        .collect()
}

fn configs(target: TargetModel) -> (EngineConfig, EngineConfig) {
    let changed = EngineConfig {
        target: Some(target),
        ..EngineConfig::paper()
    };
    let all = EngineConfig {
        trace_all_candidates: true,
        ..changed.clone()
    };
    (changed, all)
}

#[test]
fn carried_forward_the_default_lists_are_the_full_lists() {
    for target in [TargetModel::Independent, TargetModel::Unique] {
        for seed in 0..10 {
            let (changed, all) = configs(target);
            let (short, full) = (
                decided(&searched(changed, seed)),
                decided(&searched(all, seed)),
            );
            assert_eq!(short.len(), full.len(), "{target:?} seed {seed}");
            let mut last: Vec<CandidateRecord> = Vec::new();
            for (k, ((listed, d1), (every, d2))) in short.iter().zip(&full).enumerate() {
                assert_eq!(d1, d2, "the same decision ({target:?}, seed {seed})");
                for r in listed {
                    match last.iter_mut().find(|l| l.object == r.object) {
                        Some(l) => *l = r.clone(),
                        None => last.push(r.clone()),
                    }
                }
                assert_eq!(&last, every, "decision {k} ({target:?}, seed {seed})");
            }
        }
    }
}

/// Independent candidates under perfect checks: every check changes the
/// checked candidate's P or truth and no other, so after the first decision
/// each list holds exactly the candidates whose full record differs from
/// the decision before: here the one checked.
#[test]
fn independent_candidates_list_exactly_what_changed() {
    for seed in 0..10 {
        let (changed, all) = configs(TargetModel::Independent);
        let short = decided(&searched(changed, seed));
        let full = decided(&searched(all, seed));
        assert_eq!(short[0].0.len(), 12, "the first decision lists them all");
        for k in 1..full.len() {
            let differ: Vec<&CandidateRecord> = full[k]
                .0
                .iter()
                .filter(|r| !full[k - 1].0.contains(r))
                .collect();
            let listed: Vec<&CandidateRecord> = short[k].0.iter().collect();
            assert_eq!(listed, differ, "decision {k}, seed {seed}");
            assert_eq!(listed.len(), 1, "decision {k}, seed {seed}");
        }
    }
}
