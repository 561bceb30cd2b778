//! The logged readings resolved against the domain: each reading under the
//! sensor rates it was weighed by (a template, and a band of its model),
//! grouped by fact within its episode.

use std::collections::BTreeMap;

use ferret_lang::Domain;
use ferret_lang::model::{FeatureKind, Slot, TemplateId};

use crate::error::{CalibrateError, CalibrateErrorKind};
use crate::log::Episode;

/// One set of rates to estimate: a template's band (or its `otherwise`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) struct Key {
    pub template: TemplateId,
    pub slot: Slot,
}

/// One reading of a fact: under which rates, and the value index read
/// (`None`: undecided).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Obs {
    pub key: usize,
    pub read: Option<u32>,
}

/// A fact of one episode and its readings.
#[derive(Clone, Debug)]
pub(crate) struct Fact {
    /// Index into [`Data::features`].
    pub feature: usize,
    pub readings: Vec<Obs>,
    /// Its true value's index, when labelled.
    pub truth: Option<u32>,
    /// Its first argument (the object, in the paper's domain), numbered
    /// within the episode.
    pub object: u32,
    /// Its other arguments (the place it is read from, for a feature such
    /// as `observed-mark(?x, ?l)`), numbered within the object.
    pub place: u32,
}

/// A feature read somewhere in the logs.
#[derive(Clone, Debug)]
pub(crate) struct FeatureInfo {
    /// Its name.
    pub name: String,
    /// The number of values.
    pub values: u32,
    /// For a boolean feature, the index of `true`.
    pub true_index: Option<u32>,
}

/// Everything the estimators need.
#[derive(Clone, Debug, Default)]
pub(crate) struct Data {
    pub keys: Vec<Key>,
    pub features: Vec<FeatureInfo>,
    pub facts: Vec<Fact>,
    /// The facts of each episode, as a range of `facts`.
    pub episodes: Vec<std::ops::Range<usize>>,
    /// Each episode's candidates, numbered as its facts' objects (a
    /// candidate never read gets a number no fact has).
    pub candidates: Vec<Vec<u32>>,
    /// Labels that name a value the feature does not have (left out).
    pub bad_labels: usize,
}

impl Data {
    /// Resolves `episodes` against `domain`; every reading must name a
    /// template, a simple feature it reads, and one of the feature's values.
    pub fn resolve(domain: &Domain, episodes: &[Episode]) -> Result<Data, CalibrateError> {
        let mut data = Data::default();
        let mut keys: BTreeMap<Key, usize> = BTreeMap::new();
        let mut features: BTreeMap<String, usize> = BTreeMap::new();
        for e in episodes {
            let start = data.facts.len();
            let mut facts: BTreeMap<&str, usize> = BTreeMap::new();
            let mut objects: BTreeMap<&str, (u32, BTreeMap<&str, u32>)> = BTreeMap::new();
            for r in &e.readings {
                let wrong = |why: String| {
                    CalibrateError::new(CalibrateErrorKind::Domain, format!("{}: {why}", r.at))
                };
                let template = domain
                    .template_id(&r.template)
                    .ok_or_else(|| wrong(format!("the domain has no template `{}`", r.template)))?;
                let (name, args) = r
                    .fact
                    .split_once('(')
                    .and_then(|(f, rest)| Some((f, rest.strip_suffix(')')?)))
                    .ok_or_else(|| {
                        wrong(format!("`{}` is not a fact, `feature(arg, ...)`", r.fact))
                    })?;
                let id = domain
                    .feature_id(name)
                    .ok_or_else(|| wrong(format!("the domain has no feature `{name}`")))?;
                let FeatureKind::Simple(s) = domain.feature(id).kind() else {
                    return Err(wrong(format!(
                        "`{name}` is a complex feature: only simple features are read"
                    )));
                };
                if s.template() != template {
                    return Err(wrong(format!(
                        "`{name}` is read by `{}`, not by `{}`",
                        domain.template(s.template()).name(),
                        r.template
                    )));
                }
                let read = match &r.value {
                    None => None,
                    Some(v) => Some(s.value_index(v).ok_or_else(|| {
                        wrong(format!(
                            "`{v}` is not a value of `{name}` (values: {})",
                            s.values().join(", ")
                        ))
                    })? as u32),
                };
                let slot = domain.sensor(template).slot(r.distance);
                let n = keys.len();
                let key = *keys.entry(Key { template, slot }).or_insert(n);
                let n = features.len();
                let feature = *features.entry(name.to_owned()).or_insert_with(|| {
                    data.features.push(FeatureInfo {
                        name: name.to_owned(),
                        values: s.values().len() as u32,
                        true_index: s.boolean().then_some(0),
                    });
                    n
                });
                let (first, rest) = args.split_once(',').unwrap_or((args, ""));
                let n = objects.len() as u32;
                let (object, places) = objects
                    .entry(first.trim())
                    .or_insert_with(|| (n, BTreeMap::new()));
                let n = places.len() as u32;
                let place = *places.entry(rest.trim()).or_insert(n);
                let object = *object;
                let k = *facts.entry(r.fact.as_str()).or_insert_with(|| {
                    let truth = e.truths.get(&r.fact).and_then(|t| s.value_index(t));
                    if e.truths.contains_key(&r.fact) && truth.is_none() {
                        data.bad_labels += 1;
                    }
                    data.facts.push(Fact {
                        feature,
                        readings: Vec::new(),
                        truth: truth.map(|t| t as u32),
                        object,
                        place,
                    });
                    data.facts.len() - 1
                });
                data.facts[k].readings.push(Obs { key, read });
            }
            data.episodes.push(start..data.facts.len());
            let read = objects.len() as u32;
            let mut unread: BTreeMap<&str, u32> = BTreeMap::new();
            let mut candidates: Vec<u32> = Vec::new();
            let mut seen = std::collections::BTreeSet::new();
            for c in &e.candidates {
                let o = match objects.get(c.trim()) {
                    Some(&(o, _)) => o,
                    None => {
                        let n = read + unread.len() as u32;
                        *unread.entry(c.trim()).or_insert(n)
                    }
                };
                if seen.insert(o) {
                    candidates.push(o);
                }
            }
            data.candidates.push(candidates);
        }
        let mut by_index: Vec<(usize, Key)> = keys.into_iter().map(|(k, i)| (i, k)).collect();
        by_index.sort();
        data.keys = by_index.into_iter().map(|(_, k)| k).collect();
        if data.facts.is_empty() {
            return Err(CalibrateError::new(
                CalibrateErrorKind::NoReadings,
                "no reading in the logs: calibration needs the engine's `read` records (a trace of ferret 0.1 or later)",
            ));
        }
        Ok(data)
    }

    /// The readings of every fact, labelled or not.
    pub fn readings(&self) -> usize {
        self.facts.iter().map(|f| f.readings.len()).sum()
    }
}
