//! The MPO search's problem (the log-domain objective over a support) and its candidates.

/// A point of the search: normalised coefficients (0 for terms off the support).
/// Ratios the products of [`Problem::cost`] take directly (2^-900 to 2^900).
const RATIO_MIN: f64 = 1.4e-271;
const RATIO_MAX: f64 = 8.4e270;

/// A positive product as `m 2^e`, `m` kept within 2^-100 to 2^100.
#[derive(Clone, Copy)]
struct Scaled {
    m: f64,
    e: i64,
}

impl Scaled {
    const ONE: Self = Self { m: 1.0, e: 0 };
    const LIMIT: f64 = 1.2676506002282294e30; // 2^100

    fn mul(&mut self, r: f64) {
        self.m *= r;
        if !(self.m < Self::LIMIT && self.m > 1.0 / Self::LIMIT) {
            // m is a normal number here: split off its exponent.
            let bits = self.m.to_bits();
            self.e += ((bits >> 52) & 0x7ff) as i64 - 1023;
            self.m = f64::from_bits((bits & !(0x7ff << 52)) | (1023 << 52));
        }
    }

    fn ln(self) -> f64 {
        self.m.ln() + self.e as f64 * std::f64::consts::LN_2
    }
}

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
    /// `ln v_k`, the log of each point's (normalised) value.
    pub y: Vec<f64>,
    /// `1 / v_k`.
    inv_v: Vec<f64>,
    pub enabled: Vec<usize>,
}

impl<'a> Problem<'a> {
    /// The problem of the points `v_k` (positive) with the term powers `powers[k]`.
    pub fn new(powers: &'a [[f64; 5]], v: &[f64], enabled: Vec<usize>) -> Self {
        Self {
            powers,
            y: v.iter().map(|v| v.ln()).collect(),
            inv_v: v.iter().map(|v| 1.0 / v).collect(),
            enabled,
        }
    }
}

impl Problem<'_> {
    /// The objective `sum_k |ln m_k - ln v_k|` (`f64::MAX` where the model is not a
    /// positive number), by two logarithms instead of one a point: with the ratios
    /// `r_k = m_k / v_k`, it is `ln prod_{r_k >= 1} r_k - ln prod_{r_k < 1} r_k`. Each
    /// product is held as a mantissa and a binary exponent, so it neither overflows nor
    /// underflows; its rounding (half an ulp a factor) leaves an absolute error of about
    /// `k 1e-16` on the cost, the order of the sum of `k` logarithms. This is the hot
    /// path of the search (each fit evaluates it thousands of times).
    pub fn cost(&self, d: &[f64; 5]) -> f64 {
        let (mut above, mut below) = (Scaled::ONE, Scaled::ONE);
        for (pw, &iv) in self.powers.iter().zip(&self.inv_v) {
            let model = d[0] * pw[0] + d[1] * pw[1] + d[2] * pw[2] + d[3] * pw[3] + d[4] * pw[4];
            if !(model > 0.0 && model.is_finite()) {
                return f64::MAX;
            }
            let r = model * iv;
            if !(r > RATIO_MIN && r < RATIO_MAX) {
                return self.cost_by_logs(d); // a ratio beyond the products' range
            }
            if r >= 1.0 {
                above.mul(r);
            } else {
                below.mul(r);
            }
        }
        above.ln() - below.ln()
    }

    /// The objective summed one logarithm a point (the reference for [`Self::cost`]).
    pub fn cost_by_logs(&self, d: &[f64; 5]) -> f64 {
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
        let mut x = super::nnls::lstsq(&refs, &rhs)?;
        // Two steps of iterative refinement with residuals summed in twice the working
        // precision (Ogita, Rump and Oishi's Dot2): the vertex to about 1e-16 whatever the
        // order of its points, where the plain solve leaves the condition number times that.
        for _ in 0..2 {
            let residual: Vec<f64> = rows
                .iter()
                .zip(&rhs)
                .map(|(&r, &b)| {
                    let terms = support
                        .iter()
                        .zip(&x)
                        .map(|(&n, &xn)| (self.powers[r][n], xn));
                    dot2_residual(b, terms)
                })
                .collect();
            let Some(dx) = super::nnls::lstsq(&refs, &residual) else {
                break;
            };
            for (xi, d) in x.iter_mut().zip(dx) {
                *xi += d;
            }
        }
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
        match self.best_vertex(&start) {
            Some((c, _)) if c.cost < start.cost => c,
            _ => start,
        }
    }

    /// The vertex [`Self::vertex_exchange`] walks to from `start`, whether or not it beats
    /// `start`, with the points it interpolates; `None` where no vertex on the support of
    /// `start` has positive coefficients.
    pub(super) fn best_vertex(&self, start: &Candidate) -> Option<(Candidate, Vec<usize>)> {
        let support = start.support();
        let (s, k) = (support.len(), self.y.len());
        if s == 0 || k <= s {
            return None;
        }
        let residual = |d: &[f64; 5], r: usize| {
            let model: f64 = (0..5).map(|n| d[n] * self.powers[r][n]).sum();
            (model.ln() - self.y[r]).abs()
        };
        let mut order: Vec<usize> = (0..k).collect();
        order.sort_by(|&a, &b| residual(&start.d, a).total_cmp(&residual(&start.d, b)));
        let mut rows: Vec<usize> = order[..s].to_vec();
        let mut best = self.interpolate(&support, &rows);
        for _ in 0..4 * k {
            let mut step: Option<(Candidate, usize, usize)> = None;
            let bound = best.map_or(f64::INFINITY, |b| b.cost);
            for i in 0..s {
                for j in (0..k).filter(|j| !rows.contains(j)) {
                    let mut trial = rows.clone();
                    trial[i] = j;
                    if let Some(c) = self.interpolate(&support, &trial)
                        && c.cost < step.map_or(bound, |t| t.0.cost)
                    {
                        step = Some((c, i, j));
                    }
                }
            }
            match step {
                Some((c, i, j)) if c.cost < bound * (1.0 - 1e-14) => {
                    best = Some(c);
                    rows[i] = j;
                }
                _ => break,
            }
        }
        best.map(|b| (b, rows))
    }

    /// The vertices next to the vertex through `rows` (one interpolated point swapped for
    /// another) that cost at most `bound`, as (candidate, the points they interpolate).
    pub(super) fn neighbours_within(
        &self,
        support: &[usize],
        rows: &[usize],
        bound: f64,
    ) -> Vec<Candidate> {
        let k = self.y.len();
        let mut out = Vec::new();
        for i in 0..rows.len() {
            for j in (0..k).filter(|j| !rows.contains(j)) {
                let mut trial = rows.to_vec();
                trial[i] = j;
                if let Some(c) = self.interpolate(support, &trial)
                    && c.cost <= bound
                {
                    out.push(c);
                }
            }
        }
        out
    }

    /// Term `n` alone at its L1-optimal level, `ln d = median(y_k - ln t_k^n)`: with one
    /// term every residual moves one for one with `ln d`, so eq. (3) is the sum of the
    /// distances of `ln d` to the points' levels `a_k = y_k - ln t_k^n`, least anywhere
    /// between the two middle levels when there is an even number of them. The middle of
    /// that stretch is taken, `(a_(k/2) + a_(k/2+1)) / 2` of the sorted levels (the median),
    /// so the result moves with the data and not with the search's path.
    pub(super) fn single_term(&self, n: usize) -> Candidate {
        let mut r: Vec<f64> = self
            .powers
            .iter()
            .zip(&self.y)
            .map(|(pw, &y)| y - pw[n].ln())
            .collect();
        r.sort_by(f64::total_cmp);
        let m = r.len() / 2;
        let median = if r.len() % 2 == 1 {
            r[m]
        } else {
            0.5 * (r[m - 1] + r[m])
        };
        let mut d = [0.0; 5];
        d[n] = median.exp();
        self.candidate(d)
    }
}

/// `b - sum_i p_i` summed in about twice the working precision: each product split into
/// its rounded value and error by a fused multiply-add, each sum by Knuth's TwoSum (Ogita,
/// Rump and Oishi, SIAM J. Sci. Comput. 26 (2005) 1955, algorithm Dot2).
fn dot2_residual(b: f64, products: impl Iterator<Item = (f64, f64)>) -> f64 {
    let (mut sum, mut err) = (b, 0.0);
    for (p, x) in products {
        let h = -p * x;
        let h_err = (-p).mul_add(x, -h);
        let t = sum + h;
        let z = t - sum;
        err += (sum - (t - z)) + (h - z) + h_err;
        sum = t;
    }
    sum + err
}

#[cfg(test)]
mod tests {
    use super::Problem;
    use rand::{Rng, SeedableRng};

    /// The two-logarithm cost equals the sum of logarithms on random problems, near the
    /// data and far from it (ratios up to 10^±250), within rounding.
    #[test]
    fn products_give_the_sum_of_logarithms() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        for case in 0..2000 {
            let k = rng.random_range(1..=200);
            let powers: Vec<[f64; 5]> = (0..k)
                .map(|_| std::array::from_fn(|_| 10f64.powf(rng.random_range(-8.0..8.0))))
                .collect();
            let v: Vec<f64> = (0..k)
                .map(|_| 10f64.powf(rng.random_range(-3.0..3.0)))
                .collect();
            let p = Problem::new(&powers, &v, (0..5).collect());
            let spread = [0.5, 5.0, 60.0, 250.0][case % 4];
            let d: [f64; 5] =
                std::array::from_fn(|_| 10f64.powf(rng.random_range(-spread..spread)));
            let (fast, naive) = (p.cost(&d), p.cost_by_logs(&d));
            assert!(
                (fast - naive).abs() <= 1e-14 * naive.max(1.0) * k as f64,
                "case {case}: {fast} vs {naive}"
            );
        }
        // A model that is not a positive number costs f64::MAX either way.
        let powers = [[1.0; 5]];
        let p = Problem::new(&powers, &[1.0], vec![0]);
        assert_eq!(p.cost(&[-1.0, 0.0, 0.0, 0.0, 0.0]), f64::MAX);
        assert_eq!(p.cost(&[f64::INFINITY, 0.0, 0.0, 0.0, 0.0]), f64::MAX);
    }
}
