//! The steps of followed recordings: one short job each (see
//! [`allan_worker::follow`]), kept apart from the jobs the window lists.

use allan_worker::Slot;

use super::{Jobs, Message};

impl Jobs {
    /// Reads what a followed recording (the unit of `source`) has grown by, on the worker.
    pub fn follow_step(&mut self, source: u64, follower: allan_worker::follow::SharedFollower) {
        let step = allan_worker::follow::step(follower);
        let done = move |r| Message::Followed(source, r);
        let handle = self.worker.submit(Slot::Follow(source), step, done);
        self.following.insert(handle.id, (source, handle));
    }

    /// Cancels the step of `source`'s followed recording in flight, if any.
    pub fn stop_following(&mut self, source: u64) {
        self.following.retain(|_, (s, _)| *s != source);
    }
}
