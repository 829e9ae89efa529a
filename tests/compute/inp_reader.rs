//! Reads the golden valid `.inp` decks (a crane using every supported keyword, the bundled
//! mast and the A3 taut string) and checks the parsed values, warnings and locations.

// A reader must return exactly the f64 that each decimal literal denotes: exact comparison is
// the test, not an accident.
#![allow(clippy::float_cmp)]

use std::path::Path;

use deckspec::input::{parse_inp_str, read_inp};
use deckspec::model::{Dof, ElementType, Model, Property, SectionShape, Severity};

fn read(name: &str) -> Model {
    let path = format!("tests/data/inp/valid/{name}");
    read_inp(Path::new(&path)).unwrap_or_else(|e| panic!("{path}: {e}"))
}

fn elem(m: &Model, id: u64) -> &deckspec::model::Element {
    m.elements.iter().find(|e| e.id.0 == id).unwrap_or_else(|| panic!("element {id}"))
}

fn prop(m: &Model, id: u64) -> &Property {
    &m.properties[elem(m, id).property.expect("property")]
}

fn node_ids(m: &Model, idx: &[usize]) -> Vec<u64> {
    idx.iter().map(|&i| m.nodes[i].id.0).collect()
}

fn elem_ids(m: &Model, idx: &[usize]) -> Vec<u64> {
    idx.iter().map(|&i| m.elements[i].id.0).collect()
}

fn mat_name(m: &Model, p: &Property) -> String {
    let idx = match p {
        Property::Beam { material, .. }
        | Property::Truss { material, .. }
        | Property::Shell { material, .. } => *material,
        _ => panic!("no material"),
    };
    m.materials[idx].name.clone()
}

#[test]
fn crane_nodes_elements_and_includes() {
    let m = read("crane.inp");
    assert_eq!(m.nodes.len(), 12 + 7);
    // Nodes from the data-only include carry the included file's name and line.
    let n17 = &m.nodes[m.node_index(17).expect("node 17")];
    assert_eq!(n17.xyz, [-3.0, 0.0, 3.5]);
    assert_eq!(n17.loc.to_string(), "tests/data/inp/valid/crane/nodes.inp:12:1");
    // A missing coordinate is zero, as in Abaqus.
    assert_eq!(m.nodes[m.node_index(107).expect("node 107")].xyz, [2.0, 2.0, 0.0]);
    assert_eq!(m.elements.len(), 4 + 1 + 4 + 3 + 2 + 2 + 3 + 3);
    let e1 = elem(&m, 1);
    assert_eq!(e1.kind, ElementType::B33);
    assert_eq!(node_ids(&m, &e1.nodes), vec![1, 2]);
    assert_eq!(e1.loc.to_string(), "tests/data/inp/valid/crane.inp:19:1");
    // Continued element line.
    assert_eq!(elem(&m, 101).kind, ElementType::S4);
    assert_eq!(node_ids(&m, &elem(&m, 101).nodes), vec![101, 102, 103, 104]);
    assert_eq!(elem(&m, 102).kind, ElementType::S4R);
    assert_eq!(elem(&m, 103).kind, ElementType::S3);
    assert_eq!(elem(&m, 11).kind, ElementType::B31);
    assert_eq!(elem(&m, 52).kind, ElementType::Spring2);
    assert_eq!(m.modes_requested, Some(12));
}

#[test]
fn crane_sets_generate_and_names() {
    let m = read("crane.inp");
    assert_eq!(elem_ids(&m, &m.elsets["PEDESTAL2"]), vec![1, 2, 3, 4]);
    assert_eq!(node_ids(&m, &m.nsets["JIBNODES"]), vec![11, 12, 13, 14]);
    // Set of sets, with lower-case member names and a continued data line.
    assert_eq!(elem_ids(&m, &m.elsets["BEAMS"]), vec![1, 2, 3, 4, 20, 11, 12, 13, 14, 15]);
    // NSET= on *NODE, set names upper-cased.
    assert_eq!(node_ids(&m, &m.nsets["PLATFORM"]), vec![101, 102, 103, 104, 105, 106, 107]);
    assert_eq!(m.nsets["ALLN"].len(), 19);
    assert_eq!(m.nsets["CRANE"].len(), 12);
    // *ELEMENT, ELSET= accumulates over several keywords.
    assert_eq!(elem_ids(&m, &m.elsets["PLATFORM"]), vec![101, 102, 103]);
}

#[test]
fn crane_materials_and_beam_sections() {
    let m = read("crane.inp");
    assert_eq!(m.materials.len(), 2);
    let steel = &m.materials[0];
    assert_eq!(
        (steel.name.as_str(), steel.young, steel.poisson, steel.density),
        ("Steel", Some(2.1e11), Some(0.3), Some(7850.0))
    );
    assert_eq!(steel.loc.to_string(), "tests/data/inp/valid/crane/materials.inp:2:1");
    let wire = &m.materials[1];
    // ν = 0 is valid.
    assert_eq!((wire.young, wire.poisson, wire.density), (Some(1.0e11), Some(0.0), Some(8.0e3)));
    assert_eq!(wire.loc.to_string(), "tests/data/inp/valid/crane/wire.inp:1:1");

    let Property::Beam { shape, n1, loc, .. } = prop(&m, 1) else { panic!("beam") };
    assert_eq!(*shape, SectionShape::Pipe { r: 0.5, t: 0.02 });
    assert_eq!(*n1, [1.0, 0.0, 0.0]);
    assert_eq!(loc.to_string(), "tests/data/inp/valid/crane.inp:74:1");
    assert_eq!(mat_name(&m, prop(&m, 1)), "Steel");
    let Property::Beam { shape, n1, .. } = prop(&m, 20) else { panic!("beam") };
    assert_eq!(*shape, SectionShape::I { l: 0.15, h: 0.3, b1: 0.2, b2: 0.2, t1: 0.015, t2: 0.015, t3: 0.01 });
    assert_eq!(*n1, [0.0, 1.0, 0.0]);
    // Continued keyword line; default orientation.
    let Property::Beam { shape, n1, .. } = prop(&m, 13) else { panic!("beam") };
    assert_eq!(*shape, SectionShape::Box { a: 0.4, b: 0.6, t: [0.01, 0.012, 0.01, 0.012] });
    assert_eq!(*n1, [0.0, 0.0, -1.0]);
    let Property::Beam { shape, .. } = prop(&m, 15) else { panic!("beam") };
    assert_eq!(*shape, SectionShape::Rect { a: 0.2, b: 0.3 });
    let Property::Beam { shape, n1, .. } = prop(&m, 17) else { panic!("beam") };
    assert_eq!((shape, n1), (&SectionShape::Circ { r: 0.03 }, &[0.0, 0.0, 1.0]));
    let Property::Beam { shape, .. } = prop(&m, 18) else { panic!("beam") };
    assert_eq!(*shape, SectionShape::General { area: 1.2e-3, i11: 2.5e-6, i12: 0.0, i22: 4.0e-6, j: 1.5e-6 });
    // All four jib elements share one property.
    assert_eq!(elem(&m, 11).property, elem(&m, 14).property);
}

#[test]
fn crane_trusses_cables_masses_springs_shells() {
    let m = read("crane.inp");
    let Property::Truss { area, cable, .. } = prop(&m, 30) else { panic!("truss") };
    assert_eq!((*area, *cable), (1.0e-3, true));
    assert_eq!(mat_name(&m, prop(&m, 30)), "WIRE");
    assert_eq!(elem(&m, 30).prestress, Some(5.0e7));
    let Property::Truss { area, cable, .. } = prop(&m, 31) else { panic!("truss") };
    assert_eq!((*area, *cable), (2.0e-3, false));
    assert_eq!(elem(&m, 31).prestress, Some(0.0));
    assert_eq!(elem(&m, 1).prestress, None);

    assert_eq!(
        *prop(&m, 40),
        Property::Mass {
            mass: 2000.0,
            rotary: Some([10.0, 12.0, 5.0, 0.0, 0.0, 0.5]),
            loc: prop_loc(prop(&m, 40)),
        }
    );
    let Property::Mass { mass, rotary, .. } = prop(&m, 41) else { panic!("mass") };
    assert_eq!((*mass, *rotary), (5.0e3, None));

    let Property::Spring { dof1, dof2, stiffness, .. } = prop(&m, 50) else { panic!("spring") };
    assert_eq!((*dof1, *dof2, *stiffness), (Dof::Rx, None, 1.0e9));
    let Property::Spring { dof1, dof2, stiffness, .. } = prop(&m, 51) else { panic!("spring") };
    assert_eq!((*dof1, *dof2, *stiffness), (Dof::Ry, None, 2.0e9));
    let Property::Spring { dof1, dof2, stiffness, .. } = prop(&m, 52) else { panic!("spring") };
    assert_eq!((*dof1, *dof2, *stiffness), (Dof::Uz, Some(Dof::Uz), 5.0e7));

    let Property::Shell { thickness, offset, .. } = prop(&m, 102) else { panic!("shell") };
    assert_eq!((*thickness, *offset), (0.008, 0.5));
    assert_eq!(elem(&m, 101).property, elem(&m, 103).property);
}

fn prop_loc(p: &Property) -> deckspec::model::SourceLoc {
    match p {
        Property::Mass { loc, .. } => loc.clone(),
        _ => panic!("mass"),
    }
}

#[test]
fn crane_supports_merge_per_node() {
    let m = read("crane.inp");
    let dofs_of = |id: u64| {
        let n = m.node_index(id).expect("node");
        m.supports.iter().find(|s| s.node == n).map(|s| s.dofs.clone()).unwrap_or_default()
    };
    assert_eq!(dofs_of(1), vec![Dof::Ux, Dof::Uy, Dof::Uz, Dof::Rz]);
    assert_eq!(dofs_of(17), vec![Dof::Ux, Dof::Uy]);
    for id in 11..=14 {
        assert_eq!(dofs_of(id), vec![Dof::Rz]);
    }
    assert_eq!(m.supports.len(), 6);
}

#[test]
fn crane_warnings_name_keyword_and_line() {
    let m = read("crane.inp");
    let w: Vec<String> = m.warnings.iter().map(ToString::to_string).collect();
    assert!(m.warnings.iter().all(|d| d.severity == Severity::Warning));
    assert_eq!(
        w,
        vec![
            "tests/data/inp/valid/crane/materials.inp:7:1: warning: *DAMPING: damping is set in the deckspec project \
         (modal/Rayleigh), not in the model; ignored",
            "tests/data/inp/valid/crane.inp:123:1: warning: *PHYSICAL CONSTANTS: solver controls and physical \
         constants do not change K or M; ignored",
            "tests/data/inp/valid/crane.inp:127:1: warning: *CLOAD: loads do not enter a frequency analysis; ignored \
         (1 data line)",
            // the kingpost's I-section (the BOX of the jib is closed); text checked in beam_open_sections.rs
            "tests/data/inp/valid/crane.inp:77:1: warning: *BEAM SECTION ELSET=KINGPOST: SECTION=I is an open \
         thin-walled section: the beams carry torsion by Saint-Venant's GJ alone, without warping (Vlasov) or the \
         shear centre's offset, which underestimates the torsional stiffness of an open section where its warping \
         is held (CalculiX's U-profile cantilever: torsion mode 39.0 Hz Saint-Venant, 37–46 Hz by Vlasov's \
         theory); where these members' torsion matters, model them with shells (S4, S8R)",
        ]
    );
}

#[test]
fn mast_sample_model() {
    let m = read("mast.inp");
    assert_eq!(m.nodes.len(), 13);
    assert_eq!(m.elements.len(), 13);
    assert!(m.warnings.is_empty(), "{:?}", m.warnings);
    let top = m.node_index(13).expect("top");
    assert_eq!(m.nodes[top].xyz, [0.0, 0.0, 12.0]);
    assert_eq!(m.size(), 12.0);
    let Property::Beam { shape, n1, .. } = prop(&m, 7) else { panic!("beam") };
    assert_eq!((shape, n1), (&SectionShape::Pipe { r: 0.2, t: 0.01 }, &[1.0, 0.0, 0.0]));
    let Property::Mass { mass, rotary, .. } = prop(&m, 101) else { panic!("mass") };
    assert_eq!((*mass, *rotary), (500.0, Some([40.0, 40.0, 25.0, 0.0, 0.0, 0.0])));
    assert_eq!(node_ids(&m, &elem(&m, 101).nodes), vec![13]);
    assert_eq!(m.supports.len(), 1);
    assert_eq!(m.nodes[m.supports[0].node].xyz, [0.0, 0.0, 0.0]);
    assert_eq!(m.supports[0].dofs, Dof::ALL.to_vec());
    assert_eq!(m.modes_requested, Some(10));
}

#[test]
fn string_sample_model_matches_a3() {
    let m = read("string.inp");
    assert_eq!(m.elements.len(), 10);
    assert!(m.warnings.is_empty(), "{:?}", m.warnings);
    let mut length = 0.0;
    for e in &m.elements {
        let Property::Truss { material, area, cable, .. } = &m.properties[e.property.expect("prop")] else {
            panic!("truss")
        };
        assert!(*cable);
        let rho = m.materials[*material].density.expect("density");
        // μ = ρA = 1 kg/m and T = σ₀A = 10 kN, exactly as written (1e4·1e-4 rounds to 1).
        assert!((rho * area - 1.0).abs() < 1e-15);
        assert!((e.prestress.expect("prestress") * area - 1.0e4).abs() < 1e-9);
        let (a, b) = (m.nodes[e.nodes[0]].xyz, m.nodes[e.nodes[1]].xyz);
        length += b[0] - a[0];
    }
    assert_eq!(length, 10.0);
    let ends: Vec<_> =
        m.supports.iter().filter(|s| s.dofs.contains(&Dof::Ux)).map(|s| m.nodes[s.node].id.0).collect();
    assert_eq!(ends, vec![1, 11]);
    // Transverse translations free at interior nodes.
    assert!(m.supports.iter().all(|s| ends.contains(&m.nodes[s.node].id.0) || !s.dofs.contains(&Dof::Uy)));
    assert_eq!(m.modes_requested, Some(10));
}

#[test]
fn string_input_with_cwd_relative_include_and_warnings() {
    let text = "*NODE\n*INCLUDE, INPUT=tests/data/inp/valid/crane/nodes.inp\n\
                *NODE\n 99, 1e-12, 0, 0\n 98, 0, 0, 0\n\
                *ELEMENT, TYPE=MASS, ELSET=M\n 1, 1\n*MASS, ELSET=M\n 1.\n\
                *NSET, NSET=S, GENERATE\n 1, 6\n*CONTROLS, PARAMETERS=FIELD\n 1, 2\n 3\n";
    let m = parse_inp_str(text, "<memory>").expect("parses");
    assert_eq!(m.nodes.len(), 14);
    // Nodes 1..5 exist, 6 does not: skipped with a warning.
    assert_eq!(node_ids(&m, &m.nsets["S"]), vec![1, 2, 3, 4, 5]);
    let w: Vec<String> = m.warnings.iter().map(ToString::to_string).collect();
    // Warnings of the keyword pass come first, then those of the resolution.
    assert_eq!(
        w,
        vec![
            "<memory>:12:1: warning: *CONTROLS: solver controls and physical constants do not change K or M; \
         ignored (2 data lines)",
            "<memory>:4:2: warning: node 99: coincides with node 1 (at tests/data/inp/valid/crane/nodes.inp:2:1) within \
         1.100e-8 m (1e-9 × model size); the nodes are not merged",
            "<memory>:5:2: warning: node 98: coincides with node 1 (at tests/data/inp/valid/crane/nodes.inp:2:1) within \
         1.100e-8 m (1e-9 × model size); the nodes are not merged",
            "<memory>:11:2: warning: node set S: GENERATE 1..6 step 1: 1 undefined node id(s) skipped",
        ]
    );
}

#[test]
fn case_and_spacing_insensitive() {
    let a = parse_inp_str(
        "*node, nset = A\n1, 0, 0, 0\n2, 1, 0, 0\n*element, type = t3d2, elset = bar\n1, 1, 2\n\
         *material, name = m\n*elastic\n1e9, 0.2\n*density\n100\n*solid section, elset = BAR, material = M\n0.5\n",
        "a.inp",
    )
    .expect("parses");
    let b = parse_inp_str(
        "*NODE,NSET=A\n1,0,0,0\n2,1,0,0\n*ELEMENT,TYPE=T3D2,ELSET=BAR\n1,1,2\n\
         *MATERIAL,NAME=m\n*ELASTIC\n1e9,0.2\n*DENSITY\n100\n*SOLID SECTION,ELSET=BAR,MATERIAL=M\n0.5\n",
        "a.inp",
    )
    .expect("parses");
    assert_eq!(a.elements.len(), 1);
    assert_eq!(a.properties, b.properties);
    assert_eq!(a.nsets, b.nsets);
}

#[test]
fn static_step_without_nlgeom_is_no_preload_and_later_steps_are_skipped_with_warnings() {
    let text = "*NODE\n1, 0, 0, 0\n*ELEMENT, TYPE=MASS, ELSET=M\n1, 1\n*MASS, ELSET=M\n2.\n\
                *AMPLITUDE, NAME=A\n0, 0, 1, 1\n\
                *STEP\npreload\n*STATIC\n1., 1.\n*DLOAD\nM, GRAV, 9.81, 0, 0, -1\n*END STEP\n\
                *STEP\n*FREQUENCY\n3\n*END STEP\n*STEP\n*MODAL DYNAMIC\n*END STEP\n\
                *INITIAL CONDITIONS, TYPE=TEMPERATURE\n1, 20.\n";
    let m = parse_inp_str(text, "s.inp").expect("parses");
    assert_eq!(m.modes_requested, Some(3));
    let w: Vec<String> = m.warnings.iter().map(ToString::to_string).collect();
    assert_eq!(
        w,
        vec![
            "s.inp:7:1: warning: *AMPLITUDE: loads do not enter a frequency analysis; ignored (1 data line)",
            // CalculiX takes no preload from a static step for a frequency step without
            // PERTURBATION (ccx 2.20, tests/compute/inp_spellings.rs).
            "s.inp:17:1: warning: *FREQUENCY: the loads of the step at s.inp:9:1 (*DLOAD at s.inp:13:1) are no \
         preload of this frequency step (its *STEP has no PERTURBATION): the modes are those of the unloaded \
         structure, as CalculiX computes them",
            // Initial conditions are model data: CalculiX reads them wherever they stand.
            "s.inp:23:1: warning: *INITIAL CONDITIONS: TYPE=TEMPERATURE does not enter a frequency analysis; ignored \
         (1 data line)",
            "s.inp:20:1: warning: 3 keyword lines of steps and step data after the frequency step skipped: they \
         cannot change its modes",
        ]
    );
}
