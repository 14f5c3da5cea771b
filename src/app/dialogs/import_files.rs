//! The import dialog's files: each run's row (× leaves it out), and what the dialog
//! guesses anew when the files read change (a re-read with another layout, or the first
//! file removed), keeping the user's choices for the columns that stay.

use allan_core::load::Preview;

use super::Edit;
use crate::app::model::import::mismatch;
use crate::app::model::import_carry::{carry, column_map};
use crate::app::model::import_spec::{format_limits, guess};
use crate::app::model::settings::Rate;

impl Edit {
    /// The files as read again with the layout chosen: everything guessed anew from them,
    /// the user's choices that still apply kept.
    pub(super) fn take_reread(
        &mut self,
        previews: Result<Vec<Preview>, String>,
        gyro_unit: Option<Rate>,
    ) {
        self.rereading = false;
        let v = match previews {
            Ok(v) if !v.is_empty() => v,
            Ok(_) => return self.layout_problem = Some("no file".into()),
            Err(e) => return self.layout_problem = Some(e),
        };
        self.layout_problem = None;
        self.regard(v, gyro_unit);
    }

    /// The files now read as `v`: their columns guessed anew from the first one, the user's
    /// choices for columns it shares kept (a re-read with another layout, or the first
    /// file removed: never the columns of a file no longer there).
    fn regard(&mut self, v: Vec<Preview>, gyro_unit: Option<Rate>) {
        let fresh = guess(self.spec.files.clone(), &v[0], gyro_unit);
        let map = column_map(
            &self.spec.columns,
            &self.previews[0].names,
            &fresh.columns,
            &v[0].names,
        );
        // A name still the one guessed from a file no longer first is guessed anew.
        let name_typed = self.spec.name != self.guessed.name;
        self.spec = carry(&self.spec, &self.guessed, fresh.clone(), &map);
        if !name_typed {
            self.spec.name = fresh.name.clone();
        }
        self.limits = map
            .iter()
            .zip(&self.spec.columns)
            .map(|(m, c)| match m.and_then(|j| self.limits.get(j)) {
                Some(typed) => typed.clone(),
                None => format_limits(&c.limits),
            })
            .collect();
        self.guessed = fresh;
        self.problem = mismatch(&v);
        self.previews = v;
    }

    pub(super) fn files_ui(&mut self, ui: &mut egui::Ui, gyro_unit: Option<Rate>) {
        ui.horizontal(|ui| {
            let l = ui.label("unit name");
            ui.text_edit_singleline(&mut self.spec.name)
                .labelled_by(l.id);
        });
        let mut remove = None;
        for (i, p) in self.previews.iter().enumerate() {
            ui.horizontal(|ui| {
                if self.previews.len() > 1
                    && ui
                        .small_button("×")
                        .on_hover_text("Leave this file out")
                        .clicked()
                {
                    remove = Some(i);
                }
                // A long path is cut (whole on hover), never widening the dialog.
                crate::app::widgets::elided(
                    ui,
                    format!("run {}: {} rows — {}", i + 1, p.rows, p.path.display()),
                );
            });
        }
        if let Some(i) = remove {
            let mut v = self.previews.clone();
            v.remove(i);
            self.spec.files.remove(i);
            if v[0].names == self.previews[0].names {
                self.previews = v;
                self.problem = mismatch(&self.previews);
            } else {
                self.regard(v, gyro_unit);
            }
        }
    }
}
