//! Readers of the keywords whose data lines are read together when the keyword ends:
//! `GENERATE` sets, material options, sections, point masses, springs. Each reads its lines
//! to the last field: one it does not read is an error at that field.

use super::super::lexer::{DataLine, Field, Keyword, normalise, squash};
use super::super::values::{at_most, err_at, id, positive, real, real_or};
use super::{
    RawMass, RawNodalThickness, RawRotary, RawSection, RawSpring, Reader, SectionData, SetEntry, SetOp,
    check_params, dof, plural, reject_params, target, upper,
};
use crate::model::{ModelError, SectionShape};

impl Reader {
    pub(super) fn collected(&mut self, kw: &Keyword, lines: &[DataLine]) -> Result<(), ModelError> {
        let entity = kw.entity();
        let missing = |what: &str| {
            ModelError::new(Some(&kw.loc), Some(entity.clone()), format!("missing data line ({what})"))
        };
        let extra = |n: usize| {
            lines.get(n).map_or(Ok(()), |l| {
                Err(ModelError::new(
                    Some(&l.loc),
                    Some(entity.clone()),
                    format!("unexpected data line: {entity} takes {n} data line{}", plural(n)),
                ))
            })
        };
        match kw.name.as_str() {
            "NSET" | "ELSET" => {
                let mut ranges = Vec::new();
                for l in lines {
                    let f = &l.fields;
                    let first = id(&f[0], &entity, "GENERATE first id")?;
                    let last = match f.get(1) {
                        Some(x) => id(x, &entity, "GENERATE last id")?,
                        None => {
                            return Err(ModelError::new(
                                Some(&l.loc),
                                Some(entity),
                                "GENERATE needs first, last[, increment]",
                            ));
                        }
                    };
                    let step = match f.get(2).filter(|x| !x.text.is_empty()) {
                        Some(x) => id(x, &entity, "GENERATE increment")?,
                        None => 1,
                    };
                    if last < first {
                        return Err(err_at(
                            &f[1],
                            &entity,
                            format!("GENERATE last id {last} is below the first {first}"),
                        ));
                    }
                    at_most(l, 3, &entity, "GENERATE's first, last and increment")?;
                    ranges.push(SetEntry::Range { first, last, step, loc: f[0].loc.clone() });
                }
                if let Some(SetOp::Set { entries, .. }) = self.deck.set_ops.last_mut() {
                    entries.extend(ranges);
                }
            }
            "ELASTIC" => {
                check_params(kw, &["TYPE"], &[])?;
                if let Some(t) = kw.optional("TYPE") {
                    if !matches!(normalise(&t.text).as_str(), "ISOTROPIC" | "ISO") {
                        return Err(err_at(
                            t,
                            &entity,
                            format!("TYPE={} is not supported (only ISOTROPIC)", t.text),
                        ));
                    }
                }
                let line = lines.first().ok_or_else(|| missing("E, ν"))?;
                if let Some(l) = lines.get(1) {
                    return Err(ModelError::new(
                        Some(&l.loc),
                        Some(entity),
                        "temperature-dependent data (more than one data line) is not supported",
                    ));
                }
                let m = self.material.unwrap_or(0);
                let ment = format!("material {}", self.deck.materials[m].name);
                let e = positive(&line.fields[0], &ment, "Young's modulus E")?;
                let Some(nu_f) = line.fields.get(1) else {
                    return Err(ModelError::new(Some(&line.loc), Some(ment), "missing Poisson's ratio ν"));
                };
                let nu = real(nu_f, &ment, "Poisson's ratio ν")?;
                // A temperature may follow: with one data line the constants hold at every
                // temperature.
                real_or(line.fields.get(2), 0.0, &ment, "temperature")?;
                at_most(line, 3, &ment, "E, ν and a temperature")?;
                if !(nu > -1.0 && nu < 0.5) {
                    return Err(err_at(
                        nu_f,
                        &ment,
                        format!("Poisson's ratio ν = {} must lie in (-1, 0.5)", nu_f.text),
                    ));
                }
                let mat = &mut self.deck.materials[m];
                mat.young = Some((e, line.fields[0].loc.clone()));
                mat.poisson = Some(nu);
            }
            "DENSITY" => {
                check_params(kw, &[], &[])?;
                let line = lines.first().ok_or_else(|| missing("ρ"))?;
                if let Some(l) = lines.get(1) {
                    return Err(ModelError::new(
                        Some(&l.loc),
                        Some(entity),
                        "temperature-dependent data (more than one data line) is not supported",
                    ));
                }
                let m = self.material.unwrap_or(0);
                let ment = format!("material {}", self.deck.materials[m].name);
                real_or(line.fields.get(1), 0.0, &ment, "temperature")?;
                at_most(line, 2, &ment, "ρ and a temperature")?;
                self.deck.materials[m].density = Some(positive(&line.fields[0], &ment, "density ρ")?);
            }
            "BEAM SECTION" => self.beam_section(kw, lines)?,
            "BEAM GENERAL SECTION" => self.general_section(kw, lines)?,
            "SOLID SECTION" => {
                // Local material axes do not change an isotropic material.
                check_params(kw, &["ELSET", "MATERIAL"], &["ORIENTATION"])?;
                let (elset, material) = (upper(kw.required("ELSET")?), upper(kw.required("MATERIAL")?));
                let sent = format!("{entity} ELSET={}", elset.text);
                // The data line is a truss's area; solid elements take none (decided by the
                // set's element types when the section is resolved).
                extra(1)?;
                let area = match lines.first() {
                    None => None,
                    Some(line) => {
                        let area = positive(&line.fields[0], &sent, "cross-section area")?;
                        at_most(line, 1, &sent, "the cross-section area")?;
                        Some((area, line.fields[0].loc.clone()))
                    }
                };
                let data = SectionData::Solid { area };
                self.deck.sections.push(RawSection {
                    keyword: entity,
                    loc: kw.loc.clone(),
                    elset,
                    material,
                    data,
                });
            }
            "SHELL SECTION" => {
                // Local material axes do not change an isotropic material; the integration rule
                // through the thickness is checked with the number of points below.
                check_params(
                    kw,
                    &["ELSET", "MATERIAL", "OFFSET", "NODAL THICKNESS"],
                    &["ORIENTATION", "SECTION INTEGRATION"],
                )?;
                let nodal = kw.param("NODAL THICKNESS").is_some();
                let (elset, material) = (upper(kw.required("ELSET")?), upper(kw.required("MATERIAL")?));
                let sent = format!("{entity} ELSET={}", elset.text);
                let offset = match kw.optional("OFFSET") {
                    None => 0.0,
                    Some(f) => match normalise(&f.text).as_str() {
                        "SPOS" => 0.5,
                        "SNEG" => -0.5,
                        _ => real(f, &sent, "OFFSET")?,
                    },
                };
                let line = lines.first().ok_or_else(|| missing("thickness"))?;
                extra(1)?;
                let thickness = positive(&line.fields[0], &sent, "thickness")?;
                if let Some(f) = line.fields.get(1).filter(|f| !f.text.is_empty()) {
                    // Abaqus/CAE writes the number of integration points through the thickness.
                    // deckspec integrates a homogeneous linear-elastic section exactly, as
                    // Simpson's rule does from 3 points and Gauss' from 2 (the integrand is at
                    // most quadratic in the thickness coordinate); fewer would change it.
                    let gauss =
                        kw.optional("SECTION INTEGRATION").is_some_and(|g| squash(&g.text) == "GAUSS");
                    let least = if gauss { 2 } else { 3 };
                    match f.text.parse::<u32>() {
                        Ok(n) if n >= least => {}
                        _ => {
                            return Err(err_at(
                                f,
                                &sent,
                                format!(
                                    "{} integration points through the thickness: deckspec integrates the \
                                     section exactly, which {} needs at least {least} points for; give {least} \
                                     or more, or leave the field out",
                                    f.text,
                                    if gauss { "Gauss' rule" } else { "Simpson's rule" }
                                ),
                            ));
                        }
                    }
                }
                at_most(line, 2, &sent, "the thickness and the number of integration points")?;
                let data = SectionData::Shell { thickness, offset, nodal };
                self.deck.sections.push(RawSection {
                    keyword: entity,
                    loc: kw.loc.clone(),
                    elset,
                    material,
                    data,
                });
            }
            "NODAL THICKNESS" => {
                // CalculiX: node or node set, thickness (and a second one, see below).
                check_params(kw, &[], &[])?;
                if let Some(p) = &self.part {
                    return Err(ModelError::new(
                        Some(&kw.loc),
                        Some(entity),
                        format!(
                            "not read inside *PART {} yet: write it in the assembly or a flat deck",
                            p.written
                        ),
                    ));
                }
                for line in lines {
                    let t = target(&line.fields[0], &entity, "node or node set")?;
                    let Some(f) = line.fields.get(1).filter(|f| !f.text.is_empty()) else {
                        return Err(ModelError::new(
                            Some(&line.loc),
                            Some(entity.clone()),
                            "missing thickness",
                        ));
                    };
                    let thickness = positive(f, &entity, "thickness")?;
                    at_most(
                        line,
                        2,
                        &entity,
                        "the node or node set and the shell's thickness (CalculiX's second thickness is for \
                         plane elements and beams, which deckspec does not give a nodal thickness)",
                    )?;
                    self.deck.nodal_thickness.push(RawNodalThickness { target: t, thickness });
                }
                if lines.is_empty() {
                    return Err(missing("node or node set, thickness"));
                }
            }
            "MASS" => {
                check_params(kw, &["ELSET"], &[])?;
                let elset = upper(kw.required("ELSET")?);
                let sent = format!("{entity} ELSET={}", elset.text);
                let line = lines.first().ok_or_else(|| missing("mass"))?;
                extra(1)?;
                at_most(line, 1, &sent, "the mass")?;
                let mass = positive(&line.fields[0], &sent, "mass")?;
                self.deck.masses.push(RawMass { elset, loc: kw.loc.clone(), mass });
            }
            "ROTARY INERTIA" => {
                reject_params(kw, &["ORIENTATION"])?;
                check_params(kw, &["ELSET"], &[])?;
                let elset = upper(kw.required("ELSET")?);
                let sent = format!("{entity} ELSET={}", elset.text);
                let line = lines.first().ok_or_else(|| missing("I11, I22, I33, I12, I13, I23"))?;
                extra(1)?;
                at_most(line, 6, &sent, "I11, I22, I33, I12, I13, I23")?;
                let names = ["I11", "I22", "I33", "I12", "I13", "I23"];
                let mut inertia = [0.0; 6];
                for (k, name) in names.iter().enumerate() {
                    inertia[k] = real_or(line.fields.get(k), 0.0, &sent, name)?;
                    if k < 3 && inertia[k] < 0.0 {
                        return Err(err_at(
                            &line.fields[k],
                            &sent,
                            format!("{name} = {} must be >= 0", line.fields[k].text),
                        ));
                    }
                }
                check_inertia(&inertia, line, &sent)?;
                self.deck.rotary.push(RawRotary { elset, loc: kw.loc.clone(), inertia });
            }
            "SPRING" => {
                reject_params(kw, &["ORIENTATION", "NONLINEAR"])?;
                check_params(kw, &["ELSET"], &[])?;
                let elset = upper(kw.required("ELSET")?);
                let sent = format!("{entity} ELSET={}", elset.text);
                // SPRINGA: the first data line is blank (no DOFs), which the lexer skips, so
                // a single data line is the stiffness; whether the set's elements take DOFs is
                // checked when they are resolved.
                let (dof_line, l2) = if let [only] = lines {
                    (None, only)
                } else {
                    let l1 = lines.first().ok_or_else(|| missing("degree(s) of freedom"))?;
                    (Some(l1), lines.get(1).ok_or_else(|| missing("stiffness"))?)
                };
                extra(2)?;
                let dofs = dof_line
                    .map_or(&[][..], |l| &l.fields[..])
                    .iter()
                    .filter(|f| !f.text.is_empty())
                    .map(|f| Ok((dof(f, &sent)?, f.loc.clone())))
                    .collect::<Result<Vec<_>, ModelError>>()?;
                if let Some(l1) = dof_line.filter(|_| dofs.is_empty() || dofs.len() > 2) {
                    return Err(ModelError::new(
                        Some(&l1.loc),
                        Some(sent),
                        "expected one DOF (SPRING1) or two (SPRING2)",
                    ));
                }
                at_most(l2, 1, &sent, "the stiffness")?;
                let stiffness = positive(&l2.fields[0], &sent, "stiffness")?;
                self.deck.springs.push(RawSpring { elset, loc: kw.loc.clone(), dofs, stiffness });
            }
            "FREQUENCY" => self.frequency(kw, lines)?,
            "CLOAD" | "DLOAD" => self.step_load(kw, lines),
            _ => {}
        }
        Ok(())
    }

    pub(super) fn beam_section(&mut self, kw: &Keyword, lines: &[DataLine]) -> Result<(), ModelError> {
        let entity = kw.entity();
        check_params(kw, &["ELSET", "MATERIAL", "SECTION"], &[])?;
        let (elset, material) = (upper(kw.required("ELSET")?), upper(kw.required("MATERIAL")?));
        let sec = kw.required("SECTION")?;
        let sent = format!("{entity} ELSET={}", elset.text);
        let shape_name = normalise(&sec.text);
        let names: &[&str] = match shape_name.as_str() {
            "RECT" => &["a", "b"],
            "CIRC" => &["r"],
            "PIPE" => &["r", "t"],
            "BOX" => &["a", "b", "t1", "t2", "t3", "t4"],
            "I" => &["l", "h", "b1", "b2", "t1", "t2", "t3"],
            _ => {
                return Err(err_at(
                    sec,
                    &sent,
                    format!("SECTION={} is not supported (RECT, CIRC, PIPE, BOX, I)", sec.text),
                ));
            }
        };
        let Some(line) = lines.first() else {
            return Err(ModelError::new(Some(&kw.loc), Some(sent), "missing data line (section dimensions)"));
        };
        let given: Vec<&Field> = line.fields.iter().collect();
        if given.len() != names.len() {
            return Err(ModelError::new(
                Some(&line.loc),
                Some(sent),
                format!(
                    "SECTION={shape_name} takes {} dimension(s) ({}), got {}",
                    names.len(),
                    names.join(", "),
                    given.len()
                ),
            ));
        }
        let mut d = Vec::with_capacity(names.len());
        for (f, name) in given.iter().zip(names) {
            // The I-section offset l may be zero (origin at the bottom flange).
            d.push(if *name == "l" { real(f, &sent, name)? } else { positive(f, &sent, name)? });
        }
        let bad = |k: usize, msg: String| Err(err_at(given[k], &sent, msg));
        let shape = match shape_name.as_str() {
            "RECT" => SectionShape::Rect { a: d[0], b: d[1] },
            "CIRC" => SectionShape::Circ { r: d[0] },
            "PIPE" => {
                if d[1] > d[0] {
                    return bad(
                        1,
                        format!("wall thickness t = {} exceeds the outer radius r = {}", d[1], d[0]),
                    );
                }
                SectionShape::Pipe { r: d[0], t: d[1] }
            }
            "BOX" => {
                if d[2] + d[4] >= d[0] {
                    return bad(
                        2,
                        format!("walls t1 + t3 = {} leave no hollow in width a = {}", d[2] + d[4], d[0]),
                    );
                }
                if d[3] + d[5] >= d[1] {
                    return bad(
                        3,
                        format!("walls t2 + t4 = {} leave no hollow in height b = {}", d[3] + d[5], d[1]),
                    );
                }
                SectionShape::Box { a: d[0], b: d[1], t: [d[2], d[3], d[4], d[5]] }
            }
            _ => {
                if d[4] + d[5] >= d[1] {
                    return bad(
                        4,
                        format!("flanges t1 + t2 = {} leave no web in height h = {}", d[4] + d[5], d[1]),
                    );
                }
                if d[6] > d[2].min(d[3]) {
                    return bad(6, format!("web thickness t3 = {} exceeds a flange width", d[6]));
                }
                SectionShape::I { l: d[0], h: d[1], b1: d[2], b2: d[3], t1: d[4], t2: d[5], t3: d[6] }
            }
        };
        let n1 = orientation(lines.get(1), &sent)?;
        if let Some(l) = lines.get(2) {
            return Err(ModelError::new(
                Some(&l.loc),
                Some(sent),
                format!("unexpected data line: {entity} takes 2 data lines"),
            ));
        }
        let data = SectionData::Beam { shape, n1 };
        self.deck.sections.push(RawSection { keyword: entity, loc: kw.loc.clone(), elset, material, data });
        Ok(())
    }

    pub(super) fn general_section(&mut self, kw: &Keyword, lines: &[DataLine]) -> Result<(), ModelError> {
        let entity = kw.entity();
        check_params(kw, &["ELSET", "MATERIAL", "SECTION"], &[])?;
        let elset = upper(kw.required("ELSET")?);
        let sent = format!("{entity} ELSET={}", elset.text);
        if let Some(sec) = kw.optional("SECTION") {
            if normalise(&sec.text) != "GENERAL" {
                return Err(err_at(
                    sec,
                    &sent,
                    format!("SECTION={} is not supported (only GENERAL)", sec.text),
                ));
            }
        }
        let material = upper(kw.required("MATERIAL")?);
        let Some(line) = lines.first() else {
            return Err(ModelError::new(
                Some(&kw.loc),
                Some(sent),
                "missing data line (A, I11, I12, I22, J)",
            ));
        };
        let names = ["A", "I11", "I12", "I22", "J"];
        let mut v = [0.0; 5];
        for (k, name) in names.iter().enumerate() {
            let Some(f) = line.fields.get(k) else {
                return Err(ModelError::new(
                    Some(&line.loc),
                    Some(sent),
                    format!("missing {name} (A, I11, I12, I22, J)"),
                ));
            };
            v[k] = if k == 2 { real(f, &sent, name)? } else { positive(f, &sent, name)? };
        }
        if v[1] * v[3] - v[2] * v[2] <= 0.0 {
            return Err(err_at(
                &line.fields[2],
                &sent,
                "I11·I22 − I12² must be > 0 (bending stiffness positive definite)",
            ));
        }
        at_most(line, 7, &sent, "A, I11, I12, I22, J and the warping constants Γ0, Γw")?;
        if let Some(f) = line.fields.get(5).filter(|f| !f.text.is_empty()) {
            self.warn(&f.loc, sent.clone(), "warping constants after J ignored: B31 and B33 beams have no warping DOF (Abaqus uses them only in open-section B31OS beams)");
        }
        let n1 = orientation(lines.get(1), &sent)?;
        if let Some(l) = lines.get(2) {
            return Err(ModelError::new(
                Some(&l.loc),
                Some(sent),
                "E and G on a third data line are not supported: the material comes from MATERIAL=",
            ));
        }
        let shape = SectionShape::General { area: v[0], i11: v[1], i12: v[2], i22: v[3], j: v[4] };
        let data = SectionData::Beam { shape, n1 };
        self.deck.sections.push(RawSection { keyword: entity, loc: kw.loc.clone(), elset, material, data });
        Ok(())
    }
}

/// The optional orientation line n1 of a beam section; Abaqus' default (0, 0, −1).
fn orientation(line: Option<&DataLine>, entity: &str) -> Result<[f64; 3], ModelError> {
    let Some(line) = line else { return Ok([0.0, 0.0, -1.0]) };
    at_most(line, 3, entity, "the orientation vector n1x, n1y, n1z")?;
    let mut n1 = [0.0; 3];
    for (k, name) in ["n1x", "n1y", "n1z"].iter().enumerate() {
        n1[k] = real_or(line.fields.get(k), 0.0, entity, name)?;
    }
    if n1.iter().all(|&c| c == 0.0) {
        return Err(ModelError::new(
            Some(&line.loc),
            Some(entity.to_string()),
            "orientation vector n1 is zero",
        ));
    }
    Ok(n1)
}

/// A rotary inertia tensor must be positive semi-definite and not zero: all principal minors
/// ≥ 0 up to rounding (relative 1e-12 of the largest diagonal term, to the power of the minor's
/// order) and some diagonal term > 0.
fn check_inertia(i: &[f64; 6], line: &DataLine, entity: &str) -> Result<(), ModelError> {
    let [a, b, c, ab, ac, bc] = *i;
    let scale = a.max(b).max(c);
    if scale <= 0.0 {
        return Err(ModelError::new(Some(&line.loc), Some(entity.to_string()), "rotary inertia is zero"));
    }
    let tol = 1e-12;
    let minors2 = [a * b - ab * ab, a * c - ac * ac, b * c - bc * bc];
    let det = a * (b * c - bc * bc) - ab * (ab * c - bc * ac) + ac * (ab * bc - b * ac);
    if minors2.iter().any(|&m| m < -tol * scale * scale) || det < -tol * scale * scale * scale {
        return Err(ModelError::new(
            Some(&line.loc),
            Some(entity.to_string()),
            "rotary inertia tensor is not positive semi-definite (products of inertia too large)",
        ));
    }
    Ok(())
}
