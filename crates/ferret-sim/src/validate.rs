//! Validation of scenario parts: what [`crate::Scenario::new`] refuses.

use std::collections::{BTreeMap, BTreeSet};

use ferret_lang::Domain;
use ferret_lang::model::FeatureKind;

use crate::error::{Invalid, Part, ScenarioErrorKind, invalid};
use crate::map::{Grid, MAX_MAP_CELLS, Nav, cell_problem};
use crate::names::name_problem;
use crate::placement::{check_objects, check_robot, free_cell};
use crate::primitives::{bad_arguments, primitive_message, unknown_primitive};
use crate::sensor::{APPROACH_FRACTION, TrueSensor};
use crate::settings::EngineSettings;
use crate::spec::{ObjectSpec, ScenarioParts, Sensing};

/// Adds the default sensing rule of every simple feature without one.
pub(crate) fn fill_sensing(domain: &Domain, sensing: &mut BTreeMap<String, Sensing>) {
    for f in domain.features() {
        if matches!(f.kind(), FeatureKind::Simple(_)) && !sensing.contains_key(f.name()) {
            let relates = f.params().get(1).is_some_and(|p| p.ty() != "location");
            sensing.insert(
                f.name().to_owned(),
                Sensing::default_with(f.name(), relates),
            );
        }
    }
}

/// Everything but reachability.
pub(crate) fn check(p: &ScenarioParts) -> Result<(), Invalid> {
    use ScenarioErrorKind as K;
    if let Some((t, a)) = unknown_primitive(&p.domain) {
        return Err(invalid(
            Part::Whole,
            K::UnknownPrimitive,
            primitive_message(&t, &a),
        ));
    }
    if let Some(message) = bad_arguments(&p.domain) {
        return Err(invalid(Part::Whole, K::PrimitiveArguments, message));
    }
    // A where-prior names a sector by its symbol; a typo would give its
    // probability to a sector that never comes, and change the order.
    for w in p.domain.where_priors() {
        if !p.sectors.iter().any(|s| s.name == w.sector()) {
            let known: Vec<&str> = p.sectors.iter().map(|s| s.name.as_str()).collect();
            return Err(invalid(
                Part::Whole,
                K::Domain,
                format!(
                    "the domain's where-prior names sector `{}`, which the scenario does not declare (sectors: {})",
                    w.sector(),
                    if known.is_empty() {
                        "none".to_owned()
                    } else {
                        known.join(", ")
                    }
                ),
            ));
        }
    }
    if let Some(message) = cell_problem(p.map.cell_size()) {
        return Err(invalid(Part::Whole, K::OutOfRange, message));
    }
    if p.map.is_empty() {
        return Err(invalid(Part::Whole, K::Map, "the map is empty"));
    }
    if p.map.len() > MAX_MAP_CELLS {
        return Err(invalid(
            Part::Whole,
            K::Limit,
            format!(
                "the map has {} × {} cells, more than the limit MAX_MAP_CELLS = {MAX_MAP_CELLS}",
                p.map.width(),
                p.map.height()
            ),
        ));
    }
    if let Some(why) = name_problem(&p.name) {
        return Err(invalid(
            Part::Name,
            K::Invalid,
            format!("the scenario's name {why}"),
        ));
    }
    check_robot(p)?;
    check_objects(p)?;
    crate::relations::check_relations(p)?;
    check_values(p)?;
    for (i, s) in p.sectors.iter().enumerate() {
        if let Some(why) = name_problem(&s.name) {
            return Err(invalid(
                Part::Sector(i),
                K::Invalid,
                format!("sector name {:?} {why}", s.name),
            ));
        }
        free_cell(p, s.at, Part::Sector(i), &format!("sector `{}`", s.name))?;
    }
    let mut names = BTreeSet::new();
    for (i, s) in p.sectors.iter().enumerate() {
        if !names.insert(s.name.as_str()) {
            return Err(invalid(
                Part::Sector(i),
                K::Invalid,
                format!("sector `{}` is declared twice", s.name),
            ));
        }
    }
    check_sensing(p)?;
    check_sensors(&p.sensors)?;
    check_engine(&p.engine)
}

/// Every property an object gives a camera or nose feature is one of the
/// feature's values in the domain: any other could never be read, so a
/// misspelt value would make the object silently undecidable.
fn check_values(p: &ScenarioParts) -> Result<(), Invalid> {
    for (i, o) in p.objects.iter().enumerate() {
        for (feature, rule) in &p.sensing {
            let (Sensing::Camera { property } | Sensing::Nose { property }) = rule else {
                continue;
            };
            let Some(value) = o.properties.get(property) else {
                continue;
            };
            let values =
                p.domain
                    .feature_id(feature)
                    .and_then(|id| match &p.domain.feature(id).kind() {
                        FeatureKind::Simple(s) => Some(s.values()),
                        FeatureKind::Complex(_) => None,
                    });
            let Some(values) = values.filter(|v| !v.contains(value)) else {
                continue;
            };
            if let Some(why) = name_problem(value) {
                return Err(invalid(
                    Part::Property(i, property.clone()),
                    ScenarioErrorKind::Invalid,
                    format!("object `{}`: {property} {value:?} {why}", o.id),
                ));
            }
            let nearest = nearest(value, values)
                .map(|n| format!("did you mean `{n}`? "))
                .unwrap_or_default();
            return Err(invalid(
                Part::Property(i, property.clone()),
                ScenarioErrorKind::Invalid,
                format!(
                    "object `{}` has {property} = `{value}`, which is not a value of feature `{feature}` ({nearest}values: {})",
                    o.id,
                    values.join(", ")
                ),
            ));
        }
    }
    Ok(())
}

/// The value closest to `unknown` by edit distance, when it is plausibly a
/// misspelling of it (at most one edit in three characters).
fn nearest<'a>(unknown: &str, values: &'a [String]) -> Option<&'a str> {
    let limit = (unknown.chars().count() / 3).max(1);
    values
        .iter()
        .map(|v| (strsim::levenshtein(unknown, v), v.as_str()))
        .filter(|(d, _)| *d <= limit)
        .min()
        .map(|(_, v)| v)
}

fn check_sensing(p: &ScenarioParts) -> Result<(), Invalid> {
    for (feature, rule) in p.sensing.iter() {
        let simple = p.domain.feature_id(feature).and_then(|id| {
            let f = p.domain.feature(id);
            match &f.kind() {
                FeatureKind::Simple(s) => Some((f, s)),
                FeatureKind::Complex(_) => None,
            }
        });
        if let Some((f, s)) = simple {
            let wrong = match rule {
                Sensing::Mark if !s.boolean() => {
                    Some("`mark` answers true or false: it needs a boolean feature")
                }
                Sensing::Mark if !f.params().iter().any(|q| q.ty() == "location") => Some(
                    "`mark` reads from an observation location: the feature needs a location parameter",
                ),
                Sensing::CameraEquals { .. } if !s.boolean() => {
                    Some("`camera-equals` answers true or false: it needs a boolean feature")
                }
                Sensing::Relation { .. } if !s.boolean() => {
                    Some("`relation` answers true or false: it needs a boolean feature")
                }
                Sensing::Relation { .. }
                    if f.params().get(1).is_none_or(|q| q.ty() == "location") =>
                {
                    Some(
                        "`relation` relates two objects: the feature's second parameter must be an object",
                    )
                }
                _ => None,
            };
            if let Some(why) = wrong {
                return Err(invalid(
                    Part::Sensing(feature.clone()),
                    ScenarioErrorKind::Invalid,
                    format!("sensing rule for `{feature}`: {why}"),
                ));
            }
        }
        let known = p
            .domain
            .feature_id(feature)
            .is_some_and(|id| matches!(p.domain.feature(id).kind(), FeatureKind::Simple(_)));
        if !known {
            return Err(invalid(
                Part::Sensing(feature.clone()),
                ScenarioErrorKind::Invalid,
                format!(
                    "sensing rule for `{feature}`, which is not a simple feature of the domain"
                ),
            ));
        }
    }
    Ok(())
}

/// Every probability in [0, 1], range, reach and angles sensible.
pub(crate) fn check_sensors(s: &TrueSensor) -> Result<(), Invalid> {
    let c = &s.camera;
    let probabilities: [(&'static str, f64); 8] = [
        ("camera.miss-object", c.miss_object),
        ("camera.detect-near", c.detect_near),
        ("camera.detect-far", c.detect_far),
        ("camera.misclassify", c.misclassify),
        ("camera.mark-miss", c.mark_miss),
        ("camera.mark-false-positive", c.mark_false_positive),
        ("nose.accuracy", s.nose.accuracy),
        ("nose.undecided", s.nose.undecided),
    ];
    for (name, p) in probabilities {
        if !(0.0..=1.0).contains(&p) {
            return Err(invalid(
                Part::Sensor(name),
                ScenarioErrorKind::OutOfRange,
                format!("probability {name} = {p} is outside [0, 1]"),
            ));
        }
    }
    let lengths = [("camera.range", c.range), ("nose.reach", s.nose.reach)];
    for (name, v) in lengths {
        if !(v.is_finite() && v > 0.0 && v <= MAX_SENSOR_RANGE) {
            return Err(invalid(
                Part::Sensor(name),
                ScenarioErrorKind::OutOfRange,
                format!(
                    "{name} = {v} m is outside (0, {MAX_SENSOR_RANGE}] m (limit MAX_SENSOR_RANGE)"
                ),
            ));
        }
    }
    let angles = [
        (
            "camera.fov",
            c.fov,
            360.0,
            "a field of view is at most all around",
        ),
        (
            "camera.mark-window",
            c.mark_window,
            180.0,
            "a half-width of 180° already sees the mark from every side",
        ),
    ];
    for (name, v, max, why) in angles {
        // Rounded to undo the round trip through radians (999° is shown
        // as 999°, not 999.00006°).
        let deg = (v.to_degrees() * 1000.0).round() / 1000.0;
        if !(deg.is_finite() && deg > 0.0 && deg <= max) {
            return Err(invalid(
                Part::Sensor(name),
                ScenarioErrorKind::OutOfRange,
                format!("{name} = {deg}° is outside (0, {max}]°: {why}"),
            ));
        }
    }
    Ok(())
}

/// The longest camera range or nose reach, metres: a building-scale bound,
/// past which a value is a typo.
pub const MAX_SENSOR_RANGE: f32 = 1000.0;

/// The settings make sense: ferret-core's own check of an `EngineConfig`
/// (so that a scenario never builds an engine that refuses its settings),
/// and at least one decision per episode.
pub(crate) fn check_engine(e: &EngineSettings) -> Result<(), Invalid> {
    match engine_problem(e) {
        Some((_, m)) => Err(invalid(Part::Engine, ScenarioErrorKind::OutOfRange, m)),
        None => Ok(()),
    }
}

/// The first engine setting outside its range: its key in the scenario
/// file's `[engine]` table (the field's name in kebab case) and the reason,
/// naming the range. The ranges are ferret-core's own
/// ([`ferret_core::EngineConfig::problem`]); only `max-decisions` and
/// `explore-coverage` (the coverage plans' target) are the simulator's.
pub(crate) fn engine_problem(e: &EngineSettings) -> Option<(String, String)> {
    if e.max_decisions == 0 {
        return Some((
            "max-decisions".into(),
            "max-decisions = 0 must be at least 1".into(),
        ));
    }
    let p = e.config.problem()?;
    let key = p.field.replace('_', "-");
    let message = format!("{key} = {}", p.what);
    Some((key, message))
}

/// Every sector reachable from the start, and every object approachable.
pub(crate) fn check_reachable(p: &ScenarioParts, nav: &Nav) -> Result<(), Invalid> {
    use ScenarioErrorKind as K;
    for (i, s) in p.sectors.iter().enumerate() {
        let reachable = p.map.index_of(s.at).is_some_and(|c| nav.reachable[c]);
        if !reachable {
            return Err(invalid(
                Part::Sector(i),
                K::Unreachable,
                format!(
                    "sector `{}` cannot be reached from the robot's start",
                    s.name
                ),
            ));
        }
    }
    for (i, o) in p.objects.iter().enumerate() {
        let Some(c) = p.map.index_of(o.at) else {
            continue;
        };
        if !approachable(nav, c) {
            return Err(invalid(
                Part::Object(i),
                K::Unreachable,
                format!(
                    "object `{}` cannot be approached: no cell next to it is reachable from the robot's start",
                    o.id
                ),
            ));
        }
    }
    check_nose_reach(&p.sensing, &p.sensors, &p.objects, &p.map, nav)
}

/// When a feature is read by the nose, `approach` must bring it within
/// reach of every object ([`Nav::approach`], what the world does).
pub(crate) fn check_nose_reach(
    sensing: &BTreeMap<String, Sensing>,
    sensors: &TrueSensor,
    objects: &[ObjectSpec],
    map: &Grid,
    nav: &Nav,
) -> Result<(), Invalid> {
    if !sensing.values().any(|s| matches!(s, Sensing::Nose { .. })) {
        return Ok(());
    }
    let reach = sensors.nose.reach;
    for (i, o) in objects.iter().enumerate() {
        let stop = o.radius + APPROACH_FRACTION * reach;
        if nav
            .approach(o.at, map.index_of(o.at), reach + o.radius, stop)
            .is_none()
        {
            return Err(invalid(
                Part::Object(i),
                ScenarioErrorKind::Unreachable,
                format!(
                    "object `{}` cannot be smelled: the nose reaches {} m beyond its {} m radius, and no free cell next to it comes that close, nor a straight way through free cells from one",
                    o.id, reach, o.radius
                ),
            ));
        }
    }
    Ok(())
}

fn approachable(nav: &Nav, c: usize) -> bool {
    let w = nav.width as i64;
    let h = (nav.reachable.len() / nav.width) as i64;
    let (x, y) = (c as i64 % w, c as i64 / w);
    (-1..=1).any(|dy| {
        (-1..=1).any(|dx| {
            let (nx, ny) = (x + dx, y + dy);
            (dx, dy) != (0, 0)
                && nx >= 0
                && ny >= 0
                && nx < w
                && ny < h
                && nav.reachable[(ny * w + nx) as usize]
        })
    })
}
