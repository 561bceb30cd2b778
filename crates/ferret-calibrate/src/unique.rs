//! The run-level model of a feature that at most one object per world
//! holds (`--unique`), or a value at most one object has (`--unique
//! smell=ethanol`), for unlabelled calibration.
//!
//! Why: the engine reads an object's facts one after another and stops
//! once it has found what it looks for, so whether a fact is read again
//! depends on what the readings of *other* facts showed. Where the facts
//! are in truth tied together (one marked gas bottle per world, whose mark
//! faces at least one of its locations), a model of independent facts then
//! misreads the sensor: on series 1 it reads the mark detector's tpr 0.79
//! where the labels say 0.85 (docs/calibrate.md). Under the model the world
//! has, the engine's choices depend only on what was read, and they no
//! longer bias the fit.
//!
//! The model: in each run, with probability `none` none of the run's G
//! objects holds the feature; otherwise one of them does, each equally
//! likely, and the others hold none of their facts. The run's objects are
//! those read and the candidates never read (the logs' `perceived`
//! records name them): a search that stops at the holder leaves the
//! candidates after it unread, and without them the holder's share of a
//! run would depend on where the search stopped. The holder's facts
//! are those of a set of its places (its locations, read or not); the
//! set's size k (1 to L, the most places any object was read from) has a
//! frequency of its own, and each set of that size is equally likely (the
//! places of an object are interchangeable).

use crate::data::Data;
use crate::error::{CalibrateError, CalibrateErrorKind};

/// The most places an object may have: the model sums over every set of
/// them.
pub(crate) const MAX_PLACES: u32 = 12;

/// The unique feature's facts, grouped by run and object.
#[derive(Clone, Debug)]
pub(crate) struct Groups {
    /// The feature's index in [`Data::features`].
    pub feature: usize,
    /// The value the holder has (`true`, for a boolean feature); the
    /// others have one of the other values, at frequencies of their own.
    pub value: u32,
    /// L: the most places any object was read from.
    places: u32,
    /// The runs that read the feature.
    runs: Vec<Run>,
}

/// One run's objects.
#[derive(Clone, Debug)]
struct Run {
    /// The objects read, each the facts read of it, as (fact, place).
    read: Vec<Vec<(usize, u32)>>,
    /// Candidates of which the feature was never read: each is as likely
    /// the holder as a read one, with every set of places as likely as
    /// its prior says.
    unread: u32,
    /// One of its facts, whose weight is the run's.
    first: usize,
}

/// The model's own parameters during a fit.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Shape {
    /// P(no object read holds the feature).
    pub none: f64,
    /// P(the holder's set has size k), for k = 1..=L (at index k − 1).
    pub sizes: Vec<f64>,
}

/// Expected counts of one E step.
#[derive(Clone, Debug)]
pub(crate) struct Counts {
    none: f64,
    sizes: Vec<f64>,
    runs: f64,
    /// Σ over runs of ln P(the run's readings) − ln P(them | nothing
    /// holds), weighted: the run-level part of the log-likelihood.
    pub lift: f64,
}

impl Groups {
    /// Groups `data`'s facts of `feature` (index into [`Data::features`]),
    /// whose holder has `value`.
    pub fn new(
        data: &Data,
        feature: usize,
        value: u32,
        name: &str,
    ) -> Result<Groups, CalibrateError> {
        let mut places = 0;
        let mut runs = Vec::with_capacity(data.episodes.len());
        for (e, candidates) in data.episodes.iter().zip(&data.candidates) {
            let mut objects: Vec<Vec<(usize, u32)>> = Vec::new();
            let mut index: Vec<Option<usize>> = Vec::new();
            for f in e.clone() {
                let fact = &data.facts[f];
                if fact.feature != feature {
                    continue;
                }
                let o = fact.object as usize;
                if index.len() <= o {
                    index.resize(o + 1, None);
                }
                let g = *index[o].get_or_insert_with(|| {
                    objects.push(Vec::new());
                    objects.len() - 1
                });
                objects[g].push((f, 0));
            }
            // Places numbered within the object among this feature's facts.
            for facts in &mut objects {
                let mut seen: Vec<u32> = Vec::new();
                for (f, slot) in facts.iter_mut() {
                    if seen.len() > MAX_PLACES as usize {
                        break;
                    }
                    let p = data.facts[*f].place;
                    *slot = match seen.iter().position(|&q| q == p) {
                        Some(i) => i as u32,
                        None => {
                            seen.push(p);
                            seen.len() as u32 - 1
                        }
                    };
                }
                places = places.max(seen.len() as u32);
            }
            // A run that never read the feature tells nothing of it.
            let Some(&(first, _)) = objects.first().and_then(|o| o.first()) else {
                continue;
            };
            let unread = candidates
                .iter()
                .filter(|&&c| index.get(c as usize).copied().flatten().is_none())
                .count() as u32;
            runs.push(Run {
                read: objects,
                unread,
                first,
            });
        }
        if places == 0 {
            return Err(CalibrateError::new(
                CalibrateErrorKind::Unique,
                format!("`{name}` is never read in the logs"),
            ));
        }
        if places > MAX_PLACES {
            return Err(CalibrateError::new(
                CalibrateErrorKind::Unique,
                format!(
                    "an object's `{name}` is read from more than {MAX_PLACES} places: the model sums over every set of them, and takes at most {MAX_PLACES}"
                ),
            ));
        }
        Ok(Groups {
            feature,
            value,
            places,
            runs,
        })
    }

    /// The number of free parameters the model has beyond the rates and
    /// the other values' frequencies (`none` and the L set sizes, which sum
    /// to 1), less the one of the held value's frequency it replaces.
    pub fn extra_parameters(&self) -> u32 {
        self.places - 1
    }

    /// The runs that read the feature.
    pub fn runs(&self) -> usize {
        self.runs.len()
    }

    /// The start of a fit: every set size equally likely, and no holder
    /// at 1 / (L + 2).
    pub fn start(&self) -> Shape {
        Shape {
            none: 1.0 / f64::from(self.places + 2),
            sizes: vec![1.0 / f64::from(self.places); self.places as usize],
        }
    }

    /// The E step: into `truth[f]`, P(fact f has the held value | its
    /// run's readings) for each of the feature's facts, given each fact's
    /// log-likelihood ratio `ratio[f]` = ln P(its readings | it has it) −
    /// ln P(its readings | it has another); and the expected counts, runs
    /// weighted by `weight`.
    pub fn expect(
        &self,
        shape: &Shape,
        ratio: &[f64],
        weight: impl Fn(usize) -> f64,
        truth: &mut [f64],
    ) -> Counts {
        let l = self.places as usize;
        // Every set but the empty one: a holder that shows the feature at
        // none of its places reads as no holder, and the model that told
        // them apart would have a ridge of equal likelihood, along which
        // the fit crawls.
        let sets = (1usize << l) - 1;
        // ln of each set's prior share of the holder's mass.
        let set_prior: Vec<f64> = (1..=sets)
            .map(|s| {
                let k = s.count_ones() as usize;
                shape.sizes[k - 1].ln() - ln_choose(l, k)
            })
            .collect();
        let mut counts = Counts {
            none: 0.0,
            sizes: vec![0.0; l],
            runs: 0.0,
            lift: 0.0,
        };
        // lift[s]: the sum of the set's places' ratios, by subset (each set
        // from the one without its lowest place); two passes over a run's
        // objects, so that memory stays one object's sets.
        let mut lift: Vec<f64> = vec![0.0; sets + 1];
        let mut slots: Vec<f64> = vec![0.0; l];
        let mut at: Vec<f64> = vec![0.0; l];
        let lifts = |facts: &[(usize, u32)], slots: &mut Vec<f64>, lift: &mut Vec<f64>| {
            slots.iter_mut().for_each(|x| *x = 0.0);
            for &(f, slot) in facts {
                slots[slot as usize] += ratio[f];
            }
            for s in 1..=sets {
                lift[s] = lift[s & (s - 1)] + slots[s.trailing_zeros() as usize];
            }
        };
        for run in &self.runs {
            let (objects, w) = (&run.read, weight(run.first));
            if w == 0.0 {
                continue;
            }
            // Term (g, s): ln P(object g holds set s, readings) up to the
            // run's common factor P(readings | nothing holds).
            let g = objects.len() as f64 + f64::from(run.unread);
            let holder = (1.0 - shape.none).ln() - g.ln();
            let none = shape.none.ln();
            // The candidates never read: their readings are those of no
            // holder, so they add their share of the holder's mass as is.
            let unread = holder + f64::from(run.unread).ln();
            let (mut top, mut z) = if unread > none {
                (unread, 1.0 + (none - unread).exp())
            } else {
                (none, 1.0 + (unread - none).exp())
            };
            for facts in objects {
                lifts(facts, &mut slots, &mut lift);
                for s in 1..=sets {
                    let t = holder + set_prior[s - 1] + lift[s];
                    if t > top {
                        z = z * (top - t).exp() + 1.0;
                        top = t;
                    } else {
                        z += (t - top).exp();
                    }
                }
            }
            let lnz = top + z.ln();
            if !lnz.is_finite() {
                // Readings no rates can explain: the run's facts are left
                // out of the tallies (NaN), not taken as not held.
                for &(f, _) in objects.iter().flatten() {
                    truth[f] = f64::NAN;
                }
                counts.lift = f64::NEG_INFINITY;
                continue;
            }
            counts.runs += w;
            counts.lift += w * lnz;
            counts.none += w * (none - lnz).exp();
            let p = (unread - lnz).exp();
            for (c, f) in counts.sizes.iter_mut().zip(&shape.sizes) {
                *c += w * p * f;
            }
            for facts in objects {
                lifts(facts, &mut slots, &mut lift);
                at.iter_mut().for_each(|x| *x = 0.0);
                for s in 1..=sets {
                    let p = (holder + set_prior[s - 1] + lift[s] - lnz).exp();
                    counts.sizes[s.count_ones() as usize - 1] += w * p;
                    for (i, x) in at.iter_mut().enumerate() {
                        if s & (1 << i) != 0 {
                            *x += p;
                        }
                    }
                }
                for &(f, slot) in facts {
                    truth[f] = at[slot as usize];
                }
            }
        }
        counts
    }
}

impl Counts {
    /// The M step: the set sizes' frequencies moved off 0 by half a run
    /// each, `none` by a millionth of one.
    ///
    /// Why so little for `none`: it is often near 0 (every world has a
    /// holder, and most searches perceive it), and half a run each way,
    /// a prior that pulls it towards ½, moved the mark detector's tpr of
    /// 0.70 to 0.710 on average in data sets of 400 synthetic worlds,
    /// where the millionth leaves 0.706 (`tests/unique.rs`' worlds).
    pub fn shape(&self) -> Shape {
        let n = self.sizes.len() as f64;
        let held: f64 = self.sizes.iter().sum();
        Shape {
            none: (self.none + 1e-6) / (self.runs + 2e-6),
            sizes: self
                .sizes
                .iter()
                .map(|c| (c + 0.5) / (held + 0.5 * n))
                .collect(),
        }
    }
}

/// ln C(n, k).
fn ln_choose(n: usize, k: usize) -> f64 {
    (0..k)
        .map(|i| ((n - i) as f64).ln() - ((i + 1) as f64).ln())
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::log::{Episode, Reading};

    /// One run: object `a` looked at once from one place, read `false`,
    /// and `b` a candidate never looked at. At none = 0.2 and a ratio of
    /// ln(0.3 / 0.99) (a tpr of 0.7 and an fpr of 0.01 read `false`), by
    /// hand: with `b`, P(a's fact holds) = 0.4·r / (0.2 + 0.4·r + 0.4) and
    /// P(none) = 0.2 / (the same), r = 0.3 / 0.99; without `b`, 0.8·r /
    /// (0.2 + 0.8·r).
    #[test]
    fn a_candidate_never_read_takes_its_share_of_the_holder() {
        let domain = ferret_lang::Domain::parse(
            "look(?obj : object, ?loc : location){ robot-actions: (move-to(?loc);look-at(?obj)) }
             feature observed-mark(?x : object, ?l : location) by look(?x, ?l);",
        )
        .unwrap();
        let r: f64 = 0.3 / 0.99;
        let shape = Shape {
            none: 0.2,
            sizes: vec![1.0],
        };
        for (candidates, holds, none) in [
            (
                vec!["a", "b"],
                0.4 * r / (0.6 + 0.4 * r),
                0.2 / (0.6 + 0.4 * r),
            ),
            (vec![], 0.8 * r / (0.2 + 0.8 * r), 0.2 / (0.2 + 0.8 * r)),
            (
                vec!["b", "a", "b"],
                0.4 * r / (0.6 + 0.4 * r),
                0.2 / (0.6 + 0.4 * r),
            ),
        ] {
            let episode = Episode {
                readings: vec![Reading {
                    template: "look".into(),
                    fact: "observed-mark(a, a/l1)".into(),
                    value: Some("false".into()),
                    distance: None,
                    at: String::new(),
                }],
                candidates: candidates.iter().map(|c| c.to_string()).collect(),
                ..Episode::default()
            };
            let data = Data::resolve(&domain, &[episode]).unwrap();
            let groups = Groups::new(&data, 0, 0, "observed-mark").unwrap();
            let mut truth = vec![0.0];
            let counts = groups.expect(&shape, &[r.ln()], |_| 1.0, &mut truth);
            let what = format!("candidates {candidates:?}");
            assert!(
                (truth[0] - holds).abs() < 1e-12,
                "{what}: {} against {holds}",
                truth[0]
            );
            assert!(
                (counts.none - none).abs() < 1e-12,
                "{what}: none {}",
                counts.none
            );
            assert!(
                (counts.sizes[0] - (1.0 - none)).abs() < 1e-12,
                "{what}: held"
            );
            assert_eq!(counts.runs, 1.0);
        }
    }

    #[test]
    fn binomial_coefficients_by_hand() {
        for (n, k, c) in [
            (3, 0, 1.0),
            (3, 1, 3.0),
            (3, 2, 3.0),
            (5, 2, 10.0),
            (12, 6, 924.0),
        ] {
            assert!((ln_choose(n, k) - f64::ln(c)).abs() < 1e-12, "C({n}, {k})");
        }
    }
}
