//! Deck-wide settings and notes: the PARAMs read (WTMASS, COUPMASS, …), the eigenvalue
//! method selected by METHOD (EIGRL/EIGR), the closing notes (cards skipped, …).

use super::{Builder, param_text};
use crate::input::nastran::deck::Deck;
use crate::input::nastran::lexer::Card;
use crate::model::{ModelError, SourceLoc, UnstiffenedDofs};

impl<'b> Builder<'b> {
    pub(super) fn params(&mut self) -> Result<(), ModelError> {
        let bad = |loc: &SourceLoc, name: &str, v: &str, want: &str| {
            ModelError::new(Some(loc), Some(format!("PARAM {name}")), format!("'{v}': expected {want}"))
        };
        if let Some((v, loc)) = param_text(self, "WTMASS") {
            let w = crate::input::nastran::field::parse_real(&v)
                .ok_or_else(|| bad(&loc, "WTMASS", &v, "a real number"))?;
            if w.is_nan() || w <= 0.0 {
                return Err(bad(&loc, "WTMASS", &v, "a real number > 0"));
            }
            self.wtmass = w;
            if w != 1.0 {
                self.note(
                    Some(&loc),
                    format!(
                        "PARAM WTMASS {w}: every mass (densities, NSM, CONM, CMASS) is multiplied by {w} before the \
                         solve, as Nastran does; the masses shown are the scaled ones"
                    ),
                );
            }
        }
        if let Some((v, loc)) = param_text(self, "COUPMASS") {
            let c = crate::input::nastran::field::parse_int(&v)
                .ok_or_else(|| bad(&loc, "COUPMASS", &v, "an integer"))?;
            self.coupled = c > 0;
        }
        let autospc_case = self.sel.autospc.clone();
        let autospc = match (autospc_case, param_text(self, "AUTOSPC")) {
            (Some((yes, _)), _) => yes,
            (None, Some((v, loc))) => match v.to_ascii_uppercase().as_str() {
                "YES" => true,
                "NO" => false,
                _ => return Err(bad(&loc, "AUTOSPC", &v, "YES or NO")),
            },
            (None, None) => true,
        };
        self.model.unstiffened = if autospc { UnstiffenedDofs::Constrain } else { UnstiffenedDofs::Keep };
        if let Some((v, loc)) = param_text(self, "K6ROT") {
            self.note(
                Some(&loc),
                format!(
                    "PARAM K6ROT {v}: deckspec's shells keep their own drilling stiffness (a penalty of 1e-3·G·t per \
                     unit area), not Nastran's K6ROT"
                ),
            );
        }
        if let Some((v, loc)) = param_text(self, "SNORM") {
            return Err(ModelError::new(
                Some(&loc),
                Some("PARAM SNORM".into()),
                format!("'{v}': shell normals at grid points (SNORM) are not supported"),
            ));
        }
        Ok(())
    }

    /// EIGRL/EIGR selected by METHOD: number of roots and frequency window.
    pub(super) fn method(&mut self) -> Result<(), ModelError> {
        let deck: &'b Deck = self.deck;
        let eigrl = deck.get("EIGRL");
        let eigr = deck.get("EIGR");
        let find = |cards: &'b [Card], sid: u64| {
            cards.iter().find(|c| crate::input::nastran::field::parse_int(c.text(0)) == Some(sid as i64))
        };
        let chosen: Option<(&Card, bool)> = if let Some((sid, loc)) = self.sel.method.clone() {
            match (find(eigrl, sid), find(eigr, sid)) {
                (Some(c), _) => Some((c, true)),
                (None, Some(c)) => Some((c, false)),
                (None, None) => {
                    return Err(ModelError::new(
                        Some(&loc),
                        Some(format!("METHOD = {sid}")),
                        "no EIGRL or EIGR with this set identification number",
                    ));
                }
            }
        } else {
            let all: Vec<(&Card, bool)> =
                eigrl.iter().map(|c| (c, true)).chain(eigr.iter().map(|c| (c, false))).collect();
            if all.len() == 1 && !self.control.present {
                self.note(None, "no case control: the one EIGRL/EIGR of the bulk data is used");
                Some(all[0])
            } else {
                if !all.is_empty() {
                    self.note(
                        None,
                        "no METHOD in case control: the EIGRL/EIGR cards are not used (30 modes by default)",
                    );
                }
                None
            }
        };
        let Some((card, lanczos)) = chosen else { return Ok(()) };
        let f = self.fields(card);
        if lanczos {
            let v1 = f.real_opt(1, "V1")?;
            let v2 = f.real_opt(2, "V2")?;
            let nd = f.int_opt(3, "ND")?;
            if let Some(n) = nd {
                if n <= 0 {
                    return Err(f.err(3, "ND", format!("{n} must be > 0")));
                }
                self.model.modes_requested = Some(n as usize);
            }
            if let (Some(a), Some(b)) = (v1, v2) {
                if b <= a {
                    return Err(f.err(2, "V2", format!("V2 = {b} must exceed V1 = {a}")));
                }
            }
            self.model.frequency_window_hz = [v1, v2];
        } else {
            let method = f.text_opt(1, "METHOD")?.unwrap_or_default();
            let f1 = f.real_opt(2, "F1")?;
            let f2 = f.real_opt(3, "F2")?;
            let ne = f.int_opt(4, "NE")?;
            let nd = f.int_opt(5, "ND")?;
            match method.as_str() {
                "LAN" | "INV" | "SINV" => {
                    if let Some(n) = nd.or(ne) {
                        if n <= 0 {
                            return Err(f.err(5, "ND", format!("{n} must be > 0")));
                        }
                        self.model.modes_requested = Some(n as usize);
                    }
                    self.model.frequency_window_hz = [f1, f2];
                }
                "GIV" | "MGIV" | "HOU" | "MHOU" | "AGIV" | "AHOU" => {
                    // tridiagonal methods find every eigenvalue; F1–F2 and ND select vectors only
                    let dofs = 6 * self.model.nodes.len();
                    self.model.modes_requested = Some(dofs.max(1));
                    self.note(
                        Some(&f.loc(1)),
                        format!("EIGR {method}: Nastran computes every eigenvalue (F1–F2, ND select eigenvectors only): all modes are solved"),
                    );
                }
                other => {
                    return Err(f.err(
                        1,
                        "METHOD",
                        format!("'{other}' is not an EIGR method deckspec knows"),
                    ));
                }
            }
        }
        Ok(())
    }

    pub(super) fn final_notes(&mut self) {
        let skipped: Vec<String> =
            self.deck.skipped.iter().map(|(name, (n, why))| format!("{name} ×{n} ({why})")).collect();
        if !skipped.is_empty() {
            self.note(
                None,
                format!(
                    "cards skipped (they do not change the stiffness, mass or constraints of the normal modes): {}",
                    skipped.join(", ")
                ),
            );
        }
        if self.control.skipped > 0 {
            let n = self.control.skipped;
            self.note(
                None,
                format!("{n} case control command(s) skipped (output requests, titles, loads, dynamic data)"),
            );
        }
        if let Some((sol, loc)) = &self.control.sol {
            let modal = matches!(
                sol.as_str(),
                "103"
                    | "SEMODES"
                    | "110"
                    | "SEMCEIG"
                    | "111"
                    | "SEMFREQ"
                    | "112"
                    | "SEMTRAN"
                    | "145"
                    | "SEFLUTTR"
                    | "146"
                    | "SEAERO"
                    | "200"
                    | "DESOPT"
            );
            let msg = if modal {
                if sol == "103" || sol == "SEMODES" {
                    return;
                }
                format!(
                    "SOL {sol}: deckspec computes its real normal modes (the METHOD eigenvalue analysis) only"
                )
            } else {
                format!(
                    "SOL {sol} is not a normal-modes solution: deckspec computes the normal modes of its structure with the \
                     selected SPC/MPC sets"
                )
            };
            let loc = loc.clone();
            self.note(Some(&loc), msg);
        }
    }
}
