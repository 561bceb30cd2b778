//! Counts of readings under one set of rates, and the rates they give
//! with their intervals.
//!
//! Why a Jeffreys prior, Beta(½, ½): its posterior mean is never 0 or 1, so
//! that a calibrated sensor never becomes infallible (a false-positive rate
//! of exactly 0 would make one imagined mark decide a fact for good), and
//! its equal-tailed interval covers the truth at close to the stated rate
//! even for the small false-positive rates of a good camera.

use serde::Serialize;
use statrs::distribution::{Beta, ContinuousCDF};

/// The probability the intervals are stated at.
pub const LEVEL: f64 = 0.95;

/// A rate estimated from data, with its interval at [`LEVEL`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Rate {
    /// The estimate.
    pub value: f64,
    /// The interval's lower end.
    pub low: f64,
    /// Its upper end.
    pub high: f64,
    /// The readings it rests on (expected counts after
    /// expectation-maximisation, so possibly fractional).
    pub trials: f64,
}

impl Rate {
    /// Whether `x` lies in the interval.
    pub fn contains(&self, x: f64) -> bool {
        self.low <= x && x <= self.high
    }
}

/// The Jeffreys estimate of a proportion of `k` in `n` (both may be
/// fractional): the posterior mean and the equal-tailed interval of
/// Beta(k + ½, n − k + ½).
///
/// ```
/// let r = ferret_calibrate::jeffreys(17.0, 20.0);
/// assert!((r.value - 17.5 / 21.0).abs() < 1e-12);
/// assert!(r.low < 0.85 && 0.85 < r.high);
/// ```
pub fn jeffreys(k: f64, n: f64) -> Rate {
    let k = k.clamp(0.0, n.max(0.0));
    let (a, b) = (k + 0.5, (n - k).max(0.0) + 0.5);
    let tail = (1.0 - LEVEL) / 2.0;
    let (low, high) = match Beta::new(a, b) {
        Ok(beta) => (beta.inverse_cdf(tail), beta.inverse_cdf(1.0 - tail)),
        Err(_) => (0.0, 1.0),
    };
    Rate {
        value: a / (a + b),
        low: if k == 0.0 { 0.0 } else { low },
        high: if k == n { 1.0 } else { high },
        trials: n,
    }
}

/// Readings under one set of rates: all of them, the undecided ones, and
/// the decided ones by what they could show.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Tally {
    /// Every reading.
    pub tries: f64,
    /// Those that came back undecided.
    pub undecided: f64,
    /// Decided readings where the truth was the value tested (a boolean
    /// fact that holds; any valued fact, tested for its own value)...
    pub tp_n: f64,
    /// ... and those of them that read it.
    pub tp_k: f64,
    /// Decided readings that could have been false positives...
    pub fp_n: f64,
    /// ... those that were...
    pub fp_k: f64,
    /// ... and the sum over them of the wrong values a reading could
    /// name (1 for a boolean fact, n − 1 for one of n values), since `fpr`
    /// is the rate of each wrong value.
    pub fp_scale: f64,
}

impl Tally {
    /// One decided reading of a boolean fact: `holds` its truth (or the
    /// probability of it), `positive` whether it read `true`.
    pub fn boolean(&mut self, holds: f64, positive: bool) {
        let p = f64::from(u8::from(positive));
        self.tp_n += holds;
        self.tp_k += holds * p;
        self.fp_n += 1.0 - holds;
        self.fp_k += (1.0 - holds) * p;
        self.fp_scale += 1.0 - holds;
    }

    /// One decided reading of a fact of `values` values: `right` whether
    /// (or the probability that) it read the true value.
    pub fn valued(&mut self, right: f64, values: u32) {
        self.tp_n += 1.0;
        self.tp_k += right;
        self.fp_n += 1.0;
        self.fp_k += 1.0 - right;
        self.fp_scale += f64::from(values.saturating_sub(1).max(1));
    }

    /// The true-positive rate.
    pub fn tpr(&self) -> Rate {
        jeffreys(self.tp_k, self.tp_n)
    }

    /// The false-positive rate, of each wrong value.
    pub fn fpr(&self) -> Rate {
        let r = jeffreys(self.fp_k, self.fp_n);
        let scale = if self.fp_n > 0.0 {
            self.fp_scale / self.fp_n
        } else {
            1.0
        };
        Rate {
            value: r.value / scale,
            low: r.low / scale,
            high: r.high / scale,
            trials: r.trials,
        }
    }

    /// The undecided rate.
    pub fn undecided(&self) -> Rate {
        jeffreys(self.undecided, self.tries)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Known quantiles: k = ½ of n = 1 is Beta(1, 1), the uniform law.
    #[test]
    fn half_a_success_in_one_gives_the_uniform_interval() {
        let r = jeffreys(0.5, 1.0);
        assert!((r.low - 0.025).abs() < 1e-6 && (r.high - 0.975).abs() < 1e-6);
        assert_eq!(r.value, 0.5);
        let none = jeffreys(0.0, 0.0);
        assert_eq!((none.value, none.low, none.high), (0.5, 0.0, 1.0));
    }

    /// A valued reading's wrong value is one of n − 1: 3 wrong of 100
    /// readings of a 4-valued fact is an fpr of (3.5 / 101) / 3.
    #[test]
    fn a_valued_false_positive_is_spread_over_the_wrong_values() {
        let mut t = Tally::default();
        for i in 0..100 {
            t.valued(if i < 3 { 0.0 } else { 1.0 }, 4);
        }
        assert!((t.fpr().value - 3.5 / 101.0 / 3.0).abs() < 1e-12);
        assert!((t.tpr().value - 97.5 / 101.0).abs() < 1e-12);
    }
}
