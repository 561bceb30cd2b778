//! Which features an unlabelled fit takes as held by at most one object
//! per world (the run-level model of `unique.rs`), chosen from the data
//! when the user names none.
//!
//! Why: under adaptive reading (a search that stops at what it finds),
//! fitting such a feature's facts one by one reads its sensor low (−0.08
//! in the mark detector's tpr on series 1, docs/calibrate.md), and only
//! the worlds know whether it applies. Both models give the readings a
//! likelihood, and the search's choice of what to read depends only on
//! what was read, so the two can be weighed against each other on the
//! logs alone: each simple feature read (each of its values, for one
//! that is not boolean) is fitted per run, and taken when its
//! log-likelihood gain over independent facts exceeds the Bayesian
//! information criterion's price of its extra parameters, ½·k·ln(runs),
//! by [`MARGIN`]. Where there is more than one holder per world
//! (independent facts read in the same world), the run-level model
//! cannot explain the readings and loses by far.

use ferret_lang::Domain;
use ferret_lang::model::FeatureKind;
use serde::Serialize;

use crate::data::Data;
use crate::em::{self, Params};
use crate::unique::Groups;

/// How much the run-level model's log-likelihood, less its price, must
/// exceed that of independent facts: ln 20, strong evidence on Kass and
/// Raftery's scale of Bayes factors.
///
/// Why a margin: where the two models explain the readings equally (a
/// shape read once per object, whose holders the readings cannot tell
/// apart), the gain is a fraction of a nat either way, and a model taken
/// on it would be named in the report for nothing (series 1's
/// `shape=bottle`: +0.5 on 1 000 runs; its mark: +124).
pub const MARGIN: f64 = 2.995_732_273_553_991;

/// How one feature fared against independent facts (serialised with
/// [`UniqueTest::chosen`] as `chosen`).
#[derive(Clone, Debug, PartialEq)]
pub struct UniqueTest {
    /// The feature, or `feature=value`, whose run-level fit gained most.
    pub feature: String,
    /// Its fit's log-likelihood less that of independent facts.
    pub gain: f64,
    /// The criterion's price of its extra parameters.
    pub price: f64,
}

impl UniqueTest {
    /// Whether the data favour one holder per world.
    pub fn chosen(&self) -> bool {
        self.gain - self.price > MARGIN
    }
}

impl Serialize for UniqueTest {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let mut out = s.serialize_struct("UniqueTest", 4)?;
        out.serialize_field("feature", &self.feature)?;
        out.serialize_field("gain", &self.gain)?;
        out.serialize_field("price", &self.price)?;
        out.serialize_field("chosen", &self.chosen())?;
        out.end()
    }
}

/// A feature one holder per world could not be tried on, fitted as
/// independent facts.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Untested {
    /// The feature (or `feature=value`).
    pub feature: String,
    /// Why, in words.
    pub why: String,
}

/// What [`choose`] found: per simple feature read (in `data`'s order) its
/// best run-level fit against independent facts, with its groups when
/// chosen; and the features the model could not be tried on, each with
/// why (read from more places than it sums over, or likelihoods that are
/// not finite), left independent. A valued feature's domain values are
/// tried one by one, read or not; a feature of fewer than two values has
/// nothing to choose and is neither.
pub(crate) struct Choice {
    pub tests: Vec<(UniqueTest, Option<Groups>)>,
    pub untested: Vec<Untested>,
}

/// Chooses; see [`Choice`].
pub(crate) fn choose(
    domain: &Domain,
    data: &Data,
    start: &[Params],
    max_iterations: usize,
) -> Choice {
    let independent = em::point(data, start, &[], max_iterations).log_likelihood;
    let mut tests = Vec::new();
    let mut untested = Vec::new();
    for (index, info) in data.features.iter().enumerate() {
        let Some(id) = domain.feature_id(&info.name) else {
            continue;
        };
        let FeatureKind::Simple(simple) = domain.feature(id).kind() else {
            continue;
        };
        let values: Vec<u32> = match info.true_index {
            Some(yes) => vec![yes],
            None if info.values >= 2 => (0..info.values).collect(),
            None => Vec::new(),
        };
        let mut best: Option<(UniqueTest, Groups)> = None;
        let mut refused = None;
        for value in values {
            let groups = match Groups::new(data, index, value, &info.name) {
                Ok(groups) => groups,
                Err(e) => {
                    refused = Some(Untested {
                        feature: info.name.clone(),
                        why: e.message,
                    });
                    continue;
                }
            };
            let fit = em::point(data, start, std::slice::from_ref(&groups), max_iterations);
            let feature = match info.true_index {
                Some(_) => info.name.clone(),
                None => format!("{}={}", info.name, simple.values()[value as usize]),
            };
            let gain = fit.log_likelihood - independent;
            if !gain.is_finite() {
                // Why not taken: a likelihood that is not finite is no
                // evidence either way (a fit that found the readings
                // impossible), and ∞ would always win.
                refused = Some(Untested {
                    why: format!(
                        "the likelihoods of the two models cannot be compared (one holder per world {:.1}, independent facts {independent:.1})",
                        fit.log_likelihood
                    ),
                    feature,
                });
                continue;
            }
            let test = UniqueTest {
                feature,
                gain,
                price: 0.5 * f64::from(groups.extra_parameters()) * (groups.runs() as f64).ln(),
            };
            let better = best
                .as_ref()
                .is_none_or(|(b, _)| test.gain - test.price > b.gain - b.price);
            if better {
                best = Some((test, groups));
            }
        }
        match (best, refused) {
            (Some((test, groups)), _) => {
                let chosen = test.chosen().then_some(groups);
                tests.push((test, chosen));
            }
            (None, Some(why)) => untested.push(why),
            (None, None) => {}
        }
    }
    Choice { tests, untested }
}
