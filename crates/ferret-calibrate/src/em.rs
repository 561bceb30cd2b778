//! Unlabelled calibration: expectation-maximisation over the hidden truth
//! of each fact read (the model of Dawid and Skene). A fact's readings are
//! independent given its truth; each feature's values have a frequency of
//! their own, estimated with the rates, since the world's frequencies need
//! not be the domain's priors.
//!
//! What makes the rates identifiable is facts read more than once: one
//! reading of each fact tells only how often a sensor says `true`, not how
//! much of that is the world and how much the sensor. The search is
//! started from the declared rates, so that it stays with the reading of
//! the data in which the sensor is better than chance. The intervals come
//! from a bootstrap over episodes (episodes, not readings, are the
//! independent units: facts of one episode share a world).

use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};

use crate::data::Data;
use crate::tally::{LEVEL, Tally};

/// How the expectation-maximisation runs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EmOptions {
    /// Bootstrap resamples for the intervals (0: none, the intervals are
    /// then those of the expected counts, which are too narrow).
    pub bootstrap: usize,
    /// The seed of the resampling.
    pub seed: u64,
    /// At most this many iterations per fit.
    pub max_iterations: usize,
}

impl Default for EmOptions {
    fn default() -> EmOptions {
        EmOptions {
            bootstrap: 200,
            seed: 0,
            max_iterations: 20_000,
        }
    }
}

/// The rates of one key during the fit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Params {
    pub tpr: f64,
    pub fpr: f64,
}

/// A fit: the rates per key, the value frequencies per feature, and the
/// expected tallies at the fit.
#[derive(Clone, Debug)]
pub(crate) struct Fit {
    pub params: Vec<Params>,
    pub tallies: Vec<Tally>,
    pub iterations: usize,
}

/// Fits the rates to `data`'s facts taken `weights[f]` times each (1 for
/// every fact, or a bootstrap's counts), from `start`.
fn fit(data: &Data, weights: &[f64], start: &[Params], max_iterations: usize) -> Fit {
    let mut params = start.to_vec();
    let mut freq: Vec<Vec<f64>> = data
        .features
        .iter()
        .map(|f| vec![1.0 / f64::from(f.values); f.values as usize])
        .collect();
    let mut tallies = vec![Tally::default(); data.keys.len()];
    let mut iterations = 0;
    let mut post = Vec::new();
    while iterations < max_iterations {
        iterations += 1;
        tallies.iter_mut().for_each(|t| *t = Tally::default());
        let mut counts: Vec<Vec<f64>> = freq.iter().map(|v| vec![0.0; v.len()]).collect();
        for (f, &w) in data.facts.iter().zip(weights) {
            if w == 0.0 {
                continue;
            }
            let info = &data.features[f.feature];
            // E: P(truth = v | the fact's readings).
            post.clear();
            post.extend_from_slice(&freq[f.feature]);
            for o in &f.readings {
                let Some(read) = o.read else { continue };
                let p = params[o.key];
                for (v, q) in post.iter_mut().enumerate() {
                    *q *= likelihood(p, info.true_index, read, v as u32);
                }
            }
            let total: f64 = post.iter().sum();
            if !(total > 0.0 && total.is_finite()) {
                continue;
            }
            post.iter_mut().for_each(|q| *q /= total);
            for (c, q) in counts[f.feature].iter_mut().zip(&post) {
                *c += w * q;
            }
            // M's expected counts.
            for o in &f.readings {
                let t = &mut tallies[o.key];
                t.tries += w;
                let Some(read) = o.read else {
                    t.undecided += w;
                    continue;
                };
                let mut one = Tally::default();
                match info.true_index {
                    Some(yes) => one.boolean(post[yes as usize], read == yes),
                    None => one.valued(post[read as usize], info.values),
                }
                add(t, &one, w);
            }
        }
        // M.
        let mut change: f64 = 0.0;
        for (p, t) in params.iter_mut().zip(&tallies) {
            let next = Params {
                tpr: t.tpr().value,
                fpr: t.fpr().value,
            };
            change = change
                .max((next.tpr - p.tpr).abs())
                .max((next.fpr - p.fpr).abs());
            *p = next;
        }
        for (fr, c) in freq.iter_mut().zip(&counts) {
            let n = c.len() as f64;
            let total: f64 = c.iter().sum::<f64>() + 0.5 * n;
            for (x, ci) in fr.iter_mut().zip(c) {
                let next = (ci + 0.5) / total;
                change = change.max((next - *x).abs());
                *x = next;
            }
        }
        if change < 1e-10 {
            break;
        }
    }
    Fit {
        params,
        tallies,
        iterations,
    }
}

fn add(into: &mut Tally, one: &Tally, w: f64) {
    into.tp_n += w * one.tp_n;
    into.tp_k += w * one.tp_k;
    into.fp_n += w * one.fp_n;
    into.fp_k += w * one.fp_k;
    into.fp_scale += w * one.fp_scale;
}

/// P(reading `read` | truth `v`) under `p`, as the engine weighs it.
fn likelihood(p: Params, true_index: Option<u32>, read: u32, v: u32) -> f64 {
    match true_index {
        Some(yes) => match (read == yes, v == yes) {
            (true, true) => p.tpr,
            (true, false) => p.fpr,
            (false, true) => 1.0 - p.tpr,
            (false, false) => 1.0 - p.fpr,
        },
        None if read == v => p.tpr,
        None => p.fpr,
    }
}

/// The unlabelled estimate: the fit on every fact from `start` (the
/// declared rates), and per key the interval of `tpr` and of `fpr` from
/// the bootstrap (`None` without one).
pub(crate) struct Unlabelled {
    pub fit: Fit,
    pub intervals: Option<Vec<[(f64, f64); 2]>>,
}

pub(crate) fn unlabelled(data: &Data, start: &[Params], options: &EmOptions) -> Unlabelled {
    let ones = vec![1.0; data.facts.len()];
    let fit_all = fit(data, &ones, start, options.max_iterations);
    if options.bootstrap == 0 {
        return Unlabelled {
            fit: fit_all,
            intervals: None,
        };
    }
    let mut rng = ChaCha8Rng::seed_from_u64(options.seed);
    let episodes = data.episodes.len();
    let mut draws: Vec<Vec<[f64; 2]>> = vec![Vec::with_capacity(options.bootstrap); start.len()];
    let mut weights = vec![0.0; data.facts.len()];
    for _ in 0..options.bootstrap {
        weights.iter_mut().for_each(|w| *w = 0.0);
        for _ in 0..episodes {
            let e = &data.episodes[rng.random_range(0..episodes)];
            for w in &mut weights[e.clone()] {
                *w += 1.0;
            }
        }
        let f = fit(data, &weights, &fit_all.params, options.max_iterations);
        for (k, (p, t)) in f.params.iter().zip(&f.tallies).enumerate() {
            // A key no resampled episode read tells nothing.
            if t.tries > 0.0 {
                draws[k].push([p.tpr, p.fpr]);
            }
        }
    }
    let tail = (1.0 - LEVEL) / 2.0;
    let intervals = draws
        .into_iter()
        .map(|d| {
            let q = |i: usize| {
                let mut v: Vec<f64> = d.iter().map(|x| x[i]).collect();
                v.sort_by(f64::total_cmp);
                (quantile(&v, tail), quantile(&v, 1.0 - tail))
            };
            [q(0), q(1)]
        })
        .collect();
    Unlabelled {
        fit: fit_all,
        intervals: Some(intervals),
    }
}

/// The `q` quantile of sorted `v` (linear between order statistics); 0..1
/// for no value.
fn quantile(v: &[f64], q: f64) -> f64 {
    match v.len() {
        0 => {
            if q < 0.5 {
                0.0
            } else {
                1.0
            }
        }
        n => {
            let x = q * (n - 1) as f64;
            let (i, frac) = (x.floor() as usize, x - x.floor());
            let j = (i + 1).min(n - 1);
            v[i] + frac * (v[j] - v[i])
        }
    }
}

/// Where the fit starts: the declared rates, moved off 0 and 1 (a perfect
/// sensor's rates would make a contradicting reading impossible, and the
/// fit could never leave them).
pub(crate) fn start(declared: ferret_lang::model::Rates) -> Params {
    Params {
        tpr: declared.tpr.clamp(0.02, 0.995),
        fpr: declared.fpr.clamp(0.0005, 0.5),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_by_hand() {
        let v = [1.0, 2.0, 3.0, 4.0, 5.0];
        assert_eq!(quantile(&v, 0.0), 1.0);
        assert_eq!(quantile(&v, 0.5), 3.0);
        assert_eq!(quantile(&v, 0.875), 4.5);
        assert_eq!(quantile(&v, 1.0), 5.0);
        assert_eq!((quantile(&[], 0.025), quantile(&[], 0.975)), (0.0, 1.0));
    }

    /// The likelihood the engine uses (evidence.rs), case by case.
    #[test]
    fn the_likelihood_is_the_engines() {
        let p = Params {
            tpr: 0.85,
            fpr: 0.002,
        };
        let b = Some(0);
        assert_eq!(likelihood(p, b, 0, 0), 0.85);
        assert_eq!(likelihood(p, b, 0, 1), 0.002);
        assert!((likelihood(p, b, 1, 0) - 0.15).abs() < 1e-15);
        assert_eq!(likelihood(p, b, 1, 1), 0.998);
        assert_eq!(likelihood(p, None, 2, 2), 0.85);
        assert_eq!(likelihood(p, None, 2, 1), 0.002);
    }
}
