//! Evidence about one fact under noisy checks: the likelihood of its
//! readings under each of its values, with the repeated-look model.
//!
//! A fact's posterior is its (conditional) prior times this likelihood,
//! normalised: keeping the likelihood rather than the posterior lets the
//! prior change later (a conditioning feature read meanwhile) without
//! losing any reading.

use ferret_lang::model::Rates;
use glam::Vec2;

/// The decided readings of one fact.
#[derive(Clone, Debug, Default)]
pub(crate) struct Evidence {
    /// P(readings | value), per value index, scaled so that the largest is 1.
    pub lik: Vec<f64>,
    /// The readings taken into account, in order.
    pub readings: Vec<Reading>,
    /// Whether any of them came from an imperfect sensor (so that the fact
    /// may stay undecided after being read).
    pub soft: bool,
}

/// One decided reading.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Reading {
    /// Where the robot was, if known.
    pub at: Option<Vec2>,
    /// The value read, as an index into the feature's values.
    pub value: u32,
}

/// How one reading is taken: the sensor's rates and the repeated-look model.
#[derive(Clone, Copy, Debug)]
pub(crate) struct ReadingModel {
    pub rates: Rates,
    /// For a boolean feature, the index of `true`; `None` for a valued one.
    pub true_index: Option<u32>,
    /// ρ: the probability that a look from the same place repeats the
    /// latest reading taken there.
    pub correlation: f64,
    /// Metres within which two readings are from the same place.
    pub same_place: f32,
}

impl ReadingModel {
    /// P(reading `read` | the fact's value is `v`), for each of `n` values
    /// (up to the factor P(decided), the same for every value).
    pub fn likelihood(&self, n: usize, read: u32) -> Vec<f64> {
        let Rates { tpr, fpr, .. } = self.rates;
        (0..n as u32)
            .map(|v| match self.true_index {
                // Boolean: tpr = P(read true | true), fpr = P(read true | false).
                Some(t) if read == t => {
                    if v == t {
                        tpr
                    } else {
                        fpr
                    }
                }
                Some(t) => {
                    if v == t {
                        1.0 - tpr
                    } else {
                        1.0 - fpr
                    }
                }
                None if v == read => tpr,
                None => fpr,
            })
            .collect()
    }
}

impl Evidence {
    /// Evidence for a fact with `n` values and no reading yet.
    pub fn new(n: usize) -> Evidence {
        Evidence {
            lik: vec![1.0; n],
            readings: Vec::new(),
            soft: false,
        }
    }

    /// Takes reading `read` at `at` into account. Returns `false`, changing
    /// nothing, when the model deems the reading impossible given the
    /// earlier ones (a perfect sensor contradicting itself: the earlier
    /// readings stand) or when it changes nothing (a perfect sensor
    /// confirming itself, a sensor no better than chance).
    pub fn add(&mut self, model: &ReadingModel, read: u32, at: Option<Vec2>) -> bool {
        let n = self.lik.len();
        if read as usize >= n {
            return false;
        }
        let mut step = model.likelihood(n, read);
        // A repeated look: with probability ρ it copies the latest reading
        // taken from the same place, whatever the truth.
        if let Some(prev) = self.latest_near(at, model.same_place) {
            let rho = model.correlation;
            let copy = if prev == read { rho } else { 0.0 };
            for l in &mut step {
                *l = copy + (1.0 - rho) * *l;
            }
        }
        let next: Vec<f64> = self.lik.iter().zip(&step).map(|(a, b)| a * b).collect();
        let max = next.iter().copied().fold(0.0, f64::max);
        if !(max > 0.0 && max.is_finite()) {
            return false;
        }
        let next: Vec<f64> = next.into_iter().map(|l| l / max).collect();
        if next == self.lik {
            // Nothing learnt (a perfect sensor confirming itself, or an
            // uninformative one): not a reading.
            return false;
        }
        self.lik = next;
        self.readings.push(Reading { at, value: read });
        self.soft |= !model.rates.is_perfect();
        true
    }

    /// The value of the latest reading taken within `radius` of `at`.
    fn latest_near(&self, at: Option<Vec2>, radius: f32) -> Option<u32> {
        let at = at?;
        self.readings
            .iter()
            .rev()
            .find(|r| r.at.is_some_and(|p| p.distance(at) <= radius))
            .map(|r| r.value)
    }
}

/// P(value `wanted` | readings) from the values' priors and the readings'
/// likelihood. When the priors give no mass to what was read, the
/// readings alone decide.
pub(crate) fn posterior(priors: &[f64], lik: &[f64], wanted: u32) -> f64 {
    let w = wanted as usize;
    let total: f64 = priors.iter().zip(lik).map(|(p, l)| p * l).sum();
    if total > 0.0 && total.is_finite() {
        priors.get(w).copied().unwrap_or(0.0) * lik.get(w).copied().unwrap_or(0.0) / total
    } else {
        let sum: f64 = lik.iter().sum();
        if sum > 0.0 {
            lik.get(w).copied().unwrap_or(0.0) / sum
        } else {
            0.0
        }
    }
}

/// The posterior distribution over all values.
pub(crate) fn distribution(priors: &[f64], lik: &[f64]) -> Vec<f64> {
    (0..priors.len() as u32)
        .map(|v| posterior(priors, lik, v))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model(tpr: f64, fpr: f64, boolean: bool, correlation: f64) -> ReadingModel {
        ReadingModel {
            rates: Rates {
                tpr,
                fpr,
                undecided: 0.0,
            },
            true_index: boolean.then_some(0),
            correlation,
            same_place: 0.5,
        }
    }

    #[test]
    fn a_boolean_reading_is_the_issue_formula() {
        // P(f | +) = .794118 and P(f | -) = .045455 for p = .3, TPR .9, FPR .1.
        let m = model(0.9, 0.1, true, 0.0);
        let cases = [(0, 0.794118), (1, 0.045455)];
        for (read, want) in cases {
            let mut e = Evidence::new(2);
            assert!(e.add(&m, read, None));
            let got = posterior(&[0.3, 0.7], &e.lik, 0);
            assert!((got - want).abs() < 1e-6, "read {read}: {got}");
        }
    }

    #[test]
    fn a_perfect_sensor_decides_and_a_contradiction_is_ignored() {
        let m = model(1.0, 0.0, true, 0.0);
        let mut e = Evidence::new(2);
        assert!(e.add(&m, 1, None));
        assert_eq!(posterior(&[0.5, 0.5], &e.lik, 0), 0.0);
        assert!(!e.add(&m, 0, None), "an impossible reading is refused");
        assert_eq!(e.readings.len(), 1);
        assert_eq!(posterior(&[0.5, 0.5], &e.lik, 1), 1.0);
    }

    #[test]
    fn repeated_looks_from_one_place_count_for_less() {
        // Table: (correlation, second reading's place) -> P(f) after two
        // negatives of a .85/.01 sensor from prior .5.
        let independent = {
            let r: f64 = 0.15 / 0.99;
            r * r / (1.0 + r * r)
        };
        let cases = [
            (0.0, Vec2::ZERO, independent),
            (0.5, Vec2::new(3.0, 0.0), independent),
        ];
        for (rho, second, want) in cases {
            let m = model(0.85, 0.01, true, rho);
            let mut e = Evidence::new(2);
            e.add(&m, 1, Some(Vec2::ZERO));
            e.add(&m, 1, Some(second));
            let got = posterior(&[0.5, 0.5], &e.lik, 0);
            assert!((got - want).abs() < 1e-12, "rho {rho}: {got} vs {want}");
        }
        // Same place, ρ = .5: the second negative's likelihood ratio is
        // (.5 + .5·.15) / (.5 + .5·.99).
        let m = model(0.85, 0.01, true, 0.5);
        let mut e = Evidence::new(2);
        e.add(&m, 1, Some(Vec2::ZERO));
        e.add(&m, 1, Some(Vec2::new(0.2, 0.0)));
        let ratio = (0.15 / 0.99) * (0.575 / 0.995);
        let got = posterior(&[0.5, 0.5], &e.lik, 0);
        assert!((got - ratio / (1.0 + ratio)).abs() < 1e-12);
        assert!(got > independent, "a correlated repeat tells less");
        // A different value from the same place counts in full.
        let mut e = Evidence::new(2);
        e.add(&m, 1, Some(Vec2::ZERO));
        e.add(&m, 0, Some(Vec2::ZERO));
        let ratio = (0.15 / 0.99) * (0.85 / 0.01);
        let got = posterior(&[0.5, 0.5], &e.lik, 0);
        assert!((got - ratio / (1.0 + ratio)).abs() < 1e-12);
    }

    #[test]
    fn a_valued_reading_spreads_the_false_positives() {
        // shape-of: tpr .98, fpr .005 over 5 values, uniform prior.
        let m = model(0.98, 0.005, false, 0.0);
        let mut e = Evidence::new(5);
        e.add(&m, 2, None);
        let d = distribution(&[0.2; 5], &e.lik);
        assert!((d[2] - 0.98).abs() < 1e-12);
        assert!((d.iter().sum::<f64>() - 1.0).abs() < 1e-12);
    }
}
