//! Tests of the cumulative output: exactness for integer codes, the wide storage, angle
//! against increments, the in-place sum, overflow.

use super::*;

#[test]
fn integer_phase_is_exact_with_large_bias() {
    // A bias of 10^9 codes per sample: theta would reach 10^15 without mean removal.
    let codes: Vec<i64> = (0..1000).map(|i| 1_000_000_000 + (i % 7) - 3).collect();
    let s = Series::from_codes(codes.clone(), 0.01, SampleKind::Increments).unwrap();
    let ph = phase(&s).unwrap();
    assert_eq!(ph.intervals(), 1000);
    assert!(matches!(ph.data, PhaseData::Small(_)));
    // Second differences equal those of the exact integer sums.
    let mut exact = vec![0i128];
    for &c in &codes {
        exact.push(exact.last().unwrap() + c as i128);
    }
    for k in 0..990 {
        let d_exact = exact[k + 10] - 2 * exact[k + 5] + exact[k];
        let d = ph.at(k + 10) - 2.0 * ph.at(k + 5) + ph.at(k);
        assert_eq!(d, d_exact as f64);
    }
    assert!((ph.to_rate - 100.0).abs() < 1e-12);
}

#[test]
fn large_sums_are_stored_wide_and_exact() {
    // Partial sums up to 500 * 2^25 (beyond i32): the f64 storage, still exact.
    let codes: Vec<i64> = (0..1000)
        .map(|i| if i < 500 { 1 << 25 } else { -(1 << 25) } + (i % 3))
        .collect();
    let s = Series::from_codes(codes.clone(), 1.0, SampleKind::Increments).unwrap();
    let ph = phase(&s).unwrap();
    assert!(matches!(ph.data, PhaseData::Wide(_)));
    let mut exact = vec![0i128];
    for &c in &codes {
        exact.push(exact.last().unwrap() + c as i128);
    }
    for k in 0..980 {
        let d_exact = exact[k + 20] - 2 * exact[k + 10] + exact[k];
        assert_eq!(
            ph.at(k + 20) - 2.0 * ph.at(k + 10) + ph.at(k),
            d_exact as f64
        );
    }
}

#[test]
fn angle_and_increments_agree() {
    let inc = [1.5, -0.25, 2.0, 0.75, -1.0];
    let mut ang = vec![10.0];
    for x in inc {
        ang.push(ang.last().unwrap() + x);
    }
    let a = phase(&Series::new(ang, 2.0, SampleKind::Angle).unwrap()).unwrap();
    let b = phase(&Series::new(inc.to_vec(), 2.0, SampleKind::Increments).unwrap()).unwrap();
    for k in 0..=a.intervals() {
        assert!((a.at(k) - b.at(k)).abs() < 1e-12, "{k}");
    }
}

/// The copying running sums the in-place ones replaced (one output slot per step).
fn copied_phase(v: &[f64], kind: SampleKind) -> Vec<f64> {
    if kind == SampleKind::Angle {
        let n = v.len() - 1;
        let slope = (v[n] - v[0]) / n as f64;
        return v
            .iter()
            .enumerate()
            .map(|(k, &x)| (x - v[0]) - k as f64 * slope)
            .collect();
    }
    let mean = super::mean(v);
    let mut p = vec![0.0];
    let mut sum = Neumaier::default();
    for &x in v {
        sum.add(x - mean);
        p.push(sum.value());
    }
    p
}

#[test]
fn the_in_place_phase_is_the_phase_bit_for_bit() {
    // Floats with a large bias and a spread of magnitudes, every kind.
    let v: Vec<f64> = (0..5000)
        .map(|i| 1e3 + ((i * 7919) % 1000) as f64 * 1.37e-3 - (i % 3) as f64 * 1e-9)
        .collect();
    for kind in SampleKind::ALL {
        let s = Series::new(v.clone(), 0.01, kind)
            .unwrap()
            .with_scale(2.5)
            .unwrap();
        let (a, b) = (phase(&s).unwrap(), into_phase(s.clone()).unwrap());
        assert_eq!(a.to_rate, b.to_rate);
        let (PhaseData::Wide(a), PhaseData::Wide(b)) = (a.data, b.data) else {
            panic!("floats are summed wide");
        };
        let reference = copied_phase(&v, kind);
        assert_eq!(a.len(), b.len());
        assert_eq!(b.len(), reference.len());
        assert!(
            a.iter().zip(&b).all(|(x, y)| x.to_bits() == y.to_bits()),
            "{kind}"
        );
        assert!(
            b.iter()
                .zip(&reference)
                .all(|(x, y)| x.to_bits() == y.to_bits()),
            "{kind}"
        );
    }
}

#[test]
fn overflow_is_an_error() {
    let s = Series::from_codes(vec![i64::MAX, i64::MIN, 5], 1.0, SampleKind::Angle).unwrap();
    assert!(matches!(phase(&s), Err(SeriesError::Overflow(_))));
}
