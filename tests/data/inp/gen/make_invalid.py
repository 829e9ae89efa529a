#!/usr/bin/env python3
"""Writes the invalid golden decks tests/data/inp/invalid/NAME.inp and the table of their
expected messages (tests/data/inp/invalid/expected.txt: NAME<TAB>message), from a small valid
base deck with one fault each. Run from the repository root; the messages below are written
by hand, not captured from the reader."""
import os

D = "tests/data/inp/invalid"
BASE = """*NODE
1, 0, 0, 0
2, 1, 0, 0
3, 2, 0, 0
*ELEMENT, TYPE=B33, ELSET=BEAM
1, 1, 2
2, 2, 3
*MATERIAL, NAME=STEEL
*ELASTIC
2.1e11, 0.3
*DENSITY
7850
*BEAM SECTION, ELSET=BEAM, MATERIAL=STEEL, SECTION=RECT
0.1, 0.2
*BOUNDARY
1, 1, 6""".split("\n")

STRING = """*NODE
1, 0, 0, 0
2, 1, 0, 0
*ELEMENT, TYPE=T3D2, ELSET=ROPE
1, 1, 2
*MATERIAL, NAME=ROPE
*ELASTIC
1e11, 0.3
*DENSITY
8000
*NO COMPRESSION
*SOLID SECTION, ELSET=ROPE, MATERIAL=ROPE
1e-4""".split("\n")

MASS = """*NODE
1, 0, 0, 0
*ELEMENT, TYPE=MASS, ELSET=M
1, 1""".split("\n")

SHELL = """*NODE
1, 0, 0, 0
2, 1, 0, 0
3, 1, 1, 0
4, 0, 1, 0
*ELEMENT, TYPE=S4, ELSET=PLATE
1, 1, 2, 3, 4
*MATERIAL, NAME=STEEL
*ELASTIC
2.1e11, 0.3
*DENSITY
7850""".split("\n")


# One C3D8 brick (1 m cube) with a solid section, clamped on its face z = 0.
BRICK = """*NODE
1, 0, 0, 0
2, 1, 0, 0
3, 1, 1, 0
4, 0, 1, 0
5, 0, 0, 1
6, 1, 0, 1
7, 1, 1, 1
8, 0, 1, 1
*ELEMENT, TYPE=C3D8, ELSET=BLOCK
1, 1, 2, 3, 4, 5, 6, 7, 8
*MATERIAL, NAME=STEEL
*ELASTIC
2.1e11, 0.3
*DENSITY
7850
*SOLID SECTION, ELSET=BLOCK, MATERIAL=STEEL
*BOUNDARY
1, 1, 3""".split("\n")


def edit(lines, changes):
    """changes: {line_no (1-based): new text or None to delete}."""
    out = []
    for i, l in enumerate(lines, 1):
        if i in changes:
            if changes[i] is not None:
                out.append(changes[i])
        else:
            out.append(l)
    return out


cases = {}


def case(name, lines, msg):
    cases[name] = (lines, msg.replace("F:", f"{D}/{name}.inp:"))
    if msg.startswith("F: "):
        cases[name] = (lines, f"{D}/{name}.inp: " + msg[3:])


case("duplicate_node", edit(BASE, {4: "2, 2, 0, 0"}), "F:4:1: node 2: duplicate id; first defined at F:3:1")
case("duplicate_element", edit(BASE, {7: "1, 2, 3"}), "F:7:1: element 1: duplicate id; first defined at F:6:1")
case("coincident_end_nodes", edit(BASE, {4: "3, 1, 0, 0"}),
     "F:7:1: element 2: end nodes 2 and 3 coincide (length 0.000e0 m <= 1e-9 × model size 1 m)")
case("zero_length_same_node", edit(BASE, {7: "2, 2, 2"}), "F:7:1: element 2: both end nodes are node 2 (zero length)")
case("young_negative", edit(BASE, {10: "-2.1e11, 0.3"}), "F:10:1: material STEEL: Young's modulus E = -2.1e11 must be > 0")
case("young_zero", edit(BASE, {10: "0., 0.3"}), "F:10:1: material STEEL: Young's modulus E = 0. must be > 0")
case("density_zero", edit(BASE, {12: "0"}), "F:12:1: material STEEL: density ρ = 0 must be > 0")
case("density_nan", edit(BASE, {12: " NaN"}), "F:12:2: material STEEL: density ρ = NaN is not a finite number")
case("poisson_half", edit(BASE, {10: "2.1e11, 0.5"}), "F:10:9: material STEEL: Poisson's ratio ν = 0.5 must lie in (-1, 0.5)")
case("poisson_minus_one", edit(BASE, {10: "2.1e11, -1"}), "F:10:9: material STEEL: Poisson's ratio ν = -1 must lie in (-1, 0.5)")
case("poisson_missing", edit(BASE, {10: "2.1e11"}), "F:10:1: material STEEL: missing Poisson's ratio ν")
case("poisson_nan", edit(BASE, {10: "2.1e11, nan"}), "F:10:9: material STEEL: Poisson's ratio ν = nan is not a finite number")
case("coordinate_overflow", edit(BASE, {3: "2, 1e400, 0, 0"}), "F:3:4: node 2: x = 1e400 is not a finite number")
case("coordinate_inf", edit(BASE, {3: "2, 1, inf, 0"}), "F:3:7: node 2: y = inf is not a finite number")
case("coordinate_text", edit(BASE, {3: "2, 1, 0, zero"}), "F:3:10: node 2: z: cannot read 'zero' as a number")
case("too_many_coordinates", edit(BASE, {3: "2, 1, 0, 0, 5"}), "F:3:13: node 2: expected the id and at most 3 coordinates, got 5 fields")
case("rect_dimension_zero", edit(BASE, {14: "0.1, 0"}), "F:14:6: *BEAM SECTION ELSET=BEAM: b = 0 must be > 0")
case("pipe_too_thick", edit(BASE, {13: "*BEAM SECTION, ELSET=BEAM, MATERIAL=STEEL, SECTION=PIPE", 14: "0.1, 0.2"}),
     "F:14:6: *BEAM SECTION ELSET=BEAM: wall thickness t = 0.2 exceeds the outer radius r = 0.1")
case("box_walls_too_thick", edit(BASE, {13: "*BEAM SECTION, ELSET=BEAM, MATERIAL=STEEL, SECTION=BOX", 14: "0.1, 0.2, 0.05, 0.01, 0.05, 0.01"}),
     "F:14:11: *BEAM SECTION ELSET=BEAM: walls t1 + t3 = 0.1 leave no hollow in width a = 0.1")
case("wrong_dimension_count", edit(BASE, {14: "0.1"}), "F:14:1: *BEAM SECTION ELSET=BEAM: SECTION=RECT takes 2 dimension(s) (a, b), got 1")
case("unknown_section_shape", edit(BASE, {13: "*BEAM SECTION, ELSET=BEAM, MATERIAL=STEEL, SECTION=HEX"}),
     "F:13:52: *BEAM SECTION ELSET=BEAM: SECTION=HEX is not supported (RECT, CIRC, PIPE, BOX, I)")
case("orientation_zero", BASE[:14] + ["0, 0, 0"] + BASE[14:], "F:15:1: *BEAM SECTION ELSET=BEAM: orientation vector n1 is zero")
case("missing_density", edit(BASE, {11: None, 12: None}),
     "F:8:1: material STEEL: no *DENSITY given (needed by *BEAM SECTION ELSET=BEAM at F:11:1)")
case("missing_elastic", edit(BASE, {9: None, 10: None}),
     "F:8:1: material STEEL: no *ELASTIC given (needed by *BEAM SECTION ELSET=BEAM at F:11:1)")
case("undefined_node", edit(BASE, {7: "2, 2, 9"}), "F:7:7: element 2: node 9 is not defined")
case("undefined_nset", edit(BASE, {16: "SUPPORT, 1, 6"}), "F:16:1: *BOUNDARY: node set SUPPORT is not defined")
case("undefined_boundary_node", edit(BASE, {16: "7, 1, 6"}), "F:16:1: *BOUNDARY: node 7 is not defined")
case("undefined_material", edit(BASE, {13: "*BEAM SECTION, ELSET=BEAM, MATERIAL=ALU, SECTION=RECT"}),
     "F:13:37: *BEAM SECTION ELSET=BEAM: material ALU is not defined")
case("undefined_elset", edit(BASE, {13: "*BEAM SECTION, ELSET=BEEM, MATERIAL=STEEL, SECTION=RECT"}),
     "F:13:22: *BEAM SECTION: element set BEEM is not defined")
case("undefined_set_in_nset", BASE + ["*NSET, NSET=A", "B"],
     "F:18:1: node set A: node set B is not defined (define sets before using them)")
case("undefined_element_in_elset", BASE + ["*ELSET, ELSET=A", "1, 5"], "F:18:4: element set A: element 5 is not defined")
case("generate_matches_nothing", BASE + ["*NSET, NSET=A, GENERATE", "10, 20, 2"],
     "F:18:1: node set A: GENERATE 10..20 step 2 matches no defined node")
case("element_without_section", BASE + ["*ELEMENT, TYPE=T3D2", "9, 1, 3"],
     "F:18:1: element 9: no section assigns properties to this T3D2 element")
case("wrong_node_count", edit(BASE, {7: "2, 2, 3, 1"}), "F:7:1: element 2: type B33 takes 2 node(s), got 3")
case("unknown_element_type", edit(BASE, {5: "*ELEMENT, TYPE=CAX8, ELSET=BEAM"}),
     "F:5:16: *ELEMENT: element type CAX8 is not supported (supported: B31, B33, T3D2, MASS, SPRING1, SPRING2, SPRINGA, S4, S4R, "
     "S3, S8R, S8, S6, B32, B32R, C3D4, C3D6, C3D8, C3D8I, C3D8R, C3D10, C3D15, C3D20, C3D20R)")
case("missing_element_type", edit(BASE, {5: "*ELEMENT, ELSET=BEAM"}), "F:5:1: *ELEMENT: missing required parameter TYPE=")
case("non_integer_element_id", edit(BASE, {6: "1.5, 1, 2"}), "F:6:1: *ELEMENT: element id '1.5' is not a positive integer")
case("non_integer_node_ref", edit(BASE, {7: "2, 2, 3.0"}), "F:7:7: element 2: node id '3.0' is not a positive integer")
case("zero_node_id", edit(BASE, {2: "0, 0, 0, 0"}), "F:2:1: *NODE: node id '0' is not a positive integer")
case("missing_elset_param", edit(BASE, {13: "*BEAM SECTION, MATERIAL=STEEL, SECTION=RECT"}),
     "F:13:1: *BEAM SECTION: missing required parameter ELSET=")
case("missing_material_param", edit(BASE, {13: "*BEAM SECTION, ELSET=BEAM, SECTION=RECT"}),
     "F:13:1: *BEAM SECTION: missing required parameter MATERIAL=")
case("empty_parameter_value", edit(BASE, {13: "*BEAM SECTION, ELSET=, MATERIAL=STEEL, SECTION=RECT"}),
     "F:13:16: *BEAM SECTION: parameter ELSET= needs a value")
case("boundary_nonzero", edit(BASE, {16: "1, 1, 6, 0.01"}),
     "F:16:10: *BOUNDARY: prescribed value 0.01 is not supported here: a non-zero value is read only inside a "
     "linear *STATIC step, as a preload of a following *STEP, PERTURBATION frequency step; write 0 to hold the "
     "DOF fixed")
case("boundary_dof_out_of_range", edit(BASE, {16: "1, 1, 7"}), "F:16:7: *BOUNDARY: degree of freedom '7' is not one of 1..6")
case("boundary_dofs_reversed", edit(BASE, {16: "1, 4, 2"}), "F:16:7: *BOUNDARY: last DOF 2 is before the first 4")
case("mpc_chained", BASE + ["*MPC", "BEAM, 3, 2", "BEAM, 2, 1"],
     "F:18:1: *MPC BEAM node 2: is the master of this link but depends itself on node 1 through the "
     "*MPC BEAM at F:19:1: chained links are not supported; tie both to the same master")
case("mpc_unknown_type", BASE + ["*MPC", "SLIDER, 3, 2"],
     "F:18:1: *MPC: MPC type SLIDER is not supported (supported: BEAM, TIE, PIN)")
case("rigid_body_unknown_set", BASE + ["*Rigid Body, NSET=X, REF NODE=1"],
     "F:17:19: *RIGID BODY: node set X is not defined")
case("rigid_body_supported_dependent", BASE + ["*NSET, NSET=TIP", "1, 3", "*RIGID BODY, NSET=TIP, REF NODE=2"],
     "F:16:1: node 1: DOF ux is supported but depends on node 2 through the *RIGID BODY at F:19:1; a dependent "
     "DOF cannot be supported: support the master instead")
case("equation_dependent_supported", BASE + ["*EQUATION", "2", "1, 1, 1., 2, 1, -1."],
     "F:18:1: *EQUATION: node 1 ux is the dependent DOF of this constraint and is also supported; a "
     "dependent DOF cannot be supported (Nastran: an m-set DOF in the s-set)")
case("transform_not_supported", BASE + ["*TRANSFORM, NSET=A", "1, 0, 0, 0, 1, 0"],
     "F:17:18: *TRANSFORM: node set A is not defined")
case("node_system_cylindrical", edit(BASE, {1: "*NODE, SYSTEM=C"}),
     "F:1:15: *NODE: SYSTEM=C is not supported (only rectangular, SYSTEM=R)")
case("include_missing", ["*INCLUDE, INPUT=nothere.inp"],
     "F:1:17: *INCLUDE: cannot open tests/data/inp/invalid/nothere.inp: No such file or directory (os error 2)")
case("include_cycle", ["** includes a file that includes this one", "*INCLUDE, INPUT=include/cycle_b.inp"],
     "tests/data/inp/invalid/include/cycle_b.inp:2:17: *INCLUDE: include cycle: tests/data/inp/invalid/include_cycle.inp -> "
     "tests/data/inp/invalid/include/cycle_b.inp -> tests/data/inp/invalid/include/../include_cycle.inp")
# An untensioned cable is no read error since issue #19: a preload (the deck's own or a project's
# `[model] preload`) may tension it; the analysis refuses it (tests/compute/prestress.rs).
case("cable_compressed", STRING + ["*INITIAL CONDITIONS, TYPE=STRESS", "ROPE, -1e6"],
     "F:5:1: element 1: cable (material ROPE has *NO COMPRESSION) has initial stress S11 = -1000000 <= 0; a cable must be in tension")
case("stress_on_shell", SHELL + ["*SHELL SECTION, ELSET=PLATE, MATERIAL=STEEL", "0.01", "*INITIAL CONDITIONS, TYPE=STRESS", "1, 1e6"],
     "F:16:1: element 1: initial stress is read only for truss and beam elements, not S4")
case("n1_parallel", edit(BASE, {3: "2, 0, 0, 1", 4: "3, 0, 0, 2"}),
     "F:6:1: element 1: orientation vector n1 = (0, 0, -1) of *BEAM SECTION ELSET=BEAM (at F:13:1) is parallel to the beam axis; "
     "give another n1 on the section's second data line")
case("rotary_without_mass", MASS + ["*ROTARY INERTIA, ELSET=M", "1., 1., 1."],
     "F:5:24: *ROTARY INERTIA ELSET=M: no *MASS on the same element set (give the point mass too)")
case("rotary_not_psd", MASS + ["*MASS, ELSET=M", "10.", "*ROTARY INERTIA, ELSET=M", "1., 1., 1., 2."],
     "F:8:1: *ROTARY INERTIA ELSET=M: rotary inertia tensor is not positive semi-definite (products of inertia too large)")
case("rotary_negative", MASS + ["*MASS, ELSET=M", "10.", "*ROTARY INERTIA, ELSET=M", "1., -1., 1."],
     "F:8:5: *ROTARY INERTIA ELSET=M: I22 = -1. must be >= 0")
case("mass_zero", MASS + ["*MASS, ELSET=M", "0."], "F:6:1: *MASS ELSET=M: mass = 0. must be > 0")
case("mass_negative", MASS + ["*MASS, ELSET=M", "-5"], "F:6:1: *MASS ELSET=M: mass = -5 must be > 0")
case("mass_missing_line", MASS + ["*MASS, ELSET=M"], "F:5:1: *MASS: missing data line (mass)")
case("beam_section_on_truss", edit(BASE, {5: "*ELEMENT, TYPE=T3D2, ELSET=BEAM"}),
     "F:13:1: element 1: type T3D2 cannot take a *BEAM SECTION")
case("two_sections", BASE[:14] + ["*BEAM SECTION, ELSET=BEAM, MATERIAL=STEEL, SECTION=CIRC", "0.1"] + BASE[14:],
     "F:15:1: element 1: already has properties from the section at F:13:1; a second *BEAM SECTION is not allowed")
case("elastic_orthotropic", edit(BASE, {9: "*ELASTIC, TYPE=ORTHOTROPIC"}),
     "F:9:16: *ELASTIC: TYPE=ORTHOTROPIC is not supported (only ISOTROPIC)")
case("elastic_outside_material", BASE + ["*ELASTIC", "1e9, 0.3"], "F:17:1: *ELASTIC: must follow a *MATERIAL definition")
case("duplicate_material", BASE + ["*MATERIAL, NAME=steel"], "F:17:1: material steel: defined twice; first at F:8:1")
case("frequency_outside_step", BASE + ["*FREQUENCY", "5"], "F:17:1: *FREQUENCY: must be inside a *STEP")
case("frequency_zero_modes", BASE + ["*STEP", "*FREQUENCY", "0", "*END STEP"],
     "F:19:1: *FREQUENCY: number of modes '0' is not a positive integer")
case("nlgeom_static", BASE + ["*STEP, NLGEOM", "*STATIC", "*END STEP", "*STEP", "*FREQUENCY", "5", "*END STEP"],
     "F:18:1: *STATIC: a geometrically nonlinear (NLGEOM) static step before the frequency step would prestress the structure; "
     "not supported yet: give the pretension by *INITIAL CONDITIONS, TYPE=STRESS")
case("data_after_end_step", BASE + ["*STEP", "modal step", "*END STEP", "5"],
     "F:20:1: unexpected data line: *END STEP takes no data lines")
case("spring_orientation", MASS[:2] + ["*ELEMENT, TYPE=SPRING1, ELSET=K", "1, 1", "*SPRING, ELSET=K, ORIENTATION=OR1", "3", "1e6"],
     "F:5:19: *SPRING: parameter ORIENTATION is not supported yet; ignoring it would change the results")
case("spring_nonlinear", MASS[:2] + ["*ELEMENT, TYPE=SPRING1, ELSET=K", "1, 1", "*SPRING, ELSET=K, NONLINEAR", "3", "1e6, 0.1"],
     "F:5:19: *SPRING: parameter NONLINEAR is not supported yet; ignoring it would change the results")
case("spring_dof_count", MASS[:2] + ["*ELEMENT, TYPE=SPRING1, ELSET=K", "1, 1", "*SPRING, ELSET=K", "1, 2", "1e6"],
     "F:6:1: *SPRING ELSET=K: SPRING1 elements take 1 DOF(s) on the first data line, got 2")
case("spring_stiffness_zero", MASS[:2] + ["*ELEMENT, TYPE=SPRING1, ELSET=K", "1, 1", "*SPRING, ELSET=K", "3", "0"],
     "F:7:1: *SPRING ELSET=K: stiffness = 0 must be > 0")
case("shell_thickness_zero", SHELL + ["*SHELL SECTION, ELSET=PLATE, MATERIAL=STEEL", "0.0"],
     "F:14:1: *SHELL SECTION ELSET=PLATE: thickness = 0.0 must be > 0")
case("shell_degenerate", edit(SHELL, {7: "1, 1, 2, 3, 1"}) + ["*SHELL SECTION, ELSET=PLATE, MATERIAL=STEEL", "0.01"],
     "F:7:13: element 1: node 1 appears twice (degenerate shell)")
case("truss_area_negative", STRING[:-1] + ["-1e-4"], "F:13:1: *SOLID SECTION ELSET=ROPE: cross-section area = -1e-4 must be > 0")
case("general_i11_zero", edit(BASE, {13: "*BEAM GENERAL SECTION, ELSET=BEAM, MATERIAL=STEEL, SECTION=GENERAL",
                                     14: "1e-3, 0., 0., 2e-6, 1e-6"}),
     "F:14:7: *BEAM GENERAL SECTION ELSET=BEAM: I11 = 0. must be > 0")
case("general_e_and_g", edit(BASE, {13: "*BEAM GENERAL SECTION, ELSET=BEAM, MATERIAL=STEEL",
                                    14: "1e-3, 2e-6, 0., 2e-6, 1e-6\n0., 1., 0.\n2.1e11, 8.1e10"}),
     "F:16:1: *BEAM GENERAL SECTION ELSET=BEAM: E and G on a third data line are not supported: the material comes from MATERIAL=")

# Issue #15, finding 3: preloads and the messages that blamed the deck.
FREQ = ["*STEP", "*FREQUENCY", "5", "*END STEP"]
# Issue #19: the preload of a PERTURBATION frequency step is read; what it cannot take is refused.
PERT = ["*STEP, PERTURBATION", "*FREQUENCY", "5", "*END STEP"]
case("perturbation_dload_pressure", BASE + ["*STEP", "*STATIC", "*DLOAD", "BEAM, P, 1000.", "*END STEP"] + PERT,
     "F:20:7: *DLOAD: load type P is the pressure on a shell (S3, S4, S4R, S6, S8, S8R), and element 1 is a B33")
case("perturbation_two_loaded_steps", BASE + ["*STEP", "*STATIC", "*CLOAD", "3, 1, -5000.", "*END STEP",
                                              "*STEP", "*STATIC", "*CLOAD", "3, 2, -10.", "*END STEP"] + PERT,
     "F:27:8: *STEP: PERTURBATION: the steps at F:17:1 and F:22:1 both carry loads; deckspec takes the preload of "
     "one linear *STATIC step only: put all the loads in one step")
case("perturbation_cload_twice", BASE + ["*STEP", "*STATIC", "*CLOAD", "3, 1, -5000.", "3, 1, -10.",
                                         "*END STEP"] + PERT,
     "F:21:1: *CLOAD: node 3 DOF 1 is loaded twice in the preload step (first at F:20:1); give one load per node "
     "and DOF")
case("perturbation_dsload", BASE + ["*STEP", "*STATIC", "*DSLOAD", "S1, P, 1000.", "*END STEP"] + PERT,
     "F:19:1: *DSLOAD: this load of the preload step is not implemented in the static solve (read: *CLOAD, "
     "*DLOAD GRAV, non-zero *BOUNDARY values); ignoring it would change the prestressed modes")
case("perturbation_loaded_step_not_static", BASE + ["*STEP", "*CLOAD", "3, 1, -5000.", "*END STEP"] + PERT,
     "F:21:8: *STEP: PERTURBATION: the loaded step at F:17:1 is not a *STATIC step; deckspec takes the preload of "
     "a linear *STATIC step only")
case("perturbation_cload_op_new", BASE + ["*STEP", "*STATIC", "*CLOAD, OP=NEW", "3, 1, -5000.",
                                          "*END STEP"] + PERT,
     "F:19:12: *CLOAD: OP=NEW is not supported in a preload step (read: OP=MOD)")
# A lamp of 10 kg hanging 1 m below its support on a cable, pretensioned by gravity.
HANGING = edit(STRING, {3: "2, 0, 0, -1"})[:5] + ["*ELEMENT, TYPE=MASS, ELSET=LAMP", "2, 2"] + STRING[5:] + [
    "*MASS, ELSET=LAMP", "10.", "*BOUNDARY", "1, 1, 6", "2, 4, 6"]
case("cable_gravity_no_perturbation", HANGING + ["*STEP", "*STATIC", "*DLOAD", "LAMP, GRAV, 9.81, 0, 0, -1",
                                                 "*END STEP", "*STEP", "*FREQUENCY", "3", "*END STEP"],
     "F:5:1: element 1: cable (material ROPE has *NO COMPRESSION) needs a pretension: give *INITIAL CONDITIONS, "
     "TYPE=STRESS with S11 > 0 (the loads of the step at F:21:1 do not tension it: they are no preload of a "
     "frequency step without PERTURBATION)")

# Model data after the steps: CalculiX reads nodes, elements, sets, materials there (ahead of
# the steps), never sections or point-mass inertias (ccx 2.20: a *MASS after the step left its
# element without material).
case("rotary_inertia_after_steps", MASS + ["*MASS, ELSET=M", "10."] + FREQ + ["*ROTARY INERTIA, ELSET=M", "1., 1., 1."],
     "F:11:1: *ROTARY INERTIA: model data after the frequency step is not read: CalculiX reads only nodes, "
     "elements, sets, materials and initial conditions placed after the steps; move it before the first *STEP")

# Finding 4: *FREQUENCY fields.
case("frequency_fourth_field", BASE + ["*STEP", "*FREQUENCY", "4, , , 1e-5", "*END STEP"],
     "F:19:8: *FREQUENCY: field 4 ('1e-5') is not read by deckspec: the line takes the number of modes and the "
     "lower and upper frequency (Hz); CalculiX reads a fourth field as the minimum time increment of selective "
     "mass scaling (which changes the mass matrix), Abaqus as its shift point, then its block size and steps: "
     "remove it")
case("frequency_band_reversed", BASE + ["*STEP", "*FREQUENCY", "4, 10., 5.", "*END STEP"],
     "F:19:9: *FREQUENCY: upper frequency 5 Hz is not above the lower frequency 10 Hz")
case("frequency_matrixstorage", BASE + ["*STEP", "*FREQUENCY, SOLVER=MATRIXSTORAGE", "*END STEP"],
     "F:18:20: *FREQUENCY: SOLVER=MATRIXSTORAGE only writes K and M (no modes); deckspec does not read it (use "
     "`deckspec modes --export-mtx` for the matrices)")

# Finding 5: model-changing keywords and parameters are errors.
for name, kw in [("matrix_assemble", "*MATRIX ASSEMBLE, STIFFNESS=K.mtx"), ("model_change", "*MODEL CHANGE, REMOVE"),
                 ("cyclic_symmetry_model", "*CYCLIC SYMMETRY MODEL, N=12, NGRAPH=1, TIE=T"),
                 ]:
    shown = kw.split(",")[0]
    case(name, BASE + ["*STEP", kw, "*END STEP"], f"F:18:1: {shown}: not supported yet; ignoring it would change the results")
for name, kw in [("change_material", "*CHANGE MATERIAL, NAME=STEEL"),
                 ("change_solid_section", "*CHANGE SOLID SECTION, ELSET=BEAM, MATERIAL=STEEL")]:
    shown = kw.split(",")[0]
    case(name, BASE + ["*STEP", kw, "*END STEP"],
         f"F:18:1: {shown}: not supported yet: a change of the model between steps would change the results")
case("unknown_keyword", BASE + ["*NONSENSE KEYWORD", "1, 2"],
     "F:17:1: *NONSENSE KEYWORD: keyword not known to deckspec; it is refused, as ignoring it could change the "
     "results (the keywords read and skipped are listed in the manual, inp-reader.md)")
case("unknown_parameter", BASE + ["*NSET, NSET=TOP, ELSET=BEAM"],
     "F:17:18: *NSET: parameter ELSET is not read by deckspec; it is refused, as ignoring it could change the results")
case("beam_offset_parameter", edit(BASE, {13: "*BEAM SECTION, ELSET=BEAM, MATERIAL=STEEL, SECTION=RECT, OFFSET1=0.5"}),
     "F:13:58: *BEAM SECTION: parameter OFFSET1 is not read by deckspec; it is refused, as ignoring it could "
     "change the results")

case("initial_displacement", BASE + ["*INITIAL CONDITIONS, TYPE=DISPLACEMENT", "3, 3, 0.01"],
     "F:17:27: *INITIAL CONDITIONS: TYPE=DISPLACEMENT is not supported (read: STRESS; skipped: TEMPERATURE, "
     "VELOCITY, PLASTIC STRAIN, SOLUTION and fluid states); ignoring it could change the results")

# Finding 13: not a regular file.
case("include_directory", ["*INCLUDE, INPUT=include"],
     "F:1:17: *INCLUDE: cannot read tests/data/inp/invalid/include: it is a directory, not a regular file")

# Finding 15: a field deckspec does not read is an error.
case("mass_decimal_comma", MASS + ["*MASS, ELSET=M", " 1,5"],
     "F:6:4: *MASS ELSET=M: unexpected field '5' after '1': '1,5' looks like a number written with a decimal comma; "
     "write 1.5 (commas separate fields)")
case("mass_extra_text", MASS + ["*MASS, ELSET=M", " 500., abc"],
     "F:6:8: *MASS ELSET=M: unexpected field 'abc': the line takes the mass only")
case("rotary_seven_fields", MASS + ["*MASS, ELSET=M", "10.", "*ROTARY INERTIA, ELSET=M", "1., 1., 1., 0., 0., 0., 7."],
     "F:8:25: *ROTARY INERTIA ELSET=M: unexpected field '7.': the line takes I11, I22, I33, I12, I13, I23 only")
case("boundary_named_extra", edit(BASE, {16: " 1, ENCASTRE, 7"}),
     "F:16:15: *BOUNDARY: unexpected field '7': the line takes the node or node set and ENCASTRE (an Abaqus named "
     "condition) only")
case("boundary_extra_field", edit(BASE, {16: "1, 1, 6, 0., 5"}),
     "F:16:14: *BOUNDARY: unexpected field '5': the line takes the node or node set, the first and last DOF and the "
     "value only")
case("stress_calculix_order", STRING + ["*INITIAL CONDITIONS, TYPE=STRESS", "1, 1, 1e8"],
     "F:15:7: *INITIAL CONDITIONS: S22 = 1e8 is not read: deckspec reads the axial stress S11 of trusses and beams "
     "only (Abaqus order: element or set, S11, S22, …; CalculiX's lines give the integration point second, which "
     "deckspec does not read)")
case("elastic_extra_field", edit(BASE, {10: "2.1e11, 0.3, 20., 5"}),
     "F:10:19: material STEEL: unexpected field '5': the line takes E, ν and a temperature only")
case("density_extra_field", edit(BASE, {12: "7850, 20., 1"}),
     "F:12:12: material STEEL: unexpected field '1': the line takes ρ and a temperature only")
case("section_dimension_extra", edit(BASE, {14: "0.1, 0.2, 0.3"}),
     "F:14:1: *BEAM SECTION ELSET=BEAM: SECTION=RECT takes 2 dimension(s) (a, b), got 3")
case("orientation_extra_field", BASE[:14] + ["0, 1, 0, 5"] + BASE[14:],
     "F:15:10: *BEAM SECTION ELSET=BEAM: unexpected field '5': the line takes the orientation vector n1x, n1y, n1z only")
case("truss_area_extra_field", STRING[:-1] + ["1e-4, 2"],
     "F:13:7: *SOLID SECTION ELSET=ROPE: unexpected field '2': the line takes the cross-section area only")
case("shell_one_integration_point", SHELL + ["*SHELL SECTION, ELSET=PLATE, MATERIAL=STEEL", "0.01, 1"],
     "F:14:7: *SHELL SECTION ELSET=PLATE: 1 integration points through the thickness: deckspec integrates the "
     "section exactly, which Simpson's rule needs at least 3 points for; give 3 or more, or leave the field out")
case("spring_stiffness_extra", MASS[:2] + ["*ELEMENT, TYPE=SPRING1, ELSET=K", "1, 1", "*SPRING, ELSET=K", "3", "1e6, 5"],
     "F:7:6: *SPRING ELSET=K: unexpected field '5': the line takes the stiffness only")
case("generate_extra_field", BASE + ["*NSET, NSET=A, GENERATE", "1, 3, 1, 4"],
     "F:18:10: *NSET: unexpected field '4': the line takes GENERATE's first, last and increment only")
case("general_section_extra_field", edit(BASE, {13: "*BEAM GENERAL SECTION, ELSET=BEAM, MATERIAL=STEEL",
                                                14: "1e-3, 2e-6, 0., 2e-6, 1e-6, 0., 0., 9."}),
     "F:14:37: *BEAM GENERAL SECTION ELSET=BEAM: unexpected field '9.': the line takes A, I11, I12, I22, J and the "
     "warping constants Γ0, Γw only")
case("element_missing_node", edit(BASE, {7: "2, , 3"}), "F:7:4: element 2: missing node id")

# Finding 21: empty, comment-only, text-only and truncated models; bytes that are not UTF-8.
case("empty_file", [], "F: the file is empty: there is no model to read")
case("comments_only", ["** a model", "** to come"], "F: the file holds only comments (2 lines): there is no model to read")
case("text_only", ["1, 0, 0, 0", "2, 1, 0, 0"],
     "F: no keyword line (a line starting with *) in 2 lines of text: this is not an .inp deck")
case("truncated_after_nodes", BASE[:4],
     "F: the model has 3 nodes but no elements: there is nothing to analyse (is the file truncated?)")
# Solid elements (issue #18)
case("solid_section_area_on_solids", BRICK[:17] + ["1e-4"] + BRICK[17:],
     "F:18:1: *SOLID SECTION ELSET=BLOCK: the set holds solid elements (C3D8): a *SOLID SECTION of solids takes "
     "no data line (a cross-section area or a plane thickness is not read for them); delete it")
case("solid_wrong_node_count", edit(BRICK, {11: "1, 1, 2, 3, 4, 5, 6, 7"}),
     "F:11:1: element 1: type C3D8 takes 8 node(s), got 7")
# A solid record with more node fields reads its first ones, as CalculiX (tests/compute/
# inp_solid.rs); a shell record keeps the exact count.
case("shell_record_extra_node", edit(SHELL, {7: "1, 1, 2, 3, 4, 1"}),
     "F:7:1: element 1: type S4 takes 4 node(s), got 5")
case("solid_section_on_shell", SHELL + ["*SOLID SECTION, ELSET=PLATE, MATERIAL=STEEL"],
     "F:13:1: element 1: type S4 cannot take a *SOLID SECTION")
case("shell_section_on_solid", BRICK[:16] + ["*SHELL SECTION, ELSET=BLOCK, MATERIAL=STEEL", "0.01"] + BRICK[17:],
     "F:17:1: element 1: type C3D8 cannot take a *SHELL SECTION")
case("solid_and_truss_in_one_set", BRICK[:11] + ["*ELEMENT, TYPE=T3D2, ELSET=BLOCK", "2, 1, 7"] + BRICK[11:],
     "F:19:1: element 2: type T3D2 cannot take a *SOLID SECTION of solid elements")
case("solid_node_undefined", edit(BRICK, {11: "1, 1, 2, 3, 4, 5, 6, 7, 9"}),
     "F:11:25: element 1: node 9 is not defined")
case("solid_anisotropic", edit(BRICK, {13: "*ELASTIC, TYPE=ORTHO"}),
     "F:13:16: *ELASTIC: TYPE=ORTHO is not supported (only ISOTROPIC)")

# Quadratic shells and beams (issue #18)
QUAD = SHELL[:5] + ["5, 0.5, 0, 0", "6, 1, 0.5, 0", "7, 0.5, 1, 0", "8, 0, 0.5, 0",
                    "*ELEMENT, TYPE=S8R, ELSET=PLATE", "1, 1, 2, 3, 4, 5, 6, 7, 8"] + SHELL[7:] + \
    ["*SHELL SECTION, ELSET=PLATE, MATERIAL=STEEL", "0.01"]
case("s8r_node_twice", edit(QUAD, {11: "1, 1, 2, 3, 4, 5, 6, 7, 5"}),
     "F:11:25: element 1: node 5 appears twice (degenerate shell)")
case("s8r_wrong_node_count", edit(QUAD, {11: "1, 1, 2, 3, 4"}), "F:11:1: element 1: type S8R takes 8 node(s), got 4")
case("s8r_beam_section", QUAD[:16] + ["*BEAM SECTION, ELSET=PLATE, MATERIAL=STEEL, SECTION=RECT", "0.1, 0.2"],
     "F:17:1: element 1: type S8R cannot take a *BEAM SECTION")
case("b32_zero_length", BASE[:4] + ["*ELEMENT, TYPE=B32, ELSET=BEAM", "1, 1, 2, 1"] + BASE[7:],
     "F:6:1: element 1: both end nodes are node 1 (zero length)")
case("b32_shell_section", BASE[:4] + ["*ELEMENT, TYPE=B32, ELSET=BEAM", "1, 1, 2, 3"] + BASE[7:12] +
     ["*SHELL SECTION, ELSET=BEAM, MATERIAL=STEEL", "0.01"],
     "F:12:1: element 1: type B32 cannot take a *SHELL SECTION")

BYTES = {"latin1_byte": ("\n".join(edit(BASE, {8: "*MATERIAL, NAME=ST\xe9EL"})) + "\n").encode("latin-1")}
case("latin1_byte", [], "F:8:19: byte 0xE9 at byte offset 104 is not UTF-8; deckspec reads UTF-8 (or ASCII) text: "
     "save the file as UTF-8")

os.makedirs(f"{D}/include", exist_ok=True)
for old in os.listdir(D):
    if old.endswith(".inp"):
        os.remove(f"{D}/{old}")
with open(f"{D}/include/cycle_b.inp", "w") as f:
    f.write("** part of the include_cycle case\n*INCLUDE, INPUT=../include_cycle.inp\n")
with open(f"{D}/expected.txt", "w") as ex:
    for name, (lines, msg) in sorted(cases.items()):
        if name in BYTES:
            with open(f"{D}/{name}.inp", "wb") as f:
                f.write(BYTES[name])
        else:
            with open(f"{D}/{name}.inp", "w") as f:
                f.write("\n".join(lines) + "\n" if lines else "")
        ex.write(f"{name}\t{msg}\n")
print(len(cases), "cases")
