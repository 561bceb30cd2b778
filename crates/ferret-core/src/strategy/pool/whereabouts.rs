//! Where the robot may be while the lookahead plays a policy out: places
//! with their probability mass.

/// A place the robot may be at: 0 is where it is now, then one per sited
/// leaf of the pool.
pub(crate) type Place = u32;

/// Where the robot may be: places with their probability mass (not
/// normalised). A few places inline (the usual case: where one candidate
/// fails), more on the heap.
#[derive(Clone, Debug)]
pub(super) enum Whereabouts {
    Few(usize, [(Place, f64); FEW]),
    Many(Vec<(Place, f64)>),
}

/// How many places [`Whereabouts`] holds inline.
const FEW: usize = 6;

impl Default for Whereabouts {
    fn default() -> Whereabouts {
        Whereabouts::Few(0, [(0, 0.0); FEW])
    }
}

impl Whereabouts {
    pub(super) fn of(places: &[(Place, f64)]) -> Whereabouts {
        let mut w = Whereabouts::default();
        for &(p, m) in places {
            w.add(p, m);
        }
        w
    }

    pub(super) fn as_slice(&self) -> &[(Place, f64)] {
        match self {
            Whereabouts::Few(n, at) => &at[..*n],
            Whereabouts::Many(v) => v,
        }
    }

    pub(super) fn clear(&mut self) {
        match self {
            Whereabouts::Few(n, _) => *n = 0,
            Whereabouts::Many(v) => v.clear(),
        }
    }

    /// Adds mass `m` at place `p`.
    pub(super) fn add(&mut self, p: Place, m: f64) {
        let at = match self {
            Whereabouts::Few(n, at) => &mut at[..*n],
            Whereabouts::Many(v) => v.as_mut_slice(),
        };
        if let Some(e) = at.iter_mut().find(|e| e.0 == p) {
            e.1 += m;
            return;
        }
        match self {
            Whereabouts::Few(n, at) if *n < FEW => {
                at[*n] = (p, m);
                *n += 1;
            }
            Whereabouts::Few(_, at) => {
                let mut v = at.to_vec();
                v.push((p, m));
                *self = Whereabouts::Many(v);
            }
            Whereabouts::Many(v) => v.push((p, m)),
        }
    }

    pub(super) fn mass(&self) -> f64 {
        mass(self.as_slice())
    }
}

/// The total mass of `w`.
pub(super) fn mass(w: &[(Place, f64)]) -> f64 {
    w.iter().map(|e| e.1).sum()
}
