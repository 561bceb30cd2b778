//! The scenario file format: serde wire types for TOML, and their
//! conversion to the validated [`Scenario`], with every problem mapped to a
//! line of the file. docs/scenarios.md describes the format.

use std::collections::BTreeMap;
use std::ops::Range;
use std::path::Path;
use std::sync::Arc;

use glam::Vec2;
use serde::Deserialize;
use toml::Spanned;

use crate::domain_file::load_domain;
use crate::engine_file::{EngineFile, engine};
use crate::error::{Invalid, Part, ScenarioError, ScenarioErrorKind as Kind};
use crate::map::{Grid, cell_problem};
use crate::placement::MAX_OBJECTS;
use crate::scenario::Scenario;
use crate::sensor::TrueSensor;
use crate::settings::EngineSettings;
use crate::source::{MAX_FILE_BYTES, Source, read_text};
use crate::spec::{
    Area, Exploration, ObjectSpec, RelationSpec, RobotSpec, ScenarioParts, SectorSpec, Sensing,
};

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
    relation: Vec<RelationFile>,
    #[serde(default)]
    sensors: SensorsFile,
    #[serde(default)]
    engine: EngineFile,
    #[serde(default)]
    sensing: BTreeMap<String, Spanned<SensingFile>>,
    #[serde(default)]
    exploration: ExplorationFile,
}

#[derive(Deserialize, Default)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
struct ExplorationFile {
    mode: Option<Spanned<String>>,
}

#[derive(Deserialize)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
struct RobotFile {
    start: Spanned<Vec<f32>>,
    heading: Option<Spanned<f32>>,
    speed: Option<Spanned<f32>>,
}

#[derive(Deserialize)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
struct SectorFile {
    name: Spanned<String>,
    at: Spanned<Vec<f32>>,
    #[serde(default)]
    area: Vec<Spanned<Vec<f32>>>,
}

#[derive(Deserialize)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
struct ObjectFile {
    id: Spanned<String>,
    class: String,
    at: Spanned<Vec<f32>>,
    radius: Option<Spanned<f32>>,
    shape: Option<Spanned<String>>,
    colour: Option<Spanned<String>>,
    mark: Option<Spanned<f32>>,
    content: Option<Spanned<String>>,
    smell: Option<Spanned<String>>,
    #[serde(default)]
    properties: BTreeMap<String, Spanned<String>>,
}

impl ObjectFile {
    /// Its properties by name, with the span of each value: the named
    /// fields (`shape`, `colour`, `content`, `smell`) over `properties`.
    fn properties(&self) -> BTreeMap<&str, &Spanned<String>> {
        let mut out: BTreeMap<&str, &Spanned<String>> = self
            .properties
            .iter()
            .map(|(k, v)| (k.as_str(), v))
            .collect();
        let named = [
            ("shape", &self.shape),
            ("colour", &self.colour),
            ("content", &self.content),
            ("smell", &self.smell),
        ];
        for (k, v) in named {
            if let Some(v) = v {
                out.insert(k, v);
            }
        }
        out
    }
}

/// `[[relation]] name = "on", args = ["cup-1", "table-1"]`.
#[derive(Deserialize)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
struct RelationFile {
    name: Spanned<String>,
    args: Spanned<Vec<String>>,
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

impl SensorsFile {
    /// The span of the value of sensor field `name` (e.g. `camera.fov`),
    /// when given.
    fn span(&self, name: &str) -> Option<Range<usize>> {
        let (c, n) = (&self.camera, &self.nose);
        match name {
            "camera.range" => span(&c.range),
            "camera.fov" => span(&c.fov),
            "camera.detect-near" => span(&c.detect_near),
            "camera.detect-far" => span(&c.detect_far),
            "camera.misclassify" => span(&c.misclassify),
            "camera.miss-object" => span(&c.miss_object),
            "camera.mark-window" => span(&c.mark_window),
            "camera.mark-miss" => span(&c.mark_miss),
            "camera.mark-false-positive" => span(&c.mark_false_positive),
            "nose.reach" => span(&n.reach),
            "nose.accuracy" => span(&n.accuracy),
            "nose.undecided" => span(&n.undecided),
            _ => None,
        }
    }
}

/// The span of an optional field's value.
fn span<T>(v: &Option<Spanned<T>>) -> Option<Range<usize>> {
    v.as_ref().map(Spanned::span)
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

#[derive(Deserialize)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
struct SensingFile {
    sensor: String,
    property: Option<String>,
    value: Option<String>,
    relation: Option<String>,
    symmetric: Option<bool>,
}

/// Loads a scenario from TOML `text`. `file` names it in errors, and a
/// `domain` path in it is read relative to `file`'s directory. A text past
/// [`MAX_FILE_BYTES`] is refused, as [`load_file`] refuses such a file.
pub fn load(text: &str, file: &str) -> Result<Scenario, ScenarioError> {
    let src = Source { file, text };
    if text.len() as u64 > MAX_FILE_BYTES {
        return Err(src.err(
            None,
            Kind::Limit,
            format!(
                "the scenario is larger than the limit MAX_FILE_BYTES = {MAX_FILE_BYTES} bytes"
            ),
        ));
    }
    let f: ScenarioFile = toml::from_str(text).map_err(|e| {
        let message = e.message().trim().to_owned();
        src.err(e.span(), Kind::Toml, message)
    })?;
    convert(&src, f)
}

/// Reads and loads the scenario file at `path` (at most [`MAX_FILE_BYTES`]
/// of UTF-8 text).
pub fn load_file(path: &Path) -> Result<Scenario, ScenarioError> {
    let file = path.display().to_string();
    let text = read_text(path, &file, "scenario")?;
    load(&text, &file)
}

fn convert(src: &Source<'_>, f: ScenarioFile) -> Result<Scenario, ScenarioError> {
    let domain = load_domain(src, &f.domain, &f.domain_source)?;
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
    if let Some(message) = cell_problem(cell) {
        return Err(src.err(Some(f.cell.span()), Kind::OutOfRange, message));
    }
    let map = Grid::parse(f.map.get_ref(), cell).map_err(|e| ScenarioError {
        file: src.file.to_owned(),
        line: src.content_line(&f.map.span()) + e.row,
        kind: Kind::Map,
        message: e.message,
    })?;
    let sensors = sensors(src, &f.sensors)?;
    let engine = engine(src, &f.engine, EngineSettings::default())?;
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
            .map(|s| {
                Ok(SectorSpec {
                    name: s.name.get_ref().clone(),
                    at: vec2(src, "at", &s.at)?,
                    area: s
                        .area
                        .iter()
                        .map(|a| area(src, a))
                        .collect::<Result<_, _>>()?,
                })
            })
            .collect::<Result<_, ScenarioError>>()?,
        objects: f
            .object
            .iter()
            .map(|o| object(src, o))
            .collect::<Result<_, _>>()?,
        relations: f
            .relation
            .iter()
            .map(|r| relation(src, r))
            .collect::<Result<_, _>>()?,
        robot: RobotSpec {
            start: vec2(src, "start", &f.robot.start)?,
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
    let exploration = exploration(src, &f.exploration)?;
    Scenario::new(parts)
        .map(|s| s.with_exploration(exploration))
        .map_err(|e| locate(src, &f, e))
}

fn exploration(src: &Source<'_>, e: &ExplorationFile) -> Result<Exploration, ScenarioError> {
    let Some(mode) = &e.mode else {
        return Ok(Exploration::default());
    };
    Exploration::from_name(mode.get_ref()).ok_or_else(|| {
        src.err(
            Some(mode.span()),
            Kind::Invalid,
            format!(
                "unknown exploration mode `{}` (modes: coverage, point)",
                mode.get_ref()
            ),
        )
    })
}

/// A rectangle `[x0, y0, x1, y1]`; refused with any other number of
/// coordinates.
fn area(src: &Source<'_>, s: &Spanned<Vec<f32>>) -> Result<Area, ScenarioError> {
    match s.get_ref()[..] {
        [x0, y0, x1, y1] => Ok(Area {
            min: Vec2::new(x0, y0),
            max: Vec2::new(x1, y1),
        }),
        ref other => Err(src.err(
            Some(s.span()),
            Kind::Toml,
            format!(
                "an `area` rectangle takes four coordinates [x0, y0, x1, y1] in metres, given {}",
                other.len()
            ),
        )),
    }
}

/// The robot's default speed, metres per second (a Magellan Pro drives at
/// well under a metre per second indoors).
pub const DEFAULT_SPEED: f32 = 0.4;

/// The default object radius, metres.
pub const DEFAULT_RADIUS: f32 = 0.15;

/// A position `[x, y]`; refused with any other number of coordinates (a
/// third one would otherwise be dropped without a word).
fn vec2(src: &Source<'_>, key: &str, s: &Spanned<Vec<f32>>) -> Result<Vec2, ScenarioError> {
    match s.get_ref()[..] {
        [x, y] => Ok(Vec2::new(x, y)),
        ref other => Err(src.err(
            Some(s.span()),
            Kind::Toml,
            format!(
                "`{key}` takes two coordinates [x, y] in metres, given {}",
                other.len()
            ),
        )),
    }
}

fn object(src: &Source<'_>, o: &ObjectFile) -> Result<ObjectSpec, ScenarioError> {
    Ok(ObjectSpec {
        id: o.id.get_ref().clone(),
        class: o.class.clone(),
        at: vec2(src, "at", &o.at)?,
        radius: o.radius.as_ref().map_or(DEFAULT_RADIUS, |r| *r.get_ref()),
        properties: o
            .properties()
            .into_iter()
            .map(|(k, v)| (k.to_owned(), v.get_ref().clone()))
            .collect(),
        mark: o.mark.as_ref().map(|m| m.get_ref().to_radians()),
    })
}

fn relation(src: &Source<'_>, r: &RelationFile) -> Result<RelationSpec, ScenarioError> {
    match r.args.get_ref().as_slice() {
        [of, to] => Ok(RelationSpec {
            name: r.name.get_ref().clone(),
            of: of.clone(),
            to: to.clone(),
        }),
        other => Err(src.err(
            Some(r.args.span()),
            Kind::Invalid,
            format!(
                "relation `{}` relates two objects, given {} ids: write `args = [\"OBJECT\", \"OTHER\"]`",
                r.name.get_ref(),
                other.len()
            ),
        )),
    }
}

/// Maps a validation problem to the line of the field it is about.
fn locate(src: &Source<'_>, f: &ScenarioFile, e: Invalid) -> ScenarioError {
    let span = match &e.part {
        Part::Whole if e.kind == Kind::Domain => Some(f.query.span()),
        Part::Whole if e.kind == Kind::Limit => f.object.get(MAX_OBJECTS).map(|o| o.id.span()),
        Part::Name => Some(f.name.span()),
        Part::Property(i, name) => f.object.get(*i).map(|o| {
            o.properties()
                .get(name.as_str())
                .map_or_else(|| o.id.span(), |v| v.span())
        }),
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
                // A radius that does not fit the map is refused last.
                bad(&o.radius, |r| r.is_finite() && r > 0.0)
                    .or_else(|| bad(&o.mark, f32::is_finite))
                    .or_else(|| o.radius.as_ref().map(|r| r.span()))
                    .unwrap_or_else(|| o.id.span())
            }
            Kind::Placement | Kind::Unreachable => o.at.span(),
            _ => o.id.span(),
        }),
        Part::Area(i, j) => f
            .sector
            .get(*i)
            .map(|s| s.area.get(*j).map_or_else(|| s.name.span(), |a| a.span())),
        Part::Sector(i) => f.sector.get(*i).map(|s| match e.kind {
            Kind::Placement | Kind::Unreachable => s.at.span(),
            _ => s.name.span(),
        }),
        Part::Sensor(name) => f
            .sensors
            .span(name)
            .or_else(|| f.sensors.profile.as_ref().map(|p| p.span())),
        Part::Engine => None,
        Part::Sensing(feature) => f.sensing.get(feature).map(|s| s.span()),
        Part::Relation(i) => f.relation.get(*i).map(|r| match e.kind {
            Kind::Invalid if e.message.contains("object") => r.args.span(),
            _ => r.name.span(),
        }),
    };
    src.err(span, e.kind, e.message)
}

fn sensors(src: &Source<'_>, s: &SensorsFile) -> Result<TrueSensor, ScenarioError> {
    let mut m = match &s.profile {
        None => TrueSensor::perfect(),
        Some(p) => TrueSensor::profile(p.get_ref()).ok_or_else(|| {
            src.err(
                Some(p.span()),
                Kind::Invalid,
                format!(
                    "unknown sensor profile `{}` (profiles: {})",
                    p.get_ref(),
                    crate::sensor::PROFILES.join(", ")
                ),
            )
        })?,
    };
    // Ranges are checked once, with the whole scenario
    // (`validate::check_sensors`); `locate` names the line of the field.
    fn set<T: Copy>(v: &Option<Spanned<T>>, into: &mut T) {
        if let Some(v) = v {
            *into = *v.get_ref();
        }
    }
    fn degrees(v: &Option<Spanned<f32>>, into: &mut f32) {
        if let Some(v) = v {
            *into = v.get_ref().to_radians();
        }
    }
    let (c, n, mc) = (&s.camera, &s.nose, &mut m.camera);
    set(&c.range, &mut mc.range);
    degrees(&c.fov, &mut mc.fov);
    set(&c.detect_near, &mut mc.detect_near);
    set(&c.detect_far, &mut mc.detect_far);
    set(&c.misclassify, &mut mc.misclassify);
    set(&c.miss_object, &mut mc.miss_object);
    degrees(&c.mark_window, &mut mc.mark_window);
    set(&c.mark_miss, &mut mc.mark_miss);
    set(&c.mark_false_positive, &mut mc.mark_false_positive);
    set(&n.reach, &mut m.nose.reach);
    set(&n.accuracy, &mut m.nose.accuracy);
    set(&n.undecided, &mut m.nose.undecided);
    Ok(m)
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
            "relation" => Sensing::Relation {
                relation: r.relation.clone().unwrap_or_else(|| feature.clone()),
                symmetric: r.symmetric.unwrap_or(false),
            },
            "camera-equals" => match (&r.property, &r.value) {
                (Some(p), Some(v)) => Sensing::CameraEquals {
                    property: p.clone(),
                    value: v.clone(),
                },
                _ => return Err(src.err(Some(rule.span()), Kind::Invalid, format!("sensing of `{feature}`: `camera-equals` needs `property` and `value`"))),
            },
            other => return Err(src.err(Some(rule.span()), Kind::Invalid, format!("sensing of `{feature}`: unknown sensor `{other}` (sensors: camera, nose, mark, camera-equals, relation)"))),
        };
        out.insert(feature.clone(), sensing);
    }
    Ok(out)
}
