//! A validated channel: samples, sample interval and what a sample is.

use std::fmt;
use std::str::FromStr;

/// What one sample of a channel is. The default, increments, is the one default of every
/// front end (the CLI's `--input`, a unit file's `input`, Python's `input`); the window's
/// import dialog proposes one from the file (integers: increments, else rate) and shows it.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, Default, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "lowercase")]
pub enum SampleKind {
    /// Increment of the output over one step, `N(t_i)` (code or unit per sample): the
    /// method's input (docs/method.md §1). Rate = increment / dt.
    #[default]
    Increments,
    /// Rate samples (unit/s): "frequency" data in clock work.
    Rate,
    /// Cumulative output (angle, velocity): "phase" data in clock work.
    Angle,
}

impl SampleKind {
    /// The three kinds, in the order increments, rate, angle.
    pub const ALL: [Self; 3] = [Self::Increments, Self::Rate, Self::Angle];

    /// The name as written on the command line and in unit files: `increments`, `rate`,
    /// `angle`.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Increments => "increments",
            Self::Rate => "rate",
            Self::Angle => "angle",
        }
    }
}

impl fmt::Display for SampleKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for SampleKind {
    type Err = crate::ParseError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        crate::util::by_name(&Self::ALL, Self::as_str, s).ok_or_else(|| {
            crate::ParseError::new(
                crate::Parsed::SampleKind,
                s,
                format!("unknown input kind '{s}' (expected increments, rate or angle)"),
            )
        })
    }
}

/// Why a series was rejected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SeriesError {
    /// No samples at all.
    #[error("the series is empty")]
    Empty,
    /// One sample only: no interval to difference.
    #[error("the series has a single sample; the Allan variance needs at least two intervals")]
    SingleSample,
    /// A floating-point sample that is NaN or infinite.
    #[error("sample {index} is not a finite number ({value})")]
    NonFinite {
        /// 0-based index of the first such sample.
        index: usize,
        /// Its value (NaN or an infinity).
        value: f64,
    },
    /// A sample interval that is not finite and > 0 (s).
    #[error("the sample interval dt = {0} s must be a finite number > 0")]
    BadInterval(f64),
    /// A scale factor that is 0 or not finite.
    #[error("the scale factor {0} must be a finite number other than 0")]
    BadScale(f64),
    /// Integer codes whose differences or cumulative sum leave `i64`; holds the sample
    /// index near which (0 when the whole sum is refused).
    #[error("the cumulative sum of the integer samples overflows 64 bits near sample {0}")]
    Overflow(usize),
}

/// Integers up to this magnitude are exact in an `f64`.
pub(crate) const F64_EXACT_INT: f64 = 9_007_199_254_740_992.0; // 2^53

#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Samples {
    /// Integer codes, summed exactly.
    Int(Vec<i64>),
    Float(Vec<f64>),
}

/// One sensor channel: samples at a uniform interval `dt_s`, of a given [`SampleKind`], and a
/// scale factor from sample units (codes) to physical units.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    pub(crate) samples: Samples,
    dt_s: f64,
    kind: SampleKind,
    scale: f64,
}

impl Series {
    /// A series of floating-point samples. Values that are all integers (|v| <= 2^53) are
    /// kept as integer codes so that their cumulative sums stay exact.
    pub fn new(samples: Vec<f64>, dt_s: f64, kind: SampleKind) -> Result<Self, SeriesError> {
        check_len(samples.len())?;
        check_dt(dt_s)?;
        let (integral, small) = integer_codes(&samples);
        if !integral && let Some((index, value)) = first_non_finite(&samples) {
            return Err(SeriesError::NonFinite { index, value });
        }
        let samples = if integral {
            // Collected in place: the f64 buffer becomes the i64 one.
            Samples::Int(if small {
                samples.into_iter().map(small_to_i64).collect()
            } else {
                samples.into_iter().map(|v| v as i64).collect()
            })
        } else {
            Samples::Float(samples)
        };
        Ok(Self {
            samples,
            dt_s,
            kind,
            scale: 1.0,
        })
    }

    /// A series of integer codes (the usual output of pendulum accelerometers and FOGs).
    pub fn from_codes(codes: Vec<i64>, dt_s: f64, kind: SampleKind) -> Result<Self, SeriesError> {
        check_len(codes.len())?;
        check_dt(dt_s)?;
        Ok(Self {
            samples: Samples::Int(codes),
            dt_s,
            kind,
            scale: 1.0,
        })
    }

    /// The same series with a scale factor (physical units per sample unit). The samples
    /// are kept as they are; the factor is applied to the results, so codes stay exact.
    pub fn with_scale(mut self, scale: f64) -> Result<Self, SeriesError> {
        if !scale.is_finite() || scale == 0.0 {
            return Err(SeriesError::BadScale(scale));
        }
        self.scale = scale;
        Ok(self)
    }

    /// The sample interval (s).
    pub fn dt_s(&self) -> f64 {
        self.dt_s
    }
    /// What each sample is: increment, rate or cumulative angle.
    pub fn kind(&self) -> SampleKind {
        self.kind
    }
    /// Physical units per sample unit (1 unless set by [`Series::with_scale`]).
    pub fn scale(&self) -> f64 {
        self.scale
    }
    /// Number of stored samples.
    pub fn len(&self) -> usize {
        match &self.samples {
            Samples::Int(v) => v.len(),
            Samples::Float(v) => v.len(),
        }
    }
    /// Never true: constructors reject empty series.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Whether the samples are integer codes (summed exactly).
    pub fn is_integer(&self) -> bool {
        matches!(self.samples, Samples::Int(_))
    }
    /// Number of intervals `L` (increments) the series spans: the `L` of docs/method.md §2.
    pub fn intervals(&self) -> usize {
        match self.kind {
            SampleKind::Angle => self.len() - 1,
            _ => self.len(),
        }
    }
    /// Sample `i` in physical units.
    pub fn value(&self, i: usize) -> f64 {
        self.scale
            * match &self.samples {
                Samples::Int(v) => v[i] as f64,
                Samples::Float(v) => v[i],
            }
    }
    /// The rate (physical unit/s) of each interval, for plots of the raw data.
    pub fn rate(&self) -> Vec<f64> {
        let n = self.len();
        match self.kind {
            SampleKind::Increments => (0..n).map(|i| self.value(i) / self.dt_s).collect(),
            SampleKind::Rate => (0..n).map(|i| self.value(i)).collect(),
            SampleKind::Angle => (1..n)
                .map(|i| (self.value(i) - self.value(i - 1)) / self.dt_s)
                .collect(),
        }
    }
}

fn check_len(n: usize) -> Result<(), SeriesError> {
    match n {
        0 => Err(SeriesError::Empty),
        1 => Err(SeriesError::SingleSample),
        _ => Ok(()),
    }
}

fn check_dt(dt_s: f64) -> Result<(), SeriesError> {
    if dt_s.is_finite() && dt_s > 0.0 {
        Ok(())
    } else {
        Err(SeriesError::BadInterval(dt_s))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejects_bad_series() {
        assert_eq!(
            Series::new(vec![], 1.0, SampleKind::Rate),
            Err(SeriesError::Empty)
        );
        assert_eq!(
            Series::new(vec![1.0], 1.0, SampleKind::Rate),
            Err(SeriesError::SingleSample)
        );
        assert_eq!(
            Series::new(vec![1.0, f64::NAN], 1.0, SampleKind::Rate)
                .unwrap_err()
                .to_string(),
            "sample 1 is not a finite number (NaN)"
        );
        for dt in [0.0, -1.0, f64::INFINITY, f64::NAN] {
            assert!(matches!(
                Series::new(vec![1.0, 2.0], dt, SampleKind::Rate),
                Err(SeriesError::BadInterval(_))
            ));
        }
        let s = Series::new(vec![1.0, 2.0], 1.0, SampleKind::Rate).unwrap();
        assert!(matches!(s.with_scale(0.0), Err(SeriesError::BadScale(_))));
    }

    #[test]
    fn integral_values_become_codes() {
        let s = Series::new(vec![3.0, -4.0, 5.0], 0.5, SampleKind::Increments).unwrap();
        assert!(s.is_integer());
        assert_eq!(s.rate(), vec![6.0, -8.0, 10.0]);
        let s = Series::new(vec![3.5, -4.0], 0.5, SampleKind::Increments).unwrap();
        assert!(!s.is_integer());
        let a = Series::new(vec![0.0, 1.0, 3.0], 0.5, SampleKind::Angle).unwrap();
        assert_eq!(a.intervals(), 2);
        assert_eq!(a.rate(), vec![2.0, 4.0]);
    }
}

/// 1.5 * 2^52: added to |v| < 2^51, it puts v in the units of the mantissa.
const MAGIC: f64 = 6_755_399_441_055_744.0;

/// The first value of `v` that is not finite, with its index: blocks are tested whole
/// (without a branch a value, so the test vectorises) and only a failing one is searched.
fn first_non_finite(v: &[f64]) -> Option<(usize, f64)> {
    const CHUNK: usize = 4096;
    let block = v
        .chunks(CHUNK)
        .position(|c| !c.iter().fold(true, |ok, x| ok & x.is_finite()))?;
    let start = block * CHUNK;
    v[start..]
        .iter()
        .position(|x| !x.is_finite())
        .map(|i| (start + i, v[start + i]))
}

/// Whether every sample is an integer no larger than 2^53 in magnitude (so not NaN nor
/// infinite), and whether all are below 2^51 (for [`small_to_i64`]). Branch-free so that
/// it vectorises: an f64 below 2^52 is an integer exactly when adding and subtracting 2^52
/// (which rounds it to an integer) gives it back; every f64 from 2^52 on is an integer.
fn integer_codes(v: &[f64]) -> (bool, bool) {
    const TWO52: f64 = 4_503_599_627_370_496.0;
    let (mut integral, mut small) = (true, true);
    for chunk in v.chunks(4096) {
        // Eight lanes of flags, so that the loop has no dependency chain nor branch.
        let (mut int8, mut small8) = ([true; 8], [true; 8]);
        let mut lanes = chunk.chunks_exact(8);
        for c in &mut lanes {
            for k in 0..8 {
                let a = c[k].abs();
                int8[k] &= (a <= F64_EXACT_INT) & ((a >= TWO52) | ((a + TWO52) - TWO52 == a));
                small8[k] &= a < MAGIC - TWO52;
            }
        }
        for &x in lanes.remainder() {
            let a = x.abs();
            integral &= (a <= F64_EXACT_INT) & ((a >= TWO52) | ((a + TWO52) - TWO52 == a));
            small &= a < MAGIC - TWO52;
        }
        integral &= int8.iter().all(|&b| b);
        small &= small8.iter().all(|&b| b);
        if !integral {
            break;
        }
    }
    (integral, integral && small)
}

/// An integer-valued f64 of magnitude below 2^51 as i64, by its bits (vectorises, unlike
/// the saturating `as`).
fn small_to_i64(v: f64) -> i64 {
    (v + MAGIC).to_bits() as i64 - MAGIC.to_bits() as i64
}

#[cfg(test)]
mod code_tests {
    use super::*;

    #[test]
    fn integer_codes_are_recognised_and_converted_exactly() {
        let ints = [
            0.0,
            -0.0,
            1.0,
            -1.0,
            12345.0,
            -2f64.powi(50),
            2f64.powi(51) - 1.0,
        ];
        assert_eq!(integer_codes(&ints), (true, true));
        for &x in &ints {
            assert_eq!(small_to_i64(x), x as i64, "{x}");
        }
        assert_eq!(integer_codes(&[1.0, 2f64.powi(52) + 2.0]), (true, false));
        assert_eq!(integer_codes(&[1.0, 2f64.powi(53)]), (true, false));
        for bad in [
            0.5,
            -1e-300,
            f64::NAN,
            f64::INFINITY,
            2f64.powi(54),
            3.0000001,
        ] {
            assert!(!integer_codes(&[1.0, bad]).0, "{bad}");
        }
        let s = Series::new(vec![3.0, -7.0, 1e15], 1.0, SampleKind::Rate).unwrap();
        assert!(matches!(&s.samples, Samples::Int(v) if v == &[3, -7, 1_000_000_000_000_000]));
        let e = Series::new(vec![1.0, f64::NAN], 1.0, SampleKind::Rate).unwrap_err();
        assert!(matches!(e, SeriesError::NonFinite { index: 1, .. }));
    }
}
