//! The stationarity job of the channel looked at (the stationarity view asks for it).

use allan_worker::Slot;

use super::{JobKind, Jobs, Message};
use crate::app::model::keys::CurveId;
use crate::app::model::source::Source;

impl Jobs {
    /// Computes the stationarity of curve `id` of `s` unless it is there or on its way;
    /// one at a time (the newest replaces the one before).
    pub fn stationarity(&mut self, s: &Source, id: CurveId) {
        let Some(channel) = s.channel_run(id.run, id.channel) else {
            return;
        };
        let running = self
            .running
            .values()
            .any(|j| j.kind == JobKind::Stationarity(id));
        if channel.stationarity.get().is_some() || running {
            return;
        }
        let Some(dt_s) = s.unit.runs.get(id.run).map(|r| r.dt_s) else {
            return;
        };
        let job = allan_worker::jobs::stationarity(channel.clone(), dt_s, s.unit.spec.input);
        let done = move |r| Message::Stationarity(id, r);
        let handle = self.worker.submit(Slot::Stationarity, job, done);
        self.track(handle, JobKind::Stationarity(id), "stationarity");
    }
}
