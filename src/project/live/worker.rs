//! The worker side of live projects: the worker thread that runs the pipeline of each
//! requested project, newest request first-come, superseding a running one, and sends whole
//! results.
//!
//! Cancellation is a generation counter per project (`Arc<AtomicU64>`): a request bumps it,
//! a run remembers the value it started with ([`crate::project::Cancel`]) and stops at the
//! next check once they differ.

use std::collections::VecDeque;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::mpsc::Sender;
use std::sync::{Arc, Condvar, Mutex};
use std::time::Instant;

use super::event::LiveEvent;
use super::fingerprint::{self, Fingerprint};
use crate::project::cancel::{Cancel, RunStop};
use crate::project::file::Project;
use crate::project::pipeline::Pipeline;
use crate::project::result::RunResult;

/// One watched project: its folder, cancellation generation and what the watcher and the
/// worker know of its input files.
pub(crate) struct Slot {
    /// The folder as the caller gave it (events carry this path).
    pub dir: PathBuf,
    /// Bumped by every accepted request; running jobs compare against it.
    pub generation: Arc<AtomicU64>,
    pub state: Mutex<SlotState>,
}

#[derive(Default)]
pub(crate) struct SlotState {
    /// Content hash of the inputs of the latest run the worker started (what the watcher
    /// compares against to skip a save that changed nothing).
    pub accepted: Option<blake3::Hash>,
    /// The latest fingerprint taken (files to watch, include list for a broken model).
    pub last: Option<Fingerprint>,
}

/// State shared by the watcher, the worker and [`super::Live`].
pub(crate) struct Shared {
    pub slots: Vec<Slot>,
    queue: Mutex<VecDeque<usize>>,
    wake: Condvar,
    pub shutdown: AtomicBool,
}

impl Shared {
    pub fn new(dirs: Vec<PathBuf>) -> Self {
        Self {
            slots: dirs
                .into_iter()
                .map(|dir| Slot { dir, generation: Arc::default(), state: Mutex::default() })
                .collect(),
            queue: Mutex::new(VecDeque::new()),
            wake: Condvar::new(),
            shutdown: AtomicBool::new(false),
        }
    }

    /// Queues a run of slot `i`, superseding a running one (its token fires).
    pub fn request(&self, i: usize) {
        let mut q = self.queue.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
        self.slots[i].generation.fetch_add(1, Ordering::SeqCst);
        if !q.contains(&i) {
            q.push_back(i);
        }
        self.wake.notify_all();
    }

    /// Stops the worker (and the watcher, which polls the flag): running jobs are cancelled.
    pub fn stop(&self) {
        let _q = self.queue.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
        self.shutdown.store(true, Ordering::SeqCst);
        for s in &self.slots {
            s.generation.fetch_add(1, Ordering::SeqCst);
        }
        self.wake.notify_all();
    }

    /// The next queued slot, or `None` on shutdown.
    fn next(&self) -> Option<usize> {
        let mut q = self.queue.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
        loop {
            if self.shutdown.load(Ordering::SeqCst) {
                return None;
            }
            if let Some(i) = q.pop_front() {
                return Some(i);
            }
            q = self.wake.wait(q).unwrap_or_else(std::sync::PoisonError::into_inner);
        }
    }

    pub fn lock_state(&self, i: usize) -> std::sync::MutexGuard<'_, SlotState> {
        self.slots[i].state.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
    }
}

/// The post-processing step run on the worker thread after each successful run.
pub(crate) type Finish<S> = Box<dyn Fn(&Project, RunResult) -> S + Send>;

/// The worker loop: runs queued projects until shutdown or until nobody listens.
pub(crate) fn run_worker<S: Send + Sync + 'static>(
    shared: &Arc<Shared>,
    finish: &Finish<S>,
    events: &Sender<LiveEvent<S>>,
    disk_cache: bool,
) {
    let mut pipelines: Vec<Pipeline> = shared
        .slots
        .iter()
        .map(|_| {
            let mut p = Pipeline::new();
            p.disk_cache = disk_cache;
            p
        })
        .collect();
    while let Some(i) = shared.next() {
        let slot = &shared.slots[i];
        let cancel = Cancel::new(Arc::clone(&slot.generation));
        let t0 = Instant::now();
        let previous = shared.lock_state(i).last.clone();
        let pre = fingerprint::fingerprint(&slot.dir, previous.as_ref());
        {
            let mut st = shared.lock_state(i);
            st.accepted = Some(pre.content);
            st.last = Some(pre.clone());
        }
        let project_dir = slot.dir.clone();
        let say =
            |stage: &str| LiveEvent::Computing { project: project_dir.clone(), stage: stage.to_string() };
        if events.send(say("loading project.toml")).is_err() {
            return;
        }
        let outcome = crate::project::load(&slot.dir).map_err(RunStop::Failed).and_then(|project| {
            let tx = events.clone();
            let d = slot.dir.clone();
            pipelines[i].progress = Some(Box::new(move |m: &str| {
                let _ = tx.send(LiveEvent::Computing { project: d.clone(), stage: m.to_string() });
            }));
            let r = pipelines[i].run_cancellable(&project, None, &cancel);
            pipelines[i].progress = None;
            r.map(|r| (project, r))
        });
        if cancel.is_cancelled() {
            // Superseded: the newer request is queued and will report.
            continue;
        }
        // Inputs that moved while the run read them (a save during the run, even one that
        // ends with the same bytes): the result may mix old and new files. Run again.
        if !fingerprint::same_stamps(&pre, &slot.dir) {
            shared.request(i);
            continue;
        }
        // The model's files as its reader opened them are watched from now on (an include
        // however spelled, a link's target, one that could not be opened); one that changed
        // since the reader read it may have been missed by the watcher: run again.
        if let Some((post, changed)) =
            fingerprint::with_model_files(&slot.dir, &pre, pipelines[i].model_files())
        {
            {
                let mut st = shared.lock_state(i);
                if !changed {
                    st.accepted = Some(post.content);
                }
                st.last = Some(post);
            }
            if changed {
                shared.request(i);
                continue;
            }
        }
        let event = match outcome {
            Ok((project, r)) => {
                let timings = r.timings;
                let result = Arc::new(finish(&project, r));
                if cancel.is_cancelled() {
                    continue;
                }
                LiveEvent::Done {
                    project: slot.dir.clone(),
                    result,
                    timings,
                    elapsed_s: t0.elapsed().as_secs_f64(),
                }
            }
            Err(RunStop::Cancelled) => continue,
            Err(RunStop::Failed(e)) => LiveEvent::Failed { project: slot.dir.clone(), error: e },
        };
        if events.send(event).is_err() {
            return;
        }
    }
}
