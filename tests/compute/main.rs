//! Library-level tests of the compute layer: the `.inp` reader, elements, assembly and
//! constraints, the eigen solver, excitation and the response engine. One test binary (each
//! integration-test binary links the whole crate; one link instead of twenty).

mod common;

mod beam_quadratic;
mod beam_sections;
mod beam_stress;
mod drilling_warning;
mod eigen_memory;
mod eigen_solver;
mod elements;
mod excitation_deck;
mod excitation_encounter;
mod excitation_fold;
mod excitation_spectra;
mod excitation_tables;
mod fe_build;
mod frequency_band;
mod import_basis;
mod import_calculix;
mod import_nastran;
mod inp_coupling;
mod inp_equation;
mod inp_errors;
mod inp_parts;
mod inp_reader;
mod inp_solid;
mod inp_spellings;
mod inp_tie;
mod inp_transform;
mod longterm_fatigue;
mod model_faults;
mod modes_trust;
mod moment_weights;
mod nastran_equivalence;
mod nastran_fuzz;
mod nastran_reader;
mod nastran_solids;
mod outputs;
mod overlap_units;
mod prestress;
mod response_psd;
mod response_timedomain;
mod rigid_links;
mod rsm_rigid;
mod shell_cylinder;
mod shell_element;
mod shell_errors;
mod shell_membrane;
mod shell_plate;
mod shell_quadratic;
mod shell_stress;
mod solid_assembly;
mod solid_element;
mod solid_errors;
mod spring_axial;
