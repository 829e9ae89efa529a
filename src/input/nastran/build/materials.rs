//! Materials: MAT1 onto the model's isotropic materials.

use super::{Builder, Mat};
use crate::model::{Material, ModelError};

impl Builder<'_> {
    pub(super) fn materials(&mut self) -> Result<(), ModelError> {
        let deck = self.deck;
        for card in deck.get("MAT1") {
            let f = self.fields(card);
            let mid = f.id(0, "MID")?;
            let e = f.real_opt(1, "E")?;
            let g = f.real_opt(2, "G")?;
            let nu = f.real_opt(3, "NU")?;
            let rho = f.real_or(4, "RHO", 0.0)?;
            // MAT1 remark: a blank constant is computed from the other two; with only one
            // of E and G given, the others are 0.
            let (e, g, nu) = match (e, g, nu) {
                (Some(e), Some(g), Some(nu)) => (e, g, nu),
                (Some(e), Some(g), None) => {
                    if g == 0.0 {
                        return Err(f.err(2, "G", "G = 0 with NU blank: ν = E/2G − 1 cannot be formed"));
                    }
                    (e, g, e / (2.0 * g) - 1.0)
                }
                (Some(e), None, Some(nu)) => (e, e / (2.0 * (1.0 + nu)), nu),
                (None, Some(g), Some(nu)) => (2.0 * (1.0 + nu) * g, g, nu),
                (Some(e), None, None) => (e, 0.0, 0.0),
                (None, Some(g), None) => (0.0, g, 0.0),
                (None, None, _) => return Err(f.err(1, "E", "E and G are both blank")),
            };
            for (i, name, v) in [(1, "E", e), (2, "G", g)] {
                if v < 0.0 {
                    return Err(f.err(i, name, format!("{v} must be ≥ 0")));
                }
            }
            if rho < 0.0 {
                return Err(f.err(4, "RHO", format!("{rho} must be ≥ 0")));
            }
            if let Some(first) = self.mats.get(&mid) {
                let first = &self.model.materials[first.idx].loc;
                return Err(f.err(0, "MID", format!("material {mid} is already defined at {first}")));
            }
            if e > 0.0 && g > 0.0 && (1.0 - e / (2.0 * (1.0 + nu) * g)).abs() > 0.01 {
                self.warn(
                    Some(&f.loc(1)),
                    Some(format!("MAT1 {mid}")),
                    format!(
                        "E = {e}, G = {g}, NU = {nu} do not satisfy E = 2(1 + ν)G within 1 % (Nastran warns as well); bars \
                         use G, shells E and ν"
                    ),
                );
            }
            let idx = self.model.materials.len();
            self.model.materials.push(Material {
                name: mid.to_string(),
                young: Some(e),
                poisson: Some(nu),
                density: Some(rho * self.wtmass),
                loc: f.card_loc(),
            });
            self.mats.insert(mid, Mat { idx, young: e, shear: g, poisson: nu });
        }
        Ok(())
    }
}
