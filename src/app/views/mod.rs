//! The views of the central panel: curves, compare, raw, stationarity and spectrum. Each reads the
//! model and gives back commands.

pub(crate) mod compare;
pub(crate) mod curves;
pub(crate) mod legend;
pub(crate) mod limits;
pub(crate) mod raw;
pub(crate) mod runs_drawn;
pub(crate) mod spectrum;
pub(crate) mod stationarity;

use allan_worker::ChannelRun;

use crate::app::model::Model;
use crate::app::model::keys::CurveId;
use crate::app::model::source::Source;

/// The chosen run of a channel with its unit, or what to say instead.
pub fn chosen(model: &Model) -> Result<(CurveId, &Source, &ChannelRun), &'static str> {
    let id = model
        .selected
        .ok_or("Choose a run of a channel in the data panel.")?;
    let s = model
        .source(id.source)
        .ok_or("The channel's unit was closed.")?;
    let ch = s
        .channel_run(id.run, id.channel)
        .ok_or("This run of the channel is still being analysed.")?;
    Ok((id, s, ch))
}
