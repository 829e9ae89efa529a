//! Watching project folders: which files a project reads (its fingerprint), and the watcher
//! thread that turns file-system events (or, without events, polling) into run requests.
//!
//! Design (VERIFICATION.md B19):
//! - The **folders** holding the watched files are watched (non-recursively), never the
//!   files: an editor's atomic save (write a temporary file, rename it over the original)
//!   replaces the inode, and a deleted file can come back; the folder watch sees both.
//!   Events are matched by path against the project's files: `project.toml`, every file it
//!   names ([`Project::referenced_files`]) and every `*INCLUDE`d model file
//!   ([`super::pipeline::model_sources`]). The set is re-read after every change, so a new
//!   include is watched from its first mention. Anything else in the folder — the
//!   project's own `.deckspec/` cache (a sub-folder, not watched), exports, editor swap
//!   files — is ignored.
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
//!   watcher polls: every `poll_interval` it compares each file's modification time,
//!   length and status-change time (so a `chmod` is seen too), and hashes the contents only
//!   when one moved. A notice says so.

use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::Ordering;
use std::sync::mpsc::{self, RecvTimeoutError};
use std::time::{Duration, Instant, SystemTime};

use notify::{EventKind, RecursiveMode, Watcher as _};

use super::worker::Shared;

/// Modification time, length and (on unix) status-change time in ns of a file; `None` when
/// its metadata cannot be read. The status-change time moves on `chmod`/`chown`, which the
/// modification time does not: polling sees a file made unreadable (or readable again).
pub type Stamp = Option<(SystemTime, u64, i128)>;

/// What a project's inputs are, right now.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Fingerprint {
    /// The files read by a run (`project.toml` first), as paths the events will carry.
    pub files: Vec<PathBuf>,
    /// The `*INCLUDE`d model files among `files` (kept when the model breaks, so an include
    /// being fixed stays watched).
    pub includes: Vec<PathBuf>,
    /// blake3 over every file's path and contents (or read error).
    pub content: blake3::Hash,
    /// Each file's stamp, in the order of `files`.
    pub stamps: Vec<Stamp>,
}

fn stamp(path: &Path) -> Stamp {
    let m = std::fs::metadata(path).ok()?;
    #[cfg(unix)]
    let changed = {
        use std::os::unix::fs::MetadataExt as _;
        i128::from(m.ctime()) * 1_000_000_000 + i128::from(m.ctime_nsec())
    };
    #[cfg(not(unix))]
    let changed = 0;
    Some((m.modified().ok()?, m.len(), changed))
}

/// A path as folder events will name it: the canonical folder joined with the file name
/// (the file itself may be missing; the folder usually is not).
pub fn event_path(path: &Path) -> PathBuf {
    match (path.parent(), path.file_name()) {
        (Some(parent), Some(name)) => {
            let parent = if parent.as_os_str().is_empty() { Path::new(".") } else { parent };
            parent.canonicalize().map_or_else(|_| path.to_path_buf(), |p| p.join(name))
        }
        _ => path.to_path_buf(),
    }
}

/// The fingerprint of the project in `dir`. `previous` supplies the file list when the
/// project file no longer parses (a half-written save), so its files stay watched.
pub fn fingerprint(dir: &Path, previous: Option<&Fingerprint>) -> Fingerprint {
    let toml = dir.join("project.toml");
    let mut files = vec![toml.clone()];
    let mut includes = Vec::new();
    let parsed = std::fs::read_to_string(&toml).ok().and_then(|t| super::file::parse(dir, &toml, &t).ok());
    match parsed {
        Some(project) => {
            let referenced = project.referenced_files();
            match super::pipeline::model_sources(&project.model.file) {
                Ok(sources) => includes.extend(sources.into_iter().skip(1).map(|(p, _)| p)),
                Err(_) => includes.extend(previous.map(|f| f.includes.clone()).unwrap_or_default()),
            }
            files.extend(referenced);
        }
        None => {
            if let Some(prev) = previous {
                files.extend(prev.files.iter().skip(1).cloned());
                includes.clone_from(&prev.includes);
            }
        }
    }
    files.extend(includes.iter().cloned());
    let files: Vec<PathBuf> = {
        let mut seen = HashSet::new();
        files.into_iter().map(|p| event_path(&p)).filter(|p| seen.insert(p.clone())).collect()
    };
    let mut h = blake3::Hasher::new();
    let mut stamps = Vec::with_capacity(files.len());
    for f in &files {
        let p = f.as_os_str().as_encoded_bytes();
        h.update(&(p.len() as u64).to_le_bytes());
        h.update(p);
        stamps.push(stamp(f));
        match std::fs::read(f) {
            Ok(bytes) => {
                h.update(b"ok");
                h.update(&(bytes.len() as u64).to_le_bytes());
                h.update(&bytes);
            }
            Err(e) => {
                h.update(b"error");
                h.update(format!("{:?}", e.kind()).as_bytes());
            }
        }
    }
    let includes = includes.iter().map(|p| event_path(p)).collect();
    Fingerprint { files, includes, content: h.finalize(), stamps }
}

/// Whether every file of `fp` still has the stamp it had (nothing saved since).
pub fn same_stamps(fp: &Fingerprint, dir: &Path) -> bool {
    let _ = dir;
    fp.files.iter().zip(&fp.stamps).all(|(f, s)| stamp(f) == *s)
}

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
/// inputs of the run last started.
fn check(shared: &Shared, i: usize) {
    let previous = shared.lock_state(i).last.clone();
    let fp = fingerprint(&shared.slots[i].dir, previous.as_ref());
    let changed = {
        let mut st = shared.lock_state(i);
        let changed = st.accepted != Some(fp.content);
        st.last = Some(fp);
        changed
    };
    if changed {
        shared.request(i);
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
    let mut watched: HashSet<PathBuf> = HashSet::new();
    let mut failed: HashSet<PathBuf> = HashSet::new();
    // Which files of which project, by event path.
    let mut owners: HashMap<PathBuf, Vec<usize>> = HashMap::new();
    let mut dirty: HashSet<usize> = HashSet::new();
    let mut deadline: Option<Instant> = None;
    let mut next_poll = Instant::now() + opts.poll_interval;
    let mut poll_stamps: Vec<Option<Vec<Stamp>>> = vec![None; shared.slots.len()];
    let tick = Duration::from_millis(100);
    loop {
        if shared.shutdown.load(Ordering::SeqCst) {
            return;
        }
        // Keep the watch list and the event filter in step with the projects' files.
        owners.clear();
        for i in 0..shared.slots.len() {
            let files = shared.lock_state(i).last.as_ref().map(|f| f.files.clone()).unwrap_or_default();
            for f in files {
                if let (Some(w), Some(parent)) = (watcher.as_mut(), f.parent()) {
                    let parent = parent.to_path_buf();
                    if !watched.contains(&parent) && !failed.contains(&parent) {
                        match w.watch(&parent, RecursiveMode::NonRecursive) {
                            Ok(()) => {
                                watched.insert(parent);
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
                if stamps.is_none() || stamps != poll_stamps[i] {
                    check(shared, i);
                    poll_stamps[i] = shared
                        .lock_state(i)
                        .last
                        .as_ref()
                        .map(|f| f.files.iter().map(|p| stamp(p)).collect());
                }
            }
        }
    }
}
