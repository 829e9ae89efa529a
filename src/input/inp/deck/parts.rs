//! `*PART` .. `*END PART`, `*ASSEMBLY` .. `*END ASSEMBLY` and `*INSTANCE` .. `*END INSTANCE`
//! in the first pass: a part's records are read into a deck of their own (with the part's
//! ids and names); an instance records its part, translation and rotation. `flatten.rs`
//! copies the parts into the model, one copy per instance.

use super::super::keywords::{self, Class};
use super::super::lexer::{DataLine, Keyword, normalise};
use super::super::values::{at_most, err_at, real};
use super::{Block, Deck, RawInstance, RawPart, Reader, check_params, upper};
use crate::model::{ModelError, SourceLoc};

/// The part being read: its name and the model's deck, put aside while the part's records
/// are read into a deck of their own.
pub(super) struct OpenPart {
    pub name: String,
    pub written: String,
    pub loc: SourceLoc,
    pub model: Deck,
}

/// The keywords read inside a part: what a part holds in deckspec (mesh, sets, sections,
/// masses, springs, node surfaces).
const IN_PART: &[&str] = &[
    "NODE",
    "ELEMENT",
    "NSET",
    "ELSET",
    "BEAM SECTION",
    "BEAM GENERAL SECTION",
    "SOLID SECTION",
    "SHELL SECTION",
    "MASS",
    "ROTARY INERTIA",
    "SPRING",
    "SURFACE",
];

fn error(kw: &Keyword, msg: impl Into<String>) -> ModelError {
    ModelError::new(Some(&kw.loc), Some(kw.entity()), msg)
}

impl Reader {
    /// A keyword of the part/assembly structure, or one met inside a part or an instance:
    /// handled here when this returns `true`.
    pub(super) fn structure_keyword(&mut self, kw: &Keyword) -> Result<bool, ModelError> {
        let name = kw.name.as_str();
        if let Some(inst) = &self.instance {
            if name != "END INSTANCE" {
                return Err(error(
                    kw,
                    format!(
                        "inside *INSTANCE {} (at {}) only its translation and rotation lines are read: \
                         a mesh or other data written inside an instance is not supported; end it with \
                         *END INSTANCE and put the mesh in a *PART",
                        inst.written, inst.loc
                    ),
                ));
            }
        }
        match name {
            "PART" => {
                check_params(kw, &["NAME"], &[])?;
                if let Some(p) = &self.part {
                    return Err(error(
                        kw,
                        format!(
                            "nested *PART: part {} (at {}) has no *END PART before this line; parts \
                             cannot hold parts",
                            p.written, p.loc
                        ),
                    ));
                }
                if let Some(a) = &self.assembly {
                    return Err(error(
                        kw,
                        format!("a *PART cannot be defined inside the *ASSEMBLY (at {a}): define it before"),
                    ));
                }
                let f = kw.required("NAME")?;
                let key = normalise(&f.text);
                let earlier = self.deck.parts.iter().find(|p| p.name == key);
                if let Some(p) = earlier {
                    return Err(err_at(
                        f,
                        &kw.entity(),
                        format!("part {} defined twice; first at {}", f.text, p.loc),
                    ));
                }
                let model = std::mem::take(&mut self.deck);
                self.part = Some(OpenPart { name: key, written: f.text.clone(), loc: kw.loc.clone(), model });
                self.block = Block::NoData(kw.entity());
            }
            "END PART" => {
                check_params(kw, &[], &[])?;
                let Some(open) = self.part.take() else {
                    return Err(error(kw, "no *PART to end"));
                };
                let mut part = std::mem::replace(&mut self.deck, open.model);
                self.deck.warnings.append(&mut part.warnings);
                self.deck.parts.push(RawPart {
                    name: open.name,
                    written: open.written,
                    loc: open.loc,
                    deck: part,
                });
                self.block = Block::NoData(kw.entity());
            }
            "ASSEMBLY" => {
                check_params(kw, &["NAME"], &[])?;
                if let Some(p) = &self.part {
                    return Err(error(
                        kw,
                        format!("part {} (at {}) has no *END PART before the *ASSEMBLY", p.written, p.loc),
                    ));
                }
                if let Some(a) = self.assembly.as_ref().or(self.assembly_ended.as_ref()) {
                    return Err(error(kw, format!("a model has one *ASSEMBLY; the first is at {a}")));
                }
                self.assembly = Some(kw.loc.clone());
                self.block = Block::NoData(kw.entity());
            }
            "END ASSEMBLY" => {
                check_params(kw, &[], &[])?;
                let Some(a) = self.assembly.take() else {
                    return Err(error(kw, "no *ASSEMBLY to end"));
                };
                self.assembly_ended = Some(a);
                self.block = Block::NoData(kw.entity());
            }
            "INSTANCE" => {
                check_params(kw, &["NAME", "PART"], &[])?;
                if self.assembly.is_none() {
                    return Err(error(kw, "an *INSTANCE must be inside *ASSEMBLY .. *END ASSEMBLY"));
                }
                let f = kw.required("NAME")?;
                let key = normalise(&f.text);
                if let Some(i) = self.deck.instances.iter().find(|i| i.name == key) {
                    let msg = format!("instance {} defined twice; first at {}", f.text, i.loc);
                    return Err(err_at(f, &kw.entity(), msg));
                }
                self.instance = Some(RawInstance {
                    name: key,
                    written: f.text.clone(),
                    part: upper(kw.required("PART")?),
                    loc: kw.loc.clone(),
                    translation: [0.0; 3],
                    rotation: None,
                    lines: 0,
                });
                self.block = Block::Instance;
            }
            "END INSTANCE" => {
                check_params(kw, &[], &[])?;
                let Some(inst) = self.instance.take() else {
                    return Err(error(kw, "no *INSTANCE to end"));
                };
                self.deck.instances.push(inst);
                self.block = Block::NoData(kw.entity());
            }
            _ => {
                if let Some(p) = &self.part {
                    let class = keywords::lookup(name).map(|(_, c)| c);
                    if class == Some(Class::Read) && !IN_PART.contains(&name) {
                        return Err(error(
                            kw,
                            format!(
                                "not read inside a *PART (part {} at {}): deckspec reads nodes, elements, \
                                 sets, sections, masses, springs and node surfaces in a part; write it after \
                                 *END PART (at assembly level, with instance-qualified names such as \
                                 Mast-1.Base)",
                                p.written, p.loc
                            ),
                        ));
                    }
                }
                return Ok(false);
            }
        }
        Ok(true)
    }

    /// A data line of `*INSTANCE`: the translation (line 1), the rotation (line 2).
    pub(super) fn instance_line(&mut self, line: &DataLine) -> Result<(), ModelError> {
        let entity = "*INSTANCE";
        let Some(inst) = &mut self.instance else { return Ok(()) };
        let f = &line.fields;
        let num = |i: usize, what: &str| -> Result<f64, ModelError> {
            match f.get(i).filter(|x| !x.text.is_empty()) {
                Some(x) => real(x, entity, what),
                None => Ok(0.0),
            }
        };
        match inst.lines {
            0 => {
                at_most(line, 3, entity, "the translation x, y, z")?;
                inst.translation = [num(0, "x")?, num(1, "y")?, num(2, "z")?];
            }
            1 => {
                at_most(
                    line,
                    7,
                    entity,
                    "the rotation: axis point a (3), axis point b (3), angle (degrees)",
                )?;
                let a = [num(0, "a x")?, num(1, "a y")?, num(2, "a z")?];
                let b = [num(3, "b x")?, num(4, "b y")?, num(5, "b z")?];
                let angle = num(6, "angle")?;
                let d = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
                if d.iter().all(|&x| x == 0.0) && angle != 0.0 {
                    return Err(ModelError::new(
                        Some(&line.loc),
                        Some(entity.into()),
                        "the rotation axis points a and b coincide: the axis has no direction",
                    ));
                }
                inst.rotation = Some((a, b, angle));
            }
            _ => {
                return Err(ModelError::new(
                    Some(&line.loc),
                    Some(entity.into()),
                    "an *INSTANCE takes two data lines at most (the translation, then the rotation)",
                ));
            }
        }
        inst.lines += 1;
        Ok(())
    }

    /// The end of the input: a part, instance or assembly left open is an error.
    pub(super) fn structure_end(&self) -> Result<(), ModelError> {
        let open = |what: &str, end: &str, written: &str, loc: &SourceLoc| {
            ModelError::new(
                Some(loc),
                Some(format!("*{what}")),
                format!("{written}has no *{end} before the end of the input"),
            )
        };
        if let Some(i) = &self.instance {
            return Err(open("INSTANCE", "END INSTANCE", &format!("instance {} ", i.written), &i.loc));
        }
        if let Some(p) = &self.part {
            return Err(open("PART", "END PART", &format!("part {} ", p.written), &p.loc));
        }
        if let Some(a) = &self.assembly {
            return Err(open("ASSEMBLY", "END ASSEMBLY", "", a));
        }
        Ok(())
    }
}
