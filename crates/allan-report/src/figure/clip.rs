//! Clipping to the plot's box: the print backends draw whatever they are given, so lines
//! and points are cut to the axes' ranges first.

/// A box `((x0, x1), (y0, y1))` in plot coordinates.
pub type Bounds = ((f64, f64), (f64, f64));

/// Whether `p` is inside `b`.
pub fn inside(p: &[f64; 2], ((x0, x1), (y0, y1)): Bounds) -> bool {
    (x0..=x1).contains(&p[0]) && (y0..=y1).contains(&p[1])
}

/// The segment `a`-`b` cut to `b` (Liang–Barsky), or `None` when it misses the box.
fn clip_segment(a: [f64; 2], b: [f64; 2], ((x0, x1), (y0, y1)): Bounds) -> Option<[[f64; 2]; 2]> {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-dx, a[0] - x0),
        (dx, x1 - a[0]),
        (-dy, a[1] - y0),
        (dy, y1 - a[1]),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    (t0 <= t1).then(|| {
        let at = |t: f64| [a[0] + t * dx, a[1] + t * dy];
        [at(t0), at(t1)]
    })
}

/// The parts of the polyline `path` inside `b`, each a polyline.
pub fn clip_polyline(path: &[[f64; 2]], b: Bounds) -> Vec<Vec<[f64; 2]>> {
    let mut parts: Vec<Vec<[f64; 2]>> = Vec::new();
    let mut open = false;
    for w in path.windows(2) {
        match clip_segment(w[0], w[1], b) {
            Some([p, q]) => {
                if !open {
                    parts.push(vec![p]);
                }
                parts.last_mut().expect("pushed above").push(q);
                // The part goes on only when the segment ends inside.
                open = q == w[1];
            }
            None => open = false,
        }
    }
    parts
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_are_cut_at_the_box() {
        let b = ((0.0, 1.0), (0.0, 1.0));
        // In, out through the right edge, back in through the top: two parts.
        let parts = clip_polyline(&[[0.5, 0.5], [1.5, 0.5], [0.5, 1.5], [0.5, 0.8]], b);
        assert_eq!(parts.len(), 3, "{parts:?}");
        assert_eq!(parts[0], vec![[0.5, 0.5], [1.0, 0.5]]);
        // The diagonal from (1.5, 0.5) to (0.5, 1.5) passes through (1, 1) only.
        assert_eq!(parts[1], vec![[1.0, 1.0], [1.0, 1.0]]);
        assert_eq!(parts[2], vec![[0.5, 1.0], [0.5, 0.8]]);
        assert!(clip_polyline(&[[2.0, 2.0], [3.0, 2.0]], b).is_empty());
        assert!(inside(&[1.0, 0.0], b) && !inside(&[1.01, 0.0], b));
    }
}
