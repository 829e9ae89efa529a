//! One module per screen; each draws into the area between the tabs and the status line.

pub mod log;
pub mod longterm;
pub mod model;
pub mod modes;
pub mod projects;
pub mod response;
pub mod spectra;
pub mod sweep;
