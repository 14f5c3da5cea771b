//! Placing labels on a plot so that they print over neither each other nor the data: each
//! label offers candidate places in order of preference, and takes the first that stays in
//! the plot and clear of the labels already placed — off the data points too, where it can.

use emath::{Pos2, Rect, Vec2};

/// Label size estimate for `egui_plot`'s text (the body font): width per character, height.
pub fn text_size(text: &str) -> Vec2 {
    Vec2::new(7.0 * text.chars().count() as f32 + 4.0, 16.0)
}

/// The labels placed so far on one plot, and what they must keep clear of.
pub struct Placer {
    area: Rect,
    /// Never covered: the measured points.
    points: Vec<Pos2>,
    /// Kept clear of where possible: the fitted lines.
    lines: Vec<Pos2>,
    placed: Vec<Rect>,
}

impl Placer {
    /// Labels inside `area` (screen points), never over `points`, off `lines` if possible.
    pub fn new(area: Rect, mut points: Vec<Pos2>, mut lines: Vec<Pos2>) -> Self {
        // Sorted by x, so that a rectangle looks only at those in its columns.
        points.sort_by(|a, b| a.x.total_cmp(&b.x));
        lines.sort_by(|a, b| a.x.total_cmp(&b.x));
        Self {
            area: area.shrink(2.0),
            points,
            lines,
            placed: Vec::new(),
        }
    }

    /// The rectangle for a label of `size` centred on the first of `centres` that fits
    /// clear of labels, points and lines, else of labels and points; `None` when none fits
    /// (the caller lists the value elsewhere).
    pub fn place(&mut self, size: Vec2, centres: &[Pos2]) -> Option<Rect> {
        let clear = |r: &Rect, set: &[Pos2]| {
            let r = r.expand(3.0);
            let from = set.partition_point(|p| p.x < r.min.x);
            !set[from..]
                .iter()
                .take_while(|p| p.x <= r.max.x)
                .any(|&o| r.contains(o))
        };
        let fits = |r: &Rect, lines: bool| {
            self.area.contains_rect(*r)
                && !self.placed.iter().any(|p| p.intersects(*r))
                && clear(r, &self.points)
                && (!lines || clear(r, &self.lines))
        };
        let rects: Vec<Rect> = centres
            .iter()
            .map(|&c| Rect::from_center_size(c, size))
            .collect();
        let chosen = rects
            .iter()
            .find(|r| fits(r, true))
            .or_else(|| rects.iter().find(|r| fits(r, false)))
            .copied()?;
        self.placed.push(chosen);
        Some(chosen)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_never_overlap_and_avoid_points() {
        let area = Rect::from_min_size(Pos2::ZERO, Vec2::new(400.0, 300.0));
        let mut p = Placer::new(
            area,
            vec![Pos2::new(100.0, 100.0)],
            vec![Pos2::new(300.0, 140.0)],
        );
        let size = text_size("K (+1)");
        let same = [
            Pos2::new(300.0, 50.0),
            Pos2::new(300.0, 80.0),
            Pos2::new(300.0, 110.0),
        ];
        let a = p.place(size, &same).unwrap();
        let b = p.place(size, &same).unwrap();
        assert!(!a.intersects(b), "{a:?} {b:?}");
        // The point at (100, 100) is avoided when another place is offered.
        let c = p
            .place(size, &[Pos2::new(100.0, 100.0), Pos2::new(100.0, 200.0)])
            .unwrap();
        assert_eq!(c.center(), Pos2::new(100.0, 200.0));
        // A point is never covered, even when no other place is offered.
        assert!(p.place(size, &[Pos2::new(100.0, 100.0)]).is_none());
        // A line is avoided when it can be, covered when it cannot.
        let d = p
            .place(size, &[Pos2::new(300.0, 140.0), Pos2::new(300.0, 250.0)])
            .unwrap();
        assert_eq!(d.center(), Pos2::new(300.0, 250.0));
        assert!(p.place(size, &[Pos2::new(200.0, 140.0 - 3.0)]).is_some());
        // Nothing fits outside the plot.
        assert!(p.place(size, &[Pos2::new(-50.0, 10.0)]).is_none());
    }
}
