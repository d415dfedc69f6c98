//! Rainflow counting per ASTM E1049-85 §5.4.4: the series reduced to its turning points, then the
//! three-point rule over a stack of them, the residual counted as half cycles.
//!
//! [`Rainflow`] counts in one pass as samples arrive, holding only the stack of turning points
//! not yet closed into cycles (at most the number of turning points, far fewer for a stationary
//! series); [`rainflow`] counts a whole series into a list.

/// One counted cycle: its range and mean (the series' unit) and whether it is a full cycle or
/// a half.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cycle {
    /// `|a − b|` of the two turning points that bound it.
    pub range: f64,
    /// `(a + b) / 2`.
    pub mean: f64,
    /// 1 for a full cycle, 0.5 for a half.
    pub count: f64,
}

impl Cycle {
    fn between(a: f64, b: f64, count: f64) -> Cycle {
        Cycle { range: (a - b).abs(), mean: 0.5 * (a + b), count }
    }
}

/// A rainflow count in progress: push samples, then [`Rainflow::finish`].
#[derive(Clone, Debug, Default)]
pub struct Rainflow {
    /// The last sample that differs from the one before it: a turning point once the series
    /// turns back, the end of a monotone run until then.
    pending: Option<f64>,
    /// Sign of the run `pending` ends (0 before the series has moved).
    direction: f64,
    /// Turning points read but not yet counted; `stack[0]` is the starting point S.
    stack: Vec<f64>,
    /// Turning points read so far.
    turning_points: u64,
}

impl Rainflow {
    pub fn new() -> Rainflow {
        Rainflow::default()
    }

    /// Adds the next sample of the series (finite: a NaN has no place among turning points),
    /// calling `count` for every cycle it closes.
    #[inline]
    pub fn push(&mut self, sample: f64, count: &mut impl FnMut(Cycle)) {
        let Some(pending) = self.pending else {
            self.pending = Some(sample);
            return;
        };
        let step = sample - pending;
        if step == 0.0 {
            return;
        }
        let direction = step.signum();
        if direction != self.direction {
            // The series turns (or moves for the first time): `pending` is a turning point.
            self.turning_point(pending, count);
            self.direction = direction;
        }
        self.pending = Some(sample);
    }

    /// Ends the series: its last sample is a turning point, and every range left on the stack
    /// is a half cycle (§5.4.4 step 6). Returns the number of turning points.
    pub fn finish(mut self, count: &mut impl FnMut(Cycle)) -> u64 {
        if let Some(last) = self.pending.take() {
            self.turning_point(last, count);
        }
        for pair in self.stack.windows(2) {
            count(Cycle::between(pair[0], pair[1], 0.5));
        }
        self.turning_points
    }

    /// Steps 2–5 of §5.4.4 for one more turning point.
    fn turning_point(&mut self, point: f64, count: &mut impl FnMut(Cycle)) {
        self.turning_points += 1;
        self.stack.push(point);
        while let [.., a, b, c] = self.stack[..] {
            // X is the most recent range, Y the one before it.
            let (x, y) = ((c - b).abs(), (b - a).abs());
            if x < y {
                break;
            }
            if self.stack.len() == 3 {
                // Y contains the starting point: half a cycle, and S moves to Y's second point.
                count(Cycle::between(a, b, 0.5));
                self.stack.remove(0);
            } else {
                // Y is a full cycle: its two points leave the stack, X's last point stays.
                count(Cycle::between(a, b, 1.0));
                let n = self.stack.len();
                self.stack.drain(n - 3..n - 1);
            }
        }
    }
}

/// Every cycle of `series` (finite samples), in the order they are counted (the residual's half
/// cycles last).
pub fn rainflow(series: &[f64]) -> Vec<Cycle> {
    let mut cycles = Vec::new();
    let mut counter = Rainflow::new();
    let mut add = |cycle| cycles.push(cycle);
    for &sample in series {
        counter.push(sample, &mut add);
    }
    counter.finish(&mut add);
    cycles
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ASTM E1049-85's rainflow example (its Fig. 6 and Table 4): the load history
    /// −2, 1, −3, 5, −1, 3, −4, 4, −2 counts ranges 3 (½), 4 (1½), 6 (½), 8 (1) and 9 (½).
    #[test]
    fn the_standards_worked_example_is_reproduced() {
        let cycles = rainflow(&[-2.0, 1.0, -3.0, 5.0, -1.0, 3.0, -4.0, 4.0, -2.0]);
        let expected = [
            Cycle { range: 3.0, mean: -0.5, count: 0.5 },
            Cycle { range: 4.0, mean: -1.0, count: 0.5 },
            Cycle { range: 4.0, mean: 1.0, count: 1.0 },
            Cycle { range: 8.0, mean: 1.0, count: 0.5 },
            Cycle { range: 9.0, mean: 0.5, count: 0.5 },
            Cycle { range: 8.0, mean: 0.0, count: 0.5 },
            Cycle { range: 6.0, mean: 1.0, count: 0.5 },
        ];
        assert_eq!(cycles, expected);
        let mut by_range = std::collections::BTreeMap::new();
        for c in &cycles {
            *by_range.entry(c.range as i64).or_insert(0.0) += c.count;
        }
        assert_eq!(by_range.into_iter().collect::<Vec<_>>(), vec![(3, 0.5), (4, 1.5), (6, 0.5), (8, 1.0), (9, 0.5)]);
    }

    /// Samples between turning points, and repeated samples, change nothing: only the turning
    /// points count.
    #[test]
    fn samples_between_turning_points_do_not_count() {
        let dense = [-2.0, -1.0, 1.0, 1.0, 0.0, -3.0, 5.0, 5.0, 2.0, -1.0, 3.0, -4.0, 0.0, 4.0, -2.0];
        let sparse = [-2.0, 1.0, -3.0, 5.0, -1.0, 3.0, -4.0, 4.0, -2.0];
        assert_eq!(rainflow(&dense), rainflow(&sparse));
    }

    #[test]
    fn a_constant_or_single_sample_series_has_no_cycles() {
        assert!(rainflow(&[]).is_empty());
        assert!(rainflow(&[1.0]).is_empty());
        assert!(rainflow(&[2.0, 2.0, 2.0]).is_empty());
        assert_eq!(rainflow(&[0.0, 1.5]), vec![Cycle { range: 1.5, mean: 0.75, count: 0.5 }]);
    }
}
