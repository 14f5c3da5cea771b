//! Tau grids: the averaging factors `m` (tau = m dt) at which the variance is evaluated.

use std::fmt;
use std::str::FromStr;

/// How to choose the averaging factors.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub enum TauGrid {
    /// m = 1, 2, 4, 8, ... (2^k).
    #[default]
    Octave,
    /// m = 1, 2, 4, 10, 20, 40, 100, ... (1, 2, 4 x 10^k).
    Decade,
    /// About `n` log-spaced factors per decade, rounded to unique integers.
    PerDecade(u32),
    /// Every m from 1 to the estimator's limit.
    All,
    /// An explicit list of factors (kept in order given, duplicates removed).
    List(Vec<usize>),
}

/// Why a grid could not be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GridError {
    /// A grid text that is not `octave`, `decade`, `all`, a count per decade or a list of
    /// factors; holds the text.
    #[error(
        "'{0}' is not a tau grid (expected octave, decade, all, a number of points per decade, or a list m1,m2,...)"
    )]
    Syntax(String),
    /// A points-per-decade count outside 1 ..= 1000.
    #[error("points per decade must be between 1 and 1000, not {0}")]
    PerDecade(u32),
    /// A listed factor that is 0 or above the estimator's largest.
    #[error(
        "averaging factor m = {m} is out of range: the estimator allows 1 <= m <= {max} on {intervals} intervals"
    )]
    OutOfRange {
        /// The factor asked for.
        m: usize,
        /// The largest factor the estimator allows on this series.
        max: usize,
        /// Intervals of the series (samples of the rate).
        intervals: usize,
    },
    /// The series admits no averaging factor at all.
    #[error("the series is too short: no averaging factor has a term ({intervals} intervals)")]
    TooShort {
        /// Intervals of the series.
        intervals: usize,
    },
    /// The `all` grid would cost more than 2e10 factor-intervals of work.
    #[error(
        "the 'all' grid has {count} factors on {intervals} intervals (about {work:.1e} operations); use points per decade or a list"
    )]
    TooLarge {
        /// Factors the grid would have (every m up to the largest).
        count: usize,
        /// Intervals of the series.
        intervals: usize,
        /// Factors times intervals, the work estimate.
        work: f64,
    },
}

/// Work (factors x intervals) above which the `all` grid is refused.
const MAX_ALL_WORK: f64 = 2e10;

impl TauGrid {
    /// The averaging factors up to `max_m`, increasing (for `List`, as given, each checked).
    pub fn factors(&self, max_m: usize, intervals: usize) -> Result<Vec<usize>, GridError> {
        if max_m == 0 {
            return Err(GridError::TooShort { intervals });
        }
        let upto = |it: &mut dyn Iterator<Item = usize>| -> Vec<usize> {
            it.take_while(|&m| m <= max_m).collect()
        };
        Ok(match self {
            Self::Octave => upto(&mut (0..usize::BITS).map(|k| 1usize << k)),
            Self::Decade => upto(&mut (0..20u32).flat_map(|k| {
                let p = 10usize.saturating_pow(k);
                [p, 2 * p, 4 * p]
            })),
            Self::PerDecade(n) => {
                if !(1..=1000).contains(n) {
                    return Err(GridError::PerDecade(*n));
                }
                let mut out: Vec<usize> = Vec::new();
                let mut j = 0u32;
                loop {
                    let m = 10f64.powf(j as f64 / *n as f64).round() as usize;
                    if m > max_m {
                        break;
                    }
                    if out.last() != Some(&m) {
                        out.push(m);
                    }
                    j += 1;
                }
                out
            }
            Self::All => {
                let work = max_m as f64 * intervals as f64;
                if work > MAX_ALL_WORK {
                    return Err(GridError::TooLarge {
                        count: max_m,
                        intervals,
                        work,
                    });
                }
                (1..=max_m).collect()
            }
            Self::List(list) => {
                let mut out = Vec::with_capacity(list.len());
                for &m in list {
                    if m == 0 || m > max_m {
                        return Err(GridError::OutOfRange {
                            m,
                            max: max_m,
                            intervals,
                        });
                    }
                    if !out.contains(&m) {
                        out.push(m);
                    }
                }
                out
            }
        })
    }
}

impl FromStr for TauGrid {
    type Err = GridError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let t = s.trim().to_ascii_lowercase();
        match t.as_str() {
            "octave" => return Ok(Self::Octave),
            "decade" => return Ok(Self::Decade),
            "all" => return Ok(Self::All),
            _ => {}
        }
        let bad = || GridError::Syntax(s.to_owned());
        if t.contains(',') {
            let list = t
                .split(',')
                .map(|x| x.trim().parse::<usize>().map_err(|_| bad()))
                .collect::<Result<Vec<_>, _>>()?;
            return Ok(Self::List(list));
        }
        let n: u32 = t.parse().map_err(|_| bad())?;
        if !(1..=1000).contains(&n) {
            return Err(GridError::PerDecade(n));
        }
        Ok(Self::PerDecade(n))
    }
}

impl fmt::Display for TauGrid {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Octave => f.write_str("octave"),
            Self::Decade => f.write_str("decade"),
            Self::All => f.write_str("all"),
            Self::PerDecade(n) => write!(f, "{n}"),
            Self::List(l) => {
                let s: Vec<String> = l.iter().map(|m| m.to_string()).collect();
                f.write_str(&s.join(","))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grids() {
        assert_eq!(
            TauGrid::Octave.factors(100, 200).unwrap(),
            vec![1, 2, 4, 8, 16, 32, 64]
        );
        assert_eq!(
            TauGrid::Decade.factors(500, 1000).unwrap(),
            vec![1, 2, 4, 10, 20, 40, 100, 200, 400]
        );
        let g = TauGrid::PerDecade(10).factors(1000, 2000).unwrap();
        assert_eq!(&g[..8], &[1, 2, 3, 4, 5, 6, 8, 10]);
        assert_eq!(*g.last().unwrap(), 1000);
        assert!(g.windows(2).all(|w| w[0] < w[1]));
        assert_eq!(TauGrid::All.factors(5, 10).unwrap(), vec![1, 2, 3, 4, 5]);
        assert_eq!(
            TauGrid::List(vec![3, 1, 3]).factors(5, 10).unwrap(),
            vec![3, 1]
        );
        assert!(matches!(
            TauGrid::List(vec![6]).factors(5, 10),
            Err(GridError::OutOfRange { m: 6, max: 5, .. })
        ));
        assert!(matches!(
            TauGrid::All.factors(1_350_000, 2_700_000),
            Err(GridError::TooLarge { .. })
        ));
        assert!(matches!(
            TauGrid::Octave.factors(0, 1),
            Err(GridError::TooShort { .. })
        ));
    }

    #[test]
    fn parse() {
        assert_eq!("octave".parse::<TauGrid>().unwrap(), TauGrid::Octave);
        assert_eq!(" 25 ".parse::<TauGrid>().unwrap(), TauGrid::PerDecade(25));
        assert_eq!(
            "1,10,100".parse::<TauGrid>().unwrap(),
            TauGrid::List(vec![1, 10, 100])
        );
        assert!("fast".parse::<TauGrid>().is_err());
        assert!("0".parse::<TauGrid>().is_err());
        assert!("1,x".parse::<TauGrid>().is_err());
    }
}
