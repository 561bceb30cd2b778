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

use crate::data::{Data, Fact};
use crate::tally::{LEVEL, Tally};
use crate::unique::{Groups, Shape};

/// How the expectation-maximisation runs.
#[derive(Clone, Debug, PartialEq)]
pub struct EmOptions {
    /// Bootstrap resamples for the intervals (0: none, the intervals are
    /// then those of the expected counts, which are too narrow).
    pub bootstrap: usize,
    /// The seed of the resampling.
    pub seed: u64,
    /// At most this many iterations per fit.
    pub max_iterations: usize,
    /// Which features are fitted as held by at most one object per world
    /// (the run-level model of `unique.rs`), the rest as independent
    /// facts.
    pub holders: Holders,
}

/// Which features an unlabelled fit takes as held by at most one object
/// per world.
#[derive(Clone, Debug, PartialEq, Default)]
pub enum Holders {
    /// Chosen from the logs, feature by feature, by the likelihood of each
    /// model (`choose.rs`, [`crate::UniqueTest`]).
    #[default]
    Chosen,
    /// These: a boolean feature at most one object per world holds, such
    /// as `observed-mark` in worlds with one marked gas bottle, or a value
    /// at most one object has, `feature=value` (`smell=ethanol`); one
    /// entry per feature. Empty: every fact independent (the model of
    /// Dawid and Skene).
    Given(Vec<String>),
}

impl Default for EmOptions {
    fn default() -> EmOptions {
        EmOptions {
            bootstrap: 200,
            seed: 0,
            max_iterations: 20_000,
            holders: Holders::Chosen,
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
    /// The run-level models' frequencies, one per `unique` feature.
    pub shapes: Vec<Shape>,
    pub tallies: Vec<Tally>,
    pub iterations: usize,
    /// ln P(the readings) at the fit (of the last step's start, which one
    /// more step no longer moves).
    pub log_likelihood: f64,
}

/// The parameters one EM step maps to the next.
#[derive(Clone, Debug, PartialEq)]
struct Theta {
    params: Vec<Params>,
    /// Per feature, the frequency of each value.
    freq: Vec<Vec<f64>>,
    shapes: Vec<Shape>,
}

impl Theta {
    fn flat(&self) -> Vec<f64> {
        let mut v: Vec<f64> = self.params.iter().flat_map(|p| [p.tpr, p.fpr]).collect();
        v.extend(self.freq.iter().flatten());
        for s in &self.shapes {
            v.push(s.none);
            v.extend(&s.sizes);
        }
        v
    }

    /// The parameters at `v` (laid out as [`Theta::flat`]), or `None` if
    /// one is outside its range.
    fn at(&self, v: &[f64]) -> Option<Theta> {
        // Rates and probabilities strictly inside (0, 1); a frequency
        // positive (they are renormalised; one of a single value is 1).
        let inside = |x: f64| x > 1e-12 && x < 1.0 - 1e-12;
        if !v.iter().all(|&x| x > 1e-12 && x.is_finite()) {
            return None;
        }
        let mut it = v.iter().copied();
        let mut take = |n: usize| it.by_ref().take(n).collect::<Vec<f64>>();
        let params = self
            .params
            .iter()
            .map(|_| {
                let p = take(2);
                Params {
                    tpr: p[0],
                    fpr: p[1],
                }
            })
            .collect::<Vec<Params>>();
        if !params.iter().all(|p| inside(p.tpr) && inside(p.fpr)) {
            return None;
        }
        let normal = |mut x: Vec<f64>| {
            let total: f64 = x.iter().sum();
            x.iter_mut().for_each(|q| *q /= total);
            x
        };
        let freq = self.freq.iter().map(|f| normal(take(f.len()))).collect();
        let shapes = self
            .shapes
            .iter()
            .map(|s| Shape {
                none: take(1)[0],
                sizes: normal(take(s.sizes.len())),
            })
            .collect::<Vec<Shape>>();
        if !shapes.iter().all(|s| inside(s.none)) {
            return None;
        }
        Some(Theta {
            params,
            freq,
            shapes,
        })
    }

    fn distance(&self, other: &Theta) -> f64 {
        self.flat()
            .iter()
            .zip(other.flat())
            .map(|(a, b)| (a - b).abs())
            // A NaN is not convergence.
            .fold(
                0.0,
                |m, d| if d.is_nan() { f64::INFINITY } else { m.max(d) },
            )
    }
}

/// Fits the rates to `data`'s facts taken `weights[f]` times each (1 for
/// every fact, or a bootstrap's counts of episodes: the weights are the
/// same within an episode, which the run-level model relies on), from
/// `start`; the facts of
/// each `unique` feature under its run-level model (from `shapes`, or from
/// its own start), the others independent.
///
/// Why accelerated: the run-level model's fit creeps (its error shrinks
/// by about 2 % a step), so two EM steps are extrapolated along their
/// direction (SQUAREM, Varadhan and Roland 2008) and the fit goes on from
/// there; an extrapolation that leaves the parameters' ranges is not
/// taken. The fit still ends at a point that one EM step no longer moves.
fn fit(
    data: &Data,
    weights: &[f64],
    start: &[Params],
    unique: &[Groups],
    shapes: Option<&[Shape]>,
    max_iterations: usize,
) -> Fit {
    let mut theta = Theta {
        params: start.to_vec(),
        freq: data
            .features
            .iter()
            .map(|f| vec![1.0 / f64::from(f.values); f.values as usize])
            .collect(),
        shapes: match shapes {
            Some(s) => s.to_vec(),
            None => unique.iter().map(Groups::start).collect(),
        },
    };
    let mut iterations = 0;
    let done = |a: &Theta, b: &Theta| a.distance(b) < 1e-10;
    let (tallies, log_likelihood);
    loop {
        let (t1, tally1, ll1) = step(data, weights, unique, &theta);
        iterations += 1;
        if done(&t1, &theta) || iterations >= max_iterations {
            (theta, tallies, log_likelihood) = (t1, tally1, ll1);
            break;
        }
        let (t2, tally2, ll2) = step(data, weights, unique, &t1);
        iterations += 1;
        if done(&t2, &t1) || iterations >= max_iterations {
            (theta, tallies, log_likelihood) = (t2, tally2, ll2);
            break;
        }
        let (x0, x1, x2) = (theta.flat(), t1.flat(), t2.flat());
        let r: Vec<f64> = x1.iter().zip(&x0).map(|(a, b)| a - b).collect();
        let v: Vec<f64> = x2
            .iter()
            .zip(&x1)
            .zip(&r)
            .map(|((a, b), r)| a - b - r)
            .collect();
        let norm = |x: &[f64]| x.iter().map(|q| q * q).sum::<f64>().sqrt();
        let alpha = (-norm(&r) / norm(&v)).min(-1.0);
        let jump: Vec<f64> = x0
            .iter()
            .zip(&r)
            .zip(&v)
            .map(|((x, r), v)| x - 2.0 * alpha * r + alpha * alpha * v)
            .collect();
        theta = if alpha.is_finite() {
            theta.at(&jump).unwrap_or(t2)
        } else {
            t2
        };
    }
    Fit {
        params: theta.params,
        shapes: theta.shapes,
        tallies,
        iterations,
        log_likelihood,
    }
}

/// One EM step from `theta`: the next parameters, the expected tallies
/// they were estimated from, and the log-likelihood of `theta` (ln P(the
/// readings), each fact's taken `weights[f]` times).
fn step(
    data: &Data,
    weights: &[f64],
    unique: &[Groups],
    theta: &Theta,
) -> (Theta, Vec<Tally>, f64) {
    let params = &theta.params;
    let mut tallies = vec![Tally::default(); data.keys.len()];
    let mut counts: Vec<Vec<f64>> = theta.freq.iter().map(|v| vec![0.0; v.len()]).collect();
    let mut p_held = vec![
        0.0;
        if unique.is_empty() {
            0
        } else {
            data.facts.len()
        }
    ];
    // Per fact of a unique feature: its posterior over the values other
    // than the held one, given that it has another (each sums to 1).
    let mut others: Vec<Vec<f64>> = vec![Vec::new(); p_held.len()];
    let mut unique_counts = Vec::with_capacity(unique.len());
    // ln P(the readings | theta), weighted.
    let mut ll = 0.0;
    let mut lls = Vec::new();
    for (g, sh) in unique.iter().zip(&theta.shapes) {
        let info = &data.features[g.feature];
        let rest = other_values(&theta.freq[g.feature], g.value);
        let mut ratio = vec![0.0; data.facts.len()];
        for (i, f) in data.facts.iter().enumerate() {
            if f.feature != g.feature {
                continue;
            }
            let (held, other) = split(f, params, info.true_index, g.value, &rest, &mut lls);
            ratio[i] = held - other;
            if weights[i] > 0.0 {
                ll += weights[i] * other;
            }
            others[i] = lls
                .iter()
                .zip(&rest)
                .map(|(ll, r)| {
                    if *r > 0.0 {
                        (r.ln() + ll - other).exp()
                    } else {
                        0.0
                    }
                })
                .collect();
        }
        let counts = g.expect(sh, &ratio, |f| weights[f], &mut p_held);
        ll += counts.lift;
        unique_counts.push(counts);
    }
    let mut post = Vec::new();
    for (i, (f, &w)) in data.facts.iter().zip(weights).enumerate() {
        if w == 0.0 {
            continue;
        }
        let info = &data.features[f.feature];
        post.clear();
        if let Some(g) = unique.iter().find(|g| g.feature == f.feature) {
            if p_held[i].is_nan() {
                // Its run's readings fit no holder: left out.
                continue;
            }
            // P(truth = v | the run's readings), from the run-level model:
            // the held value with the run's P, else the others as the
            // fact's readings weigh them.
            post.extend(others[i].iter().map(|q| (1.0 - p_held[i]) * q));
            post[g.value as usize] = p_held[i];
            for (c, q) in counts[f.feature].iter_mut().zip(&post) {
                *c += w * q;
            }
        } else {
            // E: P(truth = v | the fact's readings), summed in logs: a
            // fact read hundreds of times would underflow a product to 0
            // (and its log-likelihood to −∞, which the choice of holders
            // would read as infinite evidence against independent facts).
            post.extend(theta.freq[f.feature].iter().map(|q| q.ln()));
            for o in &f.readings {
                let Some(read) = o.read else { continue };
                let p = params[o.key];
                for (v, q) in post.iter_mut().enumerate() {
                    *q += likelihood(p, info.true_index, read, v as u32).ln();
                }
            }
            let top = post.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            if !top.is_finite() {
                // No value explains the readings (or a rate is not a number).
                ll = f64::NEG_INFINITY;
                continue;
            }
            post.iter_mut().for_each(|q| *q = (*q - top).exp());
            let total: f64 = post.iter().sum();
            ll += w * (top + total.ln());
            post.iter_mut().for_each(|q| *q /= total);
            for (c, q) in counts[f.feature].iter_mut().zip(&post) {
                *c += w * q;
            }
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
    let next = Theta {
        params: tallies
            .iter()
            .map(|t| Params {
                tpr: t.tpr().value,
                fpr: t.fpr().value,
            })
            .collect(),
        freq: counts
            .iter()
            .map(|c| {
                let total: f64 = c.iter().sum::<f64>() + 0.5 * c.len() as f64;
                c.iter().map(|ci| (ci + 0.5) / total).collect()
            })
            .collect(),
        shapes: unique_counts.iter().map(|c| c.shape()).collect(),
    };
    (next, tallies, ll)
}

/// The frequencies of the values other than `value`, renormalised (0 at
/// `value`).
fn other_values(freq: &[f64], value: u32) -> Vec<f64> {
    let total: f64 = freq
        .iter()
        .enumerate()
        .filter(|&(v, _)| v as u32 != value)
        .map(|(_, q)| q)
        .sum();
    freq.iter()
        .enumerate()
        .map(|(v, q)| if v as u32 == value { 0.0 } else { q / total })
        .collect()
}

/// For a fact of a unique feature: ln P(its readings | the held `value`)
/// and ln P(its readings | another value), the other values weighed by
/// `rest` ([`other_values`]); `lls` gets ln P(its readings | v) for each
/// value v.
fn split(
    f: &Fact,
    params: &[Params],
    true_index: Option<u32>,
    value: u32,
    rest: &[f64],
    lls: &mut Vec<f64>,
) -> (f64, f64) {
    lls.clear();
    lls.extend((0..rest.len() as u32).map(|v| {
        f.readings
            .iter()
            .filter_map(|o| Some(likelihood(params[o.key], true_index, o.read?, v).ln()))
            .sum::<f64>()
    }));
    let top = lls
        .iter()
        .zip(rest)
        .filter(|(_, r)| **r > 0.0)
        .map(|(ll, _)| *ll)
        .fold(f64::NEG_INFINITY, f64::max);
    let other = top
        + lls
            .iter()
            .zip(rest)
            .filter(|(_, r)| **r > 0.0)
            .map(|(ll, r)| r * (ll - top).exp())
            .sum::<f64>()
            .ln();
    (lls[value as usize], other)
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

/// The fit on every fact, once, from `start`: no interval.
pub(crate) fn point(
    data: &Data,
    start: &[Params],
    unique: &[Groups],
    max_iterations: usize,
) -> Fit {
    let ones = vec![1.0; data.facts.len()];
    fit(data, &ones, start, unique, None, max_iterations)
}

/// The unlabelled estimate: the fit on every fact from `start` (the
/// declared rates), and per key the interval of `tpr` and of `fpr` from
/// the bootstrap (`None` without one).
pub(crate) struct Unlabelled {
    pub fit: Fit,
    pub intervals: Option<Vec<[(f64, f64); 2]>>,
}

pub(crate) fn unlabelled(
    data: &Data,
    start: &[Params],
    unique: &[Groups],
    options: &EmOptions,
) -> Unlabelled {
    let ones = vec![1.0; data.facts.len()];
    let fit_all = fit(data, &ones, start, unique, None, options.max_iterations);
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
        let f = fit(
            data,
            &weights,
            &fit_all.params,
            unique,
            Some(&fit_all.shapes),
            options.max_iterations,
        );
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

/// The `q` quantile of sorted `v`, at position q·(n + 1) among the n
/// order statistics (linear between them, the ends beyond); 0..1 for no
/// value.
///
/// Why that position (Hyndman and Fan's type 6, not the usual type 7,
/// q·(n − 1) + 1): the k-th of n draws lies on average at the k / (n + 1)
/// quantile of their law, so this one is unbiased for the law's quantile,
/// where type 7 takes a 95 % interval from 100 draws that holds 93 % of
/// their law on average (the 2.5 % bound at the 3.475th draw, which lies
/// at 3.4 %); with the fit's small-sample bias, the intervals of
/// `tests/unique.rs` then held the truth in 91.5 % of its data sets, and
/// with this one in 93 %.
fn quantile(v: &[f64], q: f64) -> f64 {
    let n = v.len();
    if n == 0 {
        return if q < 0.5 { 0.0 } else { 1.0 };
    }
    // 0-based position, kept on the draws.
    let x = (q * (n + 1) as f64 - 1.0).clamp(0.0, (n - 1) as f64);
    let (i, frac) = (x.floor() as usize, x - x.floor());
    let j = (i + 1).min(n - 1);
    v[i] + frac * (v[j] - v[i])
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
mod tests;
