//! The Nelder-Mead simplex method on at most five variables, in fixed-size arrays.
//!
//! The steps are those of Nelder and Mead (1965) with the usual coefficients (reflection
//! 1, expansion 2, contraction 0.5 inside or outside, shrink 0.5), stopping when the
//! standard deviation of the vertices' costs falls below a tolerance or after a number of
//! iterations; the arithmetic is done in the order argmin 0.11's `NelderMead` does it, and
//! the tests check that both give the same vertices bit for bit. Written here because it
//! is the MPO search's hot path: the general solver allocates a vector for every vector
//! operation and formats a log entry per iteration, which took a third of a fit's time.

/// Most variables.
pub(super) const MAX_DIM: usize = 5;

type Point = [f64; MAX_DIM];

/// How a run ends.
#[derive(Debug, Clone, Copy)]
pub(super) struct Stop {
    /// Standard deviation of the vertices' costs below which the run stops.
    pub sd_tolerance: f64,
    pub max_iters: u64,
}

/// Minimises `cost` over the first `dim` coordinates from the simplex `start` (`dim + 1`
/// vertices); returns the best vertex and its cost.
pub(super) fn minimise(
    cost: impl Fn(&[f64]) -> f64,
    start: &[Vec<f64>],
    stop: Stop,
) -> (Vec<f64>, f64) {
    let dim = start.len() - 1;
    assert!((1..=MAX_DIM).contains(&dim) && start.iter().all(|v| v.len() == dim));
    let eval = |p: &Point| cost(&p[..dim]);
    let mut vertices: Vec<(Point, f64)> = start
        .iter()
        .map(|v| {
            let mut p = [0.0; MAX_DIM];
            p[..dim].copy_from_slice(v);
            (p, eval(&p))
        })
        .collect();
    sort(&mut vertices);
    let mut iter = 0u64;
    while !converged(&vertices, stop.sd_tolerance) && iter < stop.max_iters {
        step(&mut vertices, dim, &eval);
        sort(&mut vertices);
        iter += 1;
    }
    (vertices[0].0[..dim].to_vec(), vertices[0].1)
}

/// Best first; equal costs keep their order.
fn sort(vertices: &mut [(Point, f64)]) {
    vertices.sort_by(|a, b| a.1.partial_cmp(&b.1).unwrap_or(std::cmp::Ordering::Equal));
}

/// The sample standard deviation of the costs below `tolerance`.
fn converged(vertices: &[(Point, f64)], tolerance: f64) -> bool {
    let n = vertices.len() as f64;
    let mean: f64 = vertices.iter().map(|v| v.1).sum::<f64>() / n;
    let sd = (1.0 / (n - 1.0) * vertices.iter().map(|v| (v.1 - mean).powi(2)).sum::<f64>()).sqrt();
    sd < tolerance
}

/// `a + (b - c) * k`, coordinate by coordinate.
fn towards(a: &Point, b: &Point, c: &Point, k: f64, dim: usize) -> Point {
    let mut out = [0.0; MAX_DIM];
    for (o, ((ai, bi), ci)) in out[..dim]
        .iter_mut()
        .zip(a[..dim].iter().zip(&b[..dim]).zip(&c[..dim]))
    {
        *o = ai + (bi - ci) * k;
    }
    out
}

/// One iteration: reflect the worst vertex through the centroid of the others, then
/// expand, contract or shrink.
fn step(vertices: &mut [(Point, f64)], dim: usize, eval: &impl Fn(&Point) -> f64) {
    let n = vertices.len();
    // Centroid of all but the worst: the others added to the best, then scaled.
    let mut x0 = vertices[0].0;
    for v in &vertices[1..n - 1] {
        for (x, vi) in x0[..dim].iter_mut().zip(&v.0[..dim]) {
            *x += vi;
        }
    }
    let scale = 1.0 / (n - 1) as f64;
    for x in &mut x0[..dim] {
        *x *= scale;
    }
    let (best, worst, second) = (vertices[0].1, vertices[n - 1], vertices[n - 2].1);
    let xr = towards(&x0, &x0, &worst.0, 1.0, dim);
    let cr = eval(&xr);
    let last = n - 1;
    if cr < second && cr >= best {
        vertices[last] = (xr, cr);
    } else if cr < best {
        let xe = towards(&x0, &xr, &x0, 2.0, dim);
        let ce = eval(&xe);
        vertices[last] = if ce < cr { (xe, ce) } else { (xr, cr) };
    } else {
        // cr >= second: contract outside (towards the reflection) or inside.
        let (xc, accept) = if cr < worst.1 {
            let xc = towards(&x0, &xr, &x0, 0.5, dim);
            let cc = eval(&xc);
            ((xc, cc), cc <= cr)
        } else {
            let xc = towards(&x0, &worst.0, &x0, 0.5, dim);
            let cc = eval(&xc);
            ((xc, cc), cc < worst.1)
        };
        if accept {
            vertices[last] = xc;
        } else {
            // Shrink every vertex towards the best.
            let x_best = vertices[0].0;
            for v in vertices.iter_mut().skip(1) {
                v.0 = towards(&x_best, &v.0, &x_best, 0.5, dim);
                v.1 = eval(&v.0);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use argmin::core::{CostFunction, Error, Executor, State};
    use argmin::solver::neldermead::NelderMead;
    use rand::{Rng, SeedableRng};

    use super::{Stop, minimise};

    /// A non-smooth test function with kinks (an L1 fit in log space, like MPO's).
    fn l1(u: &[f64], data: &[(f64, f64)]) -> f64 {
        data.iter()
            .map(|&(t, y)| {
                let m: f64 = u
                    .iter()
                    .enumerate()
                    .map(|(n, c)| c.exp() * t.powi(n as i32 - 1))
                    .sum();
                (m.ln() - y).abs()
            })
            .sum()
    }

    struct L1<'a>(&'a [(f64, f64)]);
    impl CostFunction for L1<'_> {
        type Param = Vec<f64>;
        type Output = f64;
        fn cost(&self, u: &Vec<f64>) -> Result<f64, Error> {
            Ok(l1(u, self.0))
        }
    }

    /// The same vertex and cost as argmin's Nelder-Mead, bit for bit, on random problems
    /// of one to five variables (both tolerance- and iteration-limited runs).
    #[test]
    fn agrees_with_argmin_bit_for_bit() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        for case in 0..300 {
            let dim = 1 + case % 5;
            let data: Vec<(f64, f64)> = (0..12)
                .map(|k| (1.5f64.powi(k), rng.random_range(-3.0..3.0)))
                .collect();
            let mut simplex = vec![
                (0..dim)
                    .map(|_| rng.random_range(-2.0..2.0))
                    .collect::<Vec<f64>>(),
            ];
            for i in 0..dim {
                let mut v = simplex[0].clone();
                v[i] += [0.05, 0.5][case % 2];
                simplex.push(v);
            }
            let stop = Stop {
                sd_tolerance: [1e-10, 1e-13][case % 2],
                max_iters: [30, 80 * dim as u64 + 50][case % 3 / 2],
            };
            let (u, c) = minimise(|u| l1(u, &data), &simplex, stop);
            let solver = NelderMead::new(simplex)
                .with_sd_tolerance(stop.sd_tolerance)
                .unwrap();
            let res = Executor::new(L1(&data), solver)
                .configure(|s| s.max_iters(stop.max_iters))
                .run()
                .unwrap();
            let state = res.state();
            assert_eq!(c.to_bits(), state.get_best_cost().to_bits(), "case {case}");
            let theirs = state.get_best_param().unwrap();
            assert!(
                u.iter()
                    .zip(theirs)
                    .all(|(a, b)| a.to_bits() == b.to_bits()),
                "case {case}"
            );
        }
    }
}
