//! The preprocessing steps as fields, typed as the CLI's flags take them (`10min`,
//! `mad:6`): the form of the Preprocessing panel and of the import dialog.

use allan_core::preprocess::{Detrend, GapMode, StepsText};

/// The fields as typed.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct StepsForm {
    trim_start: String,
    trim_end: String,
    outliers: String,
    detrend: Option<Detrend>,
    average: String,
    gaps: Option<GapMode>,
    temp_comp: bool,
}

impl StepsForm {
    /// The fields filled from `s`.
    pub fn of(s: &StepsText) -> Self {
        let text = |v: &Option<String>| v.clone().unwrap_or_default();
        Self {
            trim_start: text(&s.trim_start),
            trim_end: text(&s.trim_end),
            outliers: text(&s.outliers),
            detrend: s.detrend.as_deref().and_then(|d| d.parse().ok()),
            average: s.average.map(|a| a.to_string()).unwrap_or_default(),
            gaps: s.gaps.as_deref().and_then(|g| g.parse().ok()),
            temp_comp: s.temp_comp.is_some(),
        }
    }

    /// The steps typed, checked as a unit file's would be (the first that does not read).
    pub fn steps(&self) -> Result<StepsText, String> {
        let text = |v: &str| (!v.trim().is_empty()).then(|| v.trim().to_owned());
        let average = match self.average.trim() {
            "" => None,
            a => Some(
                a.parse::<usize>()
                    .map_err(|_| format!("average = {a}: give a whole number of samples"))?,
            ),
        };
        let s = StepsText {
            trim_start: text(&self.trim_start),
            trim_end: text(&self.trim_end),
            outliers: text(&self.outliers),
            detrend: self.detrend.map(|d| d.to_string()),
            average,
            gaps: self.gaps.map(|g| g.to_string()),
            temp_comp: self.temp_comp.then(|| "linear".to_owned()),
        };
        s.steps()?;
        Ok(s)
    }

    /// The fields, labelled, in a grid (`salt` tells grids of several units apart).
    pub fn ui(&mut self, ui: &mut egui::Ui, salt: impl std::hash::Hash + std::fmt::Debug + Copy) {
        egui::Grid::new(("steps", salt))
            .num_columns(2)
            .min_col_width(86.0)
            .spacing([6.0, 3.0])
            .show(ui, |ui| self.rows(ui, salt));
    }

    fn rows(&mut self, ui: &mut egui::Ui, salt: impl std::hash::Hash + std::fmt::Debug + Copy) {
        let label = |ui: &mut egui::Ui, text: &str| {
            ui.add(egui::Label::new(text).wrap_mode(egui::TextWrapMode::Extend))
        };
        let field = |ui: &mut egui::Ui, name: &str, v: &mut String, hint: &str, tip: &str| {
            let l = label(ui, name);
            ui.add(
                egui::TextEdit::singleline(v)
                    .hint_text(hint)
                    .desired_width(100.0),
            )
            .labelled_by(l.id)
            .on_hover_text(tip);
            ui.end_row();
        };
        field(
            ui,
            "trim start",
            &mut self.trim_start,
            "e.g. 10min",
            "Drop the start of each run: a time (600s, 10min, 1.5h) or samples (5000samples). Right-drag on the raw view to choose the part kept. Empty: no trim (a unit file's is taken out).",
        );
        field(
            ui,
            "trim end",
            &mut self.trim_end,
            "e.g. 600s",
            "Drop the end of each run, as trim start.",
        );
        field(
            ui,
            "outliers",
            &mut self.outliers,
            "e.g. mad:6",
            "mad:FACTOR[:WINDOW]: a sample further than FACTOR × 1.4826 MAD from its window's median (WINDOW samples, default 1000) is replaced by that median; mad:6:split leaves it out and splits the run there (no difference across it).",
        );
        label(ui, "drift");
        egui::ComboBox::from_id_salt(("drift", salt))
            .selected_text(self.detrend.map_or("kept".to_owned(), |d| d.to_string()))
            .show_ui(ui, |ui| {
                ui.selectable_value(&mut self.detrend, None, "kept");
                ui.selectable_value(&mut self.detrend, Some(Detrend::Linear), "linear");
                ui.selectable_value(&mut self.detrend, Some(Detrend::Quadratic), "quadratic");
            })
            .response
            .on_hover_text("Remove the least-squares line or parabola of the rate (a linear drift is what R would show: R then reads only what is left).");
        ui.end_row();
        field(
            ui,
            "average",
            &mut self.average,
            "N samples",
            "Average groups of N samples: the interval becomes N dt.",
        );
        label(ui, "gaps");
        egui::ComboBox::from_id_salt(("gaps", salt))
            .selected_text(self.gaps.map_or("refused".to_owned(), |g| g.to_string()))
            .show_ui(ui, |ui| {
                ui.selectable_value(&mut self.gaps, None, "refused");
                ui.selectable_value(&mut self.gaps, Some(GapMode::Split), "split");
                ui.selectable_value(&mut self.gaps, Some(GapMode::Fill), "fill");
            })
            .response
            .on_hover_text("Gaps in the time column: split (the segments' sums pooled, no difference across a gap) or fill (the line between the means on each side, counted). Refused: a gap is an error unless the unit ignores gaps.");
        ui.end_row();
        label(ui, "temperature");
        ui.checkbox(&mut self.temp_comp, "compensate")
            .on_hover_text("rate − k (T − T0): k the fitted slope of the rate on the temperature column, T0 its mean (both logged).");
        ui.end_row();
    }
}
