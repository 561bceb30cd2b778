//! Sensor models: how reliable the readings of an observation-action
//! template are, possibly by distance band, and the Bayes updates they give.
//!
//! The semantics (docs/language.md, "Sensor models"):
//!
//! - each try of a check is undecided (u) with probability `undecided`,
//!   whatever the truth: an undecided reading carries no information;
//! - `tpr` and `fpr` are conditional on a decided reading. For a boolean
//!   feature `tpr = P(read true | true)` and `fpr = P(read true | false)`.
//!   For a feature with values `v1..vn`, `tpr = P(read v | truth v)` and
//!   `fpr = P(read w | truth v)` for *each* wrong value `w != v`; what is
//!   left, `1 - tpr - (n-1)·fpr`, is a reading that names no value, which
//!   counts as undecided (it is the same whatever the truth, so it carries no
//!   information either). The test of a query atom `<f = v>` is then a
//!   boolean reading with exactly these TPR and FPR when a reading of `v` is
//!   a positive.
//! - the distance is in metres, from the robot to the site of the object the
//!   check is about (the template's first argument) when the reading is
//!   taken, i.e. after the template's robot actions.

/// The rates of one sensor in one context.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rates {
    /// True-positive rate: P(positive reading | the feature holds, decided).
    pub tpr: f64,
    /// False-positive rate: P(positive reading | it does not hold, decided);
    /// for a multi-valued feature, P(reading one given wrong value).
    pub fpr: f64,
    /// P(undecided) on each try, independent of the truth.
    pub undecided: f64,
}

impl Rates {
    /// The paper's sensor: always decided, never wrong.
    pub const PERFECT: Rates = Rates {
        tpr: 1.0,
        fpr: 0.0,
        undecided: 0.0,
    };

    /// Whether these are the perfect rates.
    pub fn is_perfect(&self) -> bool {
        *self == Rates::PERFECT
    }

    /// How much a decided reading tells: `tpr - fpr` (1 for a perfect
    /// sensor, 0 or less for one no better than chance).
    pub fn informativeness(&self) -> f64 {
        self.tpr - self.fpr
    }

    /// P(f | +) = TPR·p / (TPR·p + FPR·(1-p)), for a feature (or a query
    /// atom's test) that holds with probability `prior`.
    ///
    /// A reading the model deems impossible (denominator 0) leaves the prior
    /// unchanged.
    ///
    /// ```
    /// use ferret_lang::model::Rates;
    /// let r = Rates { tpr: 0.9, fpr: 0.1, undecided: 0.0 };
    /// assert!((r.posterior_positive(0.3) - 0.794118).abs() < 1e-6);
    /// ```
    pub fn posterior_positive(&self, prior: f64) -> f64 {
        bayes(self.tpr * prior, self.fpr * (1.0 - prior), prior)
    }

    /// P(f | -) = (1-TPR)·p / ((1-TPR)·p + (1-FPR)·(1-p)).
    ///
    /// For a multi-valued feature this is the update of `<f = v>` on a
    /// reading of another value when `tpr + (n-1)·fpr = 1`; in general use
    /// [`Rates::posterior_values`], which uses the value read.
    ///
    /// ```
    /// use ferret_lang::model::Rates;
    /// let r = Rates { tpr: 0.9, fpr: 0.1, undecided: 0.0 };
    /// assert!((r.posterior_negative(0.3) - 0.045455).abs() < 1e-6);
    /// ```
    pub fn posterior_negative(&self, prior: f64) -> f64 {
        bayes(
            (1.0 - self.tpr) * prior,
            (1.0 - self.fpr) * (1.0 - prior),
            prior,
        )
    }

    /// The posterior of each value of a multi-valued feature after a decided
    /// reading of value `read`: P(v | read) ∝ (tpr if v = read, else fpr)·P(v).
    ///
    /// Returns `priors` unchanged when `read` is out of range or the reading
    /// is impossible under the model.
    pub fn posterior_values(&self, priors: &[f64], read: usize) -> Vec<f64> {
        if read >= priors.len() {
            return priors.to_vec();
        }
        let joint: Vec<f64> = priors
            .iter()
            .enumerate()
            .map(|(i, p)| p * if i == read { self.tpr } else { self.fpr })
            .collect();
        let total: f64 = joint.iter().sum();
        if total > 0.0 && total.is_finite() {
            joint.into_iter().map(|j| j / total).collect()
        } else {
            priors.to_vec()
        }
    }
}

fn bayes(holds: f64, not: f64, prior: f64) -> f64 {
    let total = holds + not;
    if total > 0.0 && total.is_finite() {
        holds / total
    } else {
        prior
    }
}

/// One bound of a distance band, in metres.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bound {
    /// The distance in metres.
    pub(crate) metres: f64,
    /// Whether the bound itself belongs to the band.
    pub(crate) inclusive: bool,
}

impl Bound {
    /// The distance in metres.
    pub fn metres(&self) -> f64 {
        self.metres
    }

    /// Whether the bound itself belongs to the band.
    pub fn inclusive(&self) -> bool {
        self.inclusive
    }
}

/// The rates that apply within a distance band.
#[derive(Clone, Debug, PartialEq)]
pub struct Band {
    /// The lower bound; `None` from 0.
    pub(crate) lower: Option<Bound>,
    /// The upper bound; `None` without limit.
    pub(crate) upper: Option<Bound>,
    /// The rates within the band.
    pub(crate) rates: Rates,
}

impl Band {
    /// The lower bound; `None` from 0.
    pub fn lower(&self) -> Option<Bound> {
        self.lower
    }

    /// The upper bound; `None` without limit.
    pub fn upper(&self) -> Option<Bound> {
        self.upper
    }

    /// The rates within the band.
    pub fn rates(&self) -> Rates {
        self.rates
    }

    /// Whether `distance` (metres) is in the band.
    pub fn contains(&self, distance: f64) -> bool {
        let above = self
            .lower
            .is_none_or(|b| distance > b.metres || (b.inclusive && distance == b.metres));
        let below = self
            .upper
            .is_none_or(|b| distance < b.metres || (b.inclusive && distance == b.metres));
        above && below
    }
}

/// The sensor model of a template: rates by distance band, and the rates
/// elsewhere (`otherwise`). A checked model has disjoint bands and covers
/// every distance (with its bands alone or with `otherwise`).
#[derive(Clone, Debug, PartialEq)]
pub struct SensorModel {
    /// The bands, in declaration order; empty for fixed rates.
    pub(crate) bands: Vec<Band>,
    /// The rates outside every band and when the distance is unknown.
    pub(crate) otherwise: Option<Rates>,
}

impl SensorModel {
    /// The bands, in declaration order; empty for fixed rates.
    pub fn bands(&self) -> &[Band] {
        &self.bands
    }

    /// The rates outside every band and when the distance is unknown.
    pub fn otherwise(&self) -> Option<Rates> {
        self.otherwise
    }

    /// The paper's perfect sensor, the default of a template without a
    /// `sensor` declaration.
    pub const PERFECT: SensorModel = SensorModel::fixed(Rates::PERFECT);

    /// The same rates at every distance.
    pub const fn fixed(rates: Rates) -> SensorModel {
        SensorModel {
            bands: Vec::new(),
            otherwise: Some(rates),
        }
    }

    /// Whether the model is perfect at every distance.
    pub fn is_perfect(&self) -> bool {
        self.bands.iter().all(|b| b.rates.is_perfect())
            && self.otherwise.is_none_or(|r| r.is_perfect())
    }

    /// The rates at `distance` metres from the checked object (negative
    /// distances count as 0).
    ///
    /// When the distance is unknown (`None` or NaN), or no band holds it:
    /// the `otherwise` rates, else the least informative band's (smallest
    /// `tpr - fpr`, the first on ties), so as not to overrate a reading.
    ///
    /// ```
    /// use ferret_lang::Domain;
    /// let d = Domain::parse("
    ///     smell-of(?obj : object){ robot-actions: (approach(?obj);smell(?obj)) }
    ///     feature smell(?x : object) by smell-of(?x);
    ///     sensor smell-of { when distance <= 0.6 { tpr: 0.9, fpr: 0.05, undecided: 0.1 },
    ///                       otherwise { tpr: 0.6, fpr: 0.2, undecided: 0.3 } };
    /// ").unwrap();
    /// let s = d.sensor(d.template_id("smell-of").unwrap());
    /// assert_eq!(s.at(Some(0.5)).tpr, 0.9);
    /// assert_eq!(s.at(Some(0.61)).tpr, 0.6);
    /// assert_eq!(s.at(None).tpr, 0.6);
    /// ```
    pub fn at(&self, distance: Option<f64>) -> Rates {
        self.rates(self.slot(distance))
    }

    /// Which of the model's rates apply at `distance`, as [`SensorModel::at`]
    /// chooses them: so that a reading can be attributed to the band it
    /// was weighed by (`ferret calibrate`).
    pub fn slot(&self, distance: Option<f64>) -> Slot {
        if let Some(d) = distance.filter(|d| !d.is_nan()) {
            let d = d.max(0.0);
            if let Some(i) = self.bands.iter().position(|b| b.contains(d)) {
                return Slot::Band(i);
            }
        }
        if self.otherwise.is_some() {
            return Slot::Otherwise;
        }
        let mut least: Option<(usize, f64)> = None;
        for (i, b) in self.bands.iter().enumerate() {
            let info = b.rates.informativeness();
            if least.is_none_or(|(_, l)| info < l) {
                least = Some((i, info));
            }
        }
        least.map_or(Slot::Otherwise, |(i, _)| Slot::Band(i))
    }

    /// The rates of `slot` (perfect for a slot the model does not have).
    pub fn rates(&self, slot: Slot) -> Rates {
        match slot {
            Slot::Band(i) => self.bands.get(i).map(|b| b.rates),
            Slot::Otherwise => self.otherwise,
        }
        .unwrap_or(Rates::PERFECT)
    }
}

/// One of a sensor model's sets of rates: a band (its index in
/// [`SensorModel::bands`]) or the `otherwise` rates.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Slot {
    /// The band of this index.
    Band(usize),
    /// The `otherwise` rates (all of a model with fixed rates).
    Otherwise,
}
