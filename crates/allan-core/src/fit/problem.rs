//! The MPO search's problem (the log-domain objective over a support) and its candidates.

/// A point of the search: normalised coefficients (0 for terms off the support).
#[derive(Debug, Clone, Copy)]
pub(super) struct Candidate {
    pub d: [f64; 5],
    pub cost: f64,
    /// Already polished with the quick effort or more (polishing again gains nothing).
    pub polished: bool,
}

impl Candidate {
    pub fn support(&self) -> Vec<usize> {
        (0..5).filter(|&n| self.d[n] > 0.0).collect()
    }
}

pub(super) struct Problem<'a> {
    pub powers: &'a [[f64; 5]],
    pub y: Vec<f64>,
    pub enabled: Vec<usize>,
}

impl Problem<'_> {
    pub fn cost(&self, d: &[f64; 5]) -> f64 {
        let mut total = 0.0;
        for (pw, &y) in self.powers.iter().zip(&self.y) {
            let model = d[0] * pw[0] + d[1] * pw[1] + d[2] * pw[2] + d[3] * pw[3] + d[4] * pw[4];
            if !(model > 0.0 && model.is_finite()) {
                return f64::MAX;
            }
            total += (model.ln() - y).abs();
        }
        total
    }

    pub fn candidate(&self, d: [f64; 5]) -> Candidate {
        Candidate {
            d,
            cost: self.cost(&d),
            polished: false,
        }
    }

    /// The largest level of term `n` that stays under every point.
    pub(super) fn level_under_data(&self, n: usize) -> f64 {
        self.powers
            .iter()
            .zip(&self.y)
            .map(|(pw, &y)| y.exp() / pw[n])
            .fold(f64::INFINITY, f64::min)
    }

    /// The polynomial on `support` through the points `rows` exactly (as many as terms),
    /// if its coefficients are all positive.
    pub(super) fn interpolate(&self, support: &[usize], rows: &[usize]) -> Option<Candidate> {
        let cols: Vec<Vec<f64>> = support
            .iter()
            .map(|&n| rows.iter().map(|&r| self.powers[r][n]).collect())
            .collect();
        let refs: Vec<&[f64]> = cols.iter().map(|c| c.as_slice()).collect();
        let rhs: Vec<f64> = rows.iter().map(|&r| self.y[r].exp()).collect();
        let x = super::nnls::lstsq(&refs, &rhs)?;
        if x.iter().any(|&v| v.is_nan() || v <= 0.0) {
            return None;
        }
        let mut d = [0.0; 5];
        for (&n, &v) in support.iter().zip(&x) {
            d[n] = v;
        }
        Some(self.candidate(d))
    }

    /// Vertex exchange: an L1 optimum passes exactly through as many points as it has
    /// terms. From the vertex nearest to `start` (its points of smallest residual), swap one
    /// interpolated point for another while that lowers the objective (steepest descent on
    /// the graph of vertices, the nonlinear counterpart of the simplex method for L1
    /// regression). Returns `start` if no vertex beats it.
    pub(super) fn vertex_exchange(&self, start: Candidate) -> Candidate {
        let support = start.support();
        let (s, k) = (support.len(), self.y.len());
        if s == 0 || k <= s {
            return start;
        }
        let residual = |d: &[f64; 5], r: usize| {
            let model: f64 = (0..5).map(|n| d[n] * self.powers[r][n]).sum();
            (model.ln() - self.y[r]).abs()
        };
        let mut order: Vec<usize> = (0..k).collect();
        order.sort_by(|&a, &b| residual(&start.d, a).total_cmp(&residual(&start.d, b)));
        let mut rows: Vec<usize> = order[..s].to_vec();
        let mut best = start;
        if let Some(c) = self.interpolate(&support, &rows)
            && c.cost < best.cost
        {
            best = c;
        }
        for _ in 0..4 * k {
            let mut step: Option<(Candidate, usize, usize)> = None;
            for i in 0..s {
                for j in (0..k).filter(|j| !rows.contains(j)) {
                    let mut trial = rows.clone();
                    trial[i] = j;
                    if let Some(c) = self.interpolate(&support, &trial)
                        && c.cost < step.map_or(best.cost, |t| t.0.cost)
                    {
                        step = Some((c, i, j));
                    }
                }
            }
            match step {
                Some((c, i, j)) if c.cost < best.cost * (1.0 - 1e-14) => {
                    best = c;
                    rows[i] = j;
                }
                _ => break,
            }
        }
        best
    }

    /// Term `n` alone at its L1-optimal level: `ln d = median(y_k - ln t_k^n)`.
    pub(super) fn single_term(&self, n: usize) -> Candidate {
        let mut r: Vec<f64> = self
            .powers
            .iter()
            .zip(&self.y)
            .map(|(pw, &y)| y - pw[n].ln())
            .collect();
        r.sort_by(f64::total_cmp);
        let mut d = [0.0; 5];
        d[n] = r[r.len() / 2].exp();
        self.candidate(d)
    }
}
