//! Sensor adaptation within one search ([`crate::EngineConfig::adapt_sensors`]).
//!
//! Each template's rates (per band of its model) are kept as Beta
//! posteriors: the declared rates worth `adapt_sensors` readings, plus the
//! readings of facts whose truth was later settled by *other* readings.
//! Why other: a fact settled true by one positive would otherwise confirm
//! the sensor by its own reading, and every sensor would come to trust
//! itself more. A reading counts once the fact is decided (at `accept` or
//! `reject`) without it, so only a contradiction, or a confirmation, that
//! others decided can move the rates. New readings are weighed by the
//! adapted rates; readings already taken keep the weight they were given.

use std::collections::BTreeMap;

use ferret_lang::model::{Rates, Slot, TemplateId};

use crate::evidence::{ReadingModel, distribution};

/// A reading's outcome against a settled truth, per template and band.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Counts {
    /// Readings of facts settled to the value tested (a boolean fact
    /// settled true; any valued fact)...
    pub tp_n: f64,
    /// ... that read it.
    pub tp_k: f64,
    /// Readings that could have been false positives...
    pub fp_n: f64,
    /// ... that were.
    pub fp_k: f64,
    /// Σ over them of the wrong values a reading could name.
    pub fp_scale: f64,
}

/// What the search has learnt of its sensors.
#[derive(Clone, Debug, Default)]
pub(crate) struct Adaptation {
    /// By template and band.
    counts: BTreeMap<(TemplateId, Slot), Counts>,
    /// Per fact, which of its readings (in order) were counted.
    counted: BTreeMap<u32, Vec<bool>>,
}

/// One reading of a fact, as adaptation sees it: its value and the model
/// it would be weighed by now.
pub(crate) struct Seen {
    pub value: u32,
    pub key: (TemplateId, Slot),
    pub model: ReadingModel,
}

impl Adaptation {
    /// The rates of `key` after what was learnt: Beta posterior means with
    /// the declared rates worth `strength` readings.
    pub fn rates(&self, key: (TemplateId, Slot), declared: Rates, strength: f64) -> Rates {
        let Some(c) = self.counts.get(&key) else {
            return declared;
        };
        let tpr = (strength * declared.tpr + c.tp_k) / (strength + c.tp_n);
        // `fpr` is per wrong value: the counts are of any wrong value.
        let scale = if c.fp_n > 0.0 {
            c.fp_scale / c.fp_n
        } else {
            1.0
        };
        let fpr = (strength * declared.fpr * scale + c.fp_k) / ((strength + c.fp_n) * scale);
        Rates {
            tpr,
            fpr,
            undecided: declared.undecided,
        }
    }

    /// Settles what can be settled of fact `fact`: with `priors` its prior
    /// over its values, `readings` its readings in order, `true_index` the
    /// index of `true` for a boolean fact, and the thresholds. Each reading
    /// not yet counted is counted when the fact is decided without it.
    pub fn settle(
        &mut self,
        fact: u32,
        priors: &[f64],
        readings: &[Seen],
        true_index: Option<u32>,
        accept: f64,
        reject: f64,
    ) {
        let n = priors.len();
        let counted = self.counted.entry(fact).or_default();
        counted.resize(readings.len(), false);
        for (i, r) in readings.iter().enumerate() {
            if counted[i] {
                continue;
            }
            // The fact's posterior from every other reading.
            let mut lik = vec![1.0; n];
            for (j, o) in readings.iter().enumerate() {
                if j != i {
                    for (l, s) in lik.iter_mut().zip(o.model.likelihood(n, o.value)) {
                        *l *= s;
                    }
                }
            }
            let post = distribution(priors, &lik);
            let settled = match true_index {
                Some(t) => {
                    let p = post.get(t as usize).copied().unwrap_or(0.0);
                    if p >= accept {
                        Some(t)
                    } else if p <= reject {
                        // The other value of a boolean fact.
                        Some(u32::from(t == 0))
                    } else {
                        None
                    }
                }
                None => post.iter().position(|&p| p >= accept).map(|v| v as u32),
            };
            let Some(truth) = settled else {
                continue;
            };
            counted[i] = true;
            let c = self.counts.entry(r.key).or_default();
            match true_index {
                Some(t) => {
                    let positive = f64::from(u8::from(r.value == t));
                    if truth == t {
                        c.tp_n += 1.0;
                        c.tp_k += positive;
                    } else {
                        c.fp_n += 1.0;
                        c.fp_k += positive;
                        c.fp_scale += 1.0;
                    }
                }
                None => {
                    let right = f64::from(u8::from(r.value == truth));
                    c.tp_n += 1.0;
                    c.tp_k += right;
                    c.fp_n += 1.0;
                    c.fp_k += 1.0 - right;
                    c.fp_scale += (n.saturating_sub(1)).max(1) as f64;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model(tpr: f64, fpr: f64) -> ReadingModel {
        ReadingModel {
            rates: Rates {
                tpr,
                fpr,
                undecided: 0.0,
            },
            true_index: Some(0),
            correlation: 0.0,
            same_place: 0.0,
        }
    }

    fn key() -> (TemplateId, Slot) {
        let d = ferret_lang::Domain::parse(
            "look(?o : object){ robot-actions: (look-at(?o)) } feature m(?x : object) by look(?x);",
        )
        .unwrap();
        (d.template_id("look").unwrap(), Slot::Otherwise)
    }

    fn seen(value: u32) -> Seen {
        Seen {
            value,
            key: key(),
            model: model(0.85, 0.002),
        }
    }

    /// One positive of a fact with prior .5 settles it (.998 ≥ .99), but
    /// not without itself: nothing is counted, the rates stay declared.
    #[test]
    fn a_fact_settled_by_its_only_reading_teaches_nothing() {
        let mut a = Adaptation::default();
        a.settle(0, &[0.5, 0.5], &[seen(0)], Some(0), 0.99, 0.03);
        let declared = model(0.85, 0.002).rates;
        assert_eq!(a.rates(key(), declared, 20.0), declared);
    }

    /// Readings +, +, −: each positive alone with the other two leaves
    /// P(true) at .85 · .15 · .5 / (.85 · .15 · .5 + .002 · .998 · .5) =
    /// .98458 < .99, so neither counts; without the negative, two positives
    /// give P(true) = .999994 ≥ .99: the negative counts as a miss. With
    /// the declared rates worth 20 readings, tpr = 20 · .85 / 21 = .809524.
    #[test]
    fn a_miss_among_settling_readings_lowers_tpr() {
        let mut a = Adaptation::default();
        a.settle(
            0,
            &[0.5, 0.5],
            &[seen(0), seen(0), seen(1)],
            Some(0),
            0.99,
            0.03,
        );
        let r = a.rates(key(), model(0.85, 0.002).rates, 20.0);
        assert!((r.tpr - 20.0 * 0.85 / 21.0).abs() < 1e-12, "{r:?}");
        assert_eq!(r.fpr, 0.002);
    }

    /// Four negatives and one positive of a fact: without the positive,
    /// P(true) = .5 · .15⁴ / (.5 · .15⁴ + .5 · .998⁴) = .00051 ≤ .03, so the
    /// positive is a false positive: fpr = (20 · .002 + 1) / 21 = .049524.
    /// Each negative without itself still has the positive and three
    /// negatives: P(true) = .85 · .15³ / (.85 · .15³ + .002 · .998³) = .5907,
    /// undecided, so they do not count.
    #[test]
    fn a_false_positive_among_negatives_raises_fpr() {
        let mut a = Adaptation::default();
        let readings = [seen(1), seen(1), seen(0), seen(1), seen(1)];
        a.settle(0, &[0.5, 0.5], &readings, Some(0), 0.99, 0.03);
        let r = a.rates(key(), model(0.85, 0.002).rates, 20.0);
        assert!((r.fpr - (20.0 * 0.002 + 1.0) / 21.0).abs() < 1e-12, "{r:?}");
        assert_eq!(r.tpr, 0.85);
    }
}
