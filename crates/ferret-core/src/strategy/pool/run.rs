//! Running the pool's trees over where the robot may be: `ratio`'s plan
//! of a node from some whereabouts (its mega-test) and the expected cost
//! of playing it, the mass that holds and fails moved to the sites.

use super::whereabouts::{Place, Whereabouts, mass};
use super::{Given, Kind, Pool};
use crate::strategy::formula::ratio_key;

impl Pool {
    /// The mega-test (C, P) of node `n` with leaf costs = declared cost +
    /// expected travel from `from` (total mass `m` > 0), a decided leaf
    /// free: `ratio`'s plan of `n` from there.
    pub(super) fn mega(&self, n: u32, from: &[(Place, f64)], m: f64, given: Given) -> (f64, f64) {
        match self.kinds[n as usize] {
            Kind::Leaf(l) => match given.get(n) {
                Some(v) => (0.0, if v { 1.0 } else { 0.0 }),
                None => {
                    let t: f64 = from.iter().map(|&(x, w)| w * self.travel(x, &l)).sum();
                    (t / m + l.cost, l.p)
                }
            },
            Kind::Junction(is_and, ..) => {
                let kids = self.children(n);
                // (key, C, P) of each child; on the stack for small junctions.
                let mut small = [(0.0, 0.0, 0.0); 8];
                let mut large = Vec::new();
                let m2: &mut [(f64, f64, f64)] = if kids.len() <= small.len() {
                    &mut small[..kids.len()]
                } else {
                    large.resize(kids.len(), (0.0, 0.0, 0.0));
                    &mut large
                };
                for (e, &c) in m2.iter_mut().zip(kids) {
                    let (mc, mp) = self.mega(c, from, m, given);
                    *e = (ratio_key(mc, if is_and { 1.0 - mp } else { mp }), mc, mp);
                }
                m2.sort_by(|a, b| a.0.total_cmp(&b.0));
                let (mut c, mut reach) = (0.0, 1.0);
                for &(_, mc, mp) in m2.iter() {
                    c += reach * mc;
                    reach *= if is_and { mp } else { 1.0 - mp };
                }
                (c, if is_and { reach } else { 1.0 - reach })
            }
        }
    }

    /// Runs node `n` on whereabouts `w`: its expected cost; the mass for
    /// which it holds is added to `held`, the rest to `failed`, at the
    /// places the robot is then.
    pub(super) fn run(
        &self,
        n: u32,
        w: &[(Place, f64)],
        given: Given,
        held: &mut Whereabouts,
        failed: &mut Whereabouts,
    ) -> f64 {
        match self.kinds[n as usize] {
            Kind::Leaf(l) => {
                let (p, cost) = match given.get(n) {
                    Some(v) => (if v { 1.0 } else { 0.0 }, None),
                    None => (l.p, Some(l.cost)),
                };
                let mut c = 0.0;
                for &(x, q) in w {
                    let to = match cost {
                        Some(cost) => {
                            c += q * (self.travel(x, &l) + cost);
                            l.place.unwrap_or(x)
                        }
                        None => x,
                    };
                    if p > 0.0 {
                        held.add(to, q * p);
                    }
                    if p < 1.0 {
                        failed.add(to, q * (1.0 - p));
                    }
                }
                c
            }
            Kind::Junction(is_and, ..) if self.plain(n, given) => {
                self.run_plain(n, is_and, w, held, failed)
            }
            Kind::Junction(is_and, ..) => {
                let kids = self.children(n);
                let mut small = [false; 16];
                let mut large = Vec::new();
                let done: &mut [bool] = if kids.len() <= small.len() {
                    &mut small[..kids.len()]
                } else {
                    large.resize(kids.len(), false);
                    &mut large
                };
                let mut on = Whereabouts::of(w);
                let (mut h, mut f) = (Whereabouts::default(), Whereabouts::default());
                let mut cost = 0.0;
                for _ in 0..kids.len() {
                    let m = on.mass();
                    if m <= 0.0 {
                        break;
                    }
                    // The first of the best keys: declaration order breaks ties.
                    let mut best: Option<(f64, usize)> = None;
                    for (i, &c) in kids.iter().enumerate() {
                        if done[i] {
                            continue;
                        }
                        let (mc, mp) = self.mega(c, on.as_slice(), m, given);
                        let k = ratio_key(mc, if is_and { 1.0 - mp } else { mp });
                        if best.is_none_or(|b| k < b.0) {
                            best = Some((k, i));
                        }
                    }
                    let i = best.expect("a child is left").1;
                    done[i] = true;
                    h.clear();
                    f.clear();
                    cost += self.run(kids[i], on.as_slice(), given, &mut h, &mut f);
                    // An AND goes on with what held, an OR with what failed.
                    let (go_on, done, out) = if is_and {
                        (&mut h, &f, &mut *failed)
                    } else {
                        (&mut f, &h, &mut *held)
                    };
                    for &(p, q) in done.as_slice() {
                        out.add(p, q);
                    }
                    std::mem::swap(&mut on, go_on);
                }
                let rest = if is_and { held } else { failed };
                for &(p, q) in on.as_slice() {
                    rest.add(p, q);
                }
                cost
            }
        }
    }

    /// Whether junction `n` is a few sited leaves, none decided: then
    /// [`Pool::run_plain`] runs it.
    fn plain(&self, n: u32, given: Given) -> bool {
        let kids = self.children(n);
        kids.len() <= 16
            && kids.iter().all(|&c| match &self.kinds[c as usize] {
                Kind::Leaf(l) => l.place.is_some() && given.get(c).is_none(),
                Kind::Junction(..) => false,
            })
    }

    /// [`Pool::run`] of a junction of sited, undecided leaves: after the
    /// first one the robot is at one place, the last leaf's site.
    fn run_plain(
        &self,
        n: u32,
        is_and: bool,
        w: &[(Place, f64)],
        held: &mut Whereabouts,
        failed: &mut Whereabouts,
    ) -> f64 {
        let kids = self.children(n);
        let mut done = [false; 16];
        let m0 = mass(w);
        let (mut m, mut at, mut cost) = (m0, None, 0.0);
        for _ in 0..kids.len() {
            if m <= 0.0 {
                break;
            }
            let mut best: Option<(f64, usize, f64)> = None;
            for (i, &c) in kids.iter().enumerate() {
                if done[i] {
                    continue;
                }
                let l = self.leaf(c);
                // The expected travel: from the start, or from the last site.
                let t = match at {
                    None => w.iter().map(|&(x, q)| q * self.travel(x, l)).sum::<f64>() / m0,
                    Some(p) => self.travel(p, l),
                };
                let k = ratio_key(t + l.cost, if is_and { 1.0 - l.p } else { l.p });
                if best.is_none_or(|b| k < b.0) {
                    best = Some((k, i, t));
                }
            }
            let (_, i, t) = best.expect("a leaf is left");
            done[i] = true;
            let l = self.leaf(kids[i]);
            let site = l.place.expect("plain leaves have sites");
            cost += m * (t + l.cost);
            if is_and {
                failed.add(site, m * (1.0 - l.p));
                m *= l.p;
            } else {
                held.add(site, m * l.p);
                m *= 1.0 - l.p;
            }
            at = Some(site);
        }
        if m > 0.0 {
            let site = at.expect("a junction has a child");
            if is_and {
                held.add(site, m);
            } else {
                failed.add(site, m);
            }
        }
        cost
    }
}
