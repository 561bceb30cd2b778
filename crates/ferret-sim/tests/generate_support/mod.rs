//! What the generator tests check scenarios with, written apart from the
//! generators (a second statement of what "seen" means).

use ferret_sim::{Scenario, segment_hits_disc};
use glam::Vec2;

/// Whether object `k` is seen from `p`: in the camera's range, no wall and
/// no other object's disc in between.
pub fn sees(s: &Scenario, p: Vec2, k: usize) -> bool {
    let o = &s.objects()[k];
    p.distance(o.at) <= s.sensors().camera.range
        && s.map().line_of_sight(p, o.at)
        && s.objects()
            .iter()
            .enumerate()
            .all(|(j, other)| j == k || !segment_hits_disc(p, o.at, other.at, other.radius))
}

/// The map as ASCII art (top row first), objects as `o`, sector points as
/// `S`, for failure messages.
pub fn art(s: &Scenario) -> String {
    let m = s.map();
    let mut rows = vec![];
    for y in (0..m.height()).rev() {
        let row: String = (0..m.width())
            .map(|x| {
                let i = y * m.width() + x;
                if s.objects().iter().any(|o| m.index_of(o.at) == Some(i)) {
                    'o'
                } else if s.sectors().iter().any(|k| m.index_of(k.at) == Some(i)) {
                    'S'
                } else {
                    m.cell(i).to_char()
                }
            })
            .collect();
        rows.push(row);
    }
    rows.join("\n")
}
