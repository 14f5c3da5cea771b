//! A channel's spectrum as CSV: each bin's frequency, one-sided PSD and `sqrt(S / 2)` in the
//! unit asked, after `# ` lines with the Welch settings and the white level read.

/// The CSV text of a spectrum: `freq_hz` and `psd` (unit^2 / Hz, one-sided, already in the
/// unit `unit`), after `notes` as `# ` lines.
pub fn spectrum_csv(freq_hz: &[f64], psd: &[f64], unit: &str, notes: &[String]) -> String {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record([
        "frequency_hz".to_owned(),
        format!("psd_one_sided_({unit})^2/Hz"),
        format!("sqrt_psd_over_2_({unit})/sqrt(Hz)"),
    ])
    .expect("CSV into memory");
    for (f, s) in freq_hz.iter().zip(psd) {
        w.write_record([f.to_string(), s.to_string(), (s / 2.0).sqrt().to_string()])
            .expect("CSV into memory");
    }
    let body = String::from_utf8(w.into_inner().expect("CSV into memory")).expect("UTF-8");
    super::with_comments(notes, &body)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_read_back() {
        let text = spectrum_csv(&[0.0, 0.5], &[2.0, 8.0], "deg/s", &["Welch".into()]);
        let mut lines = text.lines();
        assert_eq!(lines.next(), Some("# Welch"));
        let body = lines.collect::<Vec<_>>().join("\n");
        let mut r = csv::Reader::from_reader(body.as_bytes());
        assert_eq!(
            r.headers().unwrap().iter().collect::<Vec<_>>(),
            [
                "frequency_hz",
                "psd_one_sided_(deg/s)^2/Hz",
                "sqrt_psd_over_2_(deg/s)/sqrt(Hz)"
            ]
        );
        let rows: Vec<Vec<f64>> = r
            .records()
            .map(|rec| rec.unwrap().iter().map(|x| x.parse().unwrap()).collect())
            .collect();
        assert_eq!(rows, [vec![0.0, 2.0, 1.0], vec![0.5, 8.0, 2.0]]);
    }
}
