//! CalculiX `.frd` result files (ASCII): the node block (`2C`) and, per mode of a
//! `*FREQUENCY` step, the `1PMODE`/`1PGM` parameters and the `100C … MODAL` block with its
//! `DISP` dataset (ux uy uz per node, fixed columns, E12.5: six significant digits).
//!
//! Records read (CalculiX's frd format, fixed columns): `    1U` header lines (`UVERSION`,
//! `UDATE`), `    2C` node block with ` -1` lines (I5 or I10 node number by the block's format
//! flag, 3E12.5 coordinates) closed by ` -3`, `    1P` parameter lines, `  100C` result block
//! headers (value = frequency in cycles per time, mode number, `MODAL`), ` -4 DISP`, ` -5`
//! component lines, ` -1`/` -2` data lines, ` -3` block end, ` 9999` file end. The element
//! block (`3C`: ` -1` element, type, group, material; ` -2` node numbers, I5 or I10 by the
//! format flag) is read for its connectivity (the workbench draws it); other datasets
//! (`STRESS`, …) are skipped. CalculiX 2.20 writes no rotations to
//! the `.frd` (beams and shells are expanded into bricks, whose nodes carry the `DISP`); binary
//! `.frd` files (format flag 2) are refused.

use crate::model::{ModelError, SourceLoc};

/// One mode of a `.frd`.
#[derive(Debug, Clone, PartialEq)]
pub struct FrdMode {
    /// `1PMODE` (else the block's step number).
    pub number: u32,
    /// Frequency (cycles per time unit) of the `100C` header.
    pub frequency: f64,
    /// `1PGM` generalized mass (1 for CalculiX's mass-normalised modes).
    pub generalized_mass: f64,
    /// ux uy uz per node of [`Frd::nodes`] order (`None` where the block has no value).
    pub disp: Vec<Option<[f64; 3]>>,
    pub line: usize,
}

/// What a `.frd` holds for a modal basis.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Frd {
    /// `UVERSION` (e.g. `Version 2.20`).
    pub version: Option<String>,
    /// `UDATE`.
    pub date: Option<String>,
    /// Node ids and coordinates of the node block.
    pub nodes: Vec<(u64, [f64; 3])>,
    /// The element block: (frd element type, node ids) per element, in file order (types:
    /// 1 he8, 2 pe6, 3 te4, 4 he20, 5 pe15, 6 te10, 7 tr3, 8 tr6, 9 qu4, 10 qu8, 11 be2,
    /// 12 be3; corner nodes first).
    pub elements: Vec<(u32, Vec<u64>)>,
    pub modes: Vec<FrdMode>,
}

/// The edges of a `.frd` element of type `kind` between its corner nodes (positions in its
/// node list): the wireframe the workbench draws. A 3-node beam (be3: ends first, then the
/// middle node) is drawn through its middle node; unknown types have none.
pub fn element_edges(kind: u32) -> Vec<[usize; 2]> {
    use crate::model::ElementType;
    let ring = |n: usize| (0..n).map(|i| [i, (i + 1) % n]).collect();
    match kind {
        1 | 4 => crate::element::solid::edges(ElementType::C3D8),
        2 | 5 => crate::element::solid::edges(ElementType::C3D6),
        3 | 6 => crate::element::solid::edges(ElementType::C3D4),
        7 | 8 => ring(3),
        9 | 10 => ring(4),
        11 => vec![[0, 1]],
        12 => vec![[0, 2], [2, 1]],
        _ => Vec::new(),
    }
}

fn err(file: &str, line: usize, msg: impl Into<String>) -> ModelError {
    ModelError::at(&SourceLoc::new(&std::sync::Arc::from(file), line, 1), msg)
}

/// Field `i` (12 columns) of a data line from column `start`, parsed.
#[inline]
fn field(line: &str, start: usize, i: usize) -> Option<f64> {
    let a = start + 12 * i;
    let s = line.get(a..(a + 12).min(line.len()))?.trim();
    if s.is_empty() { None } else { fast_e(s.as_bytes()).or_else(|| s.parse().ok()) }
}

/// Exact powers of ten (all representable in f64).
const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18,
    1e19, 1e20, 1e21, 1e22,
];

/// `[-]d.dddddE±dd` as CalculiX writes it (E12.5), parsed exactly: the digits form an integer
/// m < 2⁵³ and the value is m·10^e with |e| ≤ 22, one correctly rounded product or quotient of
/// two exact doubles (Clinger's fast path), hence the same double as `str::parse`. Anything
/// else (more digits, other spellings, a larger exponent) returns `None` and is left to
/// `str::parse`.
#[inline]
fn fast_e(b: &[u8]) -> Option<f64> {
    let (neg, mut i) = match b.first()? {
        b'-' => (true, 1),
        b'+' => (false, 1),
        _ => (false, 0),
    };
    let mut m: u64 = 0;
    let mut digits = 0u32;
    let mut frac = 0i32;
    let mut seen_dot = false;
    while i < b.len() {
        match b[i] {
            c @ b'0'..=b'9' => {
                m = m * 10 + u64::from(c - b'0');
                digits += 1;
                if seen_dot {
                    frac += 1;
                }
            }
            b'.' if !seen_dot => seen_dot = true,
            _ => break,
        }
        i += 1;
    }
    if digits == 0 || digits > 15 {
        return None;
    }
    let mut exp = 0i32;
    if i < b.len() {
        if !matches!(b[i], b'E' | b'e') {
            return None;
        }
        i += 1;
        let eneg = match b.get(i)? {
            b'-' => {
                i += 1;
                true
            }
            b'+' => {
                i += 1;
                false
            }
            _ => false,
        };
        let start = i;
        while i < b.len() && b[i].is_ascii_digit() && i - start < 4 {
            exp = exp * 10 + i32::from(b[i] - b'0');
            i += 1;
        }
        if i == start || i != b.len() {
            return None;
        }
        if eneg {
            exp = -exp;
        }
    }
    let e = exp - frac;
    let v = m as f64;
    let v = match usize::try_from(e.unsigned_abs()).ok().and_then(|k| POW10.get(k)) {
        Some(&p) if e >= 0 => v * p,
        Some(&p) => v / p,
        None => return None,
    };
    Some(if neg { -v } else { v })
}

/// Parses `.frd` text, naming it `file` in messages.
pub fn parse_frd(text: &str, file: &str) -> Result<Frd, ModelError> {
    let mut frd = Frd::default();
    let mut index: std::collections::HashMap<u64, usize> = Default::default();
    let mut lines = text.lines().enumerate().map(|(i, l)| (i + 1, l));
    let mut pmode: Option<u32> = None;
    let mut pgm: Option<f64> = None;
    let mut ended = false;
    let mut last_line = 0;
    while let Some((n, line)) = lines.next() {
        last_line = n;
        let key = line.trim_start();
        if line.starts_with(" 9999") {
            ended = true;
            break;
        }
        if let Some(rest) = key.strip_prefix("1U") {
            let rest = rest.trim_start();
            if let Some(v) = rest.strip_prefix("VERSION") {
                frd.version = Some(v.trim().to_string());
            } else if let Some(v) = rest.strip_prefix("DATE") {
                frd.date = Some(v.trim().to_string());
            }
            continue;
        }
        if key.starts_with("2C") {
            let long = format_flag(line, file, n)?;
            let width = if long { 10 } else { 5 };
            loop {
                let Some((m, l)) = lines.next() else {
                    return Err(err(file, n, "truncated: the node block (2C) has no \" -3\" end record"));
                };
                last_line = m;
                if l.starts_with(" -3") {
                    break;
                }
                if !l.starts_with(" -1") {
                    return Err(err(
                        file,
                        m,
                        format!("node block: expected a \" -1\" node line, found \"{}\"", l.trim()),
                    ));
                }
                let id: u64 = l
                    .get(3..3 + width)
                    .and_then(|s| s.trim().parse().ok())
                    .ok_or_else(|| err(file, m, "node block: unreadable node number"))?;
                let s = 3 + width;
                let (Some(x), Some(y), Some(z)) = (field(l, s, 0), field(l, s, 1), field(l, s, 2)) else {
                    return Err(err(file, m, format!("node {id}: unreadable coordinates")));
                };
                index.insert(id, frd.nodes.len());
                frd.nodes.push((id, [x, y, z]));
            }
            continue;
        }
        if key.starts_with("3C") {
            let width = if format_flag(line, file, n)? { 10 } else { 5 };
            loop {
                let Some((m, l)) = lines.next() else {
                    return Err(err(file, n, "truncated: the element block (3C) has no \" -3\" end record"));
                };
                last_line = m;
                if l.starts_with(" -3") {
                    break;
                }
                if l.starts_with(" -1") {
                    let kind: u32 = l
                        .get(3 + width..8 + width)
                        .and_then(|s| s.trim().parse().ok())
                        .ok_or_else(|| err(file, m, "element block: unreadable element type"))?;
                    frd.elements.push((kind, Vec::new()));
                } else if l.starts_with(" -2") {
                    let Some((_, nodes)) = frd.elements.last_mut() else {
                        return Err(err(
                            file,
                            m,
                            "element block: node numbers before an element (\" -1\") line",
                        ));
                    };
                    let mut at = 3;
                    while let Some(f) = l.get(at..(at + width).min(l.len())).filter(|f| !f.trim().is_empty())
                    {
                        let id: u64 = f.trim().parse().map_err(|_| {
                            err(file, m, format!("element block: unreadable node number \"{}\"", f.trim()))
                        })?;
                        nodes.push(id);
                        at += width;
                    }
                }
            }
            continue;
        }
        if let Some(p) = key.strip_prefix("1P") {
            let p = p.trim_start();
            if let Some(v) = p.strip_prefix("MODE") {
                pmode = v.trim().parse().ok();
            } else if let Some(v) = p.strip_prefix("GM") {
                pgm = v.trim().parse().ok();
            } else if p.starts_with("STEP") {
                pmode = None;
                pgm = None;
            }
            continue;
        }
        if key.starts_with("100C") {
            let long = format_flag(line, file, n)?;
            let analysis = line.get(63..73).unwrap_or("").trim();
            let step: u32 = line.get(58..63).and_then(|s| s.trim().parse().ok()).unwrap_or(0);
            let value: Option<f64> = line.get(12..24).and_then(|s| s.trim().parse().ok());
            // the dataset name on the next line
            let Some((m, l4)) = lines.next() else {
                return Err(err(file, n, "truncated: a result block (100C) ends after its header"));
            };
            last_line = m;
            let name = l4.get(3..).unwrap_or("").split_whitespace().next().unwrap_or("");
            let wanted = analysis == "MODAL" && name == "DISP";
            let width = if long { 10 } else { 5 };
            let mut disp = if wanted { vec![None; frd.nodes.len()] } else { Vec::new() };
            let mut count = 0usize;
            loop {
                let Some((k, l)) = lines.next() else {
                    return Err(err(
                        file,
                        last_line,
                        format!(
                            "truncated: the {name} block of mode {} (line {n}) ends after {count} nodes, before its \" -3\" end record",
                            pmode.unwrap_or(step)
                        ),
                    ));
                };
                last_line = k;
                if l.starts_with(" -3") {
                    break;
                }
                if !wanted || !l.starts_with(" -1") {
                    continue;
                }
                let id: u64 = l
                    .get(3..3 + width)
                    .and_then(|s| s.trim().parse().ok())
                    .ok_or_else(|| err(file, k, "result block: unreadable node number"))?;
                let s = 3 + width;
                let (Some(x), Some(y), Some(z)) = (field(l, s, 0), field(l, s, 1), field(l, s, 2)) else {
                    return Err(err(file, k, format!("node {id}: unreadable DISP values")));
                };
                // ccx writes the results in the node block's order: try that position first
                let p = match frd.nodes.get(count) {
                    Some(&(nid, _)) if nid == id => count,
                    _ => match index.get(&id) {
                        Some(&p) => p,
                        None => {
                            return Err(err(
                                file,
                                k,
                                format!("node {id} has results but is not in the node block"),
                            ));
                        }
                    },
                };
                disp[p] = Some([x, y, z]);
                count += 1;
            }
            if wanted {
                let frequency = value.ok_or_else(|| err(file, n, "result block: unreadable frequency"))?;
                let number = pmode.unwrap_or(step);
                if let Some(prev) = frd.modes.last() {
                    if number <= prev.number {
                        return Err(err(
                            file,
                            n,
                            format!(
                                "mode {number} follows mode {}: a second *FREQUENCY step? deckspec reads one set of modes per file",
                                prev.number
                            ),
                        ));
                    }
                }
                frd.modes.push(FrdMode {
                    number,
                    frequency,
                    generalized_mass: pgm.unwrap_or(1.0),
                    disp,
                    line: n,
                });
            }
        }
    }
    if !ended {
        return Err(err(file, last_line, "truncated: no \" 9999\" end record"));
    }
    if frd.modes.is_empty() {
        return Err(err(
            file,
            1,
            "no mode shapes: no MODAL result block with DISP (a *FREQUENCY step with *NODE FILE, U)",
        ));
    }
    Ok(frd)
}

/// The format flag (last two columns of a `2C`/`100C` header): 0 short, 1 long; 2 (binary)
/// is refused.
fn format_flag(line: &str, file: &str, n: usize) -> Result<bool, ModelError> {
    match line.split_whitespace().last() {
        Some("0") => Ok(false),
        Some("2") => Err(err(file, n, "binary .frd (format 2) is not supported: write it in ASCII")),
        _ => Ok(true),
    }
}

#[cfg(test)]
mod tests {
    use super::fast_e;

    /// The fast path must give the very double `str::parse` gives (it is exact by
    /// construction: one correctly rounded operation on exact operands), and refuse what it
    /// does not handle.
    #[test]
    fn fast_e_equals_str_parse() {
        let cases = [
            "1.23456E-01",
            "-1.23456E+00",
            "0.00000E+00",
            "-0.00000E+00",
            "9.99999E+22",
            "1.00000E-17",
            "5.00000E-04",
            "-4.99001E-04",
            "3.14159E+05",
            "1.",
            "12",
            "7.5e-1",
            "-2.5E3",
            "1.23456E-07",
        ];
        for c in cases {
            let want: f64 = c.parse().unwrap();
            let got = fast_e(c.as_bytes()).unwrap();
            assert_eq!(got.to_bits(), want.to_bits(), "{c}");
        }
        // an exhaustive sweep of E12.5 mantissas at a few exponents
        for e in [-30i32, -22, -9, -1, 0, 1, 9, 22] {
            for m in (100_000u32..1_000_000).step_by(997) {
                let c = format!("{}.{:05}E{e:+03}", m / 100_000, m % 100_000);
                let want: f64 = c.parse().unwrap();
                match fast_e(c.as_bytes()) {
                    Some(got) => assert_eq!(got.to_bits(), want.to_bits(), "{c}"),
                    None => assert!(e.unsigned_abs() + 5 > 22, "{c} refused"),
                }
            }
        }
        for bad in ["", "-", "E5", "1.2.3", "1.0E", "1.0Ex", "1.0E+5x", "nan", "inf", "1,5", "1.0E+99999"] {
            assert!(fast_e(bad.as_bytes()).is_none(), "{bad}");
        }
    }
}
