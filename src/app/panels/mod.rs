//! The panels around the views: the fit controls, the data tree, the results table, the
//! menu bar and the status line. Each reads the model and gives back commands.

pub(crate) mod data;
pub(crate) mod fit_panel;
pub(crate) mod follow;
pub(crate) mod left_out;
pub(crate) mod menu;
pub(crate) mod preprocess;
pub(crate) mod results;
pub(crate) mod results_state;
pub(crate) mod status;
pub(crate) mod steps_form;
