//! A check reported undecided again and again, with the robot at rest, is a
//! steady state: the engine makes the same check with the same work every
//! time. This is the cycle `benches/engine.rs` times (issue 14: when each
//! undecided try appended the robot's pose to the fact's tried places, the
//! check grew by one place per cycle and the benchmark measured how long it
//! had run, not the decision).

use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

use ferret_core::strategy::{self, CandidateView, Choice, Context, FeatureView, Pick, Stop, Ties};
use ferret_core::{
    Check, Decision, Engine, EngineConfig, ObjectPercept, Observed, Percept, Strategy, Vec2,
};
use ferret_lang::Domain;

/// The benchmark's domain.
const DOMAIN: &str = r#"
t0(?o : object){ robot-actions: (a0(?o)) }
t1(?o : object){ robot-actions: (a1(?o)) }
feature x0(?x : object) by t0(?x);
feature x1(?x : object) by t1(?x);
prior x0(?x) : 0.5;
prior x1(?x) : 0.7;
cost a0 = 1;
cost a1 = 2;
query q = find(object(?x)):(and <x0(?x)>, <x1(?x)>).
"#;

/// The strategy's work: candidates handed to `best_candidate` (a scan) and
/// `candidate_key` calls (re-keys).
#[derive(Default)]
struct Work {
    scanned: AtomicU64,
    keyed: AtomicU64,
}

impl Work {
    fn get(&self) -> (u64, u64) {
        (
            self.scanned.load(Ordering::Relaxed),
            self.keyed.load(Ordering::Relaxed),
        )
    }
}

/// Delegates everything, counting the work.
struct Counted(Box<dyn Strategy>, Arc<Work>);

impl Strategy for Counted {
    fn score(&mut self, choice: &Choice<'_, '_>) -> f64 {
        self.0.score(choice)
    }
    fn name(&self) -> &str {
        self.0.name()
    }
    fn best_candidate(&mut self, c: &[CandidateView<'_>], ties: &mut Ties<'_>) -> Pick {
        self.1.scanned.fetch_add(c.len() as u64, Ordering::Relaxed);
        self.0.best_candidate(c, ties)
    }
    fn best_feature(
        &mut self,
        c: &CandidateView<'_>,
        f: &[FeatureView<'_>],
        ties: &mut Ties<'_>,
    ) -> Pick {
        self.0.best_feature(c, f, ties)
    }
    fn best_sub_feature(
        &mut self,
        c: &CandidateView<'_>,
        p: &FeatureView<'_>,
        s: &[FeatureView<'_>],
        ties: &mut Ties<'_>,
    ) -> Pick {
        self.0.best_sub_feature(c, p, s, ties)
    }
    fn stop(&mut self, c: &[CandidateView<'_>], ctx: Context<'_>) -> Option<Stop> {
        self.0.stop(c, ctx)
    }
    fn candidate_key(&mut self, c: &CandidateView<'_>) -> Option<f64> {
        self.1.keyed.fetch_add(1, Ordering::Relaxed);
        self.0.candidate_key(c)
    }
}

/// Everything one cycle's work is counted by: node evaluations so far, and
/// the strategy's scans and re-keys.
fn counters(e: &Engine, work: &Work) -> (u64, u64, u64) {
    let evaluations = e.candidates().map(|c| c.evaluations).sum();
    let (scanned, keyed) = work.get();
    (evaluations, scanned, keyed)
}

/// One decision, which must be a check, and its undecided report.
fn cycle(e: &mut Engine) -> Check {
    let Decision::Check(c) = e.next_decision() else {
        panic!("every decision is a check")
    };
    e.report(c.action, [c.answer(Observed::Undecided)]).unwrap();
    c
}

#[test]
fn an_undecided_check_repeated_from_one_place_is_a_steady_state() {
    let d = Domain::parse(DOMAIN).unwrap();
    let (n, cycles) = (50, 300);
    for name in strategy::NAMES {
        let work = Arc::new(Work::default());
        let config = EngineConfig {
            record_trace: false,
            // Why unbounded: the leaf is never given up, as in the bench.
            max_undecided: u32::MAX,
            ..EngineConfig::default()
        };
        let strategy = Counted(strategy::by_name(name).unwrap(), work.clone());
        let mut e = Engine::builder(d.clone(), d.query("q").unwrap().clone())
            .config(config)
            .strategy(strategy)
            .build();
        let mut percepts = vec![Percept::Robot { at: Vec2::ZERO }];
        for i in 0..n {
            let id = format!("o{i}");
            let at = Vec2::new((i % 7) as f32, (i / 7) as f32);
            percepts.push(ObjectPercept::new(id.clone(), "thing").at(at).into());
            percepts.push(Percept::Belief {
                feature: "x0".into(),
                args: vec![id],
                value: "true".into(),
                p: 0.05 + 0.9 * (i as f64 + 0.5) / n as f64,
            });
        }
        e.perceive(percepts).unwrap();
        // The first cycle builds the index and makes the first try (no place
        // tried yet); from the second on every cycle must be alike.
        cycle(&mut e);
        let first = cycle(&mut e);
        assert_eq!(first.tried_from, [Vec2::ZERO], "{name}");
        let mut before = counters(&e, &work);
        let mut per_cycle = None;
        for k in 0..cycles {
            let c = cycle(&mut e);
            let after = counters(&e, &work);
            let spent = (after.0 - before.0, after.1 - before.1, after.2 - before.2);
            before = after;
            assert_eq!(
                Check {
                    action: first.action,
                    ..c
                },
                first,
                "{name}: cycle {k} checks something else"
            );
            let per_cycle = *per_cycle.get_or_insert(spent);
            assert_eq!(
                spent, per_cycle,
                "{name}: cycle {k} works more (evaluations, scanned, keyed)"
            );
        }
    }
}
