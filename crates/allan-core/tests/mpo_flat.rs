//! MPO where eq. (3) is flat at its minimum: one term on an even number of points, where
//! any level between the two middle points is optimal. The fit reports the median (the
//! middle of the flat stretch), computed here naively, and a last-bit change of the data
//! moves it by a last-bit amount, not across the stretch.

use allan_core::fit::fit_points;
use allan_core::{FitMethod, Term, TermSet};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// `k` points of term `term` alone at level `c` (the polynomial's coefficient, eq. (2)'s
/// `C_n`) on an octave grid, each scattered by a log-normal factor of 5 %.
fn one_term_curve(term: Term, c: f64, k: usize, seed: u64) -> (Vec<f64>, Vec<f64>) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let tau: Vec<f64> = (0..k).map(|i| 0.004 * 2f64.powi(i as i32)).collect();
    let avar = tau
        .iter()
        .map(|&t| c * t.powi(term.exponent()) * (0.05 * rng.random_range(-1.0..1.0f64)).exp())
        .collect();
    (tau, avar)
}

/// The median of the levels `ln(sigma^2_k / tau_k^n)`, sorted and read in the middle (the
/// mean of the two middle ones for an even count), as the polynomial coefficient.
fn naive_median(term: Term, tau: &[f64], avar: &[f64]) -> f64 {
    let mut a: Vec<f64> = tau
        .iter()
        .zip(avar)
        .map(|(&t, &v)| (v / t.powi(term.exponent())).ln())
        .collect();
    a.sort_by(|x, y| x.partial_cmp(y).unwrap());
    let m = a.len() / 2;
    let mid = if a.len().is_multiple_of(2) {
        (a[m - 1] + a[m]) / 2.0
    } else {
        a[m]
    };
    mid.exp()
}

/// The fitted polynomial coefficient `C_n` of the one-term fit of `term`.
fn fitted(term: Term, tau: &[f64], avar: &[f64]) -> f64 {
    let (c, _) = fit_points(tau, avar, FitMethod::Mpo, TermSet::EMPTY.with(term)).unwrap();
    let value = c.get(term).unwrap();
    // Back from the report coefficient (N, Q, ...) to the polynomial's C_n.
    term.value(value, 1.0)
}

#[test]
fn one_term_on_an_even_number_of_points_is_the_median() {
    for (i, term) in [Term::Q, Term::N, Term::B, Term::K].into_iter().enumerate() {
        for k in [8, 11, 12, 15, 16] {
            let seed = 100 * i as u64 + k as u64;
            let (tau, avar) = one_term_curve(term, 3e-6, k, seed);
            let want = naive_median(term, &tau, &avar);
            let got = fitted(term, &tau, &avar);
            assert!(
                (got / want - 1.0).abs() < 1e-13,
                "{term:?}, {k} points: {got:e} vs the median {want:e}"
            );
        }
    }
}

#[test]
fn a_last_bit_change_moves_a_one_term_fit_by_a_last_bit_amount() {
    let mut worst = 0.0f64;
    for seed in 0..6 {
        let (tau, avar) = one_term_curve(Term::N, 1e-9, 12, seed);
        let base = fitted(Term::N, &tau, &avar);
        let mut rng = ChaCha8Rng::seed_from_u64(1000 + seed);
        for _ in 0..10 {
            let moved: Vec<f64> = avar
                .iter()
                .map(|v| v * (1.0 + 1e-15 * rng.random_range(-1.0..1.0f64)))
                .collect();
            let c = fitted(Term::N, &tau, &moved);
            worst = worst.max((c / base - 1.0).abs());
        }
    }
    println!("largest relative change of N^2 for a relative 1e-15 in the curve: {worst:.3e}");
    assert!(worst < 1e-12, "moved by {worst:e}");
}
