//! The engine's settings: how readings are weighed, when a feature is
//! decided, how ties are broken, what is traced.

use ferret_lang::model::TargetModel;

/// The largest [`EngineConfig::sensor_margin`]: past it every declared
/// error rate of the paper domain is clamped to 1.
pub const MAX_SENSOR_MARGIN: f64 = 100.0;

/// Settings of an [`crate::Engine`].
#[derive(Clone, Debug, PartialEq)]
pub struct EngineConfig {
    /// How many checks of one simple feature instance may end undecided (u)
    /// before it is given up. Bounds the search: it always terminates.
    pub max_undecided: u32,
    /// Radius in metres of the circle on which generated observation
    /// locations are placed around an object.
    pub viewpoint_radius: f32,
    /// How ties between equally good options are broken.
    pub tie_break: TieBreak,
    /// Whether to record the [`crate::TraceEvent`]s (turn off for mass simulation).
    pub record_trace: bool,
    /// Whether every `Decided` event lists every candidate (`true`) or only
    /// those whose record changed since the previous `Decided` event (the
    /// default), which keeps a traced decision from costing O(candidates).
    /// A consumer that draws every candidate at every decision (the chart
    /// of Figure 3) asks for all, or carries the last record forward.
    pub trace_all_candidates: bool,
    /// How a reading is weighed: taken as the truth (the paper) or as
    /// evidence under the template's declared sensor model.
    pub check_mode: CheckMode,
    /// A simple feature instance with at least one reading is decided true
    /// (1) once P(it holds | readings) reaches this threshold.
    pub accept: f64,
    /// ... and decided false (0) once that posterior falls to this threshold.
    pub reject: f64,
    /// How many decided readings one simple feature instance may take while
    /// it stays undecided; with [`EngineConfig::max_undecided`] this bounds
    /// the search under noisy checks.
    pub max_readings: u32,
    /// ρ in [0, 1) of the repeated-look model: a reading taken within
    /// [`EngineConfig::same_place`] of an earlier reading of the same fact
    /// repeats that reading with probability ρ and is a fresh, independent
    /// reading otherwise (see [`CheckMode::Bayes`]).
    pub repeat_correlation: f64,
    /// Readings of one fact taken within this many metres of each other
    /// count as taken from the same place.
    pub same_place: f32,
    /// Under [`CheckMode::Bayes`], sensor adaptation within the search
    /// (docs/noise.md, "Adapting within a search"): 0 (the default) weighs
    /// every reading by the declared rates; above 0 each template's rates
    /// are Beta posteriors, the declared rates worth this many readings,
    /// updated by the readings of facts that other readings settled.
    pub adapt_sensors: f64,
    /// Independent candidates or a unique target; `None` takes the domain's
    /// (`target unique;`), whose default is the paper's independent candidates.
    pub target: Option<TargetModel>,
    /// Soft elimination under [`CheckMode::Bayes`]: while an unvisited sector
    /// remains, a candidate whose readings left P(c) below this waits, and
    /// the robot explores first.
    pub explore_below: f64,
    /// A sector whose reported [`crate::Percept::Coverage`] reaches this
    /// fraction counts as explored; below it, it may be explored again.
    pub explore_coverage: f64,
    /// How many times one sector may be explored: a sector that never
    /// reaches [`EngineConfig::explore_coverage`] is done after this many
    /// explorations, so the search ends. (An exploration that sees nothing
    /// new ends its sector at once, whatever this bound.)
    pub max_sector_visits: u32,
    /// Answer-level acceptance under [`CheckMode::Bayes`]: a candidate whose
    /// tree is satisfied is the answer only once P(complete match), every
    /// leaf at its posterior ([`crate::Found::confidence`]), reaches this;
    /// below it the engine reads the answer's weakest leaf again. Apart from
    /// [`EngineConfig::accept`] because a leaf at `accept` may be one of
    /// several doubts an answer adds up (0 answers at once, as in issue 9).
    pub accept_answer: f64,
    /// Recovery under [`CheckMode::Bayes`]: when nothing is checkable and no
    /// sector is left, a candidate rejected by imperfect readings is taken
    /// up again (best P(complete match) first) if that P is at least this;
    /// the search fails only when every candidate left is below it, or has
    /// no reading left. 1 never recovers (issue 9).
    pub recover_floor: f64,
    /// Under [`CheckMode::Bayes`], P(candidate) exact over the facts its
    /// leaves share (`tree/joint.rs`); false: Eq. (2) as if every leaf were
    /// independent, the approximation the exact figures are compared with
    /// (issue 9's engine had only that). No effect under Perfect.
    pub exact_probabilities: bool,
    /// A margin on the declared sensor rates under [`CheckMode::Bayes`]:
    /// the engine believes every check `m` times as error-prone as its
    /// template's `sensor` item says, `tpr' = 1 − m·(1 − tpr)`,
    /// `fpr' = m·fpr` ([`crate::believed_rates`], the one function every
    /// reading and every strategy takes its rates from); 1 believes the
    /// declared rates. Perfect templates and [`CheckMode::Perfect`] are
    /// unaffected.
    pub sensor_margin: f64,
    /// The strategy of an engine built without one
    /// ([`crate::EngineBuilder::strategy`]): the best measured criterion
    /// for the search's situation, or the paper's rule
    /// ([`EngineConfig::paper`]).
    pub default_strategy: DefaultStrategy,
}

/// Which strategy an engine built without one uses
/// ([`crate::strategy::default_strategy`] says which and why).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum DefaultStrategy {
    /// The best measured criterion for the situation (issue 14): `ratio`
    /// when readings are weighed as noisy, `lookahead` otherwise.
    #[default]
    Measured,
    /// The paper's probability criterion ([`crate::Probability`]), as the
    /// paper-faithful settings and the paper's scenarios keep it.
    Paper,
}

/// How the engine weighs a reading of a simple feature.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum CheckMode {
    /// The paper's: every check is perfect (TPR 1, FPR 0). The first reading
    /// of a fact decides it and later readings are ignored; declared sensor
    /// models are not used. This is the paper-faithful engine.
    Perfect,
    /// Bayes' rule with the template's declared sensor model at the reading's
    /// distance (a template without one is perfect, so a domain without
    /// `sensor` items makes the decisions of [`CheckMode::Perfect`], except
    /// that a check that came back undecided is retried from another
    /// observation location first). Each fact keeps the
    /// likelihood of its readings under each value; a leaf's probability is
    /// the posterior P(value | readings) from its (conditional) prior; it is
    /// decided at [`EngineConfig::accept`] / [`EngineConfig::reject`] and
    /// otherwise stays undecided and may be checked again.
    ///
    /// Repeated looks from the same place are not independent: a reading
    /// taken within [`EngineConfig::same_place`] of an earlier reading of the
    /// same fact copies the latest such reading with probability ρ
    /// ([`EngineConfig::repeat_correlation`]) and is fresh otherwise, so its
    /// likelihood is `ρ·[same value as before] + (1-ρ)·P(value | truth)`.
    /// Confirming the same value from the same place thus counts for less
    /// than an independent look; a different value counts in full.
    #[default]
    Bayes,
}

impl Default for EngineConfig {
    fn default() -> EngineConfig {
        EngineConfig {
            max_undecided: 3,
            viewpoint_radius: 1.0,
            tie_break: TieBreak::Random,
            record_trace: true,
            trace_all_candidates: false,
            check_mode: CheckMode::Bayes,
            accept: 0.99,
            reject: 0.03,
            max_readings: 10,
            repeat_correlation: 0.2,
            same_place: 0.5,
            adapt_sensors: 0.0,
            target: None,
            explore_below: 0.1,
            explore_coverage: 0.95,
            max_sector_visits: 8,
            accept_answer: 0.998,
            recover_floor: 0.01,
            exact_probabilities: true,
            sensor_margin: 1.0,
            default_strategy: DefaultStrategy::Measured,
        }
    }
}

impl EngineConfig {
    /// The paper-faithful settings: [`CheckMode::Perfect`] and the paper's
    /// rule by default ([`DefaultStrategy::Paper`]), everything else default.
    pub fn paper() -> EngineConfig {
        EngineConfig {
            check_mode: CheckMode::Perfect,
            default_strategy: DefaultStrategy::Paper,
            ..EngineConfig::default()
        }
    }

    /// The noise-aware defaults before issue 10's points 2 and 3 (kept
    /// reachable for comparison): a satisfied tree is the answer at once
    /// (`accept_answer` 0), a rejected candidate is never taken up again
    /// (`recover_floor` 1), a fact takes at most 6 decided readings
    /// (`max_readings`; 10 since recovery re-reads what was rejected), and
    /// leaves are taken as independent (`exact_probabilities` false; exact
    /// since issue 13).
    pub fn issue9() -> EngineConfig {
        EngineConfig {
            accept_answer: 0.0,
            max_readings: 6,
            recover_floor: 1.0,
            exact_probabilities: false,
            ..EngineConfig::default()
        }
    }
}

/// How ties between equal best scores are broken.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum TieBreak {
    /// Uniformly at random, from the engine's seeded generator (the paper:
    /// "gb-2 is randomly selected").
    #[default]
    Random,
    /// The first option in declaration / perception order.
    First,
}

/// A setting of an [`EngineConfig`] outside its range.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ConfigProblem {
    /// The field, e.g. `reject` or `max_readings`.
    pub field: &'static str,
    /// Its value and why it is refused, e.g. `0.5 is outside [0, 0.5): ...`.
    pub what: String,
}

impl EngineConfig {
    /// The first setting outside its range, or `None` when every one makes
    /// sense. [`crate::EngineBuilder::try_build`] refuses such settings;
    /// a driver that reads them from a file can name the field itself.
    pub fn problem(&self) -> Option<ConfigProblem> {
        let c = self;
        let problems: [(&'static str, bool, String); 14] = [
            (
                "viewpoint_radius",
                c.viewpoint_radius.is_finite() && c.viewpoint_radius > 0.0,
                format!("{} must be a positive number of metres", c.viewpoint_radius),
            ),
            (
                "max_undecided",
                c.max_undecided > 0,
                "0 must be at least 1: no feature could ever be checked".into(),
            ),
            (
                "accept",
                c.accept > 0.5 && c.accept <= 1.0,
                format!(
                    "{} is outside (0.5, 1]: a feature must be more likely than not to be accepted",
                    c.accept
                ),
            ),
            (
                "reject",
                (0.0..0.5).contains(&c.reject),
                format!(
                    "{} is outside [0, 0.5): a feature must be less likely than not to be rejected",
                    c.reject
                ),
            ),
            (
                "max_readings",
                c.max_readings > 0,
                "0 must be at least 1: no feature could ever be read".into(),
            ),
            (
                "repeat_correlation",
                (0.0..1.0).contains(&c.repeat_correlation),
                format!(
                    "{} is outside [0, 1): a probability below 1 (at 1 a look from the same place could never tell anything new)",
                    c.repeat_correlation
                ),
            ),
            (
                "same_place",
                c.same_place.is_finite() && c.same_place >= 0.0,
                format!("{} must be a non-negative number of metres", c.same_place),
            ),
            (
                "adapt_sensors",
                c.adapt_sensors.is_finite() && (0.0..=1e6).contains(&c.adapt_sensors),
                format!(
                    "{} is outside [0, 1000000]: the declared rates' weight in readings (0: no adaptation)",
                    c.adapt_sensors
                ),
            ),
            (
                "explore_below",
                (0.0..=1.0).contains(&c.explore_below),
                format!("{} is outside [0, 1]: it is a probability", c.explore_below),
            ),
            (
                "explore_coverage",
                c.explore_coverage > 0.0 && c.explore_coverage <= 1.0,
                format!(
                    "{} is outside (0, 1]: a fraction of a sector's floor (at 0 no sector would ever be explored)",
                    c.explore_coverage
                ),
            ),
            (
                "max_sector_visits",
                c.max_sector_visits > 0,
                "0 must be at least 1: no sector could ever be explored".into(),
            ),
            (
                "accept_answer",
                (0.0..=1.0).contains(&c.accept_answer),
                format!("{} is outside [0, 1]: it is a probability", c.accept_answer),
            ),
            (
                "recover_floor",
                c.recover_floor > 0.0 && c.recover_floor <= 1.0,
                format!(
                    "{} is outside (0, 1]: a probability above 0 (at 0 every rejected candidate, however unlikely, would be read again)",
                    c.recover_floor
                ),
            ),
            (
                "sensor_margin",
                (1.0..=MAX_SENSOR_MARGIN).contains(&c.sensor_margin),
                format!(
                    "{} is outside [1, {MAX_SENSOR_MARGIN}]: the declared error rates are multiplied by it (1: as declared; below 1 would believe the sensors better than declared)",
                    c.sensor_margin
                ),
            ),
        ];
        problems
            .into_iter()
            .find(|(_, ok, _)| !ok)
            .map(|(field, _, what)| ConfigProblem { field, what })
    }
}
