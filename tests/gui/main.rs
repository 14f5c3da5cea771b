//! The window's tests in one binary (one link of the GUI stack): the model, panels and
//! dialogs driven through egui_kittest, without a display.

#[path = "../common/mod.rs"]
mod common;

mod arrival;
mod bag_window;
mod cancel;
mod exports;
mod fixtures;
mod follow;
mod import;
mod import_dialog;
mod import_steps;
mod layout;
mod plot_tools;
mod preprocess;
mod provenance;
mod results;
mod session_props;
mod spectrum;
mod studio;
