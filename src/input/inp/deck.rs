//! First pass over the cards: dispatches keywords, reads and range-checks their data lines
//! into raw records that still refer to nodes, elements, sets and materials by id or name
//! (resolved in `resolve.rs`, so definitions may come in any order).
//!
//! Every keyword is read, skipped by the tables of [`super::keywords`] (which say why
//! skipping cannot change the modes), or refused; so is every parameter: one a keyword does
//! not read is an error unless it is listed there as harmless. Every data line is read to its
//! last field: a field deckspec does not read is an error at its file:line:col.

mod blocks;
mod lines;
mod parts;
mod raw;
mod sections;
mod steps;
mod ties;

use super::keywords::{self, Class};
use super::lexer::{Card, DataLine, Field, Keyword, Lexer, normalise, squash};
use super::values::{err_at, id, looks_like_id};
use crate::model::{Diagnostic, Dof, ElementType, ModelError, SourceLoc};

pub(crate) use raw::*;
use steps::Step;

/// The solid records of one `*ELEMENT` block that give more node fields than the type has
/// nodes (`lines.rs`, `Reader::element`): the first one, and how many.
struct ExtraNodeFields {
    /// The first field not read, of the first such record.
    loc: SourceLoc,
    /// That record's element id and the fields not read.
    element: u64,
    fields: Vec<String>,
    records: usize,
}

impl ExtraNodeFields {
    /// Counts one more such record; the first one is kept for the warning.
    fn add(tally: &mut Option<Self>, (element, loc, fields): (u64, SourceLoc, Vec<String>)) {
        match tally {
            Some(t) => t.records += 1,
            None => *tally = Some(Self { loc, element, fields, records: 1 }),
        }
    }
}

/// Where the data lines of the current keyword go.
enum Block {
    /// Before the first keyword: the first line of text met there and the count.
    Start {
        first: Option<SourceLoc>,
        lines: usize,
    },
    /// A keyword that takes no data lines.
    NoData(String),
    /// Data lines skipped; `warning` (if any) is reported with their count when the block ends.
    Skip {
        warning: Option<(SourceLoc, String, String)>,
        lines: usize,
    },
    Node {
        nset: Option<String>,
        first: usize,
    },
    Element {
        kind: ElementType,
        elset: Option<String>,
        first: usize,
        /// A record that needs more nodes and ended with a comma: continued by the next line.
        pending: Option<DataLine>,
        /// Solid records with node fields after the type's last node, which CalculiX does not
        /// read: reported once when the block ends.
        extra: Option<ExtraNodeFields>,
    },
    Set,
    Boundary,
    Stress,
    Mpc,
    /// `*EQUATION`: the equation being read (declared count not reached yet).
    Equation(Option<RawEquation>),
    /// `*SURFACE, TYPE=NODE`: members go to the last surface of the deck.
    Surface,
    /// `*KINEMATIC`/`*DISTRIBUTING`: the coupling, its DOF lines read so far.
    Coupling(RawCoupling),
    /// Keywords whose data lines are read together when the block ends.
    Collect(Keyword, Vec<DataLine>),
    /// `*INSTANCE`: its translation and rotation lines.
    Instance,
    /// `*TIE`: its data line (slave surface, master surface).
    Tie(RawTie),
}

/// The reading state of the first pass.
struct Reader {
    deck: Deck,
    block: Block,
    /// The material that `*ELASTIC`, `*DENSITY`... belong to.
    material: Option<usize>,
    /// The step being read (`*STEP` .. `*END STEP`).
    step: Option<Step>,
    /// Inside a step after the frequency step (skipped whole).
    skipping_step: bool,
    /// Loads of an earlier step (its `*STEP` line, the first load's keyword and line): a
    /// preload if a PERTURBATION frequency step follows.
    prior_loads: Option<(SourceLoc, String, SourceLoc)>,
    /// The loads of that step, read if a PERTURBATION frequency step takes them as preload.
    prior_step_loads: Option<steps::StepLoads>,
    /// A second step with loads before the frequency step (its `*STEP` line).
    second_loaded_step: Option<SourceLoc>,
    /// Where the frequency step ended: what follows cannot change its modes and is skipped.
    after_frequency: Option<SourceLoc>,
    /// Keyword lines skipped after the frequency step, and the first of them.
    skipped_after: Option<(SourceLoc, usize)>,
    /// A `*COUPLING` waiting for its `*KINEMATIC` or `*DISTRIBUTING`.
    coupling: Option<(Field, Field, SourceLoc)>,
    /// The `*PART` being read (its records go to a deck of their own).
    part: Option<parts::OpenPart>,
    /// Inside `*ASSEMBLY` (its line), and the assembly once ended.
    assembly: Option<SourceLoc>,
    assembly_ended: Option<SourceLoc>,
    /// The `*INSTANCE` being read.
    instance: Option<RawInstance>,
}

/// Reads every card of `lexer` into a [`Deck`].
pub(crate) fn read_deck(lexer: &mut Lexer) -> Result<Deck, ModelError> {
    let mut r = Reader {
        deck: Deck::default(),
        block: Block::Start { first: None, lines: 0 },
        material: None,
        step: None,
        skipping_step: false,
        prior_loads: None,
        prior_step_loads: None,
        second_loaded_step: None,
        after_frequency: None,
        skipped_after: None,
        coupling: None,
        part: None,
        assembly: None,
        assembly_ended: None,
        instance: None,
    };
    while let Some(card) = lexer.next_card()? {
        match card {
            Card::Keyword(kw) => {
                r.finish_block()?;
                r.keyword(kw)?;
            }
            Card::Data(line) => r.data(line)?,
        }
    }
    r.finish_block()?;
    if let Some((_, _, loc)) = &r.coupling {
        return Err(coupling_alone(loc));
    }
    r.structure_end()?;
    if lexer.counts.keywords == 0 {
        let c = lexer.counts;
        let msg = if c.lines == 0 && c.comments == 0 {
            "the file is empty: there is no model to read".to_string()
        } else if c.lines == 0 {
            format!(
                "the file holds only comments ({} line{}): there is no model to read",
                c.comments,
                plural(c.comments)
            )
        } else {
            format!(
                "no keyword line (a line starting with *) in {} line{} of text: this is not an .inp deck",
                c.lines,
                plural(c.lines)
            )
        };
        return Err(ModelError::new(None, Some(lexer.root.to_string()), msg));
    }
    if let Some(step) = &r.step {
        r.deck.warnings.push(Diagnostic::warning(
            Some(&step.loc),
            Some("*STEP".into()),
            "no *END STEP before the end of the input; the step was closed there",
        ));
    }
    if let Some((loc, n)) = &r.skipped_after {
        r.deck.warnings.push(Diagnostic::warning(
            Some(loc),
            None,
            format!(
                "{n} keyword line{} of steps and step data after the frequency step skipped: they cannot \
                 change its modes",
                plural(*n)
            ),
        ));
    }
    Ok(r.deck)
}

/// A DOF number 1..6.
fn dof(f: &Field, entity: &str) -> Result<Dof, ModelError> {
    let n = f.text.parse::<u32>().ok().and_then(Dof::from_abaqus);
    n.ok_or_else(|| err_at(f, entity, format!("degree of freedom '{}' is not one of 1..6", f.text)))
}

/// Upper-cased copy of a field (set and material names).
fn upper(f: &Field) -> Field {
    Field { text: normalise(&f.text), loc: f.loc.clone() }
}

/// A node/element id or a set name.
fn target(f: &Field, entity: &str, what: &str) -> Result<Target, ModelError> {
    if f.text.is_empty() {
        return Err(err_at(f, entity, format!("missing {what}")));
    }
    Ok(if looks_like_id(f) {
        Target::Id(id(f, entity, what)?, f.loc.clone())
    } else {
        Target::Set(normalise(&f.text), f.loc.clone())
    })
}

/// A `*COUPLING` not followed by `*KINEMATIC` or `*DISTRIBUTING`.
fn coupling_alone(loc: &SourceLoc) -> ModelError {
    ModelError::new(
        Some(loc),
        Some("*COUPLING".into()),
        "must be followed by *KINEMATIC or *DISTRIBUTING (the kind of coupling)",
    )
}

fn plural(n: usize) -> &'static str {
    if n == 1 { "" } else { "s" }
}

/// Parameters a keyword does not read are errors, except those listed in `harmless` (which
/// cannot change the modes; see `assets/manual/inp-audit.md`).
fn check_params(kw: &Keyword, read: &[&str], harmless: &[&str]) -> Result<(), ModelError> {
    let known = |name: &str| read.iter().chain(harmless).any(|k| squash(k) == squash(name));
    match kw.params.iter().find(|p| !known(&p.name)) {
        Some(p) => Err(ModelError::new(
            Some(&p.loc),
            Some(kw.entity()),
            format!(
                "parameter {} is not read by deckspec; it is refused, as ignoring it could change the \
                 results",
                p.name
            ),
        )),
        None => Ok(()),
    }
}

/// Parameters known to change the mechanics, refused with that said.
fn reject_params(kw: &Keyword, names: &[&str]) -> Result<(), ModelError> {
    match kw.params.iter().find(|p| names.iter().any(|n| squash(n) == squash(&p.name))) {
        Some(p) => Err(ModelError::new(
            Some(&p.loc),
            Some(kw.entity()),
            format!("parameter {} is not supported yet; ignoring it would change the results", p.name),
        )),
        None => Ok(()),
    }
}

/// Whether a keyword belongs to the material defined before it (so that it does not end it).
fn material_option(name: &str) -> bool {
    matches!(name, "ELASTIC" | "DENSITY" | "NO COMPRESSION" | "DAMPING")
        || matches!(keywords::lookup(name), Some((_, Class::Skip(why))) if why.starts_with("material option"))
}

impl Reader {
    fn warn(&mut self, loc: &SourceLoc, entity: String, msg: impl Into<String>) {
        self.deck.warnings.push(Diagnostic::warning(Some(loc), Some(entity), msg));
    }

    fn skip(&mut self, kw: &Keyword, why: Option<&str>) {
        let warning = why.map(|w| (kw.loc.clone(), kw.entity(), w.to_string()));
        self.block = Block::Skip { warning, lines: 0 };
    }

    fn keyword(&mut self, kw: Keyword) -> Result<(), ModelError> {
        if self.after_frequency.is_some() && !self.after_frequency_keyword(&kw)? {
            return Ok(());
        }
        if self.structure_keyword(&kw)? {
            return Ok(());
        }
        let name = kw.name.clone();
        if let Some((_, _, loc)) = &self.coupling {
            if name != "KINEMATIC" && name != "DISTRIBUTING" {
                return Err(coupling_alone(loc));
            }
        }
        if !material_option(&name) {
            self.material = None;
        }
        if keywords::is_change(&name) && keywords::lookup(&name).is_none() {
            return Err(ModelError::new(
                Some(&kw.loc),
                Some(kw.entity()),
                "not supported yet: a change of the model between steps would change the results",
            ));
        }
        let class = keywords::lookup(&name).map(|(_, c)| c);
        match class {
            None => {
                return Err(ModelError::new(
                    Some(&kw.loc),
                    Some(kw.entity()),
                    "keyword not known to deckspec; it is refused, as ignoring it could change the \
                     results (the keywords read and skipped are listed in the manual, inp-reader.md)",
                ));
            }
            Some(Class::Refuse) => {
                return Err(ModelError::new(
                    Some(&kw.loc),
                    Some(kw.entity()),
                    "not supported yet; ignoring it would change the results",
                ));
            }
            Some(Class::Silent) => {
                self.skip(&kw, None);
                return Ok(());
            }
            Some(Class::Skip(why)) => {
                if why.starts_with("loads") {
                    self.load_seen(&kw);
                }
                self.skip(&kw, Some(why));
                return Ok(());
            }
            Some(Class::Read) => {}
        }
        match name.as_str() {
            "NODE" => {
                check_params(&kw, &["NSET", "SYSTEM"], &[])?;
                if let Some(sys) = kw.optional("SYSTEM") {
                    if !sys.text.eq_ignore_ascii_case("R") {
                        return Err(err_at(
                            sys,
                            &kw.entity(),
                            format!("SYSTEM={} is not supported (only rectangular, SYSTEM=R)", sys.text),
                        ));
                    }
                }
                let nset = kw.optional("NSET").map(|f| normalise(&f.text));
                self.block = Block::Node { nset, first: self.deck.nodes.len() };
            }
            "ELEMENT" => {
                check_params(&kw, &["TYPE", "ELSET"], &[])?;
                let ty = kw.required("TYPE")?;
                let kind = keywords::element_type(&squash(&ty.text)).ok_or_else(|| {
                    // gmsh writes every 2D element as a plane-stress one.
                    let shell = match squash(&ty.text).as_str() {
                        "CPS3" => {
                            "; CPS3 is a plane-stress triangle without bending (gmsh writes 2D \
                                   elements so): for a shell mesh write S3"
                        }
                        "CPS4" | "CPS4R" => {
                            "; CPS4 is a plane-stress quadrilateral without bending (gmsh \
                                             writes 2D elements so): for a shell mesh write S4"
                        }
                        _ => "",
                    };
                    err_at(
                        ty,
                        &kw.entity(),
                        format!(
                            "element type {} is not supported (supported: B31, B33, T3D2, MASS, SPRING1, \
                             SPRING2, SPRINGA, S4, S4R, S3, S8R, S8, S6, B32, B32R, C3D4, C3D6, C3D8, C3D8I, C3D8R, \
                             C3D10, C3D15, C3D20, C3D20R){shell}",
                            ty.text
                        ),
                    )
                })?;
                let elset = kw.optional("ELSET").map(|f| normalise(&f.text));
                self.block = Block::Element {
                    kind,
                    elset,
                    first: self.deck.elements.len(),
                    pending: None,
                    extra: None,
                };
            }
            "NSET" | "ELSET" => {
                let node = name == "NSET";
                // UNSORTED keeps the order of the members, INTERNAL hides the set in Abaqus/CAE:
                // neither changes which nodes or elements a set holds.
                check_params(&kw, &[&name, "GENERATE", "INSTANCE"], &["UNSORTED", "INTERNAL"])?;
                let set = normalise(&kw.required(&name)?.text);
                let instance = kw.optional("INSTANCE").map(upper);
                if let (Some(i), Some(p)) = (&instance, &self.part) {
                    return Err(err_at(
                        i,
                        &kw.entity(),
                        format!(
                            "INSTANCE= names an instance of the assembly; inside part {} (at {}) the \
                             members are the part's own",
                            p.written, p.loc
                        ),
                    ));
                }
                if node && kw.param("UNSORTED").is_some() {
                    self.deck.unsorted_sets.insert(set.clone());
                }
                self.deck.set_ops.push(SetOp::Set { node, name: set, entries: Vec::new(), instance });
                if kw.param("GENERATE").is_some() {
                    self.block = Block::Collect(kw, Vec::new());
                } else {
                    self.block = Block::Set;
                }
            }
            "MATERIAL" => {
                check_params(&kw, &["NAME"], &[])?;
                let name = kw.required("NAME")?.text.clone();
                self.deck.materials.push(RawMaterial {
                    name,
                    loc: kw.loc.clone(),
                    young: None,
                    poisson: None,
                    density: None,
                    no_compression: false,
                });
                self.material = Some(self.deck.materials.len() - 1);
                self.block = Block::NoData(kw.entity());
            }
            "ELASTIC" | "DENSITY" | "NO COMPRESSION" => {
                if self.material.is_none() {
                    return Err(ModelError::new(
                        Some(&kw.loc),
                        Some(kw.entity()),
                        "must follow a *MATERIAL definition",
                    ));
                }
                if name == "NO COMPRESSION" {
                    check_params(&kw, &[], &[])?;
                    if let Some(m) = self.material {
                        self.deck.materials[m].no_compression = true;
                    }
                    self.block = Block::NoData(kw.entity());
                } else {
                    self.block = Block::Collect(kw, Vec::new());
                }
            }
            "BEAM SECTION"
            | "BEAM GENERAL SECTION"
            | "SOLID SECTION"
            | "SHELL SECTION"
            | "NODAL THICKNESS"
            | "MASS"
            | "ROTARY INERTIA"
            | "SPRING" => {
                self.block = Block::Collect(kw, Vec::new());
            }
            "RIGID BODY" => {
                self.rigid_body(&kw)?;
                self.block = Block::NoData(kw.entity());
            }
            "MPC" => {
                reject_params(&kw, &["USER", "MODE"])?;
                check_params(&kw, &[], &[])?;
                self.block = Block::Mpc;
            }
            "SURFACE" => self.surface(&kw)?,
            "COUPLING" => {
                reject_params(&kw, &["ORIENTATION", "INFLUENCE RADIUS"])?;
                check_params(&kw, &["REF NODE", "SURFACE"], &["CONSTRAINT NAME"])?;
                let ref_node = kw.required("REF NODE")?.clone();
                let surface = upper(kw.required("SURFACE")?);
                self.coupling = Some((ref_node, surface, kw.loc.clone()));
                self.block = Block::NoData(kw.entity());
            }
            "KINEMATIC" | "DISTRIBUTING" => {
                let Some((ref_node, surface, loc)) = self.coupling.take() else {
                    return Err(ModelError::new(
                        Some(&kw.loc),
                        Some(kw.entity()),
                        "must follow a *COUPLING (which names the reference node and the surface)",
                    ));
                };
                let kind = if name == "KINEMATIC" {
                    check_params(&kw, &[], &[])?;
                    CouplingKind::Kinematic
                } else {
                    reject_params(&kw, &["COUPLING"])?;
                    check_params(&kw, &["WEIGHTING METHOD"], &[])?;
                    if let Some(w) = kw.optional("WEIGHTING METHOD") {
                        if squash(&w.text) != "UNIFORM" {
                            return Err(err_at(
                                w,
                                &kw.entity(),
                                format!(
                                    "WEIGHTING METHOD={} is not supported (only UNIFORM, the default)",
                                    w.text
                                ),
                            ));
                        }
                    }
                    CouplingKind::Distributing
                };
                self.block = Block::Coupling(RawCoupling { ref_node, surface, loc, kind, dofs: 0 });
            }
            "TIE" => self.tie(&kw)?,
            "TRANSFORM" => {
                check_params(&kw, &["NSET", "TYPE"], &[])?;
                kw.required("NSET")?;
                self.block = Block::Collect(kw, Vec::new());
            }
            "EQUATION" => {
                check_params(&kw, &[], &[])?;
                self.block = Block::Equation(None);
            }
            "BOUNDARY" => {
                // AMPLITUDE= gives the time history of prescribed values, which must be zero here.
                check_params(&kw, &["OP"], &["AMPLITUDE"])?;
                if let Some(op) = kw.optional("OP") {
                    if !op.text.eq_ignore_ascii_case("MOD") {
                        return Err(err_at(
                            op,
                            &kw.entity(),
                            format!("OP={} is not supported (boundary conditions only accumulate)", op.text),
                        ));
                    }
                }
                self.block = Block::Boundary;
            }
            "INITIAL CONDITIONS" => {
                check_params(&kw, &["TYPE"], &[])?;
                let ty = kw.required("TYPE")?;
                match squash(&ty.text).as_str() {
                    "STRESS" => self.block = Block::Stress,
                    // Initial temperatures (deckspec's materials hold at every temperature, and
                    // a thermal load before a PERTURBATION frequency step is refused), velocities
                    // (dynamics), plastic strains (the material is linear elastic), user state
                    // variables (user materials are refused) and fluid states.
                    "TEMPERATURE" | "VELOCITY" | "PLASTICSTRAIN" | "SOLUTION" | "FLUIDVELOCITY"
                    | "PRESSURE" | "TOTALPRESSURE" | "STATICPRESSURE" | "MASSFLOW" => {
                        let why = format!("TYPE={} does not enter a frequency analysis; ignored", ty.text);
                        self.skip(&kw, Some(&why));
                    }
                    _ => {
                        return Err(err_at(
                            ty,
                            &kw.entity(),
                            format!(
                                "TYPE={} is not supported (read: STRESS; skipped: TEMPERATURE, VELOCITY, \
                                 PLASTIC STRAIN, SOLUTION and fluid states); ignoring it could change the results",
                                ty.text
                            ),
                        ));
                    }
                }
            }
            "STEP" | "END STEP" | "STATIC" | "FREQUENCY" => self.step_keyword(kw)?,
            "CLOAD" | "DLOAD" => self.load_keyword(kw),
            // *HEADING and *INCLUDE never get here (silent; read by the lexer).
            _ => self.skip(&kw, None),
        }
        Ok(())
    }
}
