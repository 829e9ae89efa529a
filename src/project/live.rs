//! Live projects: a watcher and a worker for a set of project folders, feeding one channel of
//! [`LiveEvent`]s (the workbench's and `deckspec watch`'s engine).
//!
//! # Event sequence (per project)
//! Each run sends one or more [`LiveEvent::Computing`] (stage names, for a spinner), then
//! exactly one [`LiveEvent::Done`] or [`LiveEvent::Failed`] — unless a newer request
//! superseded it, in which case the newer run's `Computing` events follow and *its* `Done`
//! or `Failed` closes the sequence. So: after any `Computing`, a `Done` or `Failed` for that
//! project always comes. The first run of every project starts at once.
//!
//! A `Failed` never carries or replaces results: the consumer keeps the last `Done` result
//! and shows it as stale (with the error, which names `file:line:col` where known) until the
//! next `Done`. [`LiveEvent::Notice`]s (polling fallback, unreadable folders, a cache rebuilt)
//! are informational and never end a sequence.
//!
//! Threads: one watcher thread (events or polling, see [`watch`]) and one worker
//! thread running the projects one at a time (each keeps its own [`super::Pipeline`] and its
//! caches). The `finish` step runs on the worker thread, so whatever the consumer derives from
//! a [`RunResult`] (figures, a snapshot for the TUI) is built there, not in its draw path.
//! Dropping the [`Live`] stops both threads (a running job stops at its next check).

pub mod event;
pub mod fingerprint;
pub mod watch;
pub mod worker;

use std::marker::PhantomData;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::mpsc::Sender;
use std::thread::JoinHandle;
use std::time::Duration;

use super::file::Project;
use super::result::RunResult;
pub use event::LiveEvent;
use watch::WatchOptions;
use worker::Shared;

/// Settings of a [`Live`] set.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LiveOptions {
    pub watch: WatchOptions,
    /// Use the on-disk mode cache (`<project>/.deckspec/`).
    pub disk_cache: bool,
}

impl Default for LiveOptions {
    fn default() -> Self {
        Self { watch: WatchOptions::default(), disk_cache: true }
    }
}

impl LiveOptions {
    /// Default options with a given debounce interval.
    pub fn with_debounce(debounce: Duration) -> Self {
        Self { watch: WatchOptions { debounce, ..WatchOptions::default() }, ..Self::default() }
    }
}

/// A watcher and a worker for a set of project folders (see the module docs).
pub struct Live<S> {
    shared: Arc<Shared>,
    threads: Vec<JoinHandle<()>>,
    _result: PhantomData<fn() -> S>,
}

impl<S: Send + Sync + 'static> Live<S> {
    /// Starts watching `dirs` with default options (debounce 200 ms, events, disk cache) and
    /// runs every project once.
    pub fn start(
        dirs: Vec<PathBuf>,
        finish: impl Fn(&Project, RunResult) -> S + Send + 'static,
        events: Sender<LiveEvent<S>>,
    ) -> Self {
        Self::start_with(dirs, LiveOptions::default(), finish, events)
    }

    /// [`Live::start`] with options.
    pub fn start_with(
        dirs: Vec<PathBuf>,
        opts: LiveOptions,
        finish: impl Fn(&Project, RunResult) -> S + Send + 'static,
        events: Sender<LiveEvent<S>>,
    ) -> Self {
        let shared = Arc::new(Shared::new(dirs));
        // The first fingerprint gives the watcher its file list before the first run ends.
        for i in 0..shared.slots.len() {
            let fp = fingerprint::fingerprint(&shared.slots[i].dir, None);
            shared.lock_state(i).last = Some(fp);
            shared.request(i);
        }
        let finish: worker::Finish<S> = Box::new(finish);
        let mut threads = Vec::new();
        let (s, tx) = (Arc::clone(&shared), events.clone());
        threads.push(
            std::thread::Builder::new()
                .name("deckspec-worker".into())
                .spawn(move || worker::run_worker(&s, &finish, &tx, opts.disk_cache))
                .expect("spawn the worker thread"),
        );
        let s = Arc::clone(&shared);
        threads.push(
            std::thread::Builder::new()
                .name("deckspec-watcher".into())
                .spawn(move || {
                    let notice = |project, message| {
                        let _ = events.send(LiveEvent::Notice { project, message });
                    };
                    watch::run_watcher(&s, opts.watch, &notice);
                })
                .expect("spawn the watcher thread"),
        );
        Self { shared, threads, _result: PhantomData }
    }

    /// Recompute `dir` now (e.g. after an edit made by the program itself), superseding a
    /// running job of that project. Unknown folders are ignored; returns whether `dir` is
    /// one of the watched projects.
    pub fn request(&self, dir: &Path) -> bool {
        match self.index(dir) {
            Some(i) => {
                self.shared.request(i);
                true
            }
            None => false,
        }
    }

    /// The project folders, as given to [`Live::start`].
    pub fn projects(&self) -> Vec<PathBuf> {
        self.shared.slots.iter().map(|s| s.dir.clone()).collect()
    }

    /// Stops the threads without waiting for them (a running eigen solve is not
    /// interruptible): for a process about to exit.
    pub fn detach(mut self) {
        self.shared.stop();
        self.threads.clear();
    }

    fn index(&self, dir: &Path) -> Option<usize> {
        let slots = &self.shared.slots;
        slots.iter().position(|s| s.dir == dir).or_else(|| {
            let c = dir.canonicalize().ok()?;
            slots.iter().position(|s| s.dir.canonicalize().is_ok_and(|d| d == c))
        })
    }
}

impl<S> Drop for Live<S> {
    fn drop(&mut self) {
        self.shared.stop();
        for t in self.threads.drain(..) {
            let _ = t.join();
        }
    }
}
