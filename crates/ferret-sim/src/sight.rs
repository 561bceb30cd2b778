//! Plane geometry of sight: angles, which way a mark faces, and whether a
//! disc lies across a line of sight.

use glam::Vec2;

/// The absolute difference of two angles, in [0, π].
pub fn angle_between(a: f32, b: f32) -> f32 {
    let d = (a - b).rem_euclid(std::f32::consts::TAU);
    d.min(std::f32::consts::TAU - d)
}

/// Whether a mark on an object at `object`, facing direction `mark`
/// (radians), is turned towards a viewer at `viewer`: the direction from the
/// object to the viewer is within `window` of the mark's direction.
pub fn mark_faces(object: Vec2, mark: f32, viewer: Vec2, window: f32) -> bool {
    let d = viewer - object;
    d.length_squared() > 1e-12 && angle_between(d.to_angle(), mark) <= window
}

/// Whether the segment `a`–`b`, ends excluded, passes within `r` of `c`.
pub fn segment_hits_disc(a: Vec2, b: Vec2, c: Vec2, r: f32) -> bool {
    let ab = b - a;
    let len2 = ab.length_squared();
    if len2 <= 1e-12 {
        return false;
    }
    let t = (c - a).dot(ab) / len2;
    if t <= 0.0 || t >= 1.0 {
        return false;
    }
    (a + ab * t).distance(c) < r
}
