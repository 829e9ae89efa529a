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
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

use notify::{EventKind, RecursiveMode, Watcher as _};

use super::worker::Shared;

/// What the polling watcher compares of a file ([`stamp`]): modification and status-change
/// times, length, and (on unix) permission bits, owner, group, inode and device. A `chmod`
/// always moves `mode`, whatever the file system's timestamp resolution (ext4 with 128-byte
/// inodes, ext3, FAT, some network file systems keep whole seconds, so a `chmod` in the
/// second of the last write moves no time at all); an editor's atomic save moves `ino`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FileStamp {
    pub modified: SystemTime,
    pub len: u64,
    /// Status-change time (ns since the epoch; 0 where the platform has none).
    pub changed_ns: i128,
    pub mode: u32,
    pub uid: u32,
    pub gid: u32,
    pub ino: u64,
    pub dev: u64,
}

/// A file's [`FileStamp`]; `None` when its metadata cannot be read (missing file or folder).
pub type Stamp = Option<FileStamp>;

/// Timestamps this close to the moment a file was hashed may hide a later change of the same
/// tick (2 s: FAT's resolution, the coarsest in use). While a file's times are that recent,
/// the polling watcher hashes its contents at every poll, whatever the stamps say — the
/// "racily clean" rule of git's index.
pub const RACY_WINDOW: Duration = Duration::from_secs(2);

impl FileStamp {
    /// Whether a change after `hashed_at` could have left this stamp as it is: the file's
    /// newest time lies less than [`RACY_WINDOW`] before `hashed_at` (or after it, with a
    /// clock ahead of ours).
    pub fn racy(&self, hashed_at: SystemTime) -> bool {
        let changed =
            UNIX_EPOCH + Duration::from_nanos(u64::try_from(self.changed_ns.max(0)).unwrap_or(u64::MAX));
        let newest = self.modified.max(changed);
        newest + RACY_WINDOW > hashed_at
    }
}

/// The [`FileStamp`] of `path` (following symbolic links), `None` when it cannot be read.
pub fn stamp(path: &Path) -> Stamp {
    let m = std::fs::metadata(path).ok()?;
    let modified = m.modified().ok()?;
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt as _;
        Some(FileStamp {
            modified,
            len: m.len(),
            changed_ns: i128::from(m.ctime()) * 1_000_000_000 + i128::from(m.ctime_nsec()),
            mode: m.mode(),
            uid: m.uid(),
            gid: m.gid(),
            ino: m.ino(),
            dev: m.dev(),
        })
    }
    #[cfg(not(unix))]
    {
        Some(FileStamp {
            modified,
            len: m.len(),
            changed_ns: 0,
            mode: u32::from(m.permissions().readonly()),
            uid: 0,
            gid: 0,
            ino: 0,
            dev: 0,
        })
    }
}

/// What a project's inputs are, right now.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Fingerprint {
    /// The files read by a run (`project.toml` first), as paths the events will carry.
    pub files: Vec<PathBuf>,
    /// The model's files among `files`, as the reader opened them in the last run (kept when
    /// the model breaks, so an include being fixed stays watched).
    pub includes: Vec<PathBuf>,
    /// blake3 over every file's path and contents (or read error).
    pub content: blake3::Hash,
    /// Each file's stamp, in the order of `files`.
    pub stamps: Vec<Stamp>,
}

/// A path as folder events will name it: the canonical folder joined with the file name (the
/// file itself may be missing, and is not resolved). When the folder is missing too (a
/// project folder deleted, to be restored), its longest existing ancestor is canonical and the
/// rest stays as written, absolute: the path is the same before and after, so the restored
/// files are matched.
pub fn event_path(path: &Path) -> PathBuf {
    let abs = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    let (Some(mut base), Some(name)) = (abs.parent(), abs.file_name()) else { return abs };
    let mut rest = vec![name.to_os_string()];
    loop {
        if let Ok(c) = base.canonicalize() {
            return rest.iter().rev().fold(c, |p: PathBuf, r| p.join(r));
        }
        match (base.parent(), base.file_name()) {
            (Some(parent), Some(name)) => {
                rest.push(name.to_os_string());
                base = parent;
            }
            _ => return abs,
        }
    }
}

/// The fingerprint of the project in `dir`. The model's files come from `previous` (the
/// list of the last run); `previous` also supplies the file list when the project file no
/// longer parses (a half-written save), so its files stay watched.
pub fn fingerprint(dir: &Path, previous: Option<&Fingerprint>) -> Fingerprint {
    let includes = previous.map(|f| f.includes.clone()).unwrap_or_default();
    fingerprint_with(dir, previous, &includes)
}

fn fingerprint_with(dir: &Path, previous: Option<&Fingerprint>, includes: &[PathBuf]) -> Fingerprint {
    let toml = dir.join("project.toml");
    let mut files = vec![toml.clone()];
    let parsed = crate::input::read_regular(&toml)
        .ok()
        .and_then(|b| String::from_utf8(b).ok())
        .and_then(|t| crate::project::file::parse(dir, &toml, &t).ok());
    match parsed {
        Some(project) => files.extend(project.referenced_files()),
        None => {
            if let Some(prev) = previous {
                files.extend(prev.files.iter().skip(1).filter(|f| !prev.includes.contains(f)).cloned());
            }
        }
    }
    files.extend(includes.iter().cloned());
    let files: Vec<PathBuf> = {
        let mut seen = HashSet::new();
        let mut out = Vec::new();
        for p in files {
            let at = event_path(&p);
            // A symbolic link is watched at its target too.
            let target = std::fs::canonicalize(&p).ok().filter(|t| *t != at);
            for q in std::iter::once(at).chain(target) {
                if seen.insert(q.clone()) {
                    out.push(q);
                }
            }
        }
        out
    };
    let mut h = blake3::Hasher::new();
    let mut stamps = Vec::with_capacity(files.len());
    for f in &files {
        let p = f.as_os_str().as_encoded_bytes();
        h.update(&(p.len() as u64).to_le_bytes());
        h.update(p);
        stamps.push(stamp(f));
        // Only regular files are read: a FIFO would block the watcher.
        match crate::input::read_regular(f) {
            Ok(bytes) => {
                h.update(b"ok");
                h.update(&(bytes.len() as u64).to_le_bytes());
                h.update(&bytes);
            }
            Err(crate::input::ReadError::Io(e)) => {
                h.update(b"error");
                h.update(format!("{:?}", e.kind()).as_bytes());
            }
            Err(crate::input::ReadError::NotRegular(what)) => {
                h.update(b"special");
                h.update(what.as_bytes());
            }
        }
    }
    let includes = includes.iter().map(|p| event_path(p)).collect();
    Fingerprint { files, includes, content: h.finalize(), stamps }
}

/// The fingerprint after a run whose model reader opened (or tried) `model`, when that list
/// differs from the one `pre` (taken at the run's start) watched: its model files become that
/// list, with whether one of them changed since the reader read it (then the run must be
/// repeated: the watcher may not have watched it yet). `None`: the list is the same.
pub fn with_model_files(
    dir: &Path,
    pre: &Fingerprint,
    model: &crate::project::stage::parse::ModelFiles,
) -> Option<(Fingerprint, bool)> {
    let mut includes: Vec<PathBuf> = Vec::new();
    for p in model.files.iter().flat_map(|f| [&f.path, &f.canonical]).chain(&model.unreadable) {
        let p = event_path(p);
        if !includes.contains(&p) {
            includes.push(p);
        }
    }
    if includes == pre.includes {
        return None;
    }
    let changed = model
        .files
        .iter()
        .any(|f| crate::input::read_regular(&f.path).map_or(true, |b| blake3::hash(&b) != f.digest))
        || model.unreadable.iter().any(|p| crate::input::read_regular(p).is_ok());
    Some((fingerprint_with(dir, Some(pre), &includes), changed))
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A `chmod` moves the stamp through its mode bits alone: on a file system that keeps
    /// whole seconds (ext4 with 128-byte inodes, ext3, FAT) it moves no time within the
    /// second of the last write, and b5df244's stamp (modification time, length, ctime) stayed
    /// the same: `deckspec watch --poll` never saw the file made unreadable (reproduced with
    /// `mkfs.ext4 -I 128` on a loop device as TMPDIR: the polling e2e test timed out).
    #[cfg(unix)]
    #[test]
    fn a_chmod_moves_the_stamp_by_its_mode() {
        use std::os::unix::fs::PermissionsExt as _;
        let tmp = tempfile::tempdir().expect("temp dir");
        let f = tmp.path().join("mast.inp");
        std::fs::write(&f, "*NODE\n").expect("write");
        let before = stamp(&f).expect("stamp");
        std::fs::set_permissions(&f, std::fs::Permissions::from_mode(0o000)).expect("chmod");
        let after = stamp(&f).expect("stamp");
        assert_ne!(before.mode & 0o777, 0, "written readable");
        assert_eq!(after.mode & 0o777, 0);
        let same_times = FileStamp { modified: before.modified, changed_ns: before.changed_ns, ..after };
        assert_ne!(same_times, before, "the mode alone tells the stamps apart");
    }

    #[test]
    fn a_stamp_is_racy_within_the_window_of_its_hashing() {
        let t = UNIX_EPOCH + Duration::from_secs(1_800_000_000);
        let s = FileStamp {
            modified: t,
            len: 6,
            changed_ns: 1_800_000_000 * 1_000_000_000,
            mode: 0,
            uid: 0,
            gid: 0,
            ino: 1,
            dev: 1,
        };
        assert!(s.racy(t), "hashed in the tick of the last write");
        assert!(s.racy(t + Duration::from_millis(1999)));
        assert!(!s.racy(t + RACY_WINDOW), "two seconds later no change can hide in the same tick");
        assert!(s.racy(t - Duration::from_secs(60)), "a file time ahead of our clock stays racy");
        // The status-change time counts too (a chmod after the last write).
        let chmodded = FileStamp { changed_ns: (1_800_000_000 + 10) * 1_000_000_000, ..s };
        assert!(chmodded.racy(t + Duration::from_secs(11)));
    }

    /// A path in a missing folder keeps its form when the folder appears: the watcher matches
    /// a restored project folder's files by these paths.
    #[test]
    fn event_paths_are_the_same_before_and_after_the_folder_exists() {
        let tmp = tempfile::tempdir().expect("temp dir");
        let f = tmp.path().join("project").join("project.toml");
        let missing = event_path(&f);
        std::fs::create_dir(tmp.path().join("project")).expect("mkdir");
        assert_eq!(event_path(&f), missing);
        std::fs::write(&f, "").expect("write");
        assert_eq!(event_path(&f), missing);
        assert!(missing.is_absolute());
        assert_eq!(missing, tmp.path().canonicalize().expect("canonical").join("project/project.toml"));
    }
}
