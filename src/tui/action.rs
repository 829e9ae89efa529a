//! The workbench's actions: what a key binding means. The doc comment of each variant is
//! its help text (the `?` overlay is generated from the bindings and these lines).

use serde::{Deserialize, Serialize};

/// One thing the user can ask for. Key bindings (`assets/keys.toml`) deserialize into this.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Action {
    /// Quit
    Quit,
    /// This help
    Help,
    /// Projects screen
    ScreenProjects,
    /// Model screen (wireframe)
    ScreenModel,
    /// Modes screen
    ScreenModes,
    /// Spectra screen (overlap)
    ScreenSpectra,
    /// Response screen (PSD, max)
    ScreenResponse,
    /// Sweep screen (heat map)
    ScreenSweep,
    /// Long-term screen (fatigue)
    ScreenLongTerm,
    /// Log screen
    ScreenLog,
    /// Next screen
    NextScreen,
    /// Previous screen
    PrevScreen,
    /// Selection down
    Down,
    /// Selection up
    Up,
    /// Left: case, direction, cell
    Left,
    /// Right: case, direction, cell
    Right,
    /// First row
    Top,
    /// Last row
    Bottom,
    /// Next project
    NextProject,
    /// Previous project
    PrevProject,
    /// Next case
    NextCase,
    /// Previous case
    PrevCase,
    /// Sort the modes table
    Sort,
    /// Log / linear frequency axis
    ToggleLogAxis,
    /// Next excitation direction
    NextDirection,
    /// Animate the mode shape
    Animate,
    /// Rotate the view left
    RotateLeft,
    /// Rotate the view right
    RotateRight,
    /// Tilt the view up
    TiltUp,
    /// Tilt the view down
    TiltDown,
    /// Zoom in
    ZoomIn,
    /// Zoom out
    ZoomOut,
    /// Reset the view
    ResetView,
    /// Next editable value
    NextField,
    /// Previous editable value
    PrevField,
    /// Increase value (writes file)
    Increase,
    /// Decrease value (writes file)
    Decrease,
    /// Undo the last file edit
    Undo,
    /// Export the chart to PNG
    Export,
    /// Export all figures to PNG
    ExportAll,
    /// Braille / dot markers
    ToggleMarker,
    /// Sweep: overlap / E[max] map
    SweepMetric,
    /// Next sweep / long-term set
    NextSweep,
}

impl Action {
    /// Every action, in help order.
    pub const ALL: [Action; 43] = [
        Action::Help,
        Action::Quit,
        Action::ScreenProjects,
        Action::ScreenModel,
        Action::ScreenModes,
        Action::ScreenSpectra,
        Action::ScreenResponse,
        Action::ScreenSweep,
        Action::ScreenLongTerm,
        Action::ScreenLog,
        Action::NextScreen,
        Action::PrevScreen,
        Action::Down,
        Action::Up,
        Action::Left,
        Action::Right,
        Action::Top,
        Action::Bottom,
        Action::NextProject,
        Action::PrevProject,
        Action::NextCase,
        Action::PrevCase,
        Action::Sort,
        Action::ToggleLogAxis,
        Action::NextDirection,
        Action::Animate,
        Action::RotateLeft,
        Action::RotateRight,
        Action::TiltUp,
        Action::TiltDown,
        Action::ZoomIn,
        Action::ZoomOut,
        Action::ResetView,
        Action::SweepMetric,
        Action::NextSweep,
        Action::NextField,
        Action::PrevField,
        Action::Increase,
        Action::Decrease,
        Action::Undo,
        Action::Export,
        Action::ExportAll,
        Action::ToggleMarker,
    ];

    /// The help line (the variant's doc comment).
    pub fn help(self) -> &'static str {
        match self {
            Action::Quit => "Quit",
            Action::Help => "This help",
            Action::ScreenProjects => "Projects screen",
            Action::ScreenModel => "Model screen (wireframe)",
            Action::ScreenModes => "Modes screen",
            Action::ScreenSpectra => "Spectra screen (overlap)",
            Action::ScreenResponse => "Response screen (PSD, max)",
            Action::ScreenSweep => "Sweep screen (heat map)",
            Action::ScreenLongTerm => "Long-term screen (fatigue)",
            Action::ScreenLog => "Log screen",
            Action::NextScreen => "Next screen",
            Action::PrevScreen => "Previous screen",
            Action::Down => "Selection down",
            Action::Up => "Selection up",
            Action::Left => "Left: case, direction, cell",
            Action::Right => "Right: case, direction, cell",
            Action::Top => "First row",
            Action::Bottom => "Last row",
            Action::NextProject => "Next project",
            Action::PrevProject => "Previous project",
            Action::NextCase => "Next case",
            Action::PrevCase => "Previous case",
            Action::Sort => "Sort the modes table",
            Action::ToggleLogAxis => "Log / linear frequency axis",
            Action::NextDirection => "Next excitation direction",
            Action::Animate => "Animate the mode shape",
            Action::RotateLeft => "Rotate the view left",
            Action::RotateRight => "Rotate the view right",
            Action::TiltUp => "Tilt the view up",
            Action::TiltDown => "Tilt the view down",
            Action::ZoomIn => "Zoom in",
            Action::ZoomOut => "Zoom out",
            Action::ResetView => "Reset the view",
            Action::NextField => "Next editable value",
            Action::PrevField => "Previous editable value",
            Action::Increase => "Increase value (writes file)",
            Action::Decrease => "Decrease value (writes file)",
            Action::Undo => "Undo the last file edit",
            Action::Export => "Export the chart to PNG",
            Action::ExportAll => "Export all figures to PNG",
            Action::ToggleMarker => "Braille / dot markers",
            Action::SweepMetric => "Sweep: overlap / E[max] map",
            Action::NextSweep => "Next sweep / long-term set",
        }
    }
}
