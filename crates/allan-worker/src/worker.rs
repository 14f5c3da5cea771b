//! The job runner: a rayon pool, a bounded event channel of the caller's messages, cancel
//! flags and slots.

use std::any::Any;
use std::collections::HashMap;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, SyncSender, sync_channel};
use std::sync::{Arc, Mutex, PoisonError};

use crate::error::WorkerError;

/// Identifies a job; ids increase in submission order.
pub type JobId = u64;

/// What a job is for. A newer job in the same slot supersedes the older one; jobs that
/// must all run get slots of their own (a count in the variant).
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum Slot {
    /// Loading (and analysing) a source; each load has its own slot.
    Load(u64),
    /// Listing the topics of bags for the bag dialog; each list its own.
    Topics(u64),
    /// Previewing files for the import dialog; each request its own.
    Preview(u64),
    /// The import dialog's re-read with the layout the user chose: the newest only.
    Reread,
    /// Fitting one curve: (source, run, channel).
    Fit(u64, usize, usize),
    /// The bootstrap uncertainties of a source's table.
    Bootstrap(u64),
    /// The spectra of a source's channels.
    Spectra(u64),
    /// The stationarity of the channel looked at: the newest only.
    Stationarity,
    /// A file the window exports (each its own).
    Export(u64),
    /// A step of a followed recording: (source).
    Follow(u64),
}

/// What comes back from the worker. `M` is the caller's message type: each job's
/// result (and its parts) reach the caller as the `M` it asked for at submission, so
/// a result can never be taken for another job's.
#[derive(Debug)]
pub enum Event<M> {
    /// A job started a stage or moved on in it (`fraction` in 0..=1). Progress events are
    /// dropped rather than block a job when the channel is full, and do not call the
    /// wake-up callback: a loader reports many, and a window redrawn for each took the
    /// cores from the analysis. A caller that shows progress draws it on its own clock
    /// (the window's busy indicator repaints at 10 Hz while a job runs).
    Progress {
        job: JobId,
        stage: String,
        fraction: f32,
    },
    /// A part of the result ahead of the rest (an opened unit's channels as each is
    /// analysed); the job goes on. Never dropped.
    Partial { job: JobId, message: M },
    /// The job ended with a result or an error (a panic is [`WorkerError::Panic`]).
    Done { job: JobId, slot: Slot, message: M },
    /// The job stopped because its handle was dropped or a newer job took its slot.
    Cancelled { job: JobId, slot: Slot },
}

impl<M> Event<M> {
    pub fn job(&self) -> JobId {
        match self {
            Self::Progress { job, .. }
            | Self::Partial { job, .. }
            | Self::Done { job, .. }
            | Self::Cancelled { job, .. } => *job,
        }
    }
}

type Wake = Arc<dyn Fn() + Send + Sync>;

/// Sends a job's progress (stage, fraction) to the caller.
type ProgressSink = Box<dyn Fn(&str, f32) + Send + Sync>;

/// The parts of a job that hands none back: no value of it exists.
#[derive(Debug)]
pub enum NoParts {}

/// What a running job sees: its cancel flag, a way to report progress, and (for a job
/// with parts `P`) a way to hand parts of its result back early.
pub struct Context<P = NoParts> {
    cancel: Arc<AtomicBool>,
    progress: ProgressSink,
    partial: Box<dyn Fn(P) + Send + Sync>,
}

impl<P> Context<P> {
    /// Whether the job should stop.
    pub fn cancelled(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }

    /// The cancel flag, for the loaders' own progress hooks.
    pub fn cancel_flag(&self) -> &AtomicBool {
        &self.cancel
    }

    /// Hands back a part of the result now (waiting for room in the channel); nothing
    /// once the job is cancelled.
    pub fn partial(&self, part: P) {
        if !self.cancelled() {
            (self.partial)(part);
        }
    }

    /// Reports `stage` at `fraction` (0..=1); dropped if the channel is full.
    pub fn progress(&self, stage: &str, fraction: f32) {
        (self.progress)(stage, fraction.clamp(0.0, 1.0));
    }
}

fn wake(w: &Mutex<Option<Wake>>) {
    let f = w.lock().unwrap_or_else(PoisonError::into_inner).clone();
    if let Some(f) = f {
        f();
    }
}

/// A running job; dropping it cancels the job.
#[derive(Debug)]
pub struct JobHandle {
    pub id: JobId,
    cancel: Arc<AtomicBool>,
}

impl JobHandle {
    pub fn cancel(&self) {
        self.cancel.store(true, Ordering::Relaxed);
    }
}

impl Drop for JobHandle {
    fn drop(&mut self) {
        self.cancel();
    }
}

/// The newest job of each slot and its cancel flag.
type Slots = Arc<Mutex<HashMap<Slot, (JobId, Arc<AtomicBool>)>>>;

/// Runs jobs on its own rayon pool and hands back their events, with results as the
/// caller's messages `M`.
pub struct Worker<M> {
    pool: Arc<rayon::ThreadPool>,
    tx: SyncSender<Event<M>>,
    rx: Receiver<Event<M>>,
    wake: Arc<Mutex<Option<Wake>>>,
    slots: Slots,
    next: JobId,
}

impl<M: Send + 'static> Worker<M> {
    /// A worker with `threads` threads (0: one per core) and room for `capacity` events.
    pub fn new(threads: usize, capacity: usize) -> Self {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .thread_name(|i| format!("allan-worker-{i}"))
            .build()
            .expect("a thread pool (the OS refused threads)");
        let (tx, rx) = sync_channel(capacity.max(1));
        Self {
            pool: Arc::new(pool),
            tx,
            rx,
            wake: Arc::new(Mutex::new(None)),
            slots: Arc::default(),
            next: 1,
        }
    }

    /// Called after every event is sent (the GUI passes `request_repaint`).
    pub fn set_wake(&self, f: impl Fn() + Send + Sync + 'static) {
        *self.wake.lock().unwrap_or_else(PoisonError::into_inner) = Some(Arc::new(f));
    }

    /// Starts `job` in `slot`, superseding the slot's older job; its result comes back as
    /// the message `done` makes of it.
    pub fn submit<T: 'static>(
        &mut self,
        slot: Slot,
        job: impl FnOnce(&Context) -> Result<T, WorkerError> + Send + 'static,
        done: impl FnOnce(Result<T, WorkerError>) -> M + Send + 'static,
    ) -> JobHandle {
        self.submit_in_parts(slot, job, |never: NoParts| match never {}, done)
    }

    /// As [`Worker::submit`], for a job that hands back parts of its result as it goes:
    /// each comes back as the message `part` makes of it.
    pub fn submit_in_parts<T: 'static, P: 'static>(
        &mut self,
        slot: Slot,
        job: impl FnOnce(&Context<P>) -> Result<T, WorkerError> + Send + 'static,
        part: impl Fn(P) -> M + Send + Sync + 'static,
        done: impl FnOnce(Result<T, WorkerError>) -> M + Send + 'static,
    ) -> JobHandle {
        let id = self.next;
        self.next += 1;
        let cancel = Arc::new(AtomicBool::new(false));
        if let Some((_, old)) = self
            .slots
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .insert(slot.clone(), (id, cancel.clone()))
        {
            old.store(true, Ordering::Relaxed);
        }
        let tx = self.tx.clone();
        let progress = move |stage: &str, fraction: f32| {
            let e = Event::Progress {
                job: id,
                stage: stage.to_owned(),
                fraction,
            };
            // Dropped when the channel is full; never a wake-up (see `Event::Progress`).
            let _ = tx.try_send(e);
        };
        let (tx, wake_fn) = (self.tx.clone(), self.wake.clone());
        let partial = move |p: P| {
            let e = Event::Partial {
                job: id,
                message: part(p),
            };
            if tx.send(e).is_ok() {
                wake(&wake_fn);
            }
        };
        let ctx = Context {
            cancel: cancel.clone(),
            progress: Box::new(progress),
            partial: Box::new(partial),
        };
        let (slots, tx, wake_fn) = (self.slots.clone(), self.tx.clone(), self.wake.clone());
        self.pool.spawn(move || {
            let result = if ctx.cancelled() {
                None
            } else {
                Some(catch_unwind(AssertUnwindSafe(|| job(&ctx))))
            };
            // Only the newest job of a slot reports; an older one ends silently.
            let newest = {
                let mut s = slots.lock().unwrap_or_else(PoisonError::into_inner);
                let newest = s.get(&slot).is_some_and(|(j, _)| *j == id);
                if newest {
                    s.remove(&slot);
                }
                newest
            };
            if !newest {
                return;
            }
            let result = match result {
                _ if ctx.cancelled() => None,
                None | Some(Ok(Err(WorkerError::Cancelled))) => None,
                Some(Ok(r)) => Some(r),
                Some(Err(panic)) => Some(Err(WorkerError::Panic(panic_message(panic.as_ref())))),
            };
            let event = match result {
                None => Event::Cancelled { job: id, slot },
                Some(r) => Event::Done {
                    job: id,
                    slot,
                    message: done(r),
                },
            };
            // The receiver gone means the app is closing: nothing to tell.
            if tx.send(event).is_ok() {
                wake(&wake_fn);
            }
        });
        JobHandle { id, cancel }
    }

    /// The next event that has arrived, without waiting.
    pub fn try_next(&self) -> Option<Event<M>> {
        self.rx.try_recv().ok()
    }

    /// The next event, waiting at most `timeout` (for tests and the command line).
    pub fn wait(&self, timeout: std::time::Duration) -> Option<Event<M>> {
        self.rx.recv_timeout(timeout).ok()
    }
}

fn panic_message(p: &(dyn Any + Send)) -> String {
    p.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "a job panicked".into())
}
