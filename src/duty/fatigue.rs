//! What counted cycles mean for fatigue: their range histogram, the damage-equivalent load of a
//! Wöhler slope, and Miner's damage on an S–N curve.

use super::rainflow::Cycle;

/// Cycles per range bin: `edges` has one more entry than `cycles`; bin k holds ranges in
/// `[edges[k], edges[k + 1])`, the last bin its upper edge too.
#[derive(Clone, Debug, PartialEq)]
pub struct RangeHistogram {
    /// Bin edges, increasing (the series' unit).
    pub edges: Vec<f64>,
    /// Cycles in each bin (half cycles count ½).
    pub cycles: Vec<f64>,
    /// Cycles whose range falls outside the edges (given edges only).
    pub outside: f64,
}

impl RangeHistogram {
    /// `bins` equal bins from 0 to the largest range (one bin of width 1 when every range is 0;
    /// for a largest range so small that its bins' edges would underflow into each other, below
    /// `bins` times the smallest normal number, about 1e-307, the bins span `bins` times it).
    pub fn equal_bins(cycles: &[Cycle], bins: usize) -> RangeHistogram {
        assert!(bins >= 1, "a histogram has at least one bin");
        let largest = cycles.iter().map(|c| c.range).fold(0.0, f64::max);
        let top = if largest > 0.0 { largest.max(bins as f64 * f64::MIN_POSITIVE) } else { 1.0 };
        // top·k/bins while top·bins is finite; for ranges near the largest number, where the
        // product would overflow, top/bins·k (never above top).
        let overflows = !(top * bins as f64).is_finite();
        let mut edges: Vec<f64> = (0..=bins).map(|k| if overflows { top / bins as f64 * k as f64 } else { top * k as f64 / bins as f64 }).collect();
        // top·bins/bins can round below top: the last edge is the largest range itself.
        edges[bins] = top;
        RangeHistogram::with_edges(cycles, edges)
    }

    /// The cycles sorted into `edges` (increasing, at least two).
    pub fn with_edges(cycles: &[Cycle], edges: Vec<f64>) -> RangeHistogram {
        assert!(edges.len() >= 2 && edges.windows(2).all(|w| w[0] < w[1]), "bin edges are two or more increasing ranges");
        let bins = edges.len() - 1;
        let mut counts = vec![0.0; bins];
        let mut outside = 0.0;
        for cycle in cycles {
            let r = cycle.range;
            if r < edges[0] || r > edges[bins] {
                outside += cycle.count;
                continue;
            }
            // The first edge above r, less one: the bin [edges[k], edges[k + 1]).
            let k = edges.partition_point(|e| *e <= r).saturating_sub(1).min(bins - 1);
            counts[k] += cycle.count;
        }
        RangeHistogram { edges, cycles: counts, outside }
    }
}

/// `Σ n_i·(S_i / S_max)^m` and `S_max`: the sum DEL and damage are made of, scaled by the largest
/// range so that no power overflows.
fn scaled_sum(cycles: &[Cycle], slope: f64) -> (f64, f64) {
    let largest = cycles.iter().map(|c| c.range).fold(0.0, f64::max);
    if largest == 0.0 {
        return (0.0, 0.0);
    }
    // Whole slopes (the usual 3, 4, 5, 10) by repeated multiplication, several times faster.
    let power = |x: f64| if slope.fract() == 0.0 && slope.abs() <= 64.0 { x.powi(slope as i32) } else { x.powf(slope) };
    (cycles.iter().map(|c| c.count * power(c.range / largest)).sum(), largest)
}

/// The damage-equivalent load for Wöhler slope `slope` and `reference_cycles` cycles:
/// `DEL = (Σ n_i·S_i^m / N_ref)^(1/m)`, the constant range that as many cycles would need to do
/// the same damage (the series' unit).
pub fn damage_equivalent_load(cycles: &[Cycle], slope: f64, reference_cycles: f64) -> f64 {
    let (sum, largest) = scaled_sum(cycles, slope);
    largest * (sum / reference_cycles).powf(1.0 / slope)
}

/// An S–N curve `N = K·S^(−m)`: the cycles to failure at range S.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SnCurve {
    /// K, in the range's unit to the power m.
    pub k: f64,
    /// The slope m.
    pub m: f64,
}

/// Miner's damage `D = Σ n_i / N_i` with `N_i = K·S_i^(−m)`; 1 is failure.
pub fn miner_damage(cycles: &[Cycle], curve: SnCurve) -> f64 {
    let (sum, largest) = scaled_sum(cycles, curve.m);
    if sum == 0.0 {
        return 0.0;
    }
    // Σ n·S^m / K = sum·S_max^m / K, formed in logarithms so that neither factor overflows.
    (sum.ln() + curve.m * largest.ln() - curve.k.ln()).exp()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cycle(range: f64, count: f64) -> Cycle {
        Cycle { range, mean: 0.0, count }
    }

    /// One range S repeated N_ref times is its own damage-equivalent load, for any slope.
    #[test]
    fn cycles_without_range_make_one_unit_of_bins() {
        // Every range 0 (a constant series): the bins span 0 to 1, all cycles in the first.
        let cycles = [Cycle { range: 0.0, mean: 3.0, count: 0.5 }, Cycle { range: 0.0, mean: 3.0, count: 0.5 }];
        let histogram = RangeHistogram::equal_bins(&cycles, 4);
        assert_eq!(histogram.edges, vec![0.0, 0.25, 0.5, 0.75, 1.0]);
        assert_eq!(histogram.cycles, vec![1.0, 0.0, 0.0, 0.0]);
    }

    #[test]
    fn ranges_at_the_edges_of_f64_make_increasing_bins() {
        // The smallest subnormal range and ranges near the largest number: the edges stay
        // finite and increasing, and every cycle lands in a bin.
        for range in [5e-324, 1e-310, 3e-308, 1.5e308, f64::MAX] {
            let cycles = [Cycle { range, mean: 0.0, count: 1.0 }, Cycle { range: range * 0.5, mean: 0.0, count: 0.5 }];
            for bins in [1, 7, 20, 1000] {
                let histogram = RangeHistogram::equal_bins(&cycles, bins);
                assert!(histogram.edges.iter().all(|e| e.is_finite()) && histogram.edges.windows(2).all(|w| w[0] < w[1]), "{range}, {bins}");
                // Equal bins: edge k at k/bins of the top, to round-off.
                let top = histogram.edges[bins];
                for (k, edge) in histogram.edges.iter().enumerate() {
                    let expected = top * (k as f64 / bins as f64);
                    assert!((edge - expected).abs() <= 4.0 * f64::EPSILON * top, "{range}, {bins}: edge {k} at {edge}, not {expected}");
                }
                assert_eq!(histogram.outside, 0.0);
                assert_eq!(histogram.cycles.iter().sum::<f64>(), 1.5);
            }
        }
    }

    #[test]
    fn constant_amplitude_cycles_are_their_own_equivalent_load() {
        let cycles = vec![cycle(250.0, 1.0); 1000];
        for m in [3.0, 4.0, 5.0, 10.0] {
            let del = damage_equivalent_load(&cycles, m, 1000.0);
            assert!((del - 250.0).abs() < 1e-12 * 250.0, "m = {m}: {del}");
        }
        // Twice the reference cycles: 2^(1/m) times the range.
        let del = damage_equivalent_load(&cycles, 4.0, 500.0);
        assert!((del - 250.0 * 2f64.powf(0.25)).abs() < 1e-12 * 250.0);
    }

    /// By hand: 2 cycles of 100 and a half of 200 at m = 3 over 10 cycles:
    /// (2·100³ + 0.5·200³)/10 = 600 000, DEL = 600 000^(1/3).
    #[test]
    fn the_equivalent_load_is_the_slope_weighted_mean_of_the_ranges() {
        let cycles = [cycle(100.0, 1.0), cycle(200.0, 0.5), cycle(100.0, 1.0)];
        let del = damage_equivalent_load(&cycles, 3.0, 10.0);
        assert!((del - 600_000f64.cbrt()).abs() < 1e-9, "{del}");
        // Miner: N(100) = 1e12/1e6 = 1e6, N(200) = 1e12/8e6 = 125 000.
        let damage = miner_damage(&cycles, SnCurve { k: 1e12, m: 3.0 });
        let by_hand = 2.0 / 1e6 + 0.5 / 125_000.0;
        assert!((damage - by_hand).abs() < 1e-12 * by_hand, "{damage} against {by_hand}");
    }

    /// Ranges of 10⁵ N at m = 10 sum past 10⁵⁰ per cycle: the scaled sums neither overflow nor
    /// lose the answer.
    #[test]
    fn large_ranges_and_steep_slopes_do_not_overflow() {
        let cycles = vec![cycle(1e40, 1.0); 10];
        let del = damage_equivalent_load(&cycles, 10.0, 10.0);
        assert!((del - 1e40).abs() < 1e-12 * 1e40);
        // 10 cycles of (10⁴⁰)¹⁰ = 10⁴⁰⁰ over K = 10³⁰⁰: 10¹⁰¹, though 10⁴⁰⁰ is no f64.
        let damage = miner_damage(&cycles, SnCurve { k: 1e300, m: 10.0 });
        assert!((damage / 1e101 - 1.0).abs() < 1e-9, "{damage}");
    }

    /// A largest range whose equal bins round (1.7000000000000002·20/20 = 1.7) still lands in the
    /// last bin.
    #[test]
    fn the_largest_range_is_in_the_last_equal_bin() {
        let cycles = [cycle(1.7000000000000002, 0.5), cycle(0.3, 1.0)];
        let histogram = RangeHistogram::equal_bins(&cycles, 20);
        assert_eq!(histogram.outside, 0.0);
        assert_eq!(histogram.cycles.iter().sum::<f64>(), 1.5);
        assert_eq!(histogram.cycles[19], 0.5);
    }

    #[test]
    fn histogram_bins_hold_every_cycle_once() {
        let cycles = [cycle(0.0, 1.0), cycle(0.5, 0.5), cycle(1.0, 1.0), cycle(2.0, 0.5)];
        let histogram = RangeHistogram::equal_bins(&cycles, 4);
        assert_eq!(histogram.edges, vec![0.0, 0.5, 1.0, 1.5, 2.0]);
        assert_eq!(histogram.cycles, vec![1.0, 0.5, 1.0, 0.5]);
        let given = RangeHistogram::with_edges(&cycles, vec![0.25, 1.0, 1.5]);
        assert_eq!(given.cycles, vec![0.5, 1.0]);
        assert_eq!(given.outside, 1.5);
    }
}
