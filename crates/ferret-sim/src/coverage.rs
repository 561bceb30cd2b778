//! Coverage exploration: the viewpoints from which a sector's visible floor
//! is seen ([`Plan`], one per sector and scenario, computed the first time
//! the sector is explored), and how much of it one episode has seen
//! ([`Progress`]). The engine never sees any of this geometry: it only
//! receives the coverage reached ([`ferret_core::Percept::Coverage`]).

use glam::Vec2;

use crate::map::{Grid, Nav};

/// The fewest candidate viewpoints a plan weighs (the sector's point and a
/// lattice of its free cells), and the fewest floor cells it samples to
/// measure coverage: a small room is planned from all of them.
pub(crate) const MIN_VIEWPOINTS: usize = 16;
/// The fewest floor cells a plan samples.
pub(crate) const MIN_SAMPLES: usize = 96;
/// Past the minimums a plan weighs one candidate per [`CELLS_PER_VIEWPOINT`]
/// free cells and samples one floor cell in [`CELLS_PER_SAMPLE`], so that a
/// large room's aisles are not missed between lattice points, up to
/// [`MAX_VIEWPOINTS`] and [`MAX_SAMPLES`]: at most about 33 000
/// line-of-sight walks for the largest room, once per sector and scenario.
pub(crate) const CELLS_PER_VIEWPOINT: usize = 6;
/// See [`CELLS_PER_VIEWPOINT`].
pub(crate) const CELLS_PER_SAMPLE: usize = 2;
/// The most candidate viewpoints a plan weighs.
pub(crate) const MAX_VIEWPOINTS: usize = 64;
/// The most floor cells a plan samples.
pub(crate) const MAX_SAMPLES: usize = 512;

/// A set of sample indices.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub(crate) struct Bits(Vec<u64>);

impl Bits {
    fn new(n: usize) -> Bits {
        Bits(vec![0; n.div_ceil(64)])
    }

    fn set(&mut self, i: usize) {
        self.0[i / 64] |= 1 << (i % 64);
    }

    fn count(&self) -> usize {
        self.0.iter().map(|w| w.count_ones() as usize).sum()
    }

    fn union(&mut self, other: &Bits) {
        for (a, b) in self.0.iter_mut().zip(&other.0) {
            *a |= b;
        }
    }

    /// How many of `self` are not in `done`.
    fn gain(&self, done: &Bits) -> usize {
        self.0
            .iter()
            .zip(&done.0)
            .map(|(a, b)| (a & !b).count_ones() as usize)
            .sum()
    }

    /// How many of `self` are in `within`.
    fn count_in(&self, within: &Bits) -> usize {
        self.0
            .iter()
            .zip(&within.0)
            .map(|(a, b)| (a & b).count_ones() as usize)
            .sum()
    }
}

/// A planned viewpoint: where the robot looks around, and which samples
/// it sees.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Viewpoint {
    /// The centre of its cell, metres.
    pub at: Vec2,
    sees: Bits,
}

/// The viewpoints of a sector, by greedy set cover over what each
/// candidate sees of the sector's sampled floor.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Plan {
    /// The sampled floor cells (cell indices).
    samples: Vec<u32>,
    /// The samples seen from at least one candidate: the visible floor.
    visible: Bits,
    /// The chosen viewpoints; the sector's point first.
    pub viewpoints: Vec<Viewpoint>,
    /// How many of the first viewpoints reach the coverage target; the
    /// others continue towards the whole visible floor.
    pub first: usize,
}

/// The samples of `samples` (cell indices) that a camera of `range` metres
/// at `from` sees: within range, with no wall between.
fn seen_from(map: &Grid, range: f32, from: Vec2, samples: &[u32]) -> Bits {
    let mut b = Bits::new(samples.len());
    for (k, &c) in samples.iter().enumerate() {
        let p = map.centre(c as usize);
        if p.distance(from) <= range && map.line_of_sight(from, p) {
            b.set(k);
        }
    }
    b
}

/// At most `max` of `cells` (sorted indices), on the coarsest-needed
/// lattice: every `k`-th column and row, for the least `k` that keeps
/// the count within `max`.
fn lattice(map: &Grid, cells: &[u32], max: usize) -> Vec<u32> {
    let w = map.width() as u32;
    let x0 = cells.iter().map(|c| c % w).min().unwrap_or(0);
    let y0 = cells.iter().map(|c| c / w).min().unwrap_or(0);
    let mut k = 1;
    loop {
        let on = |c: &&u32| (*c % w - x0) % k == k / 2 && (*c / w - y0) % k == k / 2;
        let n = cells.iter().filter(on).count();
        if n <= max || k as usize > map.width().max(map.height()) {
            return cells.iter().filter(on).copied().take(max).collect();
        }
        k += 1;
    }
}

impl Plan {
    /// The plan for a sector with floor `floor` and point `at`: candidates
    /// are the point and a lattice of the floor's reachable cells; the
    /// point is chosen first, then the candidate seeing most of the samples
    /// not yet seen (ties to the earlier one), until `target` of the
    /// visible floor is seen (`first`), then on until all of it is.
    pub(crate) fn new(
        map: &Grid,
        nav: &Nav,
        range: f32,
        floor: &[u32],
        at: Vec2,
        target: f64,
    ) -> Plan {
        let sampled = (floor.len() / CELLS_PER_SAMPLE).clamp(MIN_SAMPLES, MAX_SAMPLES);
        let samples = lattice(map, floor, sampled);
        let free: Vec<u32> = floor
            .iter()
            .copied()
            .filter(|&c| nav.reachable[c as usize])
            .collect();
        let weighed = (free.len() / CELLS_PER_VIEWPOINT).clamp(MIN_VIEWPOINTS, MAX_VIEWPOINTS);
        let at_cell = map.index_of(at).map(|c| c as u32);
        let candidates: Vec<Vec2> = std::iter::once(at)
            .chain(
                lattice(map, &free, weighed)
                    .into_iter()
                    .filter(|&c| Some(c) != at_cell)
                    .map(|c| map.centre(c as usize)),
            )
            .collect();
        let sees: Vec<Bits> = candidates
            .iter()
            .map(|&p| seen_from(map, range, p, &samples))
            .collect();
        let mut visible = Bits::new(samples.len());
        for s in &sees {
            visible.union(s);
        }
        let total = visible.count();
        let goal = ((target.clamp(0.0, 1.0) * total as f64).ceil() as usize).min(total);
        let mut chosen = vec![0usize];
        let mut covered = sees[0].clone();
        let mut first = None;
        loop {
            let n = covered.count();
            if first.is_none() && n >= goal {
                first = Some(chosen.len());
            }
            if n >= total {
                break;
            }
            let best = (0..sees.len())
                .filter(|k| !chosen.contains(k))
                .map(|k| (sees[k].gain(&covered), k))
                .max_by(|a, b| a.0.cmp(&b.0).then(b.1.cmp(&a.1)));
            let Some((_, k)) = best.filter(|b| b.0 > 0) else {
                break;
            };
            covered.union(&sees[k]);
            chosen.push(k);
        }
        let first = first.unwrap_or(chosen.len());
        let viewpoints = chosen
            .into_iter()
            .map(|k| Viewpoint {
                at: candidates[k],
                sees: sees[k].clone(),
            })
            .collect();
        Plan {
            samples,
            visible,
            viewpoints,
            first,
        }
    }
}

/// What one episode has seen of one sector, and which of its viewpoints
/// the robot has visited.
#[derive(Clone, Debug)]
pub(crate) struct Progress {
    visited: Vec<bool>,
    seen: Bits,
    /// How many of the episode's look-arounds are counted in `seen`.
    looked: usize,
    /// Legs executed so far.
    pub legs: u32,
}

impl Progress {
    pub(crate) fn new(plan: &Plan) -> Progress {
        Progress {
            visited: vec![false; plan.viewpoints.len()],
            seen: Bits::new(plan.samples.len()),
            looked: 0,
            legs: 0,
        }
    }

    /// Counts the samples seen from the look-arounds `looks` (every one of
    /// the episode, in order; those counted before are skipped).
    pub(crate) fn update(&mut self, map: &Grid, range: f32, plan: &Plan, looks: &[Vec2]) {
        for &p in &looks[self.looked.min(looks.len())..] {
            self.seen.union(&seen_from(map, range, p, &plan.samples));
        }
        self.looked = looks.len();
    }

    /// The fraction of the visible floor seen so far (1 when the sector
    /// has none).
    pub(crate) fn coverage(&self, plan: &Plan) -> f64 {
        let total = plan.visible.count();
        if total == 0 {
            return 1.0;
        }
        self.seen.count_in(&plan.visible) as f64 / total as f64
    }

    /// The next viewpoint to visit, marked visited: the sector's point
    /// first; then, among the unvisited viewpoints that reach the target,
    /// then among the others, the one nearest `robot` (straight-line; ties
    /// to the earlier) that would see something not seen yet (those that
    /// would not are skipped for good). `None` when none is left.
    pub(crate) fn next(&mut self, plan: &Plan, robot: Vec2) -> Option<usize> {
        if !self.visited.first().copied().unwrap_or(true) {
            self.visited[0] = true;
            return Some(0);
        }
        for range in [0..plan.first, plan.first..plan.viewpoints.len()] {
            for k in range.clone() {
                if plan.viewpoints[k].sees.gain(&self.seen) == 0 {
                    self.visited[k] = true;
                }
            }
            let best = range.filter(|&k| !self.visited[k]).min_by(|&a, &b| {
                let d = |k: usize| plan.viewpoints[k].at.distance_squared(robot);
                d(a).total_cmp(&d(b)).then(a.cmp(&b))
            });
            if let Some(k) = best {
                self.visited[k] = true;
                return Some(k);
            }
        }
        None
    }
}
