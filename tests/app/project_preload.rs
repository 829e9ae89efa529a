//! `[model] preload` (issue #19 item 4): the project's own static load case (gravity on all
//! the model's mass, nodal loads on nodes or node sets) enters the modes through the static
//! state and its stress stiffness; the mode cache follows the loads (a load edit re-solves, a
//! damping edit does not); every bad input is refused at `project.toml:line:col` with its
//! exact message.

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use deckspec::model::LoadCase;
use deckspec::modes::{ModalOptions, analyse, analyse_prestressed};
use deckspec::project::result::ModesSource;
use deckspec::project::{Pipeline, StageCounters, load};

use crate::common::tutorial_copy;

const G: f64 = 9.80665;
/// Hook mass (kg), rope length (m), rope EA (N).
const M: f64 = 1000.0;
const L: f64 = 10.0;
const EA: f64 = 2e11 * 1e-4;

/// A 1000 kg hook load on a 10 m rope (one T3D2 of a plain material, ρ A L = 1e-6 kg) hanging
/// from node 1; no initial tension: only a preload can hold the hook laterally. (A `*NO
/// COMPRESSION` material without `*INITIAL CONDITIONS` is refused by the reader before the
/// project's preload is known: see the last test.)
const HANG: &str = "*NODE\n1, 0, 0, 0\n2, 0, 0, -10\n*NSET, NSET=BASE\n1\n*NSET, NSET=HOOK\n2\n\
                    *ELEMENT, TYPE=T3D2, ELSET=ROPE\n1, 1, 2\n*ELEMENT, TYPE=MASS, ELSET=HOOKMASS\n2, 2\n\
                    *MATERIAL, NAME=ROPE\n*ELASTIC\n2e11, 0.3\n*DENSITY\n1e-3\n\
                    *SOLID SECTION, ELSET=ROPE, MATERIAL=ROPE\n1e-4\n*MASS, ELSET=HOOKMASS\n1000\n\
                    *BOUNDARY\n1, 1, 3\n*STEP\n*FREQUENCY\n3\n*END STEP\n";

/// The project of [`HANG`] with `preload` as the last line of `[model]` (empty: none).
fn hang_project(preload: &str) -> (tempfile::TempDir, PathBuf) {
    let tmp = tempfile::tempdir().expect("temp dir");
    std::fs::write(tmp.path().join("hang.inp"), HANG).expect("write model");
    std::fs::write(
        tmp.path().join("project.toml"),
        format!(
            "[model]\nfile = \"hang.inp\"\nmodes = 3\nbase = \"BASE\"\n{preload}\n\n\
             [damping]\nconstant = 0.02\n\n[options]\ncoverage = \"zero\"\n\n\
             [[case]]\nname = \"sea\"\nsea = {{ spectrum = \"jonswap\", hs = 3.0, tp = 9.0 }}\n\
             vessel = {{ length_m = 120.0, beam_m = 20.0, draught_m = 7.5, block_coefficient = 0.7, gm_m = 1.5, \
             roll_damping = 0.05 }}\ncrane_position = [20.0, -6.0, 12.0]\nheading_deg = 90\nspeed_kn = 0\n\
             duration_h = 3\n\n[[output]]\nname = \"hook\"\nnset = \"HOOK\"\nquantity = \"displacement\"\n\n\
             [[output]]\nname = \"base\"\nquantity = \"base_force\"\n"
        ),
    )
    .expect("write project");
    let dir = tmp.path().to_path_buf();
    (tmp, dir)
}

fn edit(dir: &Path, from: &str, to: &str) {
    let p = dir.join("project.toml");
    let text = std::fs::read_to_string(&p).expect("read");
    assert!(text.contains(from), "{from:?} not in project.toml");
    std::fs::write(p, text.replacen(from, to, 1)).expect("write");
}

fn frequencies(r: &deckspec::project::RunResult) -> Vec<f64> {
    r.modes.iter().map(|m| m.f_hz).collect()
}

/// The two pendulum modes √(g/L)/2π and the rope's axial mode √(EA/(L m))/2π, to 1e-6: the
/// rope's own mass (1e-6 kg against 1000 kg) and its weight in T shift them by ~1e-9 and the
/// eigen solve's residual tolerance is 1e-10 (the same bound as the library's pendulum test).
fn assert_pendulum(f: &[f64]) {
    let pendulum = (G / L).sqrt() / (2.0 * PI);
    let axial = (EA / (L * M)).sqrt() / (2.0 * PI);
    assert_eq!(f.len(), 3);
    for (f, exact) in f.iter().zip([pendulum, pendulum, axial]) {
        assert!((f - exact).abs() < 1e-6 * exact, "f = {f} Hz, closed form {exact} Hz");
    }
}

#[test]
fn gravity_on_the_hook_mass_tensions_the_rope_and_the_hook_swings_as_a_pendulum() {
    // Without a preload nothing holds the hook sideways: refused before any solve.
    let (_t0, bare) = hang_project("");
    let e = Pipeline::new().run(&load(&bare).unwrap(), None).unwrap_err().to_string();
    assert_eq!(
        e,
        format!(
            "{}:3:1: node 2: mechanism: 2 DOF(s) carry mass but no stiffness (node 2 ux, node 2 uy); a node held \
             only by untensioned trusses or cables has no lateral stiffness: add supports, pretension or bracing",
            bare.join("hang.inp").display()
        )
    );

    // gravity: the *MASS hook load's weight is the rope's tension
    let (_t1, dir) = hang_project("preload = { gravity = [0, 0, -9.80665] }");
    let r = Pipeline::new().run(&load(&dir).unwrap(), None).unwrap();
    assert_pendulum(&frequencies(&r));

    // the same tension from a nodal force m g on the hook (by id, then by set): the same
    // pendulum, since the lateral stiffness T/L over the mass m gives g/L again
    let (_t2, by_node) = hang_project("preload = { loads = [{ node = 2, force = [0, 0, -9806.65] }] }");
    let f_node = frequencies(&Pipeline::new().run(&load(&by_node).unwrap(), None).unwrap());
    assert_pendulum(&f_node);
    let (_t3, by_set) = hang_project("preload = { loads = [{ nset = \"HOOK\", force = [0, 0, -9806.65] }] }");
    let f_set = frequencies(&Pipeline::new().run(&load(&by_set).unwrap(), None).unwrap());
    assert_eq!(f_node, f_set, "a one-node set is that node");

    // twice the tension (gravity and the force together): the pendulum √2 stiffer, √(2g/L)
    let (_t4, both) = hang_project(
        "preload = { gravity = [0, 0, -9.80665], loads = [{ node = 2, force = [0, 0, -9806.65] }] }",
    );
    let f = frequencies(&Pipeline::new().run(&load(&both).unwrap(), None).unwrap());
    let exact = (2.0 * G / L).sqrt() / (2.0 * PI);
    assert!((f[0] - exact).abs() < 1e-6 * exact, "f1 = {} Hz, closed form {exact} Hz", f[0]);
}

#[test]
fn the_base_force_of_the_swinging_hook_is_the_rope_tension_times_its_angle() {
    // The support of a pendulum feels the rope's pull T θ sideways: the modal reaction of a
    // mass-normalised mode is (T/L) φ_x at the hook, T = m g, all of it from the stress
    // stiffness (the rope's elastic K has no lateral part). To 1e-6, as the frequencies.
    let (_tmp, dir) = hang_project("preload = { gravity = [0, 0, -9.80665] }");
    let project = load(&dir).unwrap();
    let model = deckspec::input::read_model(&project.model.file).unwrap();
    let analysis = deckspec::project::stage::modes_stage(
        &project,
        &model,
        &mut None,
        &mut StageCounters::default(),
        &|_| {},
    )
    .unwrap();
    let (basis, _) = deckspec::project::stage::basis_stage(&project, &model, &analysis).unwrap();
    let fx = basis.outputs.iter().find(|o| o.name == "base Fx").expect("base Fx");
    let hook_x = analysis.topology.free_index(1, deckspec::model::Dof::Ux).expect("hook ux is free");
    let t_over_l = M * G / L;
    let mut seen = 0.0_f64;
    for rho in 0..2 {
        let phi = analysis.modes.phi[(hook_x, rho)];
        seen = seen.max(phi.abs());
        let want = t_over_l * phi.abs();
        assert!(
            (fx.modal[rho].abs() - want).abs() < 1e-6 * t_over_l / M.sqrt(),
            "mode {rho}: {} vs {want}",
            fx.modal[rho]
        );
    }
    assert!(seen > 0.1 / M.sqrt(), "the pendulum modes move the hook in x");
}

#[test]
fn the_preload_is_part_of_the_mode_cache_key_and_damping_is_not() {
    let (_tmp, dir) = hang_project("preload = { gravity = [0, 0, -9.80665] }");
    let mut p = Pipeline::new();
    let r0 = p.run(&load(&dir).unwrap(), None).unwrap();
    assert_eq!((p.counters.modes_solved, p.counters.response), (1, 1));
    assert_eq!(r0.model.modes_source, ModesSource::Solved);

    // a damping edit: the response again, not the static solve and modes
    edit(&dir, "constant = 0.02", "constant = 0.05");
    let r1 = p.run(&load(&dir).unwrap(), None).unwrap();
    assert_eq!((p.counters.modes_solved, p.counters.modes_loaded, p.counters.response), (1, 0, 2));
    assert_eq!(r1.model.modes_source, ModesSource::Memory);

    // a load edit (g on a 4× heavier planet): re-solved, the pendulum twice as fast
    edit(&dir, "gravity = [0, 0, -9.80665]", "gravity = [0, 0, -39.2266]");
    let r2 = p.run(&load(&dir).unwrap(), None).unwrap();
    assert_eq!((p.counters.parse, p.counters.modes_solved), (1, 2));
    assert_eq!(r2.model.modes_source, ModesSource::Solved);
    let ratio = frequencies(&r2)[0] / frequencies(&r0)[0];
    assert!((ratio - 2.0).abs() < 1e-6, "f1 ratio {ratio}");

    // reopening: the cached modes of the prestressed system pass their check against K + K_σ
    let mut fresh = Pipeline::new();
    let r3 = fresh.run(&load(&dir).unwrap(), None).unwrap();
    assert_eq!((fresh.counters.modes_solved, fresh.counters.modes_loaded), (0, 1));
    assert_eq!(r3.model.modes_source, ModesSource::DiskCache);
    assert_eq!(frequencies(&r3), frequencies(&r2));
    // and the old load's entry is the old load's: back to 9.80665, loaded, not solved
    edit(&dir, "gravity = [0, 0, -39.2266]", "gravity = [0, 0, -9.80665]");
    let mut again = Pipeline::new();
    let r4 = again.run(&load(&dir).unwrap(), None).unwrap();
    assert_eq!((again.counters.modes_solved, again.counters.modes_loaded), (0, 1));
    assert_eq!(frequencies(&r4), frequencies(&r0));
}

#[test]
fn the_tutorial_mast_under_its_own_weight_as_the_library_computes_it() {
    // The project's preload is the library's load case `gravity on the whole model`: the same
    // frequencies to rounding (1e-9: the pipeline's eigen solve may reuse a symbolic
    // factorisation and eliminate in another order). The mast (12 m, 500 kg lamp on top) is
    // compressed by its weight: every bending mode lower than unloaded.
    let (_tmp, dir) = tutorial_copy();
    edit(&dir, "mass = \"consistent\"", "mass = \"consistent\"\npreload = { gravity = [0, 0, -9.80665] }");
    let r = Pipeline::new().run(&load(&dir).unwrap(), None).unwrap();
    let model = deckspec::input::read_model(&dir.join("mast.inp")).expect("mast");
    let mut opts = ModalOptions::default();
    opts.eigen.modes = 10;
    let case = LoadCase::new("gravity").with_gravity([0.0, 0.0, -G]);
    let (pre, state) = analyse_prestressed(&model, &case, &opts).expect("prestressed");
    let unloaded = analyse(&model, &opts).expect("unloaded");
    let f = frequencies(&r);
    for (i, fi) in f.iter().enumerate() {
        assert!((fi / pre.frequency_hz(i) - 1.0).abs() < 1e-9, "mode {i}: {fi} vs {}", pre.frequency_hz(i));
    }
    assert!(f[0] < unloaded.frequency_hz(0), "f1 {} against unloaded {}", f[0], unloaded.frequency_hz(0));
    // the weight is carried: the base reaction is the model's weight
    let rz: f64 = state.reactions.iter().filter(|x| x.dof == deckspec::model::Dof::Uz).map(|x| x.value).sum();
    // 12 m of PIPE r = 0.2 m, t = 0.01 m of ρ = 7850 kg/m³, and the 500 kg lamp
    let mass = 7850.0 * PI * (0.2_f64.powi(2) - 0.19_f64.powi(2)) * 12.0 + 500.0;
    assert!((rz / (mass * G) - 1.0).abs() < 1e-9, "R_z {rz} N, m g {} N", mass * G);

    // The run reports that static state (issue #19 item 1): `model.static_state` of its JSON,
    // the library's summary of it (to the same 1e-9 of rounding as the frequencies).
    let s = r.model.static_state.as_ref().expect("the run reports its static state");
    let lib = state.summary(&model);
    assert_eq!(
        (s.load_case.as_str(), s.max_displacement_node),
        ("[model] preload", lib.max_displacement_node)
    );
    assert!((s.max_displacement_m / lib.max_displacement_m - 1.0).abs() < 1e-9, "{s:?} vs {lib:?}");
    assert!((s.reaction_force_sum_n[2] / (mass * G) - 1.0).abs() < 1e-9, "{s:?}");
    // the horizontal sums are zero to rounding (1e-9 of the weight)
    assert!(s.reaction_force_sum_n[..2].iter().all(|v| v.abs() < 1e-9 * mass * G), "{s:?}");
    let json = serde_json::to_value(&r).expect("json");
    let reported = &json["model"]["static_state"];
    assert_eq!(reported["load_case"], "[model] preload");
    assert_eq!(reported["max_displacement_node"], serde_json::json!(lib.max_displacement_node));
    assert_eq!(reported["reaction_force_sum_n"][2], serde_json::json!(s.reaction_force_sum_n[2]));
    // without a preload the field is left out (the sample projects' JSON is unchanged)
    let (_plain, plain_dir) = tutorial_copy();
    let plain = Pipeline::new().run(&load(&plain_dir).unwrap(), None).unwrap();
    assert!(plain.model.static_state.is_none());
    let plain = serde_json::to_value(&plain).expect("json");
    assert!(plain["model"].get("static_state").is_none(), "{}", plain["model"]);
}

#[test]
fn bad_preloads_are_refused_at_line_and_column() {
    let parse = |preload: &str| {
        let (_tmp, dir) = hang_project(preload);
        let shown = dir.join("project.toml").display().to_string();
        match load(&dir) {
            Err(e) if e.exit_code() == 2 => e.to_string().replace(&shown, "P"),
            other => panic!("expected an input error for {preload:?}, got {other:?}"),
        }
    };
    assert_eq!(
        parse("preload = { gravty = [0, 0, -9.8] }"),
        "P:5:13: unknown key \"gravty\" in [model] (expected gravity or loads)"
    );
    assert_eq!(
        parse("preload = { gravity = [0, -9.8] }"),
        "P:5:23: [model] preload gravity: expected 3 numbers [gx, gy, gz] (m/s²), found 2"
    );
    assert_eq!(
        parse("preload = { gravity = [0, 0, nan] }"),
        "P:5:23: [model] preload gravity: NaN is not a finite number"
    );
    assert_eq!(
        parse("preload = { loads = [{ node = 2, force = [0, 0, -inf] }] }"),
        "P:5:42: [model] preload loads[0] force: -inf is not a finite number"
    );
    assert_eq!(
        parse("preload = { loads = [{ node = 2, moment = [1, 2, 3, 4] }] }"),
        "P:5:43: [model] preload loads[0] moment: expected 3 numbers [mx, my, mz] (N·m), found 4"
    );
    assert_eq!(
        parse("preload = { loads = [{ node = 2, nset = \"HOOK\", force = [0, 0, -1] }] }"),
        "P:5:22: [model] preload loads[0]: give exactly one of node = ID and nset = \"SET\""
    );
    assert_eq!(
        parse("preload = { loads = [{ node = 2 }] }"),
        "P:5:22: [model] preload loads[0]: give force = [fx, fy, fz] (N) or moment = [mx, my, mz] (N·m)"
    );
    assert_eq!(
        parse("preload = { loads = [{ node = 2, torque = [0, 0, 1] }] }"),
        "P:5:34: unknown key \"torque\" in [model] (expected one of node, nset, force, moment)"
    );
    assert_eq!(
        parse("preload = {}"),
        "P:5:11: [model] preload: give gravity = [gx, gy, gz] (m/s²) and/or loads = [{ node = ID, force = [fx, fy, fz] }]"
    );

    // against the model: nodes and sets that do not exist, at check time already
    let run = |preload: &str| {
        let (_tmp, dir) = hang_project(preload);
        let shown = dir.join("project.toml").display().to_string();
        let project = load(&dir).unwrap();
        let checked = Pipeline::new().check(&project).unwrap_err();
        let e = Pipeline::new().run(&project, None).unwrap_err();
        assert_eq!(checked, e);
        assert_eq!(e.exit_code(), 2);
        e.to_string().replace(&shown, "P")
    };
    assert_eq!(
        run("preload = { loads = [{ node = 7, force = [0, 0, -1] }] }"),
        "P:5:22: [model] preload loads[0]: node 7 is not in the model"
    );
    assert_eq!(
        run(
            "preload = { gravity = [0, 0, -9.8], loads = [{ node = 2, force = [0, 0, -1] }, { nset = \"TIP\", force = [1, 0, 0] }] }"
        ),
        "P:5:80: [model] preload loads[1]: node set \"TIP\" is not in the model (or empty)"
    );
}

#[test]
fn a_deck_with_its_own_preload_and_a_project_preload_is_refused() {
    // Adding both would count a deck's *DLOAD GRAV twice when the project's gravity repeats
    // it: the loads are given in one place.
    let (_tmp, dir) = hang_project("preload = { gravity = [0, 0, -9.80665] }");
    let deck = HANG.replace(
        "*STEP\n*FREQUENCY",
        "*STEP, NAME=WEIGHT\n*STATIC\n*DLOAD\n, GRAV, 9.80665, 0, 0, -1\n*END STEP\n*STEP, PERTURBATION\n*FREQUENCY",
    );
    std::fs::write(dir.join("hang.inp"), &deck).unwrap();
    let shown = dir.join("project.toml").display().to_string();
    let e = Pipeline::new().run(&load(&dir).unwrap(), None).unwrap_err();
    assert_eq!(
        e.to_string().replace(&shown, "P"),
        format!(
            "P:5:11: [model] preload: {} states its own preload (load case `WEIGHT`: a linear *STATIC step followed \
             by *STEP, PERTURBATION); give the loads in one place: remove [model] preload or the deck's static step",
            dir.join("hang.inp").display()
        )
    );
    // the deck's preload alone runs (the pipeline takes it, as `deckspec modes` does; before
    // issue #19's project option the pipeline dropped it and found the mechanism above)
    edit(&dir, "preload = { gravity = [0, 0, -9.80665] }", "");
    let r = Pipeline::new().run(&load(&dir).unwrap(), None).unwrap();
    assert_pendulum(&frequencies(&r));
}

#[test]
fn a_preload_does_not_apply_to_imported_modes() {
    let tmp = tempfile::tempdir().unwrap();
    std::fs::write(tmp.path().join("modes.json"), "{}").unwrap();
    std::fs::write(
        tmp.path().join("project.toml"),
        "[model]\nbasis = \"modes.json\"\npreload = { gravity = [0, 0, -9.8] }\n\n[damping]\nconstant = 0.02\n",
    )
    .unwrap();
    let shown = tmp.path().join("project.toml").display().to_string();
    let e = load(tmp.path()).unwrap_err().to_string().replace(&shown, "P");
    assert_eq!(
        e,
        "P:3:11: [model] preload applies to file = \"….inp\" only: imported modes (basis = \"FILE\") are taken as \
         they are"
    );
}

#[test]
fn a_no_compression_cable_takes_its_tension_from_the_project_preload_or_is_refused_with_its_force() {
    // The reader no longer refuses an untensioned *NO COMPRESSION cable: the project's preload
    // tensions it (the pendulum), and one that the preload compresses is refused after the
    // static state, naming the element and its force.
    let (_tmp, dir) = hang_project("preload = { gravity = [0, 0, -9.80665] }");
    let deck = HANG.replace("*DENSITY\n1e-3\n", "*DENSITY\n1e-3\n*NO COMPRESSION\n");
    std::fs::write(dir.join("hang.inp"), &deck).unwrap();
    let r = Pipeline::new().run(&load(&dir).unwrap(), None).unwrap();
    assert_pendulum(&frequencies(&r));
    edit(&dir, "preload = { gravity = [0, 0, -9.80665] }", "preload = { gravity = [0, 0, 9.80665] }");
    let e = Pipeline::new().run(&load(&dir).unwrap(), None).unwrap_err().to_string();
    assert_eq!(
        e,
        format!(
            "{}:9:1: element 1: cable (*NO COMPRESSION) in compression in load case `[model] preload`: T = -9.806650e3 N \
             (initial 0.000000e0 N, static -9.806650e3 N); a cable needs T > 0",
            dir.join("hang.inp").display()
        )
    );
}

#[test]
fn the_b577_crane_keeps_its_generated_rope_tensions_linear_statics_cannot_carry_its_luffing_ropes() {
    // The sample crane's luffing ropes are chains of 8 inclined T3D2: their inner nodes have
    // no elastic stiffness across the rope, so K of the linear static solve is singular and
    // a gravity preload cannot replace the generator's statics (*INITIAL CONDITIONS, TYPE=STRESS,
    // from the moment balance about the jib's pins). Measured on the deck with the initial
    // stresses and *NO COMPRESSION taken out; the manual (prestress.md) says why.
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/projects/b577-crane/crane.inp");
    let text = std::fs::read_to_string(path).expect("the sample crane");
    let generated = "*INITIAL CONDITIONS, TYPE=STRESS\nHOIST, 1.532289e8\nLUFFING, 9.501512e7\n";
    assert!(
        text.contains(generated),
        "the generator's rope stresses changed: update this test and the manual"
    );
    let stripped = text.replace(generated, "").replace("*NO COMPRESSION\n", "");
    let model = deckspec::input::parse_inp_str(&stripped, "crane.inp").expect("the crane without pretension");
    let case = LoadCase::new("gravity").with_gravity([0.0, 0.0, -G]);
    let e = deckspec::statics::solve_static(&model, &case, model.size()).expect_err("singular").to_string();
    assert_eq!(
        e,
        "load case `gravity`: the elastic stiffness K of the static solve is singular or not positive definite (a \
         mechanism in linear statics: add supports or bracing; an unsupported model cannot carry loads; so is a \
         chain of several trusses or cables off the global axes, whose inner nodes only a tension holds sideways: \
         give such ropes their tension by *INITIAL CONDITIONS, TYPE=STRESS)"
    );
}

/// A deck's `*FREQUENCY` band (`N, lower, upper`) is `deckspec modes`' business: the project
/// still solves the lowest `[model] modes` from 0 Hz (the pendulum pair at 0.158 Hz lies
/// below this band's 0.5 Hz lower bound and is kept) and says so in a note, naming the file.
#[test]
fn a_decks_frequency_band_is_named_in_a_note_and_the_lowest_modes_are_solved() {
    let (_t, dir) = hang_project("preload = { gravity = [0.0, 0.0, -9.80665] }");
    let inp = dir.join("hang.inp");
    let text = std::fs::read_to_string(&inp).expect("read");
    std::fs::write(&inp, text.replace("*FREQUENCY\n3\n", "*FREQUENCY\n3, 0.5, 80.\n")).expect("write");
    let project = load(&dir).expect("project loads");
    let mut p = Pipeline::new();
    p.disk_cache = false;
    let r = p.run(&project, None).expect("runs");
    assert_pendulum(&frequencies(&r));
    let note = format!(
        "note: {}: the *FREQUENCY band (0.5–80 Hz) is not used by a project: a base-excitation basis needs the \
         lowest modes, so the 3 lowest are solved ([model] modes in project.toml)",
        project.model.file.display()
    );
    assert!(r.warnings.contains(&note), "warnings: {:#?}", r.warnings);
}
