//! [`Progress`]: counting the matches of a run and cancelling it from another thread.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// Progress of a running [`landmark`](super::landmark) call, shared with another thread: matches
/// done, and a flag that cancels the run.
#[derive(Debug, Default)]
pub struct Progress {
    done: AtomicUsize,
    total: AtomicUsize,
    cancel: AtomicBool,
}

impl Progress {
    /// A fresh counter.
    pub fn new() -> Progress {
        Progress::default()
    }
    /// `(matches done, matches planned so far)`. The total is 0 until the run has started and
    /// grows when a [`Reference::Sampled`](super::Reference::Sampled) search adds a round; each
    /// final transfer counts as one match.
    pub fn get(&self) -> (usize, usize) {
        (
            self.done.load(Ordering::Relaxed),
            self.total.load(Ordering::Relaxed),
        )
    }
    /// Counts `n` more matches done (for [`Runner`](super::Runner)s that finish blocks elsewhere).
    pub fn advance(&self, n: usize) {
        self.done.fetch_add(n, Ordering::Relaxed);
    }
    /// Asks the run to stop; [`landmark`](super::landmark) then returns
    /// [`Error::Cancelled`](crate::Error::Cancelled).
    pub fn cancel(&self) {
        self.cancel.store(true, Ordering::Relaxed);
    }
    /// Whether [`Progress::cancel`] was called.
    pub fn cancelled(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }
    pub(super) fn plan(&self, n: usize) {
        self.total.fetch_add(n, Ordering::Relaxed);
    }
}
