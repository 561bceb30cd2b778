//! Validation of scenario parts: what [`crate::Scenario::new`] refuses.

use std::collections::{BTreeMap, BTreeSet};

use ferret_lang::Domain;
use ferret_lang::model::{FeatureKind, Term};

use crate::map::{Cell, Grid, MAX_CELL, MIN_CELL, Nav};
use crate::scenario::{
    EngineSettings, Invalid, ObjectSpec, PRIMITIVES, Part, ScenarioErrorKind, ScenarioParts,
    Sensing, SensorModel,
};

fn invalid(part: Part, kind: ScenarioErrorKind, message: impl Into<String>) -> Invalid {
    Invalid {
        part,
        kind,
        message: message.into(),
    }
}

/// Adds the default sensing rule of every simple feature without one.
pub(crate) fn fill_sensing(domain: &Domain, sensing: &mut BTreeMap<String, Sensing>) {
    for f in domain.features() {
        if matches!(f.kind(), FeatureKind::Simple(_)) && !sensing.contains_key(f.name()) {
            sensing.insert(f.name().to_string(), Sensing::default_for(f.name()));
        }
    }
}

/// The first template action naming a primitive the simulator lacks.
pub(crate) fn unknown_primitive(domain: &Domain) -> Option<(String, String)> {
    domain.templates().iter().find_map(|t| {
        t.actions()
            .iter()
            .find(|a| !PRIMITIVES.contains(&a.name()))
            .map(|a| (t.name().to_string(), a.name().to_string()))
    })
}

/// The message for a template naming an unknown primitive.
pub(crate) fn primitive_message(template: &str, primitive: &str) -> String {
    format!(
        "template `{template}` names robot primitive `{primitive}`, which the simulator does not implement (known: {})",
        PRIMITIVES.join(", ")
    )
}

/// What an argument of a robot primitive may be.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Accepts {
    /// An object (a template variable of type `object`).
    Object,
    /// Where to drive: a location or an object (a variable of type
    /// `location` or `object`).
    Place,
}

impl Accepts {
    fn fits(self, ty: &str) -> bool {
        match self {
            Accepts::Object => ty == "object",
            Accepts::Place => ty == "object" || ty == "location",
        }
    }

    fn describe(self) -> &'static str {
        match self {
            Accepts::Object => "an object",
            Accepts::Place => "a location or an object",
        }
    }
}

/// The arguments each primitive of [`PRIMITIVES`] accepts, as `World`
/// executes them: the required ones, then up to `optional` more. No
/// primitive accepts a constant: a symbol or number names nothing the robot
/// can drive to, look at or smell.
const SIGNATURES: &[(&str, &[Accepts], usize, &str)] = &[
    (
        "move-to",
        &[Accepts::Place],
        0,
        "move-to(location or object)",
    ),
    ("look-at", &[Accepts::Object], 0, "look-at(object)"),
    ("approach", &[Accepts::Object], 0, "approach(object)"),
    ("smell", &[Accepts::Object], 0, "smell(object)"),
    ("look-around", &[], 0, "look-around()"),
    (
        "look-from",
        &[Accepts::Place, Accepts::Object],
        1,
        "look-from(location or object[, object])",
    ),
];

/// An argument of a template's robot action, for [`arguments_message`].
pub(crate) enum ArgView {
    /// A variable, by name without `?`.
    Var(String),
    /// A symbol or number, as written.
    Constant(String),
}

/// Why template `template` (its parameters: name, type) may not call
/// `primitive` with `args`; `None` when it may (or the primitive is not
/// one of the simulator's: [`primitive_message`] tells that).
pub(crate) fn arguments_message(
    template: &str,
    params: &[(&str, &str)],
    primitive: &str,
    args: &[ArgView],
) -> Option<String> {
    let &(_, accepts, optional, usage) = SIGNATURES.iter().find(|s| s.0 == primitive)?;
    let (min, max) = (accepts.len() - optional, accepts.len());
    let why = if !(min..=max).contains(&args.len()) {
        let takes = match (min, max) {
            (0, 0) => "no argument".to_owned(),
            (1, 1) => "1 argument".to_owned(),
            (a, b) if a == b => format!("{a} arguments"),
            (a, b) => format!("{a} or {b} arguments"),
        };
        Some(format!("`{primitive}` takes {takes}, given {}", args.len()))
    } else {
        args.iter()
            .zip(accepts)
            .enumerate()
            .find_map(|(i, (arg, want))| {
                let not = match arg {
                    ArgView::Constant(c) => format!("the constant `{c}`"),
                    ArgView::Var(v) => match params.iter().find(|(n, _)| n == v) {
                        Some((_, ty)) if want.fits(ty) => return None,
                        Some((_, ty)) => format!("`?{v}` of type {ty}"),
                        None => format!("`?{v}`, which is not a parameter"),
                    },
                };
                Some(format!(
                    "argument {} of `{primitive}` must be {}, not {not}",
                    i + 1,
                    want.describe()
                ))
            })
    }?;
    Some(format!(
        "template `{template}` calls a robot primitive wrongly: {why} (the simulator's primitive is {usage})"
    ))
}

/// The first template action whose arguments its primitive does not accept.
fn bad_arguments(domain: &Domain) -> Option<String> {
    domain.templates().iter().find_map(|t| {
        let params: Vec<(&str, &str)> = t.params().iter().map(|p| (p.name(), p.ty())).collect();
        t.actions().iter().find_map(|a| {
            let args: Vec<ArgView> = a
                .args()
                .iter()
                .map(|t| match t {
                    Term::Var(v) => ArgView::Var(v.clone()),
                    Term::Symbol(s) => ArgView::Constant(s.clone()),
                    Term::Number(x) => ArgView::Constant(x.to_string()),
                })
                .collect();
            arguments_message(t.name(), &params, a.name(), &args)
        })
    })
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
    let cell = p.map.cell_size();
    if !(MIN_CELL..=MAX_CELL).contains(&cell) {
        return Err(invalid(
            Part::Whole,
            K::OutOfRange,
            format!("cell size {cell} m is outside {MIN_CELL}..={MAX_CELL} m"),
        ));
    }
    if p.map.is_empty() {
        return Err(invalid(Part::Whole, K::Map, "the map is empty"));
    }
    check_robot(p)?;
    check_objects(p)?;
    for (i, s) in p.sectors.iter().enumerate() {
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

fn check_robot(p: &ScenarioParts) -> Result<(), Invalid> {
    use ScenarioErrorKind as K;
    let r = &p.robot;
    if !(r.speed.is_finite() && r.speed > 0.0) {
        return Err(invalid(
            Part::Start,
            K::OutOfRange,
            format!(
                "robot speed {} must be a positive number of metres per second",
                r.speed
            ),
        ));
    }
    if !r.heading.is_finite() {
        return Err(invalid(
            Part::Start,
            K::OutOfRange,
            "the robot's heading must be a finite angle",
        ));
    }
    free_cell(p, r.start, Part::Start, "the robot's start")?;
    if let Some(o) = p
        .objects
        .iter()
        .find(|o| p.map.index_of(o.at) == p.map.index_of(r.start))
    {
        return Err(invalid(
            Part::Start,
            K::Placement,
            format!("the robot's start is on the cell of object `{}`", o.id),
        ));
    }
    Ok(())
}

fn check_objects(p: &ScenarioParts) -> Result<(), Invalid> {
    use ScenarioErrorKind as K;
    let mut ids = BTreeSet::new();
    for (i, o) in p.objects.iter().enumerate() {
        if o.id.is_empty() || o.class.is_empty() {
            return Err(invalid(
                Part::Object(i),
                K::Invalid,
                "an object needs a non-empty id and class",
            ));
        }
        if !ids.insert(o.id.as_str()) {
            return Err(invalid(
                Part::Object(i),
                K::Invalid,
                format!("object `{}` is declared twice", o.id),
            ));
        }
        if !(o.radius.is_finite() && o.radius > 0.0) {
            return Err(invalid(
                Part::Object(i),
                K::OutOfRange,
                format!(
                    "object `{}` has radius {}: it must be positive",
                    o.id, o.radius
                ),
            ));
        }
        if o.mark.is_some_and(|m| !m.is_finite()) {
            return Err(invalid(
                Part::Object(i),
                K::OutOfRange,
                format!("object `{}` has a mark direction that is not finite", o.id),
            ));
        }
        free_cell(p, o.at, Part::Object(i), &format!("object `{}`", o.id))?;
    }
    Ok(())
}

fn free_cell(p: &ScenarioParts, at: glam::Vec2, part: Part, what: &str) -> Result<(), Invalid> {
    use ScenarioErrorKind as K;
    let Some(i) = p.map.index_of(at) else {
        let size = p.map.size();
        return Err(invalid(
            part,
            K::Placement,
            format!(
                "{what} at ({}, {}) is off the map (0..{} × 0..{} m)",
                at.x, at.y, size.x, size.y
            ),
        ));
    };
    match p.map.cell(i) {
        Cell::Free => Ok(()),
        Cell::Wall => Err(invalid(
            part,
            K::Placement,
            format!("{what} at ({}, {}) is inside a wall", at.x, at.y),
        )),
        Cell::Furniture => Err(invalid(
            part,
            K::Placement,
            format!("{what} at ({}, {}) is inside furniture", at.x, at.y),
        )),
    }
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
pub(crate) fn check_sensors(s: &SensorModel) -> Result<(), Invalid> {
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
    let lengths: [(&'static str, f32); 4] = [
        ("camera.range", c.range),
        ("camera.fov", c.fov),
        ("camera.mark-window", c.mark_window),
        ("nose.reach", s.nose.reach),
    ];
    for (name, v) in lengths {
        if !(v.is_finite() && v > 0.0) {
            return Err(invalid(
                Part::Sensor(name),
                ScenarioErrorKind::OutOfRange,
                format!("{name} = {v} must be positive"),
            ));
        }
    }
    Ok(())
}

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
/// file's `[engine]` table and the reason, naming the range. The ranges are
/// ferret-core's own ([`ferret_core::EngineConfig::problem`]); only
/// `max-decisions` is the simulator's.
pub(crate) fn engine_problem(e: &EngineSettings) -> Option<(&'static str, String)> {
    if e.max_decisions == 0 {
        return Some((
            "max-decisions",
            "max-decisions = 0 must be at least 1".into(),
        ));
    }
    let p = e.engine_config(false).problem()?;
    let key = KEYS
        .iter()
        .find(|(field, _)| *field == p.field)
        .map_or(p.field, |(_, key)| *key);
    Some((key, format!("{key} = {}", p.what)))
}

/// The `[engine]` key of each engine setting.
const KEYS: &[(&str, &str)] = &[
    ("viewpoint_radius", "viewpoint-radius"),
    ("max_undecided", "max-undecided"),
    ("accept", "accept"),
    ("reject", "reject"),
    ("max_readings", "max-readings"),
    ("repeat_correlation", "repeat-correlation"),
    ("same_place", "same-place"),
    ("explore_below", "explore-below"),
];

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
    sensors: &SensorModel,
    objects: &[ObjectSpec],
    map: &Grid,
    nav: &Nav,
) -> Result<(), Invalid> {
    if !sensing.values().any(|s| matches!(s, Sensing::Nose { .. })) {
        return Ok(());
    }
    let reach = sensors.nose.reach;
    for (i, o) in objects.iter().enumerate() {
        let stop = o.radius + crate::world::APPROACH_FRACTION * reach;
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
