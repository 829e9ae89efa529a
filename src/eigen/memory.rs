//! What a sparse eigen solve will allocate, known before the numeric factorisation (from the
//! symbolic factor), and what the machine can give: a solve that cannot fit is refused up
//! front with the figures, instead of aborting in the middle on a failed allocation.

use super::factor::Symbolic;
use super::{EigenOptions, lanczos};
use crate::assembly::SystemMatrices;

/// Where the memory limit of a solve comes from.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub enum MemoryLimit {
    /// The machine's: [`LIMIT_VARIABLE`] (bytes) when set, else the least of the available
    /// memory, the cgroup limits and the address-space limit ([`detect`]; Linux, elsewhere no
    /// check).
    #[default]
    Detect,
    /// A given number of bytes (tests, or a cap of one's own).
    Bytes(u64),
    /// No check.
    Off,
}

/// The memory a sparse eigen solve needs at its peak (bytes).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MemoryEstimate {
    /// Entries of the Cholesky factor of K − σM (dense supernode blocks included).
    pub factor_entries: usize,
    /// The factor's values and the numeric factorisation's workspace.
    pub factor_bytes: u64,
    /// The Lanczos basis (V, MV, Op V) at the largest size the solve reserves, its Ritz work
    /// arrays and the projected matrix: an upper bound (most solves converge before the basis
    /// is full; b577, 200 modes: 567.5 MB reserved, about 165 MB used).
    pub basis_bytes: u64,
    /// The shifted matrix and the compressed M handed to the factorisation and the solve.
    pub matrices_bytes: u64,
    /// Peak: all of the above (the Sturm check's second factor comes after the basis is freed
    /// and is smaller than factor + basis; it is made beside the basis, on a second thread
    /// during the Lanczos run, only where the limit also holds factor + matrices once more).
    pub total_bytes: u64,
}

/// Bytes in words: `1.23 GB`, `45.6 MB`, `789 kB`.
pub fn bytes_text(b: u64) -> String {
    let b = b as f64;
    if b >= 1e9 {
        format!("{:.2} GB", b / 1e9)
    } else if b >= 1e6 {
        format!("{:.1} MB", b / 1e6)
    } else {
        format!("{:.0} kB", b / 1e3)
    }
}

/// The estimate for solving `nev` modes of `sys` with `symbolic` and `opts`.
pub fn estimate(
    sys: &SystemMatrices,
    symbolic: &Symbolic,
    nev: usize,
    opts: &EigenOptions,
) -> MemoryEstimate {
    let n = sys.n();
    let f64s = |count: usize| 8 * count as u64;
    let factor_entries = symbolic.factor_len();
    let opts = &opts.resolved(factor_entries);
    let factor_bytes = f64s(factor_entries) + symbolic.numeric_scratch_bytes() as u64;
    let (cap, kr) = lanczos::workspace(n, nev, opts);
    // V, MV, Op V (n × cap); Ritz vectors, their M and Op images (n × kr); H (cap × cap); the
    // start and restart blocks.
    let basis_bytes =
        f64s(3 * n * cap) + f64s(3 * n * kr) + f64s(cap * cap) + f64s(6 * n * opts.block.max(2));
    // K − σM and M on the compressed pattern: values and row indices.
    let entries = sys.k.val().len() as u64;
    let matrices_bytes = 2 * (8 + 8) * entries;
    MemoryEstimate {
        factor_entries,
        factor_bytes,
        basis_bytes,
        matrices_bytes,
        total_bytes: factor_bytes + basis_bytes + matrices_bytes,
    }
}

/// The environment variable that sets the memory limit of every solve (bytes), in place of
/// the machine's figures ([`MemoryLimit::Detect`]).
pub const LIMIT_VARIABLE: &str = "DECKSPEC_MEMORY_LIMIT";

/// The memory available to this process (bytes) and where the figure comes from, for
/// `limit`; `None` when there is nothing to check against. A [`LIMIT_VARIABLE`] that is not
/// a whole number of bytes is an error (it would otherwise be a limit silently not applied).
pub fn available(limit: &MemoryLimit) -> Result<Option<(u64, String)>, super::EigenError> {
    match limit {
        MemoryLimit::Off => Ok(None),
        MemoryLimit::Bytes(b) => Ok(Some((*b, "the limit given".into()))),
        MemoryLimit::Detect => {
            if let Some(v) = std::env::var_os(LIMIT_VARIABLE) {
                let text = v.to_string_lossy().into_owned();
                return match text.trim().parse::<u64>() {
                    Ok(b) => Ok(Some((b, LIMIT_VARIABLE.to_string()))),
                    Err(_) => Err(super::EigenError::MemoryLimitVariable { value: text }),
                };
            }
            Ok(detect(&|path| std::fs::read_to_string(path).ok()))
        }
    }
}

/// A `key: value kB` line of a /proc file, in bytes.
fn proc_kb(text: &str, key: &str) -> Option<u64> {
    let line = text.lines().find(|l| l.starts_with(key))?;
    let kb: u64 = line[key.len()..].trim().trim_end_matches("kB").trim().parse().ok()?;
    kb.checked_mul(1024)
}

/// The folders of a cgroup path, from the process's own up to the root: `/a/b` gives `/a/b`,
/// `/a`, `` (a limit anywhere above the process binds it too).
fn cgroup_ancestors(path: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut p = path.trim().trim_end_matches('/').to_string();
    loop {
        out.push(p.clone());
        match p.rfind('/') {
            Some(i) => p.truncate(i),
            None => break,
        }
        if p.is_empty() {
            out.push(String::new());
            break;
        }
    }
    out.dedup();
    out
}

/// The least of the Linux limits (see [`MemoryLimit::Detect`]), reading files with `read`
/// (a path in, its text out): `/proc/meminfo`'s `MemAvailable`; the memory limit less the
/// usage of the process's cgroup and of each cgroup above it, v2 (`memory.max`,
/// `memory.current`) or v1 (`memory.limit_in_bytes`, `memory.usage_in_bytes`), found from
/// `/proc/self/cgroup`; the soft address-space limit (`/proc/self/limits`) less the process's
/// `VmSize`. Unset limits ("max", "unlimited", v1's 2⁶³ − page) and missing files count as
/// no limit.
pub fn detect(read: &dyn Fn(&str) -> Option<String>) -> Option<(u64, String)> {
    let mut best: Option<(u64, String)> = None;
    let mut offer = |bytes: Option<u64>, what: &str| {
        if let Some(b) = bytes {
            if best.as_ref().is_none_or(|(x, _)| b < *x) {
                best = Some((b, what.to_string()));
            }
        }
    };
    offer(read("/proc/meminfo").and_then(|t| proc_kb(&t, "MemAvailable:")), "available memory");
    let number = |p: &str| read(p).and_then(|t| t.trim().parse::<u64>().ok());
    let cgroups = read("/proc/self/cgroup").unwrap_or_default();
    for line in cgroups.lines() {
        // hierarchy-id:controllers:path; v2 is "0::path", v1's memory controller "n:memory:path"
        let mut parts = line.splitn(3, ':');
        let (Some(_), Some(controllers), Some(path)) = (parts.next(), parts.next(), parts.next()) else {
            continue;
        };
        let (root, max_file, used_file) = if controllers.is_empty() {
            ("/sys/fs/cgroup", "memory.max", "memory.current")
        } else if controllers.split(',').any(|c| c == "memory") {
            ("/sys/fs/cgroup/memory", "memory.limit_in_bytes", "memory.usage_in_bytes")
        } else {
            continue;
        };
        for dir in cgroup_ancestors(path) {
            // v1 reports "no limit" as 2⁶³ less a page
            let Some(max) = number(&format!("{root}{dir}/{max_file}")).filter(|m| *m < (1u64 << 60)) else {
                continue;
            };
            let used = number(&format!("{root}{dir}/{used_file}")).unwrap_or(0);
            offer(Some(max.saturating_sub(used)), "the cgroup's memory limit");
        }
    }
    // The address-space limit (`ulimit -v`) less what the process already maps.
    if let Some(limits) = read("/proc/self/limits") {
        let soft = limits
            .lines()
            .find_map(|l| l.strip_prefix("Max address space"))
            .and_then(|rest| rest.split_whitespace().next())
            .and_then(|s| s.parse::<u64>().ok());
        if let Some(soft) = soft {
            let size = read("/proc/self/status").and_then(|t| proc_kb(&t, "VmSize:")).unwrap_or(0);
            offer(Some(soft.saturating_sub(size)), "the address-space limit (ulimit -v)");
        }
    }
    best
}
