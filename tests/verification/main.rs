//! Verification against reference values: closed forms and published results
//! (`../shared/VERIFICATION.md` part A), and peer codes' results on their own decks.

mod common;

mod calculix_prestress_decks;
mod calculix_solid_decks;
mod calculix_tie_decks;
mod calculix_transform_decks;
mod fatigue_flife;
mod fatigue_rainflow;
mod import_calculix;
mod longterm_montecarlo;
mod nastran_decks;
mod pedestal_calculix;
mod quadratic_elements;
mod reference;
mod shell_nodal_thickness;
mod solid_calculix;
mod solid_convergence;
mod solid_nafems;
