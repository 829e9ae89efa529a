//! The workbench's state and its pure update function: messages (keys, ticks, project
//! events) in, state changes and [`Effect`]s (file edits, exports, quit) out. No I/O here,
//! so key sequences can be tested as plain function calls. The [`App`] and its queries are
//! here; the state types are in `state`, the update function ([`update()`]) in `update`.

use std::collections::HashMap;
use std::path::PathBuf;

mod state;
mod update;

pub use state::{
    EditRequest, Effect, Field, LogEntry, LogKind, Msg, ProjectEntry, ProjectEvent, RunState, Screen,
    SortKey, ViewState, default_gamma,
};
pub use update::update;

use super::keymap::KeyMap;
use super::snapshot::ProjectSnapshot;
use super::theme::Theme;

/// The whole state of the workbench.
// Independent flags (help shown, quit, redraw needed): not a state machine.
#[allow(clippy::struct_excessive_bools)]
#[derive(Debug, Clone)]
pub struct App {
    /// The folder the workbench was opened on.
    pub root: PathBuf,
    pub projects: Vec<ProjectEntry>,
    pub selected: usize,
    pub screen: Screen,
    pub help: bool,
    /// Selected row of the Modes table (display order).
    pub mode_row: usize,
    /// Mode indices in display order.
    pub mode_order: Vec<usize>,
    pub sort: SortKey,
    pub case: usize,
    /// Row of the Response screen's critical-outputs table.
    pub output: usize,
    /// Index into the case's direction curves (Spectra).
    pub direction: usize,
    pub log_axis: bool,
    pub view: ViewState,
    /// The sweep shown (index into the snapshot's sweeps).
    pub sweep: usize,
    /// The sweep's layer shown (overlap, then expected maxima).
    pub sweep_layer: usize,
    /// The selected cell (row, column); `None`: the design cell.
    pub sweep_cell: Option<[usize; 2]>,
    /// The long-term set shown (index into the snapshot's sets).
    pub long_term: usize,
    /// Row of the Long-term screen's outputs table (display order).
    pub long_term_row: usize,
    /// The heading of the damage map: 0 summed over the headings, 1 + h heading h.
    pub long_term_heading: usize,
    pub log: Vec<LogEntry>,
    /// Log lines scrolled up from the bottom.
    pub log_scroll: usize,
    pub status: String,
    pub theme: Theme,
    pub keymap: KeyMap,
    pub field: Field,
    pub undo: Vec<EditRequest>,
    /// Values written but not yet seen in a result: (project, case, field) → value.
    pub pending: HashMap<(usize, Option<String>, Field), f64>,
    pub quit: bool,
    pub tick: u64,
    /// Something changed since the last draw.
    pub dirty: bool,
}

/// Log lines kept.
pub const LOG_KEEP: usize = 2000;

impl App {
    /// A workbench on the given project folders, nothing run yet.
    pub fn new(root: PathBuf, dirs: &[PathBuf], theme: Theme, keymap: KeyMap) -> Self {
        let projects = dirs
            .iter()
            .map(|d| ProjectEntry {
                name: d
                    .file_name()
                    .map_or_else(|| d.display().to_string(), |n| n.to_string_lossy().into_owned()),
                dir: d.clone(),
                state: RunState::NotRun,
                snapshot: None,
                last_run: None,
            })
            .collect();
        App {
            root,
            projects,
            selected: 0,
            screen: Screen::Projects,
            help: false,
            mode_row: 0,
            mode_order: Vec::new(),
            sort: SortKey::Number,
            case: 0,
            output: 0,
            direction: 0,
            log_axis: true,
            view: ViewState::default(),
            sweep: 0,
            sweep_layer: 0,
            sweep_cell: None,
            long_term: 0,
            long_term_row: 0,
            long_term_heading: 0,
            log: Vec::new(),
            log_scroll: 0,
            status: String::new(),
            theme,
            keymap,
            field: Field::Damping,
            undo: Vec::new(),
            pending: HashMap::new(),
            quit: false,
            tick: 0,
            dirty: true,
        }
    }

    /// The selected project.
    pub fn project(&self) -> Option<&ProjectEntry> {
        self.projects.get(self.selected)
    }

    /// The selected project's snapshot.
    pub fn snapshot(&self) -> Option<&ProjectSnapshot> {
        self.project().and_then(|p| p.snapshot.as_deref())
    }

    /// The selected case of the selected project.
    pub fn case_view(&self) -> Option<&super::snapshot::CaseView> {
        self.snapshot().and_then(|s| s.cases.get(self.case))
    }

    /// The sweep shown on the Sweep screen.
    pub fn sweep_view(&self) -> Option<&super::snapshot::SweepView> {
        self.snapshot().and_then(|s| s.sweeps.get(self.sweep))
    }

    /// The long-term set shown on the Long-term screen.
    pub fn long_term_view(&self) -> Option<&super::snapshot::LongTermView> {
        self.snapshot().and_then(|s| s.long_terms.get(self.long_term))
    }

    /// The heading of the Long-term damage map (`None`: summed over the headings).
    pub fn long_term_heading(&self) -> Option<usize> {
        self.long_term_heading.checked_sub(1)
    }

    /// The selected cell of the sweep shown (row, column): the design cell until moved.
    pub fn sweep_cell(&self) -> Option<[usize; 2]> {
        let v = self.sweep_view()?;
        let [i, j] = self.sweep_cell.unwrap_or_else(|| v.home());
        let (n, m) = (v.rows.values.len(), v.columns.values.len());
        (n > 0 && m > 0).then(|| [i.min(n - 1), j.min(m - 1)])
    }

    /// Moves the selected cell by (rows, columns), within the grid.
    fn move_sweep_cell(&mut self, di: isize, dj: isize) {
        let Some([i, j]) = self.sweep_cell() else { return };
        let Some(v) = self.sweep_view() else { return };
        let (n, m) = (v.rows.values.len(), v.columns.values.len());
        let step = |x: usize, d: isize, len: usize| x.saturating_add_signed(d).min(len - 1);
        self.sweep_cell = Some([step(i, di, n), step(j, dj, m)]);
    }

    /// The selected output (index into the case's outputs; `output` is its row in the
    /// critical-outputs table).
    pub fn output_index(&self) -> usize {
        self.case_view().map_or(self.output, |c| c.output_at(self.output))
    }

    /// The selected mode (index into the snapshot's modes).
    pub fn mode(&self) -> usize {
        self.mode_order.get(self.mode_row).copied().unwrap_or(0)
    }

    /// Whether anything is computing (the runtime ticks then, for the spinner).
    pub fn computing(&self) -> bool {
        self.projects.iter().any(|p| matches!(p.state, RunState::Computing { .. }))
    }

    /// Whether the runtime should tick (spinner or animation).
    pub fn wants_tick(&self) -> bool {
        self.computing() || (self.screen == Screen::Model && self.view.animate && self.snapshot().is_some())
    }

    /// The current value of an editable field (a written, not yet recomputed value first).
    pub fn field_value(&self, field: Field) -> Option<f64> {
        let snap = self.snapshot()?;
        let case = snap.cases.get(self.case);
        let key_case = if field == Field::Damping { None } else { Some(case?.name.clone()) };
        if let Some(v) = self.pending.get(&(self.selected, key_case, field)) {
            return Some(*v);
        }
        if field == Field::Damping {
            return snap.damping_xi.is_finite().then_some(snap.damping_xi);
        }
        let sea = case?.sea?;
        Some(match field {
            Field::Hs => sea.hs_m,
            Field::Tp => sea.tp_s,
            // The default γ follows Hs and Tp as written, before the recompute.
            Field::Gamma => sea.gamma.unwrap_or_else(|| {
                let hs = self.field_value(Field::Hs).unwrap_or(sea.hs_m);
                let tp = self.field_value(Field::Tp).unwrap_or(sea.tp_s);
                default_gamma(hs, tp)
            }),
            Field::Heading => sea.heading_deg,
            Field::Speed => sea.speed_kn,
            Field::Duration => sea.duration_h,
            Field::Damping => return None,
        })
    }

    /// Recomputes the Modes display order for the current sort and case.
    pub fn resort(&mut self) {
        let selected = self.mode();
        let Some(snap) = self.snapshot() else {
            self.mode_order.clear();
            self.mode_row = 0;
            return;
        };
        let n = snap.modes.len();
        let mut order: Vec<usize> = (0..n).collect();
        let key = |i: usize| -> f64 {
            match self.sort {
                SortKey::Number => -(i as f64),
                SortKey::Overlap => snap
                    .cases
                    .get(self.case)
                    .and_then(|c| c.mode_overlap.get(i))
                    .and_then(crate::response::Stat::value)
                    .unwrap_or(f64::NEG_INFINITY),
                SortKey::MeffX => snap.modes[i].meff[0],
                SortKey::MeffY => snap.modes[i].meff[1],
                SortKey::MeffZ => snap.modes[i].meff[2],
            }
        };
        // Descending by key (mode number ascending), stable on ties.
        order.sort_by(|&a, &b| key(b).total_cmp(&key(a)));
        self.mode_row = order.iter().position(|&i| i == selected).unwrap_or(0);
        self.mode_order = order;
    }

    fn clamp_selection(&mut self) {
        let (cases, outputs, dirs) = self.snapshot().map_or((0, 0, 0), |s| {
            let c = s.cases.get(self.case.min(s.cases.len().saturating_sub(1)));
            (
                s.cases.len(),
                c.map_or(0, |c| c.outputs.len()),
                c.and_then(|c| c.curves.as_ref()).map_or(0, |k| k.directions.len()),
            )
        });
        self.case = self.case.min(cases.saturating_sub(1));
        self.output = self.output.min(outputs.saturating_sub(1));
        self.direction = self.direction.min(dirs.saturating_sub(1));
        let (sweeps, layers) = self.snapshot().map_or((0, 0), |s| {
            let v = s.sweeps.get(self.sweep.min(s.sweeps.len().saturating_sub(1)));
            (s.sweeps.len(), v.map_or(0, |v| v.layers.len()))
        });
        self.sweep = self.sweep.min(sweeps.saturating_sub(1));
        self.sweep_layer = self.sweep_layer.min(layers.saturating_sub(1));
        let (sets, rows, headings) = self.snapshot().map_or((0, 0, 0), |s| {
            let v = s.long_terms.get(self.long_term.min(s.long_terms.len().saturating_sub(1)));
            (s.long_terms.len(), v.map_or(0, |v| v.order.len()), v.map_or(0, |v| v.headings_deg.len()))
        });
        self.long_term = self.long_term.min(sets.saturating_sub(1));
        self.long_term_row = self.long_term_row.min(rows.saturating_sub(1));
        self.long_term_heading = self.long_term_heading.min(headings);
        self.resort();
    }

    fn push_log(&mut self, e: LogEntry) {
        self.log.push(e);
        if self.log.len() > LOG_KEEP {
            let extra = self.log.len() - LOG_KEEP;
            self.log.drain(..extra);
        }
    }
}
