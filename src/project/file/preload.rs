//! `[model] preload`: the static load case of a project's prestressed modes (issue #19),
//! for the common crane case without writing load steps in the deck.
//!
//! ```toml
//! [model]
//! file = "crane.inp"
//! base = "DECK"
//! preload = { gravity = [0, 0, -9.80665] }          # self-weight of all the model's mass
//! # or with nodal loads (N, N·m, global axes), on a node or on every node of a node set:
//! # preload = { gravity = [0, 0, -9.80665], loads = [{ node = 123, force = [0, 0, -2e4] },
//! #                                                   { nset = "HOOK", moment = [0, 1e3, 0] }] }
//! ```
//!
//! `gravity` (m/s², global axes) loads the mass of every element and point mass (the
//! consistent f = M r_g, see [`crate::model::GravityLoad`]); a `*MASS` hook load is included.
//! Each `loads` entry names exactly one of `node` (a node id) and `nset` (a node set of the
//! model, or an id range `a:b`) and at least one of `force` (N) and `moment` (N·m); a set
//! load puts the whole force on each of its nodes, as `*CLOAD` on a set does. The static
//! state and its stress stiffness then enter the modes ([`crate::statics::prestress`]). A
//! deck that states its own preload (a linear `*STATIC` step followed by `*STEP,
//! PERTURBATION`) is refused with a project preload: the loads are given in one place.

use serde::Deserialize;
use toml::Spanned;

use super::ctx::Ctx;
use super::spec::{PreloadLoad, PreloadSpec, PreloadTarget};
use crate::project::ProjectError;

/// `[model] preload` as written.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawPreload {
    gravity: Option<Spanned<Vec<f64>>>,
    loads: Option<Vec<Spanned<RawLoad>>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLoad {
    node: Option<u64>,
    nset: Option<String>,
    force: Option<Spanned<Vec<f64>>>,
    moment: Option<Spanned<Vec<f64>>>,
}

fn finite3(cx: &Ctx, what: &str, form: &str, v: &Spanned<Vec<f64>>) -> Result<[f64; 3], ProjectError> {
    let a = v.get_ref();
    let a: [f64; 3] = a
        .as_slice()
        .try_into()
        .map_err(|_| cx.err_at(&v.span(), format!("{what}: expected 3 numbers {form}, found {}", a.len())))?;
    if let Some(x) = a.iter().find(|x| !x.is_finite()) {
        return Err(cx.err_at(&v.span(), format!("{what}: {x} is not a finite number")));
    }
    Ok(a)
}

/// Checks `[model] preload` as written (lengths, finiteness, one target per load).
pub(super) fn spec(cx: &Ctx, raw: &Spanned<RawPreload>) -> Result<PreloadSpec, ProjectError> {
    let r = raw.get_ref();
    let gravity = r
        .gravity
        .as_ref()
        .map(|g| finite3(cx, "[model] preload gravity", "[gx, gy, gz] (m/s²)", g))
        .transpose()?;
    let mut loads = Vec::new();
    for (i, l) in r.loads.iter().flatten().enumerate() {
        let head = format!("[model] preload loads[{i}]");
        let w = l.get_ref();
        let target = match (&w.node, &w.nset) {
            (Some(n), None) => PreloadTarget::Node(*n),
            (None, Some(s)) => PreloadTarget::Nset(s.clone()),
            _ => {
                return Err(
                    cx.err_at(&l.span(), format!("{head}: give exactly one of node = ID and nset = \"SET\""))
                );
            }
        };
        if w.force.is_none() && w.moment.is_none() {
            return Err(cx.err_at(
                &l.span(),
                format!("{head}: give force = [fx, fy, fz] (N) or moment = [mx, my, mz] (N·m)"),
            ));
        }
        let force = w.force.as_ref().map(|f| finite3(cx, &format!("{head} force"), "[fx, fy, fz] (N)", f));
        let moment =
            w.moment.as_ref().map(|m| finite3(cx, &format!("{head} moment"), "[mx, my, mz] (N·m)", m));
        loads.push(PreloadLoad {
            target,
            force: force.transpose()?.unwrap_or_default(),
            moment: moment.transpose()?.unwrap_or_default(),
            loc: cx.loc(&l.span()),
        });
    }
    if gravity.is_none() && loads.is_empty() {
        return Err(cx.err_at(
            &raw.span(),
            "[model] preload: give gravity = [gx, gy, gz] (m/s²) and/or loads = [{ node = ID, force = [fx, fy, fz] }]",
        ));
    }
    Ok(PreloadSpec { gravity, loads, loc: cx.loc(&raw.span()) })
}
