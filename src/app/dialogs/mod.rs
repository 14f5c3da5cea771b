//! The windows over the main one: the import and bag dialogs, the file dialogs (the
//! desktop's, or the in-app one) and the recording planner.

pub(crate) mod bag_dialog;
pub(crate) mod browser;
pub(crate) mod desktop;
pub(crate) mod import_dialog;
pub(crate) mod import_interval;
pub(crate) mod import_table;
pub(crate) mod planner;
