//! The trace records a session keeps for `trace`: the last
//! [`crate::Limits::max_trace_records`] of them, so that a long search with
//! `trace: true` holds bounded memory. Records are numbered from 0 over
//! the whole session; a client that asks from a record no longer held is
//! told where the held ones start (`first`), so a gap is never silent.

use std::collections::VecDeque;

use ferret_core::TraceEvent;

/// A session's last records.
#[derive(Debug)]
pub struct TraceRecords {
    held: VecDeque<TraceEvent>,
    /// The number of the first held record (= records dropped so far).
    first: u64,
    max: usize,
}

impl TraceRecords {
    /// Keeps at most `max` records (0 keeps none).
    pub fn new(max: usize) -> TraceRecords {
        TraceRecords {
            held: VecDeque::new(),
            first: 0,
            max,
        }
    }

    /// Adds `events`, dropping the oldest beyond the limit.
    pub fn extend(&mut self, events: impl IntoIterator<Item = TraceEvent>) {
        for e in events {
            if self.held.len() == self.max {
                self.first += 1;
                // With max = 0 nothing is held: the record itself is dropped.
                if self.held.pop_front().is_none() {
                    continue;
                }
            }
            self.held.push_back(e);
        }
    }

    /// The number of the first held record.
    pub fn first(&self) -> u64 {
        self.first
    }

    /// The number the next record will get.
    pub fn next(&self) -> u64 {
        self.first + self.held.len() as u64
    }

    /// The held records numbered `since` or later, with the number of the
    /// first one returned (above `since` when some were dropped).
    pub fn since(&self, since: u64) -> (u64, impl Iterator<Item = &TraceEvent>) {
        let from = since.clamp(self.first, self.next());
        let skip = (from - self.first) as usize;
        (from, self.held.iter().skip(skip))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn explored(step: u32) -> TraceEvent {
        TraceEvent::Explored {
            step,
            action: step,
            sector: "kitchen".to_owned(),
            coverage: 1.0,
        }
    }

    fn steps<'a>(it: impl Iterator<Item = &'a TraceEvent>) -> Vec<u32> {
        it.map(|e| match e {
            TraceEvent::Explored { step, .. } => *step,
            _ => unreachable!(),
        })
        .collect()
    }

    /// (limit, records added, since) → (first returned, steps returned, next).
    type Case = (usize, u32, u64, u64, &'static [u32], u64);

    /// Worked out by hand: the last `limit` of 0..added are held.
    #[test]
    fn holds_the_last_records_and_says_where_they_start() {
        let table: &[Case] = &[
            (10, 3, 0, 0, &[0, 1, 2], 3),
            (10, 3, 2, 2, &[2], 3),
            (10, 3, 7, 3, &[], 3),
            (3, 5, 0, 2, &[2, 3, 4], 5),
            (3, 5, 3, 3, &[3, 4], 5),
            (3, 5, 5, 5, &[], 5),
            (0, 4, 0, 4, &[], 4),
        ];
        for &(max, added, since, first, want, next) in table {
            let mut r = TraceRecords::new(max);
            r.extend((0..added).map(explored));
            let (from, it) = r.since(since);
            let case = format!("max {max}, added {added}, since {since}");
            assert_eq!(from, first, "{case}");
            assert_eq!(steps(it), want, "{case}");
            assert_eq!(r.next(), next, "{case}");
        }
    }
}
