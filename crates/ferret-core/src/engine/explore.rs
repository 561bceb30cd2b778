//! The paper's exploration task, extended to sectors seen in part: which
//! sector to explore next.

use super::Engine;

impl Engine {
    /// The sector to explore next, among those not done
    /// ([`crate::belief::Sector::done`]), with why it was chosen (for the
    /// trace): the nearest to the robot (the first perceived when its
    /// position is unknown). A partly covered sector counts by the distance
    /// to its point, as an unvisited one. `None` when every sector is done.
    pub(super) fn next_sector(&self) -> Option<(u32, String)> {
        let open = self
            .belief
            .sectors
            .iter()
            .enumerate()
            .filter(|(_, s)| !s.done(&self.config));
        let best = match self.belief.robot {
            Some(r) => open.min_by(|a, b| a.1.at.distance(r).total_cmp(&b.1.at.distance(r))),
            None => open.min_by_key(|(i, _)| *i),
        };
        let (i, sector) = best?;
        let what = if sector.visits == 0 {
            "unvisited sector".to_owned()
        } else {
            format!(
                "partly covered sector ({:.0} % seen)",
                100.0 * sector.coverage
            )
        };
        let reason = match self.belief.robot {
            Some(_) => format!("explore the nearest {what} {}", sector.name),
            None => format!("explore {what} {}", sector.name),
        };
        Some((i as u32, reason))
    }
}
