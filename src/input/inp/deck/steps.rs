//! Steps: `*STEP` .. `*END STEP`, the `*FREQUENCY` request with its frequency band, and the
//! preload rules. What CalculiX (ccx 2.20) does, run on a cantilever column at half its Euler
//! load (tests/data/inp/ccx/README.md): a linear `*STATIC` step with loads followed by
//! `*STEP, PERTURBATION` + `*FREQUENCY` gives the prestressed modes (12.08 Hz instead of
//! 16.74 Hz); without PERTURBATION the loads of the static step are no preload (16.74 Hz),
//! even after an NLGEOM static step (the geometry alone is updated); loads inside the
//! frequency step are ignored. deckspec reads the same (issue #19): the `*CLOAD`, `*DLOAD`
//! GRAV and non-zero `*BOUNDARY` values of one linear `*STATIC` step become the model's
//! preload ([`crate::model::Model::preload`]) when a `*STEP, PERTURBATION` frequency step
//! follows; without PERTURBATION they are no preload (a warning says so) and are not read
//! further. An NLGEOM static step before the frequency step is refused (Abaqus takes its end
//! as the base state of the frequency step), and so are loads in more than one step before a
//! PERTURBATION frequency step. Steps after the frequency step are skipped.

use super::super::keywords::LOADS;
use super::super::lexer::{DataLine, Keyword, normalise, squash};
use super::super::values::{at_most, err_at, id, real};
use super::{
    Block, FrequencyBand, RawCload, RawGravity, RawPreload, RawPrescribed, RawPressure, Reader, Target,
    check_params, dof, target,
};
use crate::model::{Diagnostic, Dof, ModelError, SourceLoc};

/// The loads of a step before the frequency step, kept as read until a PERTURBATION
/// frequency step takes them as preload.
pub(super) struct StepLoads {
    /// The `*STEP` line and its NAME=.
    pub loc: SourceLoc,
    pub name: Option<String>,
    /// Whether the step is a `*STATIC` one.
    pub is_static: bool,
    /// Its `*CLOAD` and `*DLOAD` blocks.
    pub blocks: Vec<(Keyword, Vec<DataLine>)>,
    pub prescribed: Vec<RawPrescribed>,
    /// The first load keyword of the step that a preload does not read (`*DSLOAD`,
    /// `*TEMPERATURE`, ...) and where.
    pub unread: Option<(String, SourceLoc)>,
}

/// The step being read.
pub(super) struct Step {
    /// The `*STEP` line.
    pub loc: SourceLoc,
    pub nlgeom: bool,
    /// Where its PERTURBATION parameter is.
    pub perturbation: Option<SourceLoc>,
    /// Its first load: the keyword and where.
    pub loads: Option<(String, SourceLoc)>,
    /// It holds the `*FREQUENCY` procedure.
    pub frequency: bool,
    /// Its loads as read.
    pub held: StepLoads,
}

impl Step {
    /// A non-zero `*BOUNDARY` value in this (non-frequency) step.
    pub(super) fn prescribed(&mut self, target: Target, dofs: Vec<Dof>, value: f64, loc: SourceLoc) {
        if self.loads.is_none() {
            self.loads = Some(("*BOUNDARY".into(), loc.clone()));
        }
        self.held.prescribed.push(RawPrescribed { target, dofs, value, loc });
    }
}

impl Reader {
    /// A load keyword (or a load-like input): remembered for the preload rule.
    pub(super) fn load_seen(&mut self, kw: &Keyword) {
        if let Some(step) = &mut self.step {
            if !step.frequency && step.loads.is_none() {
                step.loads = Some((kw.entity(), kw.loc.clone()));
            }
            // An *AMPLITUDE defines a time history and loads nothing (a load that names one is
            // refused by its parameters).
            let read = matches!(kw.name.as_str(), "CLOAD" | "DLOAD" | "AMPLITUDE");
            if !step.frequency && !read && step.held.unread.is_none() {
                step.held.unread = Some((kw.entity(), kw.loc.clone()));
            }
        }
    }

    /// `*STEP`, `*END STEP`, `*STATIC`, `*FREQUENCY`.
    pub(super) fn step_keyword(&mut self, kw: Keyword) -> Result<(), ModelError> {
        match kw.name.as_str() {
            "STEP" => {
                if let Some(step) = &self.step {
                    return Err(ModelError::new(
                        Some(&kw.loc),
                        Some(kw.entity()),
                        format!("a step is already open (the *STEP at {} has no *END STEP)", step.loc),
                    ));
                }
                // Increment counts and limits, names, the amplitude default, the matrix
                // storage and extrapolation choices: none changes a linear frequency step.
                check_params(
                    &kw,
                    &["NLGEOM", "PERTURBATION"],
                    &["INC", "INCF", "NAME", "AMPLITUDE", "UNSYMM", "EXTRAPOLATION", "THERMAL NETWORK"],
                )?;
                let nlgeom = kw.param("NLGEOM").is_some_and(|p| {
                    p.value.as_ref().is_none_or(|v| v.text.is_empty() || v.text.eq_ignore_ascii_case("YES"))
                });
                let perturbation = kw.param("PERTURBATION").map(|p| p.loc.clone());
                let held = StepLoads {
                    loc: kw.loc.clone(),
                    name: kw.optional("NAME").map(|n| n.text.clone()),
                    is_static: false,
                    blocks: Vec::new(),
                    prescribed: Vec::new(),
                    unread: None,
                };
                self.step = Some(Step {
                    loc: kw.loc.clone(),
                    nlgeom,
                    perturbation,
                    loads: None,
                    frequency: false,
                    held,
                });
                // Abaqus allows one data line with a description of the step.
                self.block = Block::Skip { warning: None, lines: 0 };
            }
            "END STEP" => {
                let Some(step) = self.step.take() else {
                    return Err(ModelError::new(Some(&kw.loc), Some(kw.entity()), "no *STEP is open"));
                };
                if step.frequency {
                    self.after_frequency = Some(kw.loc.clone());
                } else if let Some((load, at)) = step.loads {
                    if self.prior_loads.is_none() {
                        self.prior_loads = Some((step.loc, load, at));
                        self.prior_step_loads = Some(step.held);
                    } else if self.second_loaded_step.is_none() {
                        self.second_loaded_step = Some(step.loc);
                    }
                }
                self.block = Block::NoData(kw.entity());
            }
            "STATIC" => {
                if self.step.as_ref().is_some_and(|s| s.nlgeom) {
                    return Err(ModelError::new(
                        Some(&kw.loc),
                        Some(kw.entity()),
                        "a geometrically nonlinear (NLGEOM) static step before the frequency step \
                         would prestress the structure; not supported yet: give the pretension by \
                         *INITIAL CONDITIONS, TYPE=STRESS",
                    ));
                }
                if let Some(step) = &mut self.step {
                    step.held.is_static = true;
                }
                // Its data line (time incrementation) does not change a linear static state.
                self.skip(&kw, None);
            }
            _ => self.frequency_keyword(kw)?,
        }
        Ok(())
    }

    /// The `*FREQUENCY` keyword line: inside a step, the only one, and not prestressed.
    fn frequency_keyword(&mut self, kw: Keyword) -> Result<(), ModelError> {
        let entity = kw.entity();
        // Solver, storage and normalisation choices, Abaqus' Lanczos and AMS settings: none
        // changes which modes a frequency step has.
        check_params(
            &kw,
            &[],
            &[
                "SOLVER",
                "STORAGE",
                "GLOBAL",
                "CYCMPC",
                "EIGENSOLVER",
                "NORMALIZATION",
                "ACOUSTIC COUPLING",
                "PROPERTY EVALUATION",
                "BIAS",
                "NUMBER INTERVAL",
                "SIM",
                "DAMPING PROJECTION",
            ],
        )?;
        if let Some(s) = kw.optional("SOLVER").filter(|s| squash(&s.text) == "MATRIXSTORAGE") {
            return Err(err_at(
                s,
                &entity,
                "SOLVER=MATRIXSTORAGE only writes K and M (no modes); deckspec does not read it (use \
                 `deckspec modes --export-mtx` for the matrices)",
            ));
        }
        let Some(step) = &mut self.step else {
            return Err(ModelError::new(Some(&kw.loc), Some(entity), "must be inside a *STEP"));
        };
        if let Some((_, loc)) = &self.deck.modes_requested {
            return Err(ModelError::new(
                Some(&kw.loc),
                Some(entity),
                format!("only one frequency step is supported; the first is at {loc}"),
            ));
        }
        let perturbation = step.perturbation.clone();
        step.frequency = true;
        if let (Some(at), Some((step_loc, _, _))) = (&perturbation, &self.prior_loads) {
            if let Some(second) = &self.second_loaded_step {
                return Err(ModelError::new(
                    Some(at),
                    Some("*STEP".into()),
                    format!(
                        "PERTURBATION: the steps at {step_loc} and {second} both carry loads; deckspec takes \
                         the preload of one linear *STATIC step only: put all the loads in one step"
                    ),
                ));
            }
            let held = self.prior_step_loads.take();
            if let Some(held) = held {
                if !held.is_static {
                    return Err(ModelError::new(
                        Some(at),
                        Some("*STEP".into()),
                        format!(
                            "PERTURBATION: the loaded step at {step_loc} is not a *STATIC step; deckspec \
                             takes the preload of a linear *STATIC step only"
                        ),
                    ));
                }
                self.deck.preload = Some(preload(held)?);
            }
        } else if let Some((step_loc, load, load_loc)) = &self.prior_loads {
            self.deck.ignored_preload = Some(step_loc.clone());
            self.deck.warnings.push(Diagnostic::warning(
                Some(&kw.loc),
                Some(entity.clone()),
                format!(
                    "the loads of the step at {step_loc} ({load} at {load_loc}) are no preload of this \
                     frequency step (its *STEP has no PERTURBATION): the modes are those of the unloaded \
                     structure, as CalculiX computes them"
                ),
            ));
        }
        self.block = Block::Collect(kw, Vec::new());
        Ok(())
    }

    /// The `*FREQUENCY` data line: number of modes, lower and upper frequency (Hz).
    pub(super) fn frequency(&mut self, kw: &Keyword, lines: &[DataLine]) -> Result<(), ModelError> {
        let entity = kw.entity();
        let Some(line) = lines.first() else {
            return Err(ModelError::new(Some(&kw.loc), Some(entity), "missing data line (number of modes)"));
        };
        if let Some(l) = lines.get(1) {
            return Err(ModelError::new(
                Some(&l.loc),
                Some(entity.clone()),
                format!("unexpected data line: {entity} takes 1 data line"),
            ));
        }
        let f = &line.fields;
        let n = id(&f[0], &entity, "number of modes")?;
        // CalculiX's default for both bounds is -1: no bound.
        let bound = |k: usize, what: &str| -> Result<Option<(f64, SourceLoc)>, ModelError> {
            match f.get(k).filter(|x| !x.text.is_empty()) {
                Some(x) => {
                    let v = real(x, &entity, what)?;
                    Ok((v > 0.0).then(|| (v, x.loc.clone())))
                }
                None => Ok(None),
            }
        };
        let lower = bound(1, "lower frequency")?;
        let upper = bound(2, "upper frequency")?;
        if let (Some((lo, _)), Some((hi, at))) = (&lower, &upper) {
            if hi <= lo {
                return Err(ModelError::new(
                    Some(at),
                    Some(entity),
                    format!("upper frequency {hi} Hz is not above the lower frequency {lo} Hz"),
                ));
            }
        }
        if let Some((k, extra)) = f.iter().enumerate().skip(3).find(|(_, x)| !x.text.is_empty()) {
            return Err(err_at(
                extra,
                &entity,
                format!(
                    "field {} ('{}') is not read by deckspec: the line takes the number of modes and the \
                     lower and upper frequency (Hz); CalculiX reads a fourth field as the minimum time \
                     increment of selective mass scaling (which changes the mass matrix), Abaqus as its \
                     shift point, then its block size and steps: remove it",
                    k + 1,
                    extra.text
                ),
            ));
        }
        self.deck.modes_requested = Some((n as usize, f[0].loc.clone()));
        if lower.is_some() || upper.is_some() {
            self.deck.frequency_band = Some(FrequencyBand {
                lower_hz: lower.map_or(0.0, |(v, _)| v),
                upper_hz: upper.map(|(v, _)| v),
            });
        }
        Ok(())
    }
}

impl Reader {
    /// `*CLOAD`, `*DLOAD`: in a step before the frequency step their data lines are kept (a
    /// preload if a PERTURBATION frequency step follows); elsewhere they are ignored, as
    /// CalculiX ignores loads in a frequency step.
    pub(super) fn load_keyword(&mut self, kw: Keyword) {
        self.load_seen(&kw);
        if self.step.as_ref().is_some_and(|s| !s.frequency) {
            self.block = Block::Collect(kw, Vec::new());
        } else {
            self.skip(&kw, Some(LOADS));
        }
    }

    /// The data lines of a `*CLOAD` or `*DLOAD` in a step before the frequency step.
    pub(super) fn step_load(&mut self, kw: &Keyword, lines: &[DataLine]) {
        if let Some(step) = &mut self.step {
            step.held.blocks.push((kw.clone(), lines.to_vec()));
        }
    }
}

/// Reads the kept loads of the preload step: `*CLOAD` (node or node set, DOF, value) and
/// `*DLOAD` GRAV (element set, element or blank for the whole model, magnitude, direction),
/// `*DLOAD` P and P1 … P6 (element or element set, pressure);
/// anything else that would load the structure is refused.
fn preload(held: StepLoads) -> Result<RawPreload, ModelError> {
    if let Some((load, at)) = &held.unread {
        return Err(ModelError::new(
            Some(at),
            Some(load.clone()),
            "this load of the preload step is not implemented in the static solve (read: *CLOAD, *DLOAD \
             GRAV, non-zero *BOUNDARY values); ignoring it would change the prestressed modes",
        ));
    }
    let mut out = RawPreload {
        step: held.loc,
        name: held.name,
        cloads: Vec::new(),
        gravity: Vec::new(),
        pressure: Vec::new(),
        prescribed: held.prescribed,
    };
    for (kw, lines) in &held.blocks {
        let entity = kw.entity();
        // OP=MOD (the default) adds to the loads of earlier steps, and there are none.
        check_params(kw, &["OP"], &[])?;
        if let Some(op) = kw.optional("OP").filter(|op| !op.text.eq_ignore_ascii_case("MOD")) {
            return Err(err_at(
                op,
                &entity,
                format!("OP={} is not supported in a preload step (read: OP=MOD)", op.text),
            ));
        }
        for line in lines {
            let f = &line.fields;
            if kw.name == "CLOAD" {
                at_most(line, 3, &entity, "the node or node set, the DOF and the value")?;
                let t = target(&f[0], &entity, "node or node set")?;
                let Some(d) = f.get(1).filter(|x| !x.text.is_empty()) else {
                    return Err(ModelError::new(Some(&line.loc), Some(entity), "missing degree of freedom"));
                };
                let d = dof(d, &entity)?;
                let Some(v) = f.get(2).filter(|x| !x.text.is_empty()) else {
                    return Err(ModelError::new(Some(&line.loc), Some(entity), "missing load value"));
                };
                let value = real(v, &entity, "load value")?;
                out.cloads.push(RawCload { target: t, dof: d, value, loc: f[0].loc.clone() });
                continue;
            }
            let Some(ty) = f.get(1).filter(|x| !x.text.is_empty()) else {
                return Err(ModelError::new(Some(&line.loc), Some(entity), "missing load type (GRAV)"));
            };
            let label = normalise(&ty.text);
            // P (a shell's pressure) and P1 … P6 (a solid's face), as CalculiX and Abaqus
            let face = match label.as_str() {
                "P" => Some(None),
                _ => label
                    .strip_prefix('P')
                    .and_then(|n| n.parse::<u8>().ok())
                    .filter(|n| (1..=6).contains(n) && label.len() == 2)
                    .map(Some),
            };
            if let Some(face) = face {
                at_most(line, 3, &entity, "the element or element set, the load type and the pressure")?;
                if f[0].text.is_empty() {
                    return Err(err_at(
                        &f[0],
                        &entity,
                        "a pressure needs the element or element set it acts on",
                    ));
                }
                let t = target(&f[0], &entity, "element or element set")?;
                let Some(v) = f.get(2).filter(|x| !x.text.is_empty()) else {
                    return Err(ModelError::new(Some(&line.loc), Some(entity), "missing pressure value"));
                };
                let value = real(v, &entity, "pressure")?;
                out.pressure.push(RawPressure { target: t, face, label, value, loc: ty.loc.clone() });
                continue;
            }
            if label != "GRAV" {
                return Err(err_at(
                    ty,
                    &entity,
                    format!(
                        "load type {} is not implemented in the static solve of a preload (read: GRAV, P on \
                         shells, P1 … P6 on solid faces); ignoring it would change the prestressed modes",
                        ty.text
                    ),
                ));
            }
            at_most(line, 6, &entity, "the element set, GRAV, the magnitude and the direction")?;
            let t = if f[0].text.is_empty() {
                None
            } else {
                Some(target(&f[0], &entity, "element or element set")?)
            };
            let field = |k: usize, what: &str| match f.get(k) {
                Some(x) => real(x, &entity, what),
                None => {
                    Err(ModelError::new(Some(&line.loc), Some(entity.clone()), format!("missing {what}")))
                }
            };
            let g = field(2, "gravity magnitude")?;
            let n = [field(3, "direction x")?, field(4, "direction y")?, field(5, "direction z")?];
            let norm = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
            if norm == 0.0 {
                return Err(err_at(&f[3], &entity, "the gravity direction (0, 0, 0) has no length"));
            }
            // CalculiX and Abaqus take the direction's unit vector.
            out.gravity.push(RawGravity {
                target: t,
                acceleration: [g * n[0] / norm, g * n[1] / norm, g * n[2] / norm],
                loc: f[0].loc.clone(),
            });
        }
    }
    Ok(out)
}

/// Keywords after the frequency step (CalculiX's reading of the rest of the deck).
impl super::Reader {
    /// A keyword after the frequency step: whether it is read (CalculiX reads nodes, elements,
    /// sets, materials and initial conditions wherever they stand, ahead of the steps); steps
    /// and step data are skipped (they cannot change the modes of an earlier step); other model
    /// data there is refused (CalculiX never reads it: a *ROTARY INERTIA there would be lost).
    pub(super) fn after_frequency_keyword(&mut self, kw: &Keyword) -> Result<bool, ModelError> {
        let name = kw.name.as_str();
        let skip = |r: &mut Self| -> Result<bool, ModelError> {
            let n = r.skipped_after.get_or_insert_with(|| (kw.loc.clone(), 0));
            n.1 += 1;
            r.block = super::Block::Skip { warning: None, lines: 0 };
            Ok(false)
        };
        if self.skipping_step {
            if name == "END STEP" {
                self.skipping_step = false;
            }
            return skip(self);
        }
        let class = super::keywords::lookup(name).map(|(_, c)| c);
        match (name, class) {
            ("STEP", _) => {
                self.skipping_step = true;
                skip(self)
            }
            ("BOUNDARY" | "CLOAD" | "DLOAD", _) => skip(self),
            (_, Some(super::Class::Skip(why)))
                if why.starts_with("loads") || why.starts_with("procedure") =>
            {
                skip(self)
            }
            // A surface there can only serve the loads of later steps (skipped) or a coupling,
            // which is refused there.
            ("NODE" | "ELEMENT" | "NSET" | "ELSET" | "MATERIAL" | "INITIAL CONDITIONS" | "SURFACE", _) => {
                Ok(true)
            }
            _ if super::material_option(name) => Ok(true),
            (_, Some(super::Class::Read)) => Err(ModelError::new(
                Some(&kw.loc),
                Some(kw.entity()),
                "model data after the frequency step is not read: CalculiX reads only nodes, elements, \
                 sets, materials and initial conditions placed after the steps; move it before the first \
                 *STEP",
            )),
            _ => Ok(true),
        }
    }
}
