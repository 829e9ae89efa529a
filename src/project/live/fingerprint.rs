//! What the watcher and the worker compare: a file's stamp (times, length, mode, inode) and
//! a project's fingerprint (its files, their stamps and a content hash), from `project.toml`,
//! the files it names and the files the model's reader opened (see [`super::watch`]).

use std::collections::HashSet;
use std::path::{Path, PathBuf};
use std::time::{Duration, SystemTime, UNIX_EPOCH};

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
