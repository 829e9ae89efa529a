//! Reader of Abaqus/CalculiX `.inp` decks (the subset a deck-structure modal model needs)
//! into a [`Model`], with `file:line:col` errors and warnings.
//!
//! # Files and lines
//! Each file is read once, as bytes, and refused unless it is a regular file (a FIFO, a
//! device, a directory); its text is UTF-8 (a byte-order mark is skipped; a byte that is not
//! UTF-8 is an error at its line, column and byte offset). [`read_inp_files`] returns every
//! file opened ([`SourceFile`]: path as opened, path shown in messages, canonical path,
//! blake3 of the bytes parsed), whether the read succeeded or not; [`Preread`] and
//! [`read_inp_with`] let a caller that compared those digests hand its bytes over, so the
//! cache key, the watcher and the parse see one list.
//!
//! Keywords and parameters are case-insensitive and blank-insensitive (`*BEAMSECTION` is
//! `*BEAM SECTION`, `REFNODE` is `REF NODE`, as CalculiX reads them); `**` starts a comment
//! line; blank lines are skipped; `NAME = VALUE` parameters may carry blanks and quotes
//! (`INPUT = "sub file.inp"`). A keyword line ending with a comma is continued by the next
//! line only when that line holds parameters (`NAME=VALUE` or a value-less parameter of the
//! keyword: `GENERATE`, `NLGEOM`, …); otherwise it is the keyword's first data line
//! (`*BOUNDARY,` then `DECK, ENCASTRE`). A data line is one record: a trailing comma ends it
//! with an empty field; only an element record that needs more nodes continues on the next
//! line. An empty field is a zero (or a default). Text before the first keyword is skipped
//! with a warning. An empty, comment-only, keyword-less or element-less model is an error
//! that says so. Units are whatever the deck uses consistently; deckspec's conventions are SI
//! (m, kg, s, N, Pa).
//!
//! Every keyword is read, skipped with a warning that says why skipping cannot change the
//! modes, or refused (the tables of `keywords.rs`, audited in `assets/manual/inp-audit.md`);
//! a keyword or parameter deckspec does not know is refused. Every data line is read to its
//! last field: a field deckspec does not read is an error at its file:line:col.
//!
//! # Subset
//! - `*HEADING` (skipped), `*NODE [, NSET=]`, `*ELEMENT, TYPE=B31|B33|T3D2|MASS|SPRING1|
//!   SPRING2|SPRINGA|S4|S4R|S3 [, ELSET=]`, `*NSET`/`*ELSET` (ids or names of earlier sets,
//!   `GENERATE` ranges; undefined ids inside a range are skipped with a warning).
//! - `*MATERIAL, NAME=` with `*ELASTIC` (E, ν[, temperature]; `TYPE=ISOTROPIC` only, one data
//!   line), `*DENSITY` (ρ[, temperature], one line) and `*NO COMPRESSION`.
//! - **Cables:** `*NO COMPRESSION` marks the material tension-only. Truss (T3D2) elements of
//!   such a material become cables, [`Property::Truss`](crate::model::Property::Truss) with
//!   `cable: true`: linear elastic about a pretensioned state, which must be given by
//!   `*INITIAL CONDITIONS, TYPE=STRESS` with S11 > 0 (an error otherwise). A T3D2 of an
//!   ordinary material is a plain bar and may have no pretension. On beams and shells
//!   `*NO COMPRESSION` has no effect (warning).
//! - `*BEAM SECTION, ELSET=, MATERIAL=, SECTION=RECT|CIRC|PIPE|BOX|I`: first data line the
//!   dimensions in Abaqus order (RECT a, b; CIRC r; PIPE outer r, wall t; BOX a, b, t1..t4;
//!   I l, h, b1, b2, t1, t2, t3); optional second line n1 (default (0, 0, −1), as Abaqus).
//!   BOX walls are taken in the Abaqus order t1 (+1 side), t2 (+2), t3 (−1), t4 (−2): the
//!   reader checks t1 + t3 < a and t2 + t4 < b. Geometric checks: PIPE t ≤ r, I t1 + t2 < h
//!   and t3 ≤ min(b1, b2); n1 must not be zero nor parallel to a beam's axis.
//! - `*BEAM GENERAL SECTION, ELSET=, MATERIAL= [, SECTION=GENERAL]`: A, I11, I12, I22, J
//!   (warping constants after J are ignored with a warning: B31/B33 have no warping DOF) on
//!   line 1, n1 on line 2. E, G and ρ come from `MATERIAL=` (a deckspec requirement: the
//!   Abaqus form with E and G on a third data line is rejected).
//! - `*SOLID SECTION, ELSET=, MATERIAL=` on T3D2 (area), `*SHELL SECTION, ELSET=, MATERIAL=
//!   [, OFFSET=number|SPOS|SNEG]` (thickness[, integration points ≥ 3, ≥ 2 with Gauss]),
//!   `*MASS, ELSET=` (mass), `*ROTARY INERTIA, ELSET=` (I11 I22 I33 I12 I13 I23, merged with
//!   the `*MASS` of the same set), `*SPRING, ELSET=` (DOF or DOF pair, then stiffness).
//! - `*BOUNDARY` (node or node set; first DOF, last DOF, value that must be zero; or
//!   ENCASTRE, PINNED, XSYMM, YSYMM, ZSYMM, XASYMM, YASYMM, ZASYMM),
//!   `*INITIAL CONDITIONS, TYPE=STRESS` (element or set, S11 = axial stress; the other
//!   components must be zero), `*INCLUDE, INPUT=` (relative to the including file).
//! - **Steps:** `*STEP` .. `*END STEP`; `*FREQUENCY` with `N[, lower, upper]` (Hz): N modes
//!   from the lower frequency up, none above the upper ([`crate::model::FrequencyBand`];
//!   a fourth field is an error). A PERTURBATION frequency step after a step with loads is
//!   refused (prestress is not computed yet), and so is an NLGEOM static step before it;
//!   without PERTURBATION the loads are no preload (warning), as in CalculiX. After the
//!   frequency step, steps and step data are skipped; nodes, elements, sets, materials and
//!   initial conditions are read (CalculiX reads them there); other model data is refused.
//! - **Rigid links** (eliminated exactly in assembly, `crate::assembly`):
//!   `*RIGID BODY, NSET=|ELSET=, REF NODE= [, ROT NODE=]` (CalculiX: every node of the set,
//!   or of the set's elements, follows the REF NODE rigidly in all six DOFs; with ROT NODE its
//!   translations are the body's rotations) and `*MPC` with data lines `BEAM|TIE|PIN,
//!   dependent node or node set, master node` (Abaqus order). Chained links, supported
//!   dependent DOFs, unknown nodes and sets are errors at the link's line.
//! - `*EQUATION` (any number of terms, node sets as terms, the first term dependent),
//!   `*SURFACE, TYPE=NODE` and `*COUPLING` + `*KINEMATIC` (DOF lines) or `*DISTRIBUTING`
//!   (uniform weights, RBE3-like) become exact constraint equations (`Model::equations`).
//! - **Parts:** `*PART` .. `*END PART` (mesh, sets, sections, masses, springs, node
//!   surfaces), `*ASSEMBLY` .. `*END ASSEMBLY`, `*INSTANCE, NAME=, PART=` (translation line,
//!   rotation line: axis points a, b and the angle in degrees, applied after the translation)
//!   .. `*END INSTANCE`; flattened once (`flatten.rs`): each instance its own copy, internal
//!   ids, labels `Mast-1.13` kept in `Model::node_labels`, sets `MAST-1.BASE`, and
//!   `Mast-1.13`/`Mast-1.Base`/`INSTANCE=` references at assembly and model level.
//! - Output requests are skipped silently; loads, damping, other procedures and properties
//!   whose users are refused are skipped with a warning; keywords whose omission would change
//!   the mechanics (`*TRANSFORMF`, a cyclic `*TIE`, couplings on element surfaces,
//!   `*MODEL CHANGE`, `*CHANGE …`, …) are errors, and so is any keyword deckspec does not know.

mod deck;
mod flatten;
mod keywords;
mod lexer;
mod resolve;
mod source;
mod values;

use std::path::Path;

use crate::model::{Model, ModelError};

pub use resolve::COINCIDENT_REL_TOL;
pub use source::{InpRead, Preread, ReadError, SourceFile, read_regular};

/// Reads the `.inp` file at `path` (named as given in messages). `*INCLUDE, INPUT=` paths are
/// relative to the including file.
pub fn read_inp(path: &Path) -> Result<Model, ModelError> {
    read_inp_with(path, Preread::default()).model
}

/// [`read_inp`], with the list of every file it opened (on failure too).
pub fn read_inp_files(path: &Path) -> InpRead {
    read_inp_with(path, Preread::default())
}

/// [`read_inp_files`] taking the bytes of files already read by [`Preread::check`] instead of
/// reading them again.
pub fn read_inp_with(path: &Path, preread: Preread) -> InpRead {
    let (mut lexer, opened) = lexer::Lexer::open(path, preread);
    let model = opened.and_then(|()| {
        let mut deck = deck::read_deck(&mut lexer)?;
        flatten::flatten(&mut deck)?;
        resolve::resolve(deck, &lexer.root)
    });
    InpRead { model, files: lexer.files, unreadable: lexer.unreadable }
}

/// Parses `.inp` text, naming it `file_name` in messages. `*INCLUDE, INPUT=` paths are
/// relative to the current directory.
pub fn parse_inp_str(text: &str, file_name: &str) -> Result<Model, ModelError> {
    let mut lexer = lexer::Lexer::from_text(text, file_name);
    let mut deck = deck::read_deck(&mut lexer)?;
    flatten::flatten(&mut deck)?;
    resolve::resolve(deck, &lexer.root)
}
