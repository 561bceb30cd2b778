//! Workloads: simulator scenarios (the built-ins and generated families)
//! and seeded families of abstract instances.

use std::path::{Path, PathBuf};

use ferret_sim::{
    Generator, GeneratorConfig, HouseConfig, PROFILES, RelationsConfig, RelationsQuery, Scenario,
    TrueSensor,
};

use super::error::{HarnessError, HarnessErrorKind};

use crate::generate::{Family, Shape};

/// The number of tests of the instance families.
pub const FAMILY_TESTS: usize = 8;

/// The most tests an instance family may have ([`super::Config::family_tests`]):
/// `rollout` and the harness's `planner` plan at most this many open tests
/// and decide by `ratio` past it, so larger families would report `ratio`
/// under their names; the exact optimum of 16 tests takes tens of
/// milliseconds per instance.
pub const FAMILY_MAX_TESTS: usize = crate::rollout::MAX_ROLLOUT_TESTS;

/// A kind of workload.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Kind {
    /// A simulated world driven through `ferret_sim::drive`.
    Scenario,
    /// An abstract instance, evaluated exactly.
    Instance,
}

impl Kind {
    /// `scenario` or `instance`.
    pub fn as_str(self) -> &'static str {
        match self {
            Kind::Scenario => "scenario",
            Kind::Instance => "instance",
        }
    }

    /// The kind called `s`.
    pub fn parse(s: &str) -> Option<Kind> {
        match s {
            "scenario" => Some(Kind::Scenario),
            "instance" => Some(Kind::Instance),
            _ => None,
        }
    }
}

/// What one episode of a workload is made from.
#[derive(Clone, Debug)]
pub enum Source {
    /// The same scenario for every seed (a built-in).
    Fixed(Box<Scenario>),
    /// The same scenario for every seed, from a user's file.
    File(Box<Scenario>),
    /// A scenario generated from each seed.
    Generated(Box<Generator>),
    /// An instance drawn from each seed.
    Family(Family),
}

/// A named workload.
#[derive(Clone, Debug)]
pub struct Workload {
    /// Its name, as on the command line.
    pub name: String,
    /// What its episodes are made from.
    pub source: Source,
}

impl Workload {
    /// Scenario or instance.
    pub fn kind(&self) -> Kind {
        match self.source {
            Source::Fixed(_) | Source::File(_) | Source::Generated(_) => Kind::Scenario,
            Source::Family(_) => Kind::Instance,
        }
    }

    /// One line saying what the workload is.
    pub fn describe(&self) -> String {
        match &self.source {
            Source::Fixed(s) => format!("built-in scenario `{}`", s.name()),
            Source::File(s) => format!("scenario `{}` from {}", s.name(), self.name),
            Source::Generated(g) => {
                let what = match **g {
                    Generator::Series1(_) => "generated scenarios (paper protocol, series 1",
                    Generator::Series2(_) => "generated scenarios (paper protocol, series 2",
                    Generator::Houses(_) => "generated homes (2-6 rooms, either series",
                    Generator::Relations(_) => {
                        "generated kitchens (the cup on a kitchen table that contains tea"
                    }
                };
                let sensors = PROFILES
                    .iter()
                    .find(|p| TrueSensor::profile(p).as_ref() == Some(g.sensors()))
                    .map_or("custom sensors", |&p| match p {
                        "perfect" => "perfect sensors",
                        other => other,
                    });
                format!("{what}, {sensors})")
            }
            Source::Family(f) => format!(
                "instances: {} tests, {}{}",
                f.tests,
                match f.shape {
                    Shape::OrOfAnds => "depth 2 (OR of ANDs)".to_string(),
                    Shape::AndOfOrs => "depth 2 (AND of ORs)".to_string(),
                    Shape::Depth3 => "depth 3".to_string(),
                    Shape::Random(d) => format!("random trees of depth {d}"),
                },
                if f.travel {
                    ", with travel"
                } else {
                    ", fixed costs"
                }
            ),
        }
    }
}

/// The generated and family workloads of the default run, after the
/// built-ins.
const OTHERS: &[&str] = &[
    "gen",
    "gen-noise",
    "gen-noise-harsh",
    "depth2",
    "depth3",
    "travel",
];

/// The workloads run only when named: series 2 and homes, whose figures
/// are measured on 2000 episodes each, apart from the default run, and the
/// built-in scenario of relations between objects (not one of the paper's).
const NAMED_ONLY: &[&str] = &[
    "gen2",
    "gen2-noise",
    "houses",
    "houses-noise",
    "kitchen-tea-cup",
    "relations",
    "relations-noise",
    "relations-shared",
    "relations-shared-noise",
];

/// The workloads of a run that names none, in report order: the built-in
/// scenarios, `gen` (generated, perfect sensors), `gen-noise` (generated,
/// paper-noise), `gen-noise-harsh` (generated, paper-noise-harsh),
/// `depth2` (OR of ANDs, fixed costs), `depth3` (fixed costs), `travel`
/// (OR of ANDs with travel).
pub fn default_workload_names() -> Vec<&'static str> {
    let mut v = ferret_sim::builtin_names();
    v.retain(|n| !NAMED_ONLY.contains(n));
    v.extend_from_slice(OTHERS);
    v
}

/// Every workload name, in report order: [`default_workload_names`], then
/// `gen2` and `gen2-noise` (series 2 generated, perfect sensors and
/// paper-noise), `houses` and `houses-noise` (generated homes, either
/// series, perfect sensors and paper-noise), `kitchen-tea-cup` (relations
/// between objects), `relations` and `relations-noise` (the relational
/// series generated, perfect sensors and paper-noise), `relations-shared`
/// and `relations-shared-noise` (the same asking for a cup of tea or
/// coffee: two leaves of one fact).
pub fn workload_names() -> Vec<&'static str> {
    let mut v = default_workload_names();
    v.extend_from_slice(NAMED_ONLY);
    v
}

/// The workload called `name` (instance families with [`FAMILY_TESTS`]
/// tests), or `None`.
pub fn workload(name: &str) -> Option<Workload> {
    workload_with(name, FAMILY_TESTS)
}

/// The workload called `name`, its instance families with `tests` tests.
pub fn workload_with(name: &str, tests: usize) -> Option<Workload> {
    let family = |shape, travel| {
        Source::Family(Family {
            tests,
            shape,
            travel,
        })
    };
    let source = match name {
        "gen" => generated(Generator::default()),
        "gen-noise" => generated(Generator::Series1(GeneratorConfig::paper_noise())),
        "gen-noise-harsh" => generated(Generator::Series1(GeneratorConfig {
            sensors: TrueSensor::paper_noise_harsh(),
            ..GeneratorConfig::default()
        })),
        "gen2" => generated(Generator::Series2(GeneratorConfig::default())),
        "gen2-noise" => generated(Generator::Series2(GeneratorConfig::paper_noise())),
        "houses" => generated(Generator::Houses(HouseConfig::default())),
        "houses-noise" => generated(Generator::Houses(HouseConfig::paper_noise())),
        "relations" => generated(Generator::Relations(RelationsConfig::default())),
        "relations-noise" => generated(Generator::Relations(RelationsConfig::paper_noise())),
        "relations-shared" => generated(Generator::Relations(
            RelationsConfig::default().asking(RelationsQuery::HotDrink),
        )),
        "relations-shared-noise" => generated(Generator::Relations(
            RelationsConfig::paper_noise().asking(RelationsQuery::HotDrink),
        )),
        "depth2" => family(Shape::OrOfAnds, false),
        "depth3" => family(Shape::Depth3, false),
        "travel" => family(Shape::OrOfAnds, true),
        other => Source::Fixed(Box::new(ferret_sim::builtin(other)?)),
    };
    Some(Workload {
        name: name.to_owned(),
        source,
    })
}

fn generated(g: Generator) -> Source {
    Source::Generated(Box::new(g))
}

/// The position of `name` in report order (unknown names last).
pub(crate) fn order(name: &str) -> usize {
    workload_names()
        .iter()
        .position(|&n| n == name)
        .unwrap_or(usize::MAX)
}

/// The workloads of scenario files: each path is a `.toml` scenario file or
/// a directory whose `.toml` files (not its subdirectories) are taken in
/// name order; each file is a workload named by its path. A file is
/// refused with its `file:line` and the reason, as `ferret run` refuses it.
pub fn scenario_workloads(paths: &[PathBuf]) -> Result<Vec<Workload>, HarnessError> {
    let bad = |message: String| HarnessError::new(HarnessErrorKind::Scenario, message);
    let mut files: Vec<PathBuf> = vec![];
    for path in paths {
        if path.is_dir() {
            let entries = std::fs::read_dir(path)
                .map_err(|e| bad(format!("cannot read directory {}: {e}", path.display())))?;
            let mut inside: Vec<PathBuf> = entries
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.is_file() && p.extension().is_some_and(|x| x == "toml"))
                .collect();
            if inside.is_empty() {
                return Err(bad(format!(
                    "directory {} holds no .toml scenario file",
                    path.display()
                )));
            }
            inside.sort();
            files.extend(inside);
        } else {
            files.push(path.clone());
        }
    }
    let mut out: Vec<Workload> = vec![];
    for file in files {
        let name = file.display().to_string();
        if out.iter().any(|w| w.name == name) {
            continue;
        }
        let scenario = load(&file).map_err(bad)?;
        out.push(Workload {
            name,
            source: Source::File(Box::new(scenario)),
        });
    }
    Ok(out)
}

fn load(file: &Path) -> Result<Scenario, String> {
    ferret_sim::load_file(file).map_err(|e| e.to_string())
}
