//! Sensor models estimated from logged runs (`ferret calibrate`).
//!
//! The engine weighs each reading by the sensor model its domain declares
//! (`sensor look-for-mark { tpr: 0.85, fpr: 0.002 };`), and a real robot's
//! sensors never match what anyone writes by hand. This crate estimates
//! each template's rates (by distance band where the domain uses bands)
//! from the engine's `read` records:
//!
//! - **labelled** runs, where the truth of the facts read is known (the
//!   simulator's `truth` record, or labels a person wrote), by counting
//!   ([`Method::Labelled`]);
//! - **unlabelled** runs, by expectation-maximisation over the hidden
//!   truths ([`Method::Unlabelled`]).
//!
//! Each rate comes with a 95 % interval, and the result can be written as
//! the domain's `sensor` items ([`Calibration::fragment`]) or patched into
//! the domain's source ([`Calibration::patch`]).
//!
//! ```
//! use ferret_calibrate::{Calibration, Method, episodes};
//! use ferret_lang::Domain;
//!
//! let domain = Domain::parse("
//!     look-for-mark(?obj : object){ robot-actions: (look-at(?obj)) }
//!     feature marked(?x : object) by look-for-mark(?x);
//!     sensor look-for-mark { tpr: 0.85, fpr: 0.002 };
//! ").unwrap();
//! // Two marked objects, each read twice: three marks seen, one missed.
//! let log = r#"{"event":"read","template":"look-for-mark","fact":"marked(a)","value":"true"}
//! {"event":"read","template":"look-for-mark","fact":"marked(a)","value":"false"}
//! {"event":"read","template":"look-for-mark","fact":"marked(b)","value":"true"}
//! {"event":"read","template":"look-for-mark","fact":"marked(b)","value":"true"}
//! {"event":"truth","facts":[{"fact":"marked(a)","value":"true"},{"fact":"marked(b)","value":"true"}]}"#;
//! let c = Calibration::new(&domain, &episodes("run.jsonl", log)?, Method::Labelled)?;
//! let e = &c.estimates()[0];
//! assert_eq!(e.template, "look-for-mark");
//! // Jeffreys' estimate: (3 + ½) / (4 + 1).
//! assert!((e.tpr.value - 0.7).abs() < 1e-12);
//! // No unmarked object was read: the false-positive rate stays as declared.
//! assert_eq!(e.fpr.value, 0.002);
//! assert!(c.fragment(&domain).contains("sensor look-for-mark { tpr: 0.7, fpr: 0.002, undecided: 0.1 };"));
//! # Ok::<(), ferret_calibrate::CalibrateError>(())
//! ```

#![deny(missing_docs)]

mod band;
mod choose;
mod count;
mod data;
mod em;
mod error;
mod log;
mod tally;
mod unique;
mod write;

use ferret_lang::Domain;
use ferret_lang::model::{FeatureKind, Rates, Slot};
use serde::Serialize;

pub use choose::{MARGIN, UniqueTest, Untested};
pub use em::{EmOptions, Holders};
pub use error::{CalibrateError, CalibrateErrorKind};
pub use log::{Episode, Reading, episodes};
pub use tally::{LEVEL, Rate, jeffreys};

/// The largest log file calibration reads (bytes): a log past it is
/// refused rather than read into memory whole.
pub const MAX_LOG_BYTES: u64 = 1 << 28;

use data::Data;

/// How the rates are estimated.
#[derive(Clone, Debug, PartialEq)]
pub enum Method {
    /// By counting the readings of labelled facts (the others count only
    /// towards the undecided rate).
    Labelled,
    /// By expectation-maximisation over the truths, labels ignored.
    Unlabelled(EmOptions),
}

/// The estimated rates of one template in one band.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Estimate {
    /// The template.
    pub template: String,
    /// The band, as the domain writes it (`distance <= 0.6`), or
    /// `otherwise` (every distance, for a model with fixed rates).
    pub band: String,
    /// Which of the model's rates these are.
    #[serde(skip)]
    pub slot: Slot,
    /// The declared rates, `[tpr, fpr, undecided]`.
    pub declared: [f64; 3],
    /// P(reading the value tested | it is the truth), decided readings.
    pub tpr: Rate,
    /// P(reading a wrong value | the truth), for each wrong value.
    pub fpr: Rate,
    /// P(undecided) on each try.
    pub undecided: Rate,
    /// Readings under these rates.
    pub readings: usize,
}

impl Estimate {
    /// The estimate as the engine's rates.
    pub fn rates(&self) -> Rates {
        Rates {
            tpr: self.tpr.value,
            fpr: self.fpr.value,
            undecided: self.undecided.value,
        }
    }

    /// The declared rates that lie outside their interval, by name.
    pub fn declared_outside(&self) -> Vec<&'static str> {
        let [tpr, fpr, undecided] = self.declared;
        [
            ("tpr", self.tpr.contains(tpr)),
            ("fpr", self.fpr.contains(fpr)),
            ("undecided", self.undecided.contains(undecided)),
        ]
        .into_iter()
        .filter(|(_, inside)| !inside)
        .map(|(n, _)| n)
        .collect()
    }
}

/// How an unlabelled fit's holders were set (serialised in lower case).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum HolderModel {
    /// Chosen from the logs ([`Holders::Chosen`]).
    Chosen,
    /// Named by the user ([`Holders::Given`], `--unique`).
    Given,
    /// None: every fact independent (`--independent`).
    Independent,
}

/// A calibration: the estimates, and what they rest on.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Calibration {
    /// `labelled` or `unlabelled`.
    pub method: &'static str,
    /// Episodes read.
    pub episodes: usize,
    /// Readings read.
    pub readings: usize,
    /// Readings of labelled facts (labelled calibration).
    pub labelled_readings: usize,
    /// Expectation-maximisation iterations (unlabelled calibration).
    pub iterations: usize,
    /// The features (or values) fitted with one holder per world
    /// ([`EmOptions::holders`]), as given or chosen.
    pub unique: Vec<String>,
    /// With [`Holders::Chosen`], how each feature read fared against
    /// independent facts; empty otherwise.
    pub tests: Vec<UniqueTest>,
    /// With [`Holders::Chosen`], the features one holder per world could
    /// not be tried on, each with why; they are fitted as independent facts.
    pub untested: Vec<Untested>,
    /// How the holders of an unlabelled fit were set; `None` for a
    /// labelled one.
    pub holders: Option<HolderModel>,
    estimates: Vec<Estimate>,
}

impl Calibration {
    /// Estimates the rates of every template (and band) read in
    /// `episodes`, whose readings must resolve in `domain`.
    pub fn new(
        domain: &Domain,
        episodes: &[Episode],
        method: Method,
    ) -> Result<Calibration, CalibrateError> {
        let data = Data::resolve(domain, episodes)?;
        let declared: Vec<Rates> = data
            .keys
            .iter()
            .map(|k| domain.sensor(k.template).rates(k.slot))
            .collect();
        let describe = |k: usize, tpr: Rate, fpr: Rate, undecided: Rate, readings: usize| {
            let key = data.keys[k];
            let d = declared[k];
            // A rate no reading could show (no false fact read, say) keeps
            // its declared value rather than the prior's ½.
            let kept = |r: Rate, declared: f64| {
                if r.trials > 0.0 {
                    r
                } else {
                    Rate {
                        value: declared,
                        low: 0.0,
                        high: 1.0,
                        trials: 0.0,
                    }
                }
            };
            let (tpr, fpr, undecided) = (
                kept(tpr, d.tpr),
                kept(fpr, d.fpr),
                kept(undecided, d.undecided),
            );
            Estimate {
                template: domain.template(key.template).name().to_owned(),
                band: band::band_text(domain.sensor(key.template), key.slot),
                slot: key.slot,
                declared: [d.tpr, d.fpr, d.undecided],
                tpr,
                fpr,
                undecided,
                readings,
            }
        };
        let readings_of = |k: usize| {
            data.facts
                .iter()
                .flat_map(|f| &f.readings)
                .filter(|o| o.key == k)
                .count()
        };
        let mut unique = Vec::new();
        let mut tests = Vec::new();
        let mut untested = Vec::new();
        let mut holders = None;
        let (name, labelled_readings, iterations, mut estimates) = match method {
            Method::Labelled => {
                let labelled = count::labelled_readings(&data);
                if labelled == 0 {
                    return Err(CalibrateError::new(
                        CalibrateErrorKind::NoLabels,
                        "no reading in the logs is of a labelled fact (no `truth` record names a fact read): calibrate them unlabelled",
                    ));
                }
                let tallies = count::labelled(&data);
                let e: Vec<Estimate> = tallies
                    .iter()
                    .enumerate()
                    .map(|(k, t)| describe(k, t.tpr(), t.fpr(), t.undecided(), readings_of(k)))
                    .collect();
                ("labelled", labelled, 0, e)
            }
            Method::Unlabelled(options) => {
                let start: Vec<em::Params> = declared.iter().map(|r| em::start(*r)).collect();
                let mut groups: Vec<unique::Groups> = Vec::new();
                match &options.holders {
                    Holders::Given(names) => {
                        holders = Some(if names.is_empty() {
                            HolderModel::Independent
                        } else {
                            HolderModel::Given
                        });
                        for name in names {
                            let g = unique_groups(domain, &data, name)?;
                            if groups.iter().any(|h| h.feature == g.feature) {
                                return Err(CalibrateError::new(
                                    CalibrateErrorKind::Unique,
                                    format!("`{name}`: its feature is named twice"),
                                ));
                            }
                            groups.push(g);
                            unique.push(name.clone());
                        }
                    }
                    Holders::Chosen => {
                        holders = Some(HolderModel::Chosen);
                        let choice = choose::choose(domain, &data, &start, options.max_iterations);
                        for (test, g) in choice.tests {
                            if let Some(g) = g {
                                groups.push(g);
                                unique.push(test.feature.clone());
                            }
                            tests.push(test);
                        }
                        untested = choice.untested;
                    }
                }
                let u = em::unlabelled(&data, &start, &groups, &options);
                let e: Vec<Estimate> = u
                    .fit
                    .tallies
                    .iter()
                    .enumerate()
                    .map(|(k, t)| {
                        let (mut tpr, mut fpr) = (t.tpr(), t.fpr());
                        tpr.value = u.fit.params[k].tpr;
                        fpr.value = u.fit.params[k].fpr;
                        if let Some(iv) = &u.intervals {
                            (tpr.low, tpr.high) = iv[k][0];
                            (fpr.low, fpr.high) = iv[k][1];
                        }
                        describe(k, tpr, fpr, t.undecided(), readings_of(k))
                    })
                    .collect();
                ("unlabelled", 0, u.fit.iterations, e)
            }
        };
        estimates.sort_by(|a: &Estimate, b: &Estimate| {
            (domain.template_id(&a.template), a.slot)
                .cmp(&(domain.template_id(&b.template), b.slot))
        });
        Ok(Calibration {
            method: name,
            episodes: episodes.len(),
            readings: data.readings(),
            labelled_readings,
            iterations,
            unique,
            tests,
            untested,
            holders,
            estimates,
        })
    }

    /// The estimates, by template in the domain's order, then by band.
    pub fn estimates(&self) -> &[Estimate] {
        &self.estimates
    }

    /// The estimate of `template` in `slot`.
    pub fn estimate(&self, template: &str, slot: Slot) -> Option<&Estimate> {
        self.estimates
            .iter()
            .find(|e| e.template == template && e.slot == slot)
    }
}

/// The run-level grouping of the facts `unique` names (`feature`, a
/// boolean one, or `feature=value`), or why there is none.
fn unique_groups(
    domain: &Domain,
    data: &Data,
    unique: &str,
) -> Result<unique::Groups, CalibrateError> {
    let wrong = |why: String| CalibrateError::new(CalibrateErrorKind::Unique, why);
    let (name, value) = match unique.split_once('=') {
        Some((n, v)) => (n.trim(), Some(v.trim())),
        None => (unique.trim(), None),
    };
    let id = domain
        .feature_id(name)
        .ok_or_else(|| wrong(format!("the domain has no feature `{name}`")))?;
    let FeatureKind::Simple(simple) = domain.feature(id).kind() else {
        return Err(wrong(format!(
            "`{name}` is a complex feature: name the simple feature a sensor reads (such as `observed-mark` for `marked`)"
        )));
    };
    if simple.values().len() < 2 {
        return Err(wrong(format!(
            "`{name}` has one value: every object has it"
        )));
    }
    let value = match value {
        Some(v) => simple.value_index(v).ok_or_else(|| {
            wrong(format!(
                "`{v}` is not a value of `{name}` (values: {})",
                simple.values().join(", ")
            ))
        })? as u32,
        None if simple.boolean() => 0,
        None => {
            return Err(wrong(format!(
                "`{name}` has {} values: name the one a single object has, as `{name}={}`",
                simple.values().len(),
                simple.values()[0]
            )));
        }
    };
    let index = data
        .features
        .iter()
        .position(|f| f.name == name)
        .ok_or_else(|| wrong(format!("`{name}` is never read in the logs")))?;
    unique::Groups::new(data, index, value, name)
}
