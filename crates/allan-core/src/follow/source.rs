//! A recording followed as it grows: its new bytes ([`Tail`]), decoded into rows
//! ([`GrowingRows`]), added to each channel's [`GrowingCurve`].

use std::path::{Path, PathBuf};

use super::curve::GrowingCurve;
use super::tail::{POLL_MAX_BYTES, Poll, Restart, Tail};
use crate::analysis::{AllanVariance, AnalysisError, AnalysisOptions};
use crate::load::{Format, GrowingRows, LoadError, TextOptions};
use crate::series::SampleKind;

/// What a followed recording is read as, and analysed with.
#[derive(Debug, Clone, PartialEq)]
pub struct FollowSpec {
    /// How the file is read (text or binary layout).
    pub format: Format,
    /// How text is read (delimiter, decimal comma, header, time column).
    pub text: TextOptions,
    /// Channels by name or 1-based number (empty: all).
    pub columns: Vec<String>,
    /// What the samples are (increments, rate, angle).
    pub kind: SampleKind,
    /// The scale factor of each channel in order (physical units per code); a channel
    /// beyond the list takes its last entry, an empty list 1.
    pub scales: Vec<f64>,
    /// The sample interval given; else the time column's.
    pub dt_s: Option<f64>,
    /// The interval of a file without a time column when none is given.
    pub fallback_dt_s: Option<f64>,
    /// What each channel's curve is computed with (the estimator must be OAVAR).
    pub analysis: AnalysisOptions,
}

impl FollowSpec {
    /// The scale factor of channel `k`.
    pub fn scale(&self, k: usize) -> f64 {
        self.scales
            .get(k)
            .or(self.scales.last())
            .copied()
            .unwrap_or(1.0)
    }

    /// How the run `run` of `unit` is followed: its format, columns, input, scales and
    /// intervals (its preprocessing is not applied: a recording is followed as written).
    pub fn of_unit(
        unit: &crate::unit::UnitSpec,
        run: usize,
        analysis: &AnalysisOptions,
    ) -> (PathBuf, Self) {
        (
            unit.runs[run].clone(),
            Self {
                format: unit.format.clone(),
                text: unit.text.clone(),
                columns: unit.channels.iter().map(|c| c.column.clone()).collect(),
                kind: unit.input,
                scales: unit.channels.iter().map(|c| c.scale).collect(),
                dt_s: unit.dt_s,
                fallback_dt_s: unit.fallback_dt_s,
                analysis: analysis.clone(),
            },
        )
    }
}

/// Why a followed recording cannot be analysed.
#[derive(Debug, thiserror::Error)]
pub enum FollowError {
    /// The file could not be opened, read or decoded.
    #[error(transparent)]
    Load(#[from] LoadError),
    /// A channel's curve could not be started (bad interval, scale or options).
    #[error("{path}: {source}")]
    Analysis {
        /// The recording.
        path: PathBuf,
        /// What the analysis refused.
        source: AnalysisError,
    },
}

/// What one poll brought.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Update {
    /// Samples added to each channel (after the last restart, if any).
    pub added: usize,
    /// Those samples, per channel (as read, before the scale factor), when asked for
    /// ([`Growing::keep_samples`]; else empty).
    pub values: Vec<Vec<f64>>,
    /// The file was cut or replaced, and followed again from its start.
    pub restarted: Vec<Restart>,
}

/// A recording followed while it is written.
#[derive(Debug)]
pub struct Growing {
    spec: FollowSpec,
    tail: Tail,
    rows: GrowingRows,
    /// Bytes of an unfinished line or record.
    pending: Vec<u8>,
    curves: Vec<GrowingCurve>,
    /// Whether each update hands back its samples.
    keep_samples: bool,
}

impl Growing {
    /// Starts following `path` (nothing is read until [`Self::poll`]).
    pub fn open(path: &Path, spec: FollowSpec) -> Result<Self, FollowError> {
        let tail = Tail::open(path)?;
        let rows = GrowingRows::new(path, &spec.format, &spec.text, &spec.columns)?;
        if let Some(dt) = spec.dt_s.or(spec.fallback_dt_s) {
            GrowingCurve::new(spec.kind, dt, spec.scale(0), &spec.analysis).map_err(|source| {
                FollowError::Analysis {
                    path: path.to_path_buf(),
                    source,
                }
            })?;
        }
        Ok(Self {
            spec,
            tail,
            rows,
            pending: Vec::new(),
            curves: Vec::new(),
            keep_samples: false,
        })
    }

    /// The recording followed.
    pub fn path(&self) -> &Path {
        self.tail.path()
    }

    /// Hands back the samples of each update ([`Update::values`]), for a caller that keeps
    /// the run (to draw it); without, only the curves hold the run (its cumulative sum).
    pub fn keep_samples(mut self) -> Self {
        self.keep_samples = true;
        self
    }

    /// Reads what was written since the last poll, up to the end of the file. With
    /// `at_end` (the file has stopped growing) a text file shorter than the lines its layout
    /// is judged from is laid out from those it has.
    pub fn poll(&mut self, at_end: bool) -> Result<Update, FollowError> {
        let mut update = Update::default();
        loop {
            match self.tail.poll(&mut self.pending)? {
                Poll::Grew(n) => {
                    self.decode(false, &mut update)?;
                    if n < POLL_MAX_BYTES {
                        break;
                    }
                }
                Poll::Same => break,
                Poll::Restarted(why) => {
                    self.rows = GrowingRows::new(
                        self.tail.path(),
                        &self.spec.format,
                        &self.spec.text,
                        &self.spec.columns,
                    )?;
                    self.pending.clear();
                    self.curves.clear();
                    update = Update::default();
                    update.restarted.push(why);
                }
            }
        }
        if at_end && self.curves.is_empty() {
            self.decode(true, &mut update)?;
        }
        Ok(update)
    }

    /// Decodes the pending bytes into the curves and `update`.
    fn decode(&mut self, at_end: bool, update: &mut Update) -> Result<(), FollowError> {
        let new = self.rows.decode(&mut self.pending, at_end)?;
        let Some(names) = self.rows.names() else {
            return Ok(());
        };
        let added = new.first().map_or(0, Vec::len);
        if added == 0 {
            return Ok(());
        }
        let path = self.tail.path().to_path_buf();
        let analysis = |source| FollowError::Analysis {
            path: path.clone(),
            source,
        };
        let dt = self.dt_s();
        if self.curves.is_empty() {
            let dt = dt.ok_or_else(|| LoadError::NoInterval { path: path.clone() })?;
            let spec = &self.spec;
            self.curves = (0..names.len())
                .map(|k| GrowingCurve::new(spec.kind, dt, spec.scale(k), &spec.analysis))
                .collect::<Result<_, _>>()
                .map_err(analysis)?;
        }
        for (curve, values) in self.curves.iter_mut().zip(&new) {
            if let Some(dt) = dt {
                curve.set_dt(dt);
            }
            curve.extend(values);
        }
        update.added += added;
        if !self.keep_samples {
            return Ok(());
        }
        if update.values.is_empty() {
            update.values = new;
        } else {
            for (all, more) in update.values.iter_mut().zip(new) {
                all.extend(more);
            }
        }
        Ok(())
    }

    /// The channels' names (empty until the first rows are read).
    pub fn names(&self) -> &[String] {
        self.rows
            .names()
            .filter(|_| !self.curves.is_empty())
            .unwrap_or(&[])
    }

    /// Samples of each channel so far.
    pub fn samples(&self) -> usize {
        self.curves.first().map_or(0, GrowingCurve::samples)
    }

    /// The sample interval in use: the one given, else the time column's, else the
    /// fallback.
    pub fn dt_s(&self) -> Option<f64> {
        self.spec
            .dt_s
            .or_else(|| self.rows.time_interval_s())
            .or(self.spec.fallback_dt_s)
    }

    /// Bytes read of the file.
    pub fn bytes_read(&self) -> u64 {
        self.tail.offset()
    }

    /// The variance curve of each channel so far (an error for a run still too short).
    pub fn curves(&mut self) -> Vec<Result<AllanVariance, AnalysisError>> {
        self.curves.iter_mut().map(GrowingCurve::curve).collect()
    }

    /// Forgets the noise types identified, so that the next curves identify them on every
    /// average (see [`super::curve::ID_REFRESH`]).
    pub fn refresh_noise_types(&mut self) {
        self.curves
            .iter_mut()
            .for_each(GrowingCurve::refresh_noise_types);
    }
}
