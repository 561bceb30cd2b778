//! Where things stand: the robot's start and the objects on free cells of
//! the map, each object's disc inside the map and clear of the others and
//! of the start, and the names that identify them.

use std::collections::BTreeSet;

use crate::error::{Invalid, Part, ScenarioErrorKind, invalid};
use crate::map::Cell;
use crate::names::name_problem;
use crate::spec::ScenarioParts;

pub(crate) fn check_robot(p: &ScenarioParts) -> Result<(), Invalid> {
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

pub(crate) fn check_objects(p: &ScenarioParts) -> Result<(), Invalid> {
    use ScenarioErrorKind as K;
    let mut ids = BTreeSet::new();
    if p.objects.len() > MAX_OBJECTS {
        return Err(invalid(
            Part::Whole,
            K::Limit,
            format!(
                "the scenario has {} objects, more than the limit MAX_OBJECTS = {MAX_OBJECTS}",
                p.objects.len()
            ),
        ));
    }
    for (i, o) in p.objects.iter().enumerate() {
        for (what, name) in [("id", &o.id), ("class", &o.class)] {
            if let Some(why) = name_problem(name) {
                return Err(invalid(
                    Part::Object(i),
                    K::Invalid,
                    format!("object {} {name:?} {why}", what),
                ));
            }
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
        check_disc(p, i)?;
    }
    Ok(())
}

/// The most objects a scenario may have: the world keeps a line-of-sight
/// cache per map cell and object, so with [`crate::map::MAX_MAP_CELLS`]
/// this bounds an episode's memory (64 MB).
pub const MAX_OBJECTS: usize = 256;

/// Object `i`'s disc lies inside the map, does not cover the robot's start,
/// and does not overlap an earlier object's disc.
fn check_disc(p: &ScenarioParts, i: usize) -> Result<(), Invalid> {
    use ScenarioErrorKind as K;
    let o = &p.objects[i];
    let size = p.map.size();
    let (lo, hi) = (o.at - o.radius, o.at + o.radius);
    if lo.x < 0.0 || lo.y < 0.0 || hi.x > size.x || hi.y > size.y {
        return Err(invalid(
            Part::Object(i),
            K::OutOfRange,
            format!(
                "object `{}` of radius {} m at ({}, {}) reaches off the map (0..{} × 0..{} m)",
                o.id, o.radius, o.at.x, o.at.y, size.x, size.y
            ),
        ));
    }
    if o.at.distance(p.robot.start) < o.radius {
        return Err(invalid(
            Part::Object(i),
            K::Placement,
            format!(
                "object `{}` of radius {} m covers the robot's start",
                o.id, o.radius
            ),
        ));
    }
    if let Some(other) = p.objects[..i]
        .iter()
        .find(|b| o.at.distance(b.at) < o.radius + b.radius)
    {
        return Err(invalid(
            Part::Object(i),
            K::Placement,
            format!(
                "object `{}` overlaps object `{}`: their centres are {} m apart, less than their radii {} m + {} m",
                o.id,
                other.id,
                o.at.distance(other.at),
                o.radius,
                other.radius
            ),
        ));
    }
    Ok(())
}

pub(crate) fn free_cell(
    p: &ScenarioParts,
    at: glam::Vec2,
    part: Part,
    what: &str,
) -> Result<(), Invalid> {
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
