//! The data lines of the current keyword and the end of its block: each line goes where
//! the keyword's block says, and a block is checked as a whole when the next keyword comes.

use super::super::lexer::{DataLine, Keyword};
use super::super::values::{at_most, err_at};
use super::{
    Block, CouplingKind, ExtraNodeFields, RawRigidBody, Reader, SetOp, check_params, dof, plural, upper,
};
use crate::model::{Diagnostic, ModelError};

impl Reader {
    /// One data line of the current keyword.
    pub(super) fn data(&mut self, line: DataLine) -> Result<(), ModelError> {
        match &mut self.block {
            Block::Start { first, lines } => {
                first.get_or_insert_with(|| line.loc.clone());
                *lines += 1;
                Ok(())
            }
            Block::NoData(kw) => Err(ModelError::new(
                Some(&line.loc),
                None,
                format!("unexpected data line: {kw} takes no data lines"),
            )),
            Block::Skip { lines, .. } => {
                *lines += 1;
                Ok(())
            }
            Block::Collect(_, lines) => {
                lines.push(line);
                Ok(())
            }
            Block::Node { .. } => self.node(&line),
            Block::Element { kind, pending, .. } => {
                let kind = *kind;
                let mut record = match pending.take() {
                    Some(mut p) => {
                        p.fields.extend(line.fields);
                        p.trailing_comma = line.trailing_comma;
                        p
                    }
                    None => line,
                };
                // A record continues on the next line only when it needs more nodes and ends
                // with a comma (Abaqus and CalculiX element lines longer than a line).
                let given = record.fields.iter().filter(|f| !f.text.is_empty()).count();
                if record.trailing_comma && given > 0 && given < kind.node_count() + 1 {
                    if let Block::Element { pending, .. } = &mut self.block {
                        record.fields.retain(|f| !f.text.is_empty());
                        *pending = Some(record);
                    }
                    return Ok(());
                }
                let extra = self.element(kind, &record)?;
                if let (Some(x), Block::Element { extra: tally, .. }) = (extra, &mut self.block) {
                    ExtraNodeFields::add(tally, x);
                }
                Ok(())
            }
            Block::Set => self.set_line(&line),
            Block::Boundary => self.boundary(&line),
            Block::Mpc => self.mpc(&line),
            Block::Equation(_) => self.equation(&line),
            Block::Surface => self.surface_line(&line),
            Block::Tie(_) => self.tie_line(&line),
            Block::Coupling(c) => {
                let entity = if c.kind == CouplingKind::Kinematic { "*KINEMATIC" } else { "*DISTRIBUTING" };
                at_most(&line, 2, entity, "the first and the last DOF")?;
                let d1 = dof(&line.fields[0], entity)?;
                let d2 = match line.fields.get(1).filter(|x| !x.text.is_empty()) {
                    Some(x) => dof(x, entity)?,
                    None => d1,
                };
                if d2 < d1 {
                    return Err(err_at(
                        &line.fields[1],
                        entity,
                        format!(
                            "last DOF {} is before the first {}",
                            line.fields[1].text, line.fields[0].text
                        ),
                    ));
                }
                for d in d1.index()..=d2.index() {
                    c.dofs |= 1 << d;
                }
                Ok(())
            }
            Block::Stress => self.stress(&line),
            Block::Instance => self.instance_line(&line),
        }
    }

    pub(super) fn rigid_body(&mut self, kw: &Keyword) -> Result<(), ModelError> {
        let entity = kw.entity();
        check_params(kw, &["NSET", "ELSET", "REF NODE", "ROT NODE"], &[])?;
        let (node_set, set) = match (kw.optional("NSET"), kw.optional("ELSET")) {
            (Some(n), None) => (true, upper(n)),
            (None, Some(e)) => (false, upper(e)),
            (Some(_), Some(e)) => {
                return Err(err_at(e, &entity, "give either NSET= or ELSET=, not both"));
            }
            (None, None) => {
                return Err(ModelError::new(
                    Some(&kw.loc),
                    Some(entity),
                    "missing required parameter NSET= (or ELSET=): the nodes of the rigid body",
                ));
            }
        };
        let Some(ref_node) = kw.optional("REF NODE").cloned() else {
            return Err(ModelError::new(
                Some(&kw.loc),
                Some(entity),
                "missing required parameter REF NODE= (deckspec does not generate a reference node: \
                 give the node whose translations and rotations the body follows)",
            ));
        };
        let rot_node = kw.optional("ROT NODE").cloned();
        self.deck.rigid_bodies.push(RawRigidBody { node_set, set, ref_node, rot_node, loc: kw.loc.clone() });
        Ok(())
    }

    /// Ends the current keyword: reads collected data lines, reports skipped ones.
    pub(super) fn finish_block(&mut self) -> Result<(), ModelError> {
        match std::mem::replace(&mut self.block, Block::Start { first: None, lines: 0 }) {
            Block::Start { first: Some(loc), lines } => {
                let msg = format!(
                    "{lines} line{} of text before the first keyword skipped (CalculiX skips them too)",
                    plural(lines)
                );
                self.deck.warnings.push(Diagnostic::warning(Some(&loc), None, msg));
            }
            Block::Skip { warning: Some((loc, entity, why)), lines } => {
                let msg =
                    if lines == 0 { why } else { format!("{why} ({lines} data line{})", plural(lines)) };
                self.warn(&loc, entity, msg);
            }
            Block::Node { nset: Some(set), first } => {
                let range = first..self.deck.nodes.len();
                self.deck.set_ops.push(SetOp::NodeBlock { set, range });
            }
            Block::Element { kind, elset, first, pending, mut extra } => {
                if let Some(record) = pending
                    && let Some(x) = self.element(kind, &record)?
                {
                    ExtraNodeFields::add(&mut extra, x);
                }
                if let Some(x) = extra {
                    let others = match x.records {
                        1 => String::new(),
                        n => format!(" ({} more record{} of this block likewise)", n - 1, plural(n - 1)),
                    };
                    let msg = format!(
                        "field{s} {} after the {n} nodes of a {} record not read{others}: CalculiX reads \
                         the first {n} node fields of a solid record and ignores the rest (ccx 2.20 \
                         src/elements.f:479), so deckspec does too; the node{s} named there {are} not \
                         part of the element",
                        x.fields.join(", "),
                        kind.name(),
                        s = plural(x.fields.len()),
                        n = kind.node_count(),
                        are = if x.fields.len() == 1 { "is" } else { "are" },
                    );
                    self.warn(&x.loc, format!("element {}", x.element), msg);
                }
                if let Some(set) = elset {
                    let range = first..self.deck.elements.len();
                    self.deck.set_ops.push(SetOp::ElementBlock { set, range });
                }
            }
            Block::Collect(kw, lines) if kw.name == "TRANSFORM" => {
                self.deck.transforms.push(super::RawTransform { kw, lines });
            }
            Block::Collect(kw, lines) => self.collected(&kw, &lines)?,
            Block::Tie(tie) => {
                if tie.surfaces.is_none() {
                    return Err(ModelError::new(
                        Some(&tie.loc),
                        Some("*TIE".into()),
                        "no data line: a *TIE is followed by one line, the slave surface and the master surface",
                    ));
                }
                self.deck.ties.push(tie);
            }
            Block::Coupling(mut c) => {
                if c.dofs == 0 {
                    c.dofs = 0b11_1111;
                }
                self.deck.couplings.push(c);
            }
            Block::Equation(Some(eq)) => {
                return Err(ModelError::new(
                    Some(&eq.loc),
                    Some("*EQUATION".into()),
                    format!(
                        "the equation declares {} term{} but {} {} given before the next keyword",
                        eq.count,
                        plural(eq.count),
                        eq.terms.len(),
                        if eq.terms.len() == 1 { "is" } else { "are" }
                    ),
                ));
            }
            _ => {}
        }
        Ok(())
    }
}
