//! The overlapping Allan variance of a run that grows, kept up to date in proportion to the
//! samples that arrive.
//!
//! For a phase `p_0 .. p_L` and averaging factor `m` the estimator is
//! `S_m / (2 m^2 tau^2 n_m)` with `S_m = sum_{k < n_m} (p_{k+2m} - 2 p_{k+m} + p_k)^2` and
//! `n_m = L + 1 - 2m` (see `crate::estimator`). When `a` samples arrive, `n_m` grows by
//! `a` and `S_m` by exactly the `a` new terms; a factor that the longer run admits for the
//! first time (an octave reached) is summed once over the whole phase, which happens
//! `log2 L` times in a run. The phase is integrated with a constant taken out, the mean of
//! the first samples (the batch analysis takes out the mean of the whole run: the second
//! difference cancels any constant exactly, so the two differ by rounding only).
//!
//! The noise type of each point (the lag-1 autocorrelation of up to
//! `ID_MAX_VALUES` averages, which picks the EDF) is identified again when its number
//! of averages has grown by [`ID_REFRESH`] since it was last identified, so that its cost
//! too stays in proportion to the samples added; so are the chi-squared quantiles of its
//! interval when its EDF has grown by [`CI_REFRESH`].

use std::collections::HashMap;

use crate::AnalysisOptions;
use crate::analysis::{
    AllanPoint, AllanVariance, AnalysisError, ID_MAX_VALUES, complete_points, noise_at, physical,
};
use crate::confidence::{
    CARRY_MIN_EDF, carry_quantile, chi2_quantiles, interval_of, relative_error,
};
use crate::estimator::Estimator;
use crate::grid::{GridError, TauGrid};
use crate::phase::{Neumaier, Phase, PhaseData};
use crate::series::{SampleKind, SeriesError};

/// Relative growth of a point's averages after which its noise type is identified again.
pub const ID_REFRESH: f64 = 1.0 / 16.0;

/// Relative growth of a point's EDF after which the chi-squared quantiles of its interval
/// are computed again (statrs' quantile costs about a millisecond at an EDF of a million);
/// in between, from an EDF of [`CARRY_MIN_EDF`] on, they are carried (`carry_quantile`:
/// a relative error below 1e-7).
pub const CI_REFRESH: f64 = 1.0 / 1000.0;

/// The overlapping Allan variance of a growing run of one channel.
#[derive(Debug, Clone)]
pub struct GrowingCurve {
    kind: SampleKind,
    dt_s: f64,
    scale: f64,
    options: AnalysisOptions,
    /// `p_0 ..= p_L`, in sample units with [`Self::offset`] taken out of each sample (for
    /// angles: the line through the first samples).
    phase: Phase,
    /// What is taken out of each sample before integrating (for angles, of each step).
    offset: Option<f64>,
    /// The first angle (angles only: the phase is the angle less it and the offset line).
    first_angle: f64,
    /// Running sum of the rate less the offset (rate and increments).
    sum: Neumaier,
    /// `(m, S_m, n_m)` for every factor of the grid reached so far, increasing `m`.
    sums: Vec<(usize, f64, usize)>,
    /// Noise type of each factor and the averages it was identified on.
    ids: HashMap<usize, (usize, Option<i32>)>,
    /// The chi-squared quantiles of each factor's interval, and the EDF they are of.
    quantiles: HashMap<usize, (f64, (f64, f64))>,
}

impl GrowingCurve {
    /// An empty run of samples of `kind` every `dt_s`, multiplied by `scale`. Only the
    /// overlapping Allan variance on a grid that grows with the run (octave, decade, points
    /// per decade, or a list, whose factors join as the run reaches them) is kept so.
    pub fn new(
        kind: SampleKind,
        dt_s: f64,
        scale: f64,
        options: &AnalysisOptions,
    ) -> Result<Self, AnalysisError> {
        if !(dt_s.is_finite() && dt_s > 0.0) {
            return Err(SeriesError::BadInterval(dt_s).into());
        }
        if !scale.is_finite() || scale == 0.0 {
            return Err(SeriesError::BadScale(scale).into());
        }
        crate::analysis::check_level(options)?;
        if options.estimator != Estimator::Overlapping {
            return Err(AnalysisError::Follow(options.estimator.as_str()));
        }
        if options.grid == TauGrid::All {
            return Err(AnalysisError::Grid(GridError::Syntax(
                "all (every factor of a growing run cannot be kept up to date: use octave, decade or points per decade)".into(),
            )));
        }
        Ok(Self {
            kind,
            dt_s,
            scale,
            options: options.clone(),
            phase: Phase {
                data: PhaseData::Wide(Vec::new()),
                to_rate: 1.0,
            },
            offset: None,
            first_angle: 0.0,
            sum: Neumaier::default(),
            sums: Vec::new(),
            ids: HashMap::new(),
            quantiles: HashMap::new(),
        })
    }

    /// Samples taken so far.
    pub fn samples(&self) -> usize {
        match self.kind {
            SampleKind::Angle => self.values().len(),
            _ => self.values().len().saturating_sub(1),
        }
    }

    /// Intervals `L` so far.
    pub fn intervals(&self) -> usize {
        self.values().len().saturating_sub(1)
    }

    /// The interval used for tau (a time column's estimate may be refined as rows arrive).
    pub fn set_dt(&mut self, dt_s: f64) {
        if dt_s.is_finite() && dt_s > 0.0 {
            self.dt_s = dt_s;
        }
    }

    fn values(&self) -> &Vec<f64> {
        match &self.phase.data {
            PhaseData::Wide(v) => v,
            PhaseData::Small(_) => unreachable!("a growing phase is kept as f64"),
        }
    }

    /// Appends `samples` (finite: the reader checked them) and brings every sum up to date.
    pub fn extend(&mut self, samples: &[f64]) {
        if samples.is_empty() {
            return;
        }
        let offset = *self
            .offset
            .get_or_insert_with(|| first_offset(self.kind, samples));
        let PhaseData::Wide(p) = &mut self.phase.data else {
            unreachable!("a growing phase is kept as f64")
        };
        p.reserve(samples.len() + 1);
        match self.kind {
            SampleKind::Angle => {
                if p.is_empty() {
                    self.first_angle = samples[0];
                }
                for &x in samples {
                    let k = p.len() as f64;
                    p.push((x - self.first_angle) - k * offset);
                }
            }
            SampleKind::Rate | SampleKind::Increments => {
                if p.is_empty() {
                    p.push(0.0);
                }
                for &x in samples {
                    self.sum.add(x - offset);
                    p.push(self.sum.value());
                }
            }
        }
        let intervals = p.len().saturating_sub(1);
        let max_m = Estimator::Overlapping.max_m(intervals);
        let factors = self.factors(max_m, intervals);
        let PhaseData::Wide(p) = &self.phase.data else {
            unreachable!("a growing phase is kept as f64")
        };
        for (m, s, n) in &mut self.sums {
            let terms = Estimator::Overlapping.terms(intervals, *m);
            let mut added = 0.0;
            for k in *n..terms {
                let d = p[k + 2 * *m] - 2.0 * p[k + *m] + p[k];
                added += d * d;
            }
            *s += added;
            *n = terms;
        }
        // Factors the run reaches now: summed whole, once.
        let known = self.sums.last().map_or(0, |s| s.0);
        for m in factors {
            if m > known {
                let n = Estimator::Overlapping.terms(intervals, m);
                let s = Estimator::Overlapping.sum_of_squares(p, m, n);
                self.sums.push((m, s, n));
            }
        }
    }

    /// The grid's factors up to `max_m` (a list's, those reached).
    fn factors(&self, max_m: usize, intervals: usize) -> Vec<usize> {
        if max_m == 0 {
            return Vec::new();
        }
        match &self.options.grid {
            TauGrid::List(list) => {
                let mut v: Vec<usize> = list.iter().copied().filter(|&m| m <= max_m).collect();
                v.sort_unstable();
                v.dedup();
                v
            }
            grid => grid.factors(max_m, intervals).unwrap_or_default(),
        }
    }

    /// The curve of the run so far, as [`crate::analyze`] gives it (up to rounding, and to
    /// the noise types identified on slightly fewer averages, see [`ID_REFRESH`]).
    pub fn curve(&mut self) -> Result<AllanVariance, AnalysisError> {
        let intervals = self.intervals();
        if self.sums.is_empty() {
            return Err(GridError::TooShort { intervals }.into());
        }
        self.phase.to_rate = match self.kind {
            SampleKind::Rate => self.scale,
            SampleKind::Increments | SampleKind::Angle => self.scale / self.dt_s,
        };
        let is_phase = self.kind == SampleKind::Angle;
        let identify = self.options.confidence.is_some();
        let mut points = Vec::with_capacity(self.sums.len());
        for &(m, s, n) in &self.sums {
            let tau_s = m as f64 * self.dt_s;
            let avar = physical(
                self.phase.to_rate,
                s / (2.0 * (m * m) as f64 * n as f64),
                tau_s,
            )?;
            let alpha = if identify {
                let averages = (intervals / m).min(ID_MAX_VALUES);
                let stale = self.ids.get(&m).is_none_or(|&(at, _)| {
                    averages >= ID_MAX_VALUES && at < ID_MAX_VALUES
                        || averages as f64 >= at as f64 * (1.0 + ID_REFRESH) + 1.0
                });
                if stale {
                    let id = noise_at(&self.phase, m, is_phase, Estimator::Overlapping);
                    self.ids.insert(m, (averages, id));
                }
                self.ids[&m].1
            } else {
                None
            };
            points.push(AllanPoint {
                m,
                tau_s,
                avar,
                terms: n,
                rel_error: relative_error(intervals, m),
                alpha,
                alpha_identified: alpha.is_some(),
                edf: None,
                ci: None,
                averaged: 1,
                response: crate::response::response(Estimator::Overlapping, m, intervals + 1),
            });
        }
        let by = vec![Estimator::Overlapping; points.len()];
        let quantiles = &mut self.quantiles;
        complete_points(
            &mut points,
            &by,
            Estimator::Overlapping,
            intervals,
            identify,
            &self.options,
            |pt, edf, level| {
                // Computed again once the EDF has grown by CI_REFRESH; carried till then.
                let q = match quantiles.get(&pt.m) {
                    Some(&(k, (lo, hi)))
                        if k >= CARRY_MIN_EDF && edf >= k && edf <= k * (1.0 + CI_REFRESH) =>
                    {
                        (carry_quantile(lo, k, edf), carry_quantile(hi, k, edf))
                    }
                    _ => {
                        let q = chi2_quantiles(edf, level)?;
                        quantiles.insert(pt.m, (edf, q));
                        q
                    }
                };
                interval_of(pt.avar, edf, q)
            },
        );
        Ok(AllanVariance {
            estimator: Estimator::Overlapping,
            dt_s: self.dt_s,
            intervals,
            kind: self.kind,
            confidence: self.options.confidence,
            points,
            preprocess: None,
        })
    }

    /// Forgets every noise type identified and interval quantile computed, so that the next
    /// [`Self::curve`] identifies each on all its averages and computes each interval anew
    /// (as the batch analysis does).
    pub fn refresh_noise_types(&mut self) {
        self.ids.clear();
        self.quantiles.clear();
    }
}

/// What is taken out of each sample: the nearest integer to the mean of integer codes (so
/// their sums stay exact integers), else the mean; for angles the mean step.
fn first_offset(kind: SampleKind, samples: &[f64]) -> f64 {
    let n = samples.len();
    match kind {
        SampleKind::Angle if n >= 2 => (samples[n - 1] - samples[0]) / (n - 1) as f64,
        SampleKind::Angle => 0.0,
        _ => {
            let mean = samples.iter().sum::<f64>() / n as f64;
            if samples.iter().all(|x| x.fract() == 0.0) {
                mean.round()
            } else {
                mean
            }
        }
    }
}
