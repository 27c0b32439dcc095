//! Paired ratios: two methods timed in the same rounds (one after the other, in shuffled
//! order, many short rounds), compared round by round, so that the machine's drift and its
//! other loads hit both alike. The figure is the median over rounds of the per-round ratio;
//! its 95% interval comes from a percentile bootstrap over the rounds.

use super::median;
use rand::rngs::SmallRng;
use rand::{RngExt, SeedableRng};
use serde::{Deserialize, Serialize};

/// Bootstrap resamples per interval: enough that the interval's ends move by well under the
/// 2% the benchmark has to resolve when it is drawn again.
pub const RESAMPLES: usize = 2000;
/// Every interval is drawn from the same seeded generator: the same rounds give the same
/// interval.
const SEED: u64 = 0x5eed;

/// Fewer rounds than this decide nothing: a bootstrap over two or three rounds gives an
/// interval that looks narrow and means little.
pub const MIN_ROUNDS: usize = 5;

/// A ratio of frame times with its 95% confidence interval.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Ratio {
    pub median: f64,
    pub ci95: [f64; 2],
    /// The rounds it comes from (0: from two medians, no rounds kept).
    #[serde(default)]
    pub rounds: usize,
}

impl Ratio {
    /// The median over rounds of `numerator[i] / denominator[i]`, with the 2.5th and 97.5th
    /// percentiles of that median over rounds resampled with replacement. `None` without a
    /// round measured by both.
    pub fn paired(numerator: &[f64], denominator: &[f64]) -> Option<Self> {
        let ratios: Vec<f64> = numerator
            .iter()
            .zip(denominator)
            .map(|(n, d)| n / d)
            .filter(|r| r.is_finite())
            .collect();
        if ratios.is_empty() {
            return None;
        }
        let mut rng = SmallRng::seed_from_u64(SEED);
        let mut resample = vec![0.0; ratios.len()];
        let mut medians: Vec<f64> = (0..RESAMPLES)
            .map(|_| {
                for r in resample.iter_mut() {
                    *r = ratios[rng.random_range(0..ratios.len())];
                }
                median(&mut resample)
            })
            .collect();
        medians.sort_by(f64::total_cmp);
        let at = |p: f64| medians[((RESAMPLES - 1) as f64 * p).round() as usize];
        Some(Self {
            median: median(&mut ratios.clone()),
            ci95: [at(0.025), at(0.975)],
            rounds: ratios.len(),
        })
    }

    /// The ratio the other way round (b over a for a over b).
    pub fn inverse(self) -> Self {
        Self {
            median: 1.0 / self.median,
            ci95: [1.0 / self.ci95[1], 1.0 / self.ci95[0]],
            rounds: self.rounds,
        }
    }
}

/// Whether a target is met, judged by an interval rather than by one figure.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// The whole interval is on the right side of the bound.
    Met,
    /// The whole interval is on the wrong side.
    Missed,
    /// The interval holds the bound: this run cannot tell.
    Undecided,
}

impl Verdict {
    /// For "`ratio` at most `bound`"; undecided on fewer than [`MIN_ROUNDS`] rounds.
    pub fn at_most(ratio: &Ratio, bound: f64) -> Self {
        if ratio.rounds < MIN_ROUNDS {
            return Self::Undecided;
        }
        Self::interval_at_most(ratio.ci95, bound)
    }

    /// For "`ratio` at least `bound`", likewise.
    pub fn at_least(ratio: &Ratio, bound: f64) -> Self {
        if ratio.rounds < MIN_ROUNDS {
            return Self::Undecided;
        }
        Self::interval_at_most([-ratio.ci95[1], -ratio.ci95[0]], -bound)
    }

    fn interval_at_most(ci95: [f64; 2], bound: f64) -> Self {
        if ci95[1] <= bound {
            Self::Met
        } else if ci95[0] > bound {
            Self::Missed
        } else {
            Self::Undecided
        }
    }

    /// For a target every one of several figures must meet: missed if any misses, met if
    /// all meet, else undecided. `None` for no figures.
    pub fn all(verdicts: impl IntoIterator<Item = Self>) -> Option<Self> {
        verdicts.into_iter().reduce(|a, b| match (a, b) {
            (Self::Missed, _) | (_, Self::Missed) => Self::Missed,
            (Self::Met, Self::Met) => Self::Met,
            _ => Self::Undecided,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_constant_ratio_has_an_interval_of_no_width() {
        let r = Ratio::paired(&[2.0, 4.0, 6.0], &[1.0, 2.0, 3.0]).unwrap();
        assert_eq!((r.median, r.ci95), (2.0, [2.0, 2.0]));
    }

    #[test]
    fn the_interval_holds_the_median_and_narrows_with_rounds() {
        // Ratios 1.00 to 1.09, repeated: more rounds of the same spread give a narrower
        // interval around the same median.
        let spread: Vec<f64> = (0..10).map(|i| 1.0 + 0.01 * i as f64).collect();
        let rounds = |n: usize| -> Vec<f64> { spread.iter().copied().cycle().take(n).collect() };
        let ones = vec![1.0; 100];
        let few = Ratio::paired(&rounds(10), &ones[..10]).unwrap();
        let many = Ratio::paired(&rounds(100), &ones).unwrap();
        for r in [few, many] {
            assert!(r.ci95[0] <= r.median && r.median <= r.ci95[1], "{r:?}");
            assert!((r.median - 1.045).abs() < 1e-9, "{r:?}");
        }
        assert!(many.ci95[1] - many.ci95[0] < few.ci95[1] - few.ci95[0]);
    }

    #[test]
    fn verdicts_come_from_the_whole_interval() {
        let r = |low, high| Ratio {
            median: 0.5 * (low + high),
            ci95: [low, high],
            rounds: 20,
        };
        assert_eq!(Verdict::at_most(&r(1.01, 1.04), 1.05), Verdict::Met);
        assert_eq!(Verdict::at_most(&r(1.03, 1.07), 1.05), Verdict::Undecided);
        assert_eq!(Verdict::at_most(&r(1.06, 1.07), 1.05), Verdict::Missed);
        assert_eq!(Verdict::at_least(&r(1.4, 1.5), 1.3), Verdict::Met);
        assert_eq!(Verdict::at_least(&r(1.2, 1.5), 1.3), Verdict::Undecided);
        let few = Ratio {
            rounds: 2,
            ..r(1.06, 1.07)
        };
        assert_eq!(Verdict::at_most(&few, 1.05), Verdict::Undecided);
        use Verdict::*;
        assert_eq!(Verdict::all([Met, Undecided, Met]), Some(Undecided));
        assert_eq!(Verdict::all([Met, Missed, Undecided]), Some(Missed));
        assert_eq!(Verdict::all([]), None);
    }
}
