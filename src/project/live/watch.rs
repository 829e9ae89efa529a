//! Watching project folders: which files a project reads (its fingerprint), and the watcher
//! thread that turns file-system events (or, without events, polling) into run requests.
//!
//! Design (VERIFICATION.md B19):
//! - The **folders** holding the watched files are watched (non-recursively), never the
//!   files: an editor's atomic save (write a temporary file, rename it over the original)
//!   replaces the inode, and a deleted file can come back; the folder watch sees both.
//!   Events are matched by path against the project's files: `project.toml`, every file it
//!   names ([`Project::referenced_files`]) and every file the model's reader opened or tried
//!   to open in the last run (`stage::parse::ModelFiles`, recorded by the worker with
//!   [`with_model_files`]): the same list that keyed and fed the parse, whatever the include
//!   spelling, and kept when the model breaks. A new include is watched from the run that
//!   first read it. A file reached through a symbolic link is watched at its target too (an
//!   edit of the target does not touch the link's folder). Anything else in the folder — the
//!   project's own `.deckspec/` cache (a sub-folder, not watched), exports, editor swap
//!   files — is ignored. Only regular files are read (a FIFO would block the watcher).
//!   Events that come before a folder is watched are lost, so a project is checked by
//!   content once its watches are set: at the watcher's first look at it (a first run can
//!   end before the thread watches anything) and whenever its list grows.
//! - **Debounce**: one quiet period for the whole watcher. Every relevant event restarts it;
//!   when no relevant event came for `debounce`, each project touched is checked once. A
//!   burst of saves closer together than `debounce` is one check, whatever files it hits.
//! - **Content, not events, decides**: the check hashes the project's files (blake3 of each
//!   path and its bytes, or of its read error) and requests a run only when the hash differs
//!   from the inputs of the run last started. A `touch`, a save without change or an editor
//!   opening the file recomputes nothing. A missing, unreadable (permissions) or half-written
//!   file gives a different hash, so the run reports the error; the good save that follows
//!   gives a run that recovers.
//! - **Polling fallback**: when the platform watcher cannot start or a folder cannot be
//!   watched (inotify limits, permissions, some network file systems), or when asked, the
//!   watcher polls: every `poll_interval` it compares each file's [`FileStamp`]
//!   (modification and status-change times, length, permission bits, owner, inode), and
//!   hashes the contents when one moved — or while the file's times are within
//!   [`RACY_WINDOW`] of the last hashing: on a file system that keeps whole seconds, a save
//!   or a `chmod` in the same second as the one before moves no time, and only the contents
//!   (or the read error) tell. A notice says the watcher polls.
//! - **Folders deleted and restored**: a watched folder that disappears or is replaced (its
//!   device and inode differ) loses its watch with its inode; the watcher drops it, tries it
//!   again at every tick until it exists, re-arms it and checks its projects (what was written
//!   before the new watch has no events). Paths are absolute with their longest existing
//!   ancestor canonical ([`event_path`]), so a project folder given by an absolute or a
//!   relative path is matched the same before and after.

use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::Ordering;
use std::sync::mpsc::{self, RecvTimeoutError};
use std::time::{Duration, Instant, SystemTime};

use notify::{EventKind, RecursiveMode, Watcher as _};

use super::fingerprint::{Stamp, fingerprint, stamp};
use super::worker::Shared;

/// Watcher settings.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct WatchOptions {
    /// Quiet period after the last relevant event before the files are checked.
    pub debounce: Duration,
    /// Poll instead of using file-system events.
    pub poll: bool,
    /// Polling period (when polling).
    pub poll_interval: Duration,
}

impl Default for WatchOptions {
    fn default() -> Self {
        Self { debounce: Duration::from_millis(200), poll: false, poll_interval: Duration::from_secs(1) }
    }
}

/// Whether an event kind can change a file's contents or presence (opening and reading a
/// file, which the watcher itself does, cannot).
fn changes(kind: EventKind) -> bool {
    use notify::event::{AccessKind, AccessMode};
    match kind {
        EventKind::Access(AccessKind::Close(AccessMode::Write))
        | EventKind::Any
        | EventKind::Create(_)
        | EventKind::Modify(_)
        | EventKind::Remove(_)
        | EventKind::Other => true,
        EventKind::Access(_) => false,
    }
}

/// Checks project `i`: fingerprint, and a run request when the contents differ from the
/// inputs of the run last started. Returns the fingerprint's stamps (each taken before its
/// file was read, so a change during the check shows as a moved stamp at the next poll) and
/// whether any of them is racy ([`FileStamp::racy`]): then the next poll hashes again.
fn check(shared: &Shared, i: usize) -> (Vec<Stamp>, bool) {
    let previous = shared.lock_state(i).last.clone();
    let hashed_at = SystemTime::now();
    let fp = fingerprint(&shared.slots[i].dir, previous.as_ref());
    let stamps = fp.stamps.clone();
    let racy = stamps.iter().flatten().any(|s| s.racy(hashed_at));
    let changed = {
        let mut st = shared.lock_state(i);
        let changed = st.accepted != Some(fp.content);
        st.last = Some(fp);
        changed
    };
    if changed {
        shared.request(i);
    }
    (stamps, racy)
}

/// Identity of a folder (device, inode), to see it deleted and re-created under one name.
fn folder_id(path: &Path) -> Option<(u64, u64)> {
    let m = std::fs::metadata(path).ok().filter(std::fs::Metadata::is_dir)?;
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt as _;
        Some((m.dev(), m.ino()))
    }
    #[cfg(not(unix))]
    {
        let _ = m;
        Some((0, 0))
    }
}

/// The watcher thread: runs until `shared` shuts down.
pub(crate) fn run_watcher(
    shared: &Arc<Shared>,
    opts: WatchOptions,
    notice: &dyn Fn(Option<PathBuf>, String),
) {
    let (tx, rx) = mpsc::channel::<notify::Result<notify::Event>>();
    let mut poll = opts.poll;
    let mut watcher = None;
    if poll {
        notice(
            None,
            format!("polling every {:.1} s (file-system events off)", opts.poll_interval.as_secs_f64()),
        );
    } else {
        match notify::recommended_watcher(move |e| {
            let _ = tx.send(e);
        }) {
            Ok(w) => watcher = Some(w),
            Err(e) => {
                notice(
                    None,
                    format!(
                        "file-system events unavailable ({e}); polling every {:.1} s instead",
                        opts.poll_interval.as_secs_f64()
                    ),
                );
                poll = true;
            }
        }
    }
    // Watched folders with their identity when the watch was set: a folder deleted (its
    // watch is gone with its inode) or replaced is re-armed, and a missing one is tried
    // again at every tick until it exists, so a project folder deleted and restored is
    // watched again (and checked: its files came back).
    let mut watched: HashMap<PathBuf, Option<(u64, u64)>> = HashMap::new();
    let mut failed: HashSet<PathBuf> = HashSet::new();
    let mut rearm: HashSet<PathBuf> = HashSet::new();
    // Which files of which project, by event path.
    let mut owners: HashMap<PathBuf, Vec<usize>> = HashMap::new();
    let mut dirty: HashSet<usize> = HashSet::new();
    let mut deadline: Option<Instant> = None;
    let mut next_poll = Instant::now() + opts.poll_interval;
    let mut poll_stamps: Vec<Option<Vec<Stamp>>> = vec![None; shared.slots.len()];
    let mut racy: Vec<bool> = vec![false; shared.slots.len()];
    // Each project's file list as the event filter last knew it.
    let mut known: Vec<Option<Vec<PathBuf>>> = vec![None; shared.slots.len()];
    // Projects to check by content, once a run has taken its inputs (see below).
    let mut verify: HashSet<usize> = HashSet::new();
    let tick = Duration::from_millis(100);
    loop {
        if shared.shutdown.load(Ordering::SeqCst) {
            return;
        }
        // A watched folder deleted or replaced: drop its watch (re-armed below) and check its
        // projects after the quiet period.
        if let Some(w) = watcher.as_mut() {
            let gone: Vec<PathBuf> =
                watched.iter().filter(|(p, id)| folder_id(p) != **id).map(|(p, _)| p.clone()).collect();
            for p in gone {
                let _ = w.unwatch(&p);
                watched.remove(&p);
                rearm.insert(p.clone());
                for i in 0..shared.slots.len() {
                    if shared
                        .lock_state(i)
                        .last
                        .as_ref()
                        .is_some_and(|f| f.files.iter().any(|f| f.parent() == Some(&p)))
                    {
                        dirty.insert(i);
                        deadline = Some(Instant::now() + opts.debounce);
                    }
                }
            }
        }
        // Keep the watch list and the event filter in step with the projects' files.
        owners.clear();
        for i in 0..shared.slots.len() {
            let files = shared.lock_state(i).last.as_ref().map(|f| f.files.clone()).unwrap_or_default();
            // Events before a folder was watched are lost: at the first look at a project (a
            // first run may end before this thread watches anything) and whenever its list
            // grows (a run's reader opened a new include, perhaps in a folder not watched
            // until now), its files are checked by content once the watches are set.
            if known[i].as_ref().is_none_or(|k| files.iter().any(|f| !k.contains(f))) {
                verify.insert(i);
                deadline.get_or_insert_with(|| Instant::now() + opts.debounce);
            }
            known[i] = Some(files.clone());
            for f in files {
                if let (Some(w), Some(parent)) = (watcher.as_mut(), f.parent()) {
                    let parent = parent.to_path_buf();
                    let id = folder_id(&parent);
                    // A missing folder is not a failure: it is tried again until it exists.
                    if !watched.contains_key(&parent) && !failed.contains(&parent) && id.is_some() {
                        match w.watch(&parent, RecursiveMode::NonRecursive) {
                            Ok(()) => {
                                watched.insert(parent.clone(), id);
                                // Back after a deletion: what was written before the watch
                                // was set has no events.
                                if rearm.remove(&parent) {
                                    dirty.insert(i);
                                    deadline = Some(Instant::now() + opts.debounce);
                                }
                            }
                            Err(e) => {
                                if !poll {
                                    notice(
                                        Some(shared.slots[i].dir.clone()),
                                        format!(
                                            "cannot watch {} ({e}); polling every {:.1} s instead",
                                            parent.display(),
                                            opts.poll_interval.as_secs_f64()
                                        ),
                                    );
                                }
                                poll = true;
                                failed.insert(parent);
                            }
                        }
                    }
                }
                owners.entry(f).or_default().push(i);
            }
        }
        let now = Instant::now();
        let mut wait = tick;
        if let Some(d) = deadline {
            wait = wait.min(d.saturating_duration_since(now));
        }
        if poll {
            wait = wait.min(next_poll.saturating_duration_since(now));
        }
        match rx.recv_timeout(wait) {
            Ok(Ok(event)) => {
                if changes(event.kind) {
                    let mut hit = false;
                    for p in &event.paths {
                        if let Some(is) = owners.get(p) {
                            dirty.extend(is.iter().copied());
                            hit = true;
                        }
                    }
                    if hit {
                        deadline = Some(Instant::now() + opts.debounce);
                    }
                }
            }
            Ok(Err(e)) => {
                // Lost events (queue overflow, …): check everything after the quiet period.
                notice(None, format!("file watcher: {e}; checking all files"));
                dirty.extend(0..shared.slots.len());
                deadline = Some(Instant::now() + opts.debounce);
            }
            Err(RecvTimeoutError::Timeout) => {}
            Err(RecvTimeoutError::Disconnected) => {
                if !poll {
                    notice(
                        None,
                        format!(
                            "file watcher stopped; polling every {:.1} s instead",
                            opts.poll_interval.as_secs_f64()
                        ),
                    );
                    poll = true;
                }
                std::thread::sleep(wait);
            }
        }
        let now = Instant::now();
        if deadline.is_some_and(|d| now >= d) {
            deadline = None;
            // A project whose first run has not yet taken its inputs needs no check: that run
            // reads the files as they are now.
            let taken: Vec<usize> =
                verify.drain().filter(|&i| shared.lock_state(i).accepted.is_some()).collect();
            dirty.extend(taken);
            let mut is: Vec<usize> = dirty.drain().collect();
            is.sort_unstable();
            for i in is {
                check(shared, i);
            }
        }
        if poll && now >= next_poll {
            next_poll = now + opts.poll_interval;
            for i in 0..shared.slots.len() {
                let last = shared.lock_state(i).last.clone();
                let stamps = last.as_ref().map(|f| f.files.iter().map(|p| stamp(p)).collect::<Vec<_>>());
                if stamps.is_none() || stamps != poll_stamps[i] || racy[i] {
                    let (after, is_racy) = check(shared, i);
                    poll_stamps[i] = Some(after);
                    racy[i] = is_racy;
                }
            }
        }
    }
}
