//! Non-negative least squares, `min ||A x - b||_2` subject to `x >= 0`, by the active-set
//! algorithm of Lawson and Hanson ("Solving Least Squares Problems", 1974, ch. 23), with
//! Householder QR for each unconstrained sub-problem. Sized for the noise polynomial: a few
//! columns, tens to hundreds of rows.

/// Least squares `min ||A x - b||` over the columns `cols` (each of length `b.len()`), by
/// Householder QR. `None` when the columns are numerically dependent.
pub(crate) fn lstsq(cols: &[&[f64]], b: &[f64]) -> Option<Vec<f64>> {
    let rows = b.len();
    let n = cols.len();
    if n == 0 {
        return Some(Vec::new());
    }
    if rows < n {
        return None;
    }
    // Column scaling: the columns tau^-2 .. tau^2 differ by many orders of magnitude.
    let scale: Vec<f64> = cols
        .iter()
        .map(|c| c.iter().map(|v| v * v).sum::<f64>().sqrt())
        .collect();
    if scale.iter().any(|&s| s == 0.0 || !s.is_finite()) {
        return None;
    }
    let mut a: Vec<Vec<f64>> = cols
        .iter()
        .zip(&scale)
        .map(|(c, s)| c.iter().map(|v| v / s).collect())
        .collect();
    let mut rhs = b.to_vec();
    for k in 0..n {
        let norm = a[k][k..].iter().map(|v| v * v).sum::<f64>().sqrt();
        if norm < 1e-13 {
            return None;
        }
        let alpha = if a[k][k] > 0.0 { -norm } else { norm };
        let mut v: Vec<f64> = a[k][k..].to_vec();
        v[0] -= alpha;
        let vnorm2: f64 = v.iter().map(|x| x * x).sum();
        if vnorm2 == 0.0 {
            continue;
        }
        let reflect = |col: &mut [f64]| {
            let dot: f64 = v.iter().zip(col.iter()).map(|(x, y)| x * y).sum();
            let f = 2.0 * dot / vnorm2;
            for (c, x) in col.iter_mut().zip(&v) {
                *c -= f * x;
            }
        };
        for col in a.iter_mut().skip(k) {
            reflect(&mut col[k..]);
        }
        reflect(&mut rhs[k..]);
    }
    let mut x = vec![0.0; n];
    for i in (0..n).rev() {
        let mut s = rhs[i];
        for j in i + 1..n {
            s -= a[j][i] * x[j];
        }
        x[i] = s / a[i][i];
    }
    for (xi, s) in x.iter_mut().zip(&scale) {
        *xi /= s;
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// Lawson-Hanson NNLS. Returns `x >= 0` (exact zeros for the inactive columns).
pub(crate) fn nnls(cols: &[&[f64]], b: &[f64]) -> Vec<f64> {
    let n = cols.len();
    let rows = b.len();
    let scale: Vec<f64> = cols
        .iter()
        .map(|c| {
            c.iter()
                .map(|v| v * v)
                .sum::<f64>()
                .sqrt()
                .max(f64::MIN_POSITIVE)
        })
        .collect();
    let scaled: Vec<Vec<f64>> = cols
        .iter()
        .zip(&scale)
        .map(|(c, s)| c.iter().map(|v| v / s).collect())
        .collect();
    let bnorm = b.iter().map(|v| v * v).sum::<f64>().sqrt();
    let tol = 1e-12 * bnorm.max(f64::MIN_POSITIVE);
    let mut x = vec![0.0; n];
    let mut passive = vec![false; n];
    let residual = |x: &[f64]| -> Vec<f64> {
        (0..rows)
            .map(|r| b[r] - (0..n).map(|j| scaled[j][r] * x[j]).sum::<f64>())
            .collect()
    };
    let solve = |passive: &[bool]| -> Vec<f64> {
        let idx: Vec<usize> = (0..n).filter(|&j| passive[j]).collect();
        let sub: Vec<&[f64]> = idx.iter().map(|&j| scaled[j].as_slice()).collect();
        let mut z = vec![0.0; n];
        if let Some(s) = lstsq(&sub, b) {
            for (k, &j) in idx.iter().enumerate() {
                z[j] = s[k];
            }
        } else {
            // Dependent columns: mark as failed with a non-positive value for the newest.
            for &j in &idx {
                z[j] = f64::NAN;
            }
        }
        z
    };
    for _outer in 0..3 * n + 3 {
        let res = residual(&x);
        let w: Vec<f64> = (0..n)
            .map(|j| scaled[j].iter().zip(&res).map(|(a, r)| a * r).sum())
            .collect();
        let Some(t) = (0..n)
            .filter(|&j| !passive[j])
            .max_by(|&i, &j| w[i].total_cmp(&w[j]))
        else {
            break;
        };
        if w[t] <= tol {
            break;
        }
        passive[t] = true;
        for _inner in 0..3 * n + 3 {
            let z = solve(&passive);
            if (0..n).filter(|&j| passive[j]).all(|j| z[j] > 0.0) {
                x = z;
                break;
            }
            if z.iter().any(|v| v.is_nan()) {
                // The entering column is dependent on the others: leave it out.
                passive[t] = false;
                break;
            }
            let mut alpha = 1.0f64;
            for j in (0..n).filter(|&j| passive[j] && z[j] <= 0.0) {
                alpha = alpha.min(x[j] / (x[j] - z[j]));
            }
            for j in 0..n {
                x[j] += alpha * (z[j] - x[j]);
                if passive[j] && x[j] <= 1e-15 * x.iter().fold(0.0f64, |a, v| a.max(v.abs())) {
                    passive[j] = false;
                    x[j] = 0.0;
                }
            }
        }
    }
    x.iter()
        .zip(&scale)
        .map(|(v, s)| (v / s).max(0.0))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_polynomial_is_recovered() {
        let t: Vec<f64> = (0..30).map(|i| 10f64.powf(-2.0 + 0.2 * i as f64)).collect();
        let cols: Vec<Vec<f64>> = (-2..=2)
            .map(|n| t.iter().map(|x| x.powi(n)).collect())
            .collect();
        let truth = [3e-4, 2e-2, 1e-3, 5e-5, 1e-7];
        let b: Vec<f64> = (0..t.len())
            .map(|r| (0..5).map(|j| truth[j] * cols[j][r]).sum())
            .collect();
        let refs: Vec<&[f64]> = cols.iter().map(|c| c.as_slice()).collect();
        let x = lstsq(&refs, &b).unwrap();
        let y = nnls(&refs, &b);
        for j in 0..5 {
            assert!((x[j] / truth[j] - 1.0).abs() < 1e-8, "{j}: {}", x[j]);
            assert!((y[j] / truth[j] - 1.0).abs() < 1e-8, "{j}: {}", y[j]);
        }
    }

    #[test]
    fn negative_solution_is_clipped() {
        // b = 1 - t over t in [0, 1]: the unconstrained fit of [1, t] is (1, -1); with
        // x >= 0 the best is the constant 1/2 (the mean of b), slope 0.
        let t: Vec<f64> = (0..11).map(|i| i as f64 / 10.0).collect();
        let ones = vec![1.0; 11];
        let b: Vec<f64> = t.iter().map(|x| 1.0 - x).collect();
        let x = nnls(&[&ones, &t], &b);
        assert!((x[0] - 0.5).abs() < 1e-12 && x[1] == 0.0, "{x:?}");
    }
}
