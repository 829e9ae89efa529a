//! Generators of `.inp` models from a few dimensions: benchmark workloads, test fixtures and
//! the sample projects' models. Each writes plain Abaqus/CalculiX text that the reader
//! parses like any pre-processor's output.

pub mod crane;
pub mod lattice;
pub mod pedestal;
pub mod solid_block;
