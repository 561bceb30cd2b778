//! The scenario file format: serde wire types for TOML, and their
//! conversion to the validated [`Scenario`], with every problem mapped to a
//! line of the file. docs/scenarios.md describes the format.

use std::collections::BTreeMap;
use std::ops::Range;
use std::path::Path;
use std::sync::Arc;

use ferret_core::Checks;
use ferret_lang::Domain;
use ferret_lang::ast::{Item, Term};
use ferret_lang::model::TargetModel;
use glam::Vec2;
use serde::Deserialize;
use toml::Spanned;

use crate::map::{Grid, MAX_CELL, MIN_CELL};
use crate::scenario::{
    EngineSettings, Invalid, ObjectSpec, PRIMITIVES, Part, RobotSpec, Scenario, ScenarioError,
    ScenarioErrorKind as Kind, ScenarioParts, SectorSpec, Sensing, SensorModel,
};
use crate::validate::ArgView;

/// The bundled paper domain, used when a scenario names none.
pub const PAPER_DOMAIN: &str = include_str!("../../../domains/paper.fer");

#[derive(Deserialize)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
struct ScenarioFile {
    name: Spanned<String>,
    #[serde(default)]
    description: String,
    domain: Option<Spanned<String>>,
    domain_source: Option<Spanned<String>>,
    query: Spanned<String>,
    cell: Spanned<f32>,
    map: Spanned<String>,
    robot: RobotFile,
    #[serde(default)]
    sector: Vec<SectorFile>,
    #[serde(default)]
    object: Vec<ObjectFile>,
    #[serde(default)]
    sensors: SensorsFile,
    #[serde(default)]
    engine: EngineFile,
    #[serde(default)]
    sensing: BTreeMap<String, Spanned<SensingFile>>,
}

#[derive(Deserialize)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
struct RobotFile {
    start: Spanned<[f32; 2]>,
    heading: Option<Spanned<f32>>,
    speed: Option<Spanned<f32>>,
}

#[derive(Deserialize)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
struct SectorFile {
    name: Spanned<String>,
    at: Spanned<[f32; 2]>,
}

#[derive(Deserialize)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
struct ObjectFile {
    id: Spanned<String>,
    class: String,
    at: Spanned<[f32; 2]>,
    radius: Option<Spanned<f32>>,
    shape: Option<String>,
    colour: Option<String>,
    mark: Option<Spanned<f32>>,
    content: Option<String>,
    smell: Option<String>,
    #[serde(default)]
    properties: BTreeMap<String, String>,
}

#[derive(Deserialize, Default)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
struct SensorsFile {
    profile: Option<Spanned<String>>,
    #[serde(default)]
    camera: CameraFile,
    #[serde(default)]
    nose: NoseFile,
}

#[derive(Deserialize, Default)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
struct CameraFile {
    range: Option<Spanned<f32>>,
    fov: Option<Spanned<f32>>,
    detect_near: Option<Spanned<f64>>,
    detect_far: Option<Spanned<f64>>,
    misclassify: Option<Spanned<f64>>,
    miss_object: Option<Spanned<f64>>,
    mark_window: Option<Spanned<f32>>,
    mark_miss: Option<Spanned<f64>>,
    mark_false_positive: Option<Spanned<f64>>,
}

#[derive(Deserialize, Default)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
struct NoseFile {
    reach: Option<Spanned<f32>>,
    accuracy: Option<Spanned<f64>>,
    undecided: Option<Spanned<f64>>,
}

#[derive(Deserialize, Default)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
struct EngineFile {
    viewpoint_radius: Option<Spanned<f32>>,
    max_undecided: Option<Spanned<i64>>,
    max_decisions: Option<Spanned<i64>>,
    checks: Option<Spanned<String>>,
    accept: Option<Spanned<f64>>,
    reject: Option<Spanned<f64>>,
    max_readings: Option<Spanned<i64>>,
    repeat_correlation: Option<Spanned<f64>>,
    same_place: Option<Spanned<f32>>,
    target: Option<Spanned<String>>,
    explore_below: Option<Spanned<f64>>,
}

impl EngineFile {
    /// The span of the value of `key` (as in the file), when given.
    fn span(&self, key: &str) -> Option<Range<usize>> {
        fn s<T>(v: &Option<Spanned<T>>) -> Option<Range<usize>> {
            v.as_ref().map(Spanned::span)
        }
        match key {
            "viewpoint-radius" => s(&self.viewpoint_radius),
            "max-undecided" => s(&self.max_undecided),
            "max-decisions" => s(&self.max_decisions),
            "checks" => s(&self.checks),
            "accept" => s(&self.accept),
            "reject" => s(&self.reject),
            "max-readings" => s(&self.max_readings),
            "repeat-correlation" => s(&self.repeat_correlation),
            "same-place" => s(&self.same_place),
            "target" => s(&self.target),
            "explore-below" => s(&self.explore_below),
            _ => None,
        }
    }
}

#[derive(Deserialize)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
struct SensingFile {
    sensor: String,
    property: Option<String>,
    value: Option<String>,
}

/// Converts file offsets to lines and builds errors for one file.
struct Source<'a> {
    file: &'a str,
    text: &'a str,
}

impl Source<'_> {
    fn line(&self, offset: usize) -> usize {
        let end = offset.min(self.text.len());
        self.text.as_bytes()[..end]
            .iter()
            .filter(|&&b| b == b'\n')
            .count()
            + 1
    }

    fn err(
        &self,
        span: Option<Range<usize>>,
        kind: Kind,
        message: impl Into<String>,
    ) -> ScenarioError {
        ScenarioError {
            file: self.file.to_owned(),
            line: span.map_or(0, |s| self.line(s.start)),
            kind,
            message: message.into(),
        }
    }

    /// The line on which the content of a string literal starts (a
    /// multi-line literal's content starts after its opening newline).
    fn content_line(&self, span: &Range<usize>) -> usize {
        let lit = self.text.get(span.start..).unwrap_or_default();
        let opens_block = (lit.starts_with("\"\"\"") || lit.starts_with("'''"))
            && matches!(lit.as_bytes().get(3), Some(b'\n') | Some(b'\r'));
        self.line(span.start) + usize::from(opens_block)
    }
}

/// Loads a scenario from TOML `text`. `file` names it in errors, and a
/// `domain` path in it is read relative to `file`'s directory.
pub fn load(text: &str, file: &str) -> Result<Scenario, ScenarioError> {
    let src = Source { file, text };
    let f: ScenarioFile = toml::from_str(text).map_err(|e| {
        let message = e.message().trim().to_owned();
        src.err(e.span(), Kind::Toml, message)
    })?;
    convert(&src, f)
}

/// Reads and loads the scenario file at `path`.
pub fn load_file(path: &Path) -> Result<Scenario, ScenarioError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| ScenarioError {
        file: file.clone(),
        line: 0,
        kind: Kind::Io,
        message: format!("cannot read the scenario: {e}"),
    })?;
    load(&text, &file)
}

fn convert(src: &Source<'_>, f: ScenarioFile) -> Result<Scenario, ScenarioError> {
    let domain = load_domain(src, &f)?;
    let query = domain.query(f.query.get_ref()).cloned().ok_or_else(|| {
        let names: Vec<&str> = domain.queries().iter().map(|q| q.name()).collect();
        src.err(
            Some(f.query.span()),
            Kind::Domain,
            format!(
                "the domain has no query `{}` (queries: {})",
                f.query.get_ref(),
                names.join(", ")
            ),
        )
    })?;
    let cell = *f.cell.get_ref();
    if !(MIN_CELL..=MAX_CELL).contains(&cell) {
        return Err(src.err(
            Some(f.cell.span()),
            Kind::OutOfRange,
            format!("cell size {cell} m is outside {MIN_CELL}..={MAX_CELL} m"),
        ));
    }
    let map = Grid::parse(f.map.get_ref(), cell).map_err(|e| ScenarioError {
        file: src.file.to_owned(),
        line: src.content_line(&f.map.span()) + e.row,
        kind: Kind::Map,
        message: e.message,
    })?;
    let sensors = sensors(src, &f.sensors)?;
    let engine = engine(src, &f.engine)?;
    let sensing = sensing(src, &f.sensing)?;
    let parts = ScenarioParts {
        name: f.name.get_ref().clone(),
        description: f.description.clone(),
        domain: Arc::new(domain),
        query,
        map,
        sectors: f
            .sector
            .iter()
            .map(|s| SectorSpec {
                name: s.name.get_ref().clone(),
                at: vec2(&s.at),
            })
            .collect(),
        objects: f.object.iter().map(object).collect(),
        robot: RobotSpec {
            start: vec2(&f.robot.start),
            heading: f
                .robot
                .heading
                .as_ref()
                .map_or(0.0, |h| h.get_ref().to_radians()),
            speed: f
                .robot
                .speed
                .as_ref()
                .map_or(DEFAULT_SPEED, |s| *s.get_ref()),
        },
        sensors,
        sensing,
        engine,
    };
    Scenario::new(parts).map_err(|e| locate(src, &f, e))
}

/// The robot's default speed, metres per second (a Magellan Pro drives at
/// well under a metre per second indoors).
pub const DEFAULT_SPEED: f32 = 0.4;

/// The default object radius, metres.
pub const DEFAULT_RADIUS: f32 = 0.15;

fn vec2(s: &Spanned<[f32; 2]>) -> Vec2 {
    let [x, y] = *s.get_ref();
    Vec2::new(x, y)
}

fn object(o: &ObjectFile) -> ObjectSpec {
    let mut properties = o.properties.clone();
    let named = [
        ("shape", &o.shape),
        ("colour", &o.colour),
        ("content", &o.content),
        ("smell", &o.smell),
    ];
    for (k, v) in named {
        if let Some(v) = v {
            properties.insert(k.to_owned(), v.clone());
        }
    }
    ObjectSpec {
        id: o.id.get_ref().clone(),
        class: o.class.clone(),
        at: vec2(&o.at),
        radius: o.radius.as_ref().map_or(DEFAULT_RADIUS, |r| *r.get_ref()),
        properties,
        mark: o.mark.as_ref().map(|m| m.get_ref().to_radians()),
    }
}

/// Maps a validation problem to the line of the field it is about.
fn locate(src: &Source<'_>, f: &ScenarioFile, e: Invalid) -> ScenarioError {
    let span = match &e.part {
        Part::Whole if e.kind == Kind::Domain => Some(f.query.span()),
        Part::Whole => None,
        // The field at fault: validation refuses a bad speed, then a bad
        // heading, then a bad start; a bad radius, then a bad mark.
        Part::Start if e.kind == Kind::OutOfRange => {
            let bad = |v: &Option<Spanned<f32>>, ok: fn(f32) -> bool| {
                v.as_ref().filter(|v| !ok(*v.get_ref())).map(|v| v.span())
            };
            bad(&f.robot.speed, |x| x.is_finite() && x > 0.0)
                .or_else(|| bad(&f.robot.heading, f32::is_finite))
                .or_else(|| Some(f.robot.start.span()))
        }
        Part::Start => Some(f.robot.start.span()),
        Part::Object(i) => f.object.get(*i).map(|o| match e.kind {
            Kind::OutOfRange => {
                let bad = |v: &Option<Spanned<f32>>, ok: fn(f32) -> bool| {
                    v.as_ref().filter(|v| !ok(*v.get_ref())).map(|v| v.span())
                };
                bad(&o.radius, |r| r.is_finite() && r > 0.0)
                    .or_else(|| bad(&o.mark, f32::is_finite))
                    .unwrap_or_else(|| o.id.span())
            }
            Kind::Placement | Kind::Unreachable => o.at.span(),
            _ => o.id.span(),
        }),
        Part::Sector(i) => f.sector.get(*i).map(|s| match e.kind {
            Kind::Placement | Kind::Unreachable => s.at.span(),
            _ => s.name.span(),
        }),
        Part::Sensor(_) => f.sensors.profile.as_ref().map(|p| p.span()),
        Part::Engine => None,
        Part::Sensing(feature) => f.sensing.get(feature).map(|s| s.span()),
    };
    src.err(span, e.kind, e.message)
}

fn load_domain(src: &Source<'_>, f: &ScenarioFile) -> Result<Domain, ScenarioError> {
    match (&f.domain, &f.domain_source) {
        (Some(_), Some(s)) => Err(src.err(
            Some(s.span()),
            Kind::Toml,
            "give either `domain` (a path) or `domain-source` (the text), not both",
        )),
        (Some(path), None) => {
            let base = Path::new(src.file).parent().unwrap_or(Path::new(""));
            let full = base.join(path.get_ref());
            let text = std::fs::read_to_string(&full).map_err(|e| {
                src.err(
                    Some(path.span()),
                    Kind::Domain,
                    format!("cannot read domain `{}`: {e}", full.display()),
                )
            })?;
            let name = full.display().to_string();
            check_domain(
                &Source {
                    file: &name,
                    text: &text,
                },
                0,
            )
        }
        (None, Some(s)) => {
            let offset = src.content_line(&s.span()) - 1;
            check_domain(
                &Source {
                    file: src.file,
                    text: s.get_ref(),
                },
                offset,
            )
        }
        (None, None) => check_domain(
            &Source {
                file: "domains/paper.fer",
                text: PAPER_DOMAIN,
            },
            0,
        ),
    }
}

/// Checks domain text; `offset` lines are added (for text inlined in the
/// scenario file). Refuses templates naming unknown primitives or calling
/// one with arguments it does not accept.
fn check_domain(src: &Source<'_>, offset: usize) -> Result<Domain, ScenarioError> {
    let at = |start: usize, kind, message: String| ScenarioError {
        file: src.file.to_owned(),
        line: src.line(start) + offset,
        kind,
        message,
    };
    let domain = Domain::parse(src.text).map_err(|diags| {
        match diags.iter().find(|d| d.is_error()).or(diags.first()) {
            Some(d) => at(
                d.span.start,
                Kind::Domain,
                format!("the domain does not check: {}", d.message),
            ),
            None => at(0, Kind::Domain, "the domain does not check".into()),
        }
    })?;
    if let Ok(ast) = ferret_lang::parse(src.text) {
        for item in &ast.items {
            let Item::Template(t) = item else { continue };
            let params: Vec<(&str, &str)> = t
                .params
                .iter()
                .map(|p| (p.var.name.as_str(), p.ty.text.as_str()))
                .collect();
            for a in &t.actions {
                if !PRIMITIVES.contains(&a.name.text.as_str()) {
                    let message = crate::validate::primitive_message(&t.name.text, &a.name.text);
                    return Err(at(a.span.start, Kind::UnknownPrimitive, message));
                }
                let args: Vec<ArgView> = a
                    .args
                    .iter()
                    .map(|t| match t {
                        Term::Var(v) => ArgView::Var(v.name.clone()),
                        Term::Symbol(s) => ArgView::Constant(s.text.clone()),
                        Term::Number(x) => ArgView::Constant(x.value.to_string()),
                    })
                    .collect();
                if let Some(message) =
                    crate::validate::arguments_message(&t.name.text, &params, &a.name.text, &args)
                {
                    return Err(at(a.span.start, Kind::PrimitiveArguments, message));
                }
            }
        }
    }
    Ok(domain)
}

fn sensors(src: &Source<'_>, s: &SensorsFile) -> Result<SensorModel, ScenarioError> {
    let mut m = match &s.profile {
        None => SensorModel::perfect(),
        Some(p) => SensorModel::profile(p.get_ref()).ok_or_else(|| {
            src.err(
                Some(p.span()),
                Kind::Invalid,
                format!(
                    "unknown sensor profile `{}` (profiles: {})",
                    p.get_ref(),
                    crate::scenario::PROFILES.join(", ")
                ),
            )
        })?,
    };
    let (c, n) = (&s.camera, &s.nose);
    let prob =
        |name: &str, v: &Option<Spanned<f64>>, into: &mut f64| -> Result<(), ScenarioError> {
            if let Some(v) = v {
                let p = *v.get_ref();
                if !(0.0..=1.0).contains(&p) {
                    return Err(src.err(
                        Some(v.span()),
                        Kind::OutOfRange,
                        format!("probability {name} = {p} is outside [0, 1]"),
                    ));
                }
                *into = p;
            }
            Ok(())
        };
    prob(
        "camera.detect-near",
        &c.detect_near,
        &mut m.camera.detect_near,
    )?;
    prob("camera.detect-far", &c.detect_far, &mut m.camera.detect_far)?;
    prob(
        "camera.misclassify",
        &c.misclassify,
        &mut m.camera.misclassify,
    )?;
    prob(
        "camera.miss-object",
        &c.miss_object,
        &mut m.camera.miss_object,
    )?;
    prob("camera.mark-miss", &c.mark_miss, &mut m.camera.mark_miss)?;
    prob(
        "camera.mark-false-positive",
        &c.mark_false_positive,
        &mut m.camera.mark_false_positive,
    )?;
    prob("nose.accuracy", &n.accuracy, &mut m.nose.accuracy)?;
    prob("nose.undecided", &n.undecided, &mut m.nose.undecided)?;
    let positive = |name: &str,
                    v: &Option<Spanned<f32>>,
                    scale: f32,
                    into: &mut f32|
     -> Result<(), ScenarioError> {
        if let Some(v) = v {
            let x = *v.get_ref();
            if !(x.is_finite() && x > 0.0) {
                return Err(src.err(
                    Some(v.span()),
                    Kind::OutOfRange,
                    format!("{name} = {x} must be positive"),
                ));
            }
            *into = x * scale;
        }
        Ok(())
    };
    let deg = 1f32.to_radians();
    positive("camera.range", &c.range, 1.0, &mut m.camera.range)?;
    positive("camera.fov", &c.fov, deg, &mut m.camera.fov)?;
    positive(
        "camera.mark-window",
        &c.mark_window,
        deg,
        &mut m.camera.mark_window,
    )?;
    positive("nose.reach", &n.reach, 1.0, &mut m.nose.reach)?;
    Ok(m)
}

fn engine(src: &Source<'_>, e: &EngineFile) -> Result<EngineSettings, ScenarioError> {
    let mut s = EngineSettings::default();
    let count =
        |name: &str, v: &Option<Spanned<i64>>, into: &mut u32| -> Result<(), ScenarioError> {
            if let Some(v) = v {
                let n = *v.get_ref();
                *into = u32::try_from(n)
                    .ok()
                    .filter(|&n| (1..=100_000).contains(&n))
                    .ok_or_else(|| {
                        src.err(
                            Some(v.span()),
                            Kind::OutOfRange,
                            format!("{name} = {n} must be between 1 and 100000"),
                        )
                    })?;
            }
            Ok(())
        };
    count("max-undecided", &e.max_undecided, &mut s.max_undecided)?;
    count("max-decisions", &e.max_decisions, &mut s.max_decisions)?;
    count("max-readings", &e.max_readings, &mut s.max_readings)?;
    fn set<T: Copy>(v: &Option<Spanned<T>>, into: &mut T) {
        if let Some(v) = v {
            *into = *v.get_ref();
        }
    }
    set(&e.viewpoint_radius, &mut s.viewpoint_radius);
    set(&e.accept, &mut s.accept);
    set(&e.reject, &mut s.reject);
    set(&e.repeat_correlation, &mut s.repeat_correlation);
    set(&e.same_place, &mut s.same_place);
    set(&e.explore_below, &mut s.explore_below);
    if let Some(c) = &e.checks {
        s.checks = match c.get_ref().as_str() {
            "perfect" => Checks::Perfect,
            "bayes" => Checks::Bayes,
            other => {
                return Err(src.err(
                    Some(c.span()),
                    Kind::Invalid,
                    format!("unknown checks = `{other}` (checks: perfect, bayes)"),
                ));
            }
        };
    }
    if let Some(t) = &e.target {
        s.target = match t.get_ref().as_str() {
            "independent" => Some(TargetModel::Independent),
            "unique" => Some(TargetModel::Unique),
            other => {
                return Err(src.err(
                    Some(t.span()),
                    Kind::Invalid,
                    format!("unknown target = `{other}` (targets: independent, unique)"),
                ));
            }
        };
    }
    if let Some((key, message)) = crate::validate::engine_problem(&s) {
        return Err(src.err(e.span(key), Kind::OutOfRange, message));
    }
    Ok(s)
}

fn sensing(
    src: &Source<'_>,
    table: &BTreeMap<String, Spanned<SensingFile>>,
) -> Result<BTreeMap<String, Sensing>, ScenarioError> {
    let mut out = BTreeMap::new();
    for (feature, rule) in table {
        let r = rule.get_ref();
        let property = || r.property.clone().unwrap_or_else(|| feature.clone());
        let sensing = match r.sensor.as_str() {
            "camera" => Sensing::Camera { property: property() },
            "nose" => Sensing::Nose { property: property() },
            "mark" => Sensing::Mark,
            "camera-equals" => match (&r.property, &r.value) {
                (Some(p), Some(v)) => Sensing::CameraEquals {
                    property: p.clone(),
                    value: v.clone(),
                },
                _ => return Err(src.err(Some(rule.span()), Kind::Invalid, format!("sensing of `{feature}`: `camera-equals` needs `property` and `value`"))),
            },
            other => return Err(src.err(Some(rule.span()), Kind::Invalid, format!("sensing of `{feature}`: unknown sensor `{other}` (sensors: camera, nose, mark, camera-equals)"))),
        };
        out.insert(feature.clone(), sensing);
    }
    Ok(out)
}
