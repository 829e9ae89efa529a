//! The staged recompute pipeline of a project: parse → modes → (outputs) → excitation per
//! case → response per case. Each stage is a pure function of its inputs; [`Pipeline`] keys
//! every stage's result by a blake3 hash of exactly those inputs, so an edit reruns only the
//! stages it reaches (a damping edit never re-solves the modes), and results are whole
//! values (`Arc`s) that a worker thread can hand over as they are. The modes are also kept
//! on disk (`<project>/.deckspec/`, see [`super::cache`]).

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

use super::ProjectError;
use super::cache;
use super::cancel::{Cancel, RunStop};
use super::file::{CaseSpec, Project};
use super::key::{hash_parts, json_bytes, parse_key};
use super::longterm::{LongTermResult, long_term_sets};
use super::result::{
    Artefacts, CheckReport, ModeReport, ModelSummary, ModesArtefact, ModesSource, RUN_SCHEMA, RunResult,
};

/// What a run's basis stands on: modes solved here (or cached) with their analysis, or the
/// import stage's modes (the basis stage of each is its own).
enum Standing<'a> {
    Solved(Arc<crate::modes::ModalAnalysis>),
    Imported(&'a super::imported::ImportedFront),
}
use super::stage::excitation::{ExcitationResult, case_files, read, show};
use super::stage::parse::ModelFiles;
use super::stage::response::CaseResult;
use super::stage::{
    StageCounters, StageTimings, analysis_from_modes, basis_stage, damping_ratios, excitation_stage,
    modes_stage, parse_stage, response_stage, validate,
};
use super::sweep::{SweepResult, sweep_stage};
use crate::modal::ModalBasis;
use crate::model::Model;
use crate::modes::ModalAnalysis;
use crate::response::psd::PsdEngine;

/// Mode-cache files kept per project (the most recent ones).
pub const CACHE_KEEP: usize = 4;

/// A progress callback.
pub type Progress = Box<dyn Fn(&str) + Send>;

/// The pipeline with its per-stage caches (each keyed by the hash of the stage's inputs).
#[derive(Default)]
pub struct Pipeline {
    /// The last parse: the model path, the files read (with digests), key and model.
    parse: Option<(PathBuf, Vec<crate::input::SourceFile>, String, Arc<Model>)>,
    /// The files of the last parse, successful or not.
    model_files: ModelFiles,
    modes: Option<(String, Arc<ModalAnalysis>, ModesSource)>,
    basis: Option<(String, Arc<ModalBasis>)>,
    /// The `limit` of each output of `basis` (same key).
    limits: Option<(String, Arc<Vec<Option<f64>>>)>,
    excitation: HashMap<String, Arc<ExcitationResult>>,
    /// Each case's result with the PSD engine it came from (`None`: response-spectrum case).
    response: HashMap<String, (Arc<CaseResult>, Option<Arc<PsdEngine>>)>,
    sweeps: HashMap<String, Arc<SweepResult>>,
    long_terms: HashMap<String, Arc<LongTermResult>>,
    /// The symbolic factorisation of the last eigen solve, kept for the next solve on the same
    /// sparsity pattern (`crate::eigen::Symbolic::serves`): a density edit re-assembles and
    /// refactorises numerically, but does not analyse again. Memory only.
    symbolic: Option<crate::eigen::Symbolic>,
    /// Stage run counts since creation.
    pub counters: StageCounters,
    /// Use the on-disk mode cache in `<project>/.deckspec/` (default true).
    pub disk_cache: bool,
    /// Progress messages (stderr in the CLI).
    pub progress: Option<Progress>,
    /// The import stage of `[model] basis = "FILE"` projects.
    pub imported: super::imported::ImportCache,
}

impl Pipeline {
    /// A pipeline with empty caches, using the disk cache.
    pub fn new() -> Self {
        Self { disk_cache: true, ..Self::default() }
    }

    /// The files the model's reader opened in the last parse (or that the last cached parse
    /// read), successful or not: what a watcher watches.
    pub fn model_files(&self) -> &ModelFiles {
        &self.model_files
    }

    fn say(&self, msg: &str) {
        if let Some(p) = &self.progress {
            p(msg);
        }
    }

    /// The import stage of a `[model] basis` project (`None` for a model deckspec solves).
    fn import(&mut self, project: &Project) -> Result<Option<super::imported::ImportedFront>, ProjectError> {
        let Some(spec) = &project.model.basis else { return Ok(None) };
        let progress = &self.progress;
        let say = |m: &str| {
            if let Some(p) = progress {
                p(m);
            }
        };
        let f = self.imported.front(project, spec, &say, &mut self.counters.parse);
        self.model_files = match &f {
            Ok(f) => f.files.clone(),
            Err(_) => ModelFiles {
                files: Vec::new(),
                unreadable: project.referenced_files().into_iter().take(1).collect(),
            },
        };
        f.map(Some)
    }

    /// Parse stage (cached) and validation; returns the model, its hash and warnings.
    fn parsed(
        &mut self,
        project: &Project,
        t: &mut StageTimings,
    ) -> Result<(Arc<Model>, String, Vec<String>), ProjectError> {
        let path = &project.model.file;
        // The cached parse serves while every file it read holds the bytes it parsed; the
        // bytes read for that check are handed to the reader, so no file is read twice.
        let mut preread = crate::input::Preread::default();
        if let Some((p, files, key, m)) = &self.parse {
            if p == path {
                let (same, pre) = crate::input::Preread::check(files);
                if same {
                    let (key, m) = (key.clone(), Arc::clone(m));
                    self.model_files = ModelFiles { files: files.clone(), unreadable: Vec::new() };
                    let mut warnings: Vec<String> = m.warnings.iter().map(ToString::to_string).collect();
                    warnings.extend(validate(project, &m)?);
                    return Ok((m, key, warnings));
                }
                preread = pre;
            }
        }
        self.say(&format!("parsing {}", path.display()));
        let t0 = Instant::now();
        let read = parse_stage(path, preread);
        self.model_files = read.files.clone();
        let m = Arc::new(read.model?);
        t.parse_s = t0.elapsed().as_secs_f64();
        self.counters.parse += 1;
        let key = parse_key(&read.files.files);
        self.parse = Some((path.clone(), read.files.files, key.clone(), Arc::clone(&m)));
        let model = m;
        let mut warnings: Vec<String> = model.warnings.iter().map(ToString::to_string).collect();
        warnings.extend(validate(project, &model)?);
        Ok((model, key, warnings))
    }

    fn excitations(
        &mut self,
        project: &Project,
        cases: &[&CaseSpec],
        t: &mut StageTimings,
    ) -> Result<Vec<(String, Arc<ExcitationResult>)>, ProjectError> {
        let mut out = Vec::new();
        for case in cases {
            let files = case_files(case)?;
            let spec = json_bytes(&case.kind);
            let mut parts: Vec<&[u8]> = vec![&spec];
            for (_, text) in &files {
                parts.push(text.as_bytes());
            }
            let key = hash_parts(&parts);
            let exc = if let Some(e) = self.excitation.get(&key) {
                Arc::clone(e)
            } else {
                self.say(&format!("excitation: case \"{}\"", case.name));
                let t0 = Instant::now();
                let e = Arc::new(excitation_stage(project, case, &files)?);
                t.excitation_s += t0.elapsed().as_secs_f64();
                self.counters.excitation += 1;
                self.excitation.insert(key.clone(), Arc::clone(&e));
                e
            };
            out.push((key, exc));
        }
        Ok(out)
    }

    fn select<'p>(project: &'p Project, case: Option<&str>) -> Result<Vec<&'p CaseSpec>, ProjectError> {
        match case {
            None => Ok(project.cases.iter().collect()),
            Some(name) => match project.cases.iter().find(|c| c.name == name) {
                Some(c) => Ok(vec![c]),
                None => Err(ProjectError::project_file(format!(
                    "no case named \"{name}\" in {} (cases: {})",
                    project.file.display(),
                    project.cases.iter().map(|c| format!("\"{}\"", c.name)).collect::<Vec<_>>().join(", ")
                ))),
            },
        }
    }

    /// `deckspec check`: parse and validate everything without solving; returns warnings.
    pub fn check(&mut self, project: &Project) -> Result<CheckReport, ProjectError> {
        let mut t = StageTimings::default();
        let (mut warnings, mesh_quality) = if let Some(f) = self.import(project)? {
            // imported modes: the import's checks and the outputs the file must supply
            super::imported::basis_stage(project, &f)?;
            (f.modes.messages(), None)
        } else {
            let (model, _, mut warnings) = self.parsed(project, &mut t)?;
            // The shells' mesh quality (VERIFICATION B7), as a run would meet it: an error stops.
            let quality: Vec<crate::model::Diagnostic> =
                (0..model.elements.len()).flat_map(|e| crate::element::element_warnings(&model, e)).collect();
            if let Some(error) = quality.iter().find(|d| d.severity == crate::model::Severity::Error) {
                return Err(crate::model::ModelError(error.clone()).into());
            }
            warnings.extend(quality.iter().map(ToString::to_string));
            warnings.extend(crate::element::model_warnings(&model).iter().map(ToString::to_string));
            (warnings, crate::element::mesh_quality(&model))
        };
        let cases = Self::select(project, None)?;
        for (case, (_, e)) in cases.iter().zip(self.excitations(project, &cases, &mut t)?) {
            warnings
                .extend(e.summary.warnings.iter().map(|w| format!("warning: case \"{}\": {w}", case.name)));
        }
        // Scatter diagrams of the sweeps are read and checked too.
        for spec in &project.sweeps {
            if let super::file::SweepGrid::Scatter { file } = &spec.grid {
                crate::excitation::sea_state::ScatterDiagram::parse(&show(file), &read(file)?)
                    .map_err(ProjectError::excitation)?;
            }
        }
        for spec in &project.long_terms {
            let d = crate::excitation::sea_state::ScatterDiagram::parse(
                &show(&spec.scatter),
                &read(&spec.scatter)?,
            )
            .map_err(ProjectError::excitation)?;
            warnings.extend(spec.warnings.iter().cloned());
            // the same words as the run's (`CellSet::from_scatter` carries them there)
            warnings.extend(d.normalised.map(|m| format!("warning: [[long_term]] \"{}\": {m}", spec.name)));
        }
        Ok(CheckReport { warnings, mesh_quality })
    }

    fn modal(
        &mut self,
        project: &Project,
        model: &Model,
        parse_key: &str,
        notices: &mut Vec<String>,
        t: &mut StageTimings,
    ) -> Result<(Arc<ModalAnalysis>, String, ModesSource), ProjectError> {
        let m = &project.model;
        // The preload enters only when given, so the keys of projects without one stay as they were.
        let spec = match &m.preload {
            None => json_bytes(&(m.modes, m.mass, &m.base, m.base_point_m)),
            Some(p) => json_bytes(&(m.modes, m.mass, &m.base, m.base_point_m, p)),
        };
        // The cache's format and the formulation it was solved with are part of the key: a
        // build with a corrected element never reads the modes of an older one.
        let key = hash_parts(&[parse_key.as_bytes(), &spec, cache::key_salt().as_bytes()]);
        if let Some((k, a, _)) = &self.modes {
            if *k == key {
                return Ok((Arc::clone(a), key, ModesSource::Memory));
            }
        }
        let dir = project.dir.join(".deckspec");
        let t0 = Instant::now();
        let mut loaded = None;
        if self.disk_cache {
            match cache::load(&dir, &key) {
                Ok(modes) => loaded = Some(modes),
                Err(cache::CacheMiss::Absent) => {}
                Err(cache::CacheMiss::Corrupt(why)) => {
                    let n = format!(
                        "mode cache {} unusable ({why}): rebuilt",
                        cache::cache_path(&dir, &key).display()
                    );
                    self.say(&n);
                    notices.push(n);
                }
            }
        }
        let (analysis, source) = match loaded.map(|modes| analysis_from_modes(project, model, modes)) {
            Some(Ok(a)) => {
                self.counters.modes_loaded += 1;
                self.counters.assembly += 1;
                (a, ModesSource::DiskCache)
            }
            other => {
                if let Some(Err(e)) = other {
                    let n = format!(
                        "mode cache {} failed its check against K and M ({e}): discarded, modes solved afresh",
                        cache::cache_path(&dir, &key).display()
                    );
                    self.say(&n);
                    notices.push(n);
                }
                self.say(&format!("solving {} modes", m.modes));
                let progress = self.progress.take();
                let say = |m: &str| {
                    if let Some(p) = &progress {
                        p(m);
                    }
                };
                let a = modes_stage(project, model, &mut self.symbolic, &mut self.counters, &say);
                self.progress = progress;
                let a = a?;
                self.counters.modes_solved += 1;
                if self.disk_cache {
                    if let Err(e) = cache::store(&dir, &key, &a.modes) {
                        notices.push(format!("could not write the mode cache in {}: {e}", dir.display()));
                    }
                    cache::prune(&dir, CACHE_KEEP);
                }
                (a, ModesSource::Solved)
            }
        };
        t.modes_s = t0.elapsed().as_secs_f64();
        let a = Arc::new(analysis);
        self.modes = Some((key.clone(), Arc::clone(&a), source));
        Ok((a, key, source))
    }

    /// Runs the project (all cases, or the one named), reusing every stage whose inputs are
    /// unchanged since the last run.
    pub fn run(&mut self, project: &Project, case: Option<&str>) -> Result<RunResult, ProjectError> {
        self.run_cancellable(project, case, &Cancel::never()).map_err(|s| match s {
            RunStop::Failed(e) => e,
            // `Cancel::never` cannot fire; kept total rather than panicking.
            RunStop::Cancelled => ProjectError::Cancelled,
        })
    }

    /// [`Pipeline::run`] that gives up at the next stage boundary (or the next case of the
    /// response loop) once `cancel` fires. Stages finished before that stay cached, so the
    /// superseding run reuses them. The eigen solve itself is not interrupted: its result
    /// is cached (memory and disk) and is what a superseding damping or sea edit needs.
    pub fn run_cancellable(
        &mut self,
        project: &Project,
        case: Option<&str>,
        cancel: &Cancel,
    ) -> Result<RunResult, RunStop> {
        let mut t = StageTimings::default();
        let mut notices = Vec::new();
        let cases = Self::select(project, case)?;
        cancel.check()?;
        let t0 = Instant::now();
        let imported = self.import(project)?;
        let (model, parse_key, mut warnings) = match &imported {
            Some(f) => {
                t.modes_s = t0.elapsed().as_secs_f64();
                (Arc::clone(&f.model), f.key.clone(), Vec::new())
            }
            None => self.parsed(project, &mut t)?,
        };
        cancel.check()?;
        let excitations = self.excitations(project, &cases, &mut t)?;
        cancel.check()?;
        // The modes the basis stands on: solved (or cached) with their analysis, or imported.
        let (solved, modes_key, source) = if let Some(f) = &imported {
            (Standing::Imported(f), f.key.clone(), ModesSource::Imported)
        } else {
            let (a, key, source) = self.modal(project, &model, &parse_key, &mut notices, &mut t)?;
            (Standing::Solved(a), key, source)
        };
        let modes = match &solved {
            Standing::Solved(a) => ModesArtefact::Solved(Arc::clone(a)),
            Standing::Imported(f) => ModesArtefact::Imported(Arc::clone(&f.modes)),
        };
        cancel.check()?;
        warnings.extend(modes.warnings());

        let outputs = json_bytes(&project.outputs);
        let basis_key = hash_parts(&[modes_key.as_bytes(), &outputs]);
        let (basis, limits) = match (&self.basis, &self.limits) {
            (Some((k, b)), Some((kl, l))) if *k == basis_key && *kl == basis_key => {
                (Arc::clone(b), Arc::clone(l))
            }
            _ => {
                let t0 = Instant::now();
                let (b, l) = match &solved {
                    Standing::Solved(a) => basis_stage(project, &model, a)?,
                    Standing::Imported(f) => super::imported::basis_stage(project, f)?,
                };
                let (b, l) = (Arc::new(b), Arc::new(l));
                t.basis_s = t0.elapsed().as_secs_f64();
                self.counters.basis += 1;
                self.basis = Some((basis_key.clone(), Arc::clone(&b)));
                self.limits = Some((basis_key.clone(), Arc::clone(&l)));
                (b, l)
            }
        };

        let damping = json_bytes(&project.damping);
        let coverage = json_bytes(&project.coverage);
        // Once per run: every case, the sweeps and the artefacts use these ratios.
        let xi = damping_ratios(project, &basis)?;
        // The cases missing from the cache run in parallel (they are independent; the PSD
        // engine's own parallel parts leave serial stretches, e.g. the grid sampling of the
        // deck PSD, that a second case fills). Cancellation is checked before them.
        let used: Vec<String> = cases
            .iter()
            .zip(&excitations)
            .map(|(case, (exc_key, _))| {
                hash_parts(&[
                    basis_key.as_bytes(),
                    exc_key.as_bytes(),
                    &damping,
                    &coverage,
                    case.name.as_bytes(),
                ])
            })
            .collect();
        cancel.check()?;
        let todo: Vec<usize> = (0..cases.len()).filter(|&i| !self.response.contains_key(&used[i])).collect();
        for &i in &todo {
            self.say(&format!("response: case \"{}\"", cases[i].name));
        }
        let t0 = Instant::now();
        let computed = {
            use rayon::prelude::*;
            todo.par_iter()
                .map(|&i| {
                    response_stage(project, cases[i], &basis, &excitations[i].1, &limits, &xi)
                        .map(|r| (i, (Arc::new(r.result), r.engine)))
                })
                .collect::<Vec<_>>()
                .into_iter()
                // The first failing case in the project's order, as a serial loop would report.
                .collect::<Result<Vec<_>, ProjectError>>()?
        };
        if !todo.is_empty() {
            t.response_s += t0.elapsed().as_secs_f64();
        }
        for (i, r) in computed {
            self.counters.response += 1;
            self.response.insert(used[i].clone(), r);
        }
        let (results, engines): (Vec<Arc<CaseResult>>, Vec<Option<Arc<PsdEngine>>>) = used
            .iter()
            .map(|k| {
                self.response
                    .get(k)
                    .map(|(r, e)| (Arc::clone(r), e.clone()))
                    .ok_or_else(|| ProjectError::analysis("response missing from the cache"))
            })
            .collect::<Result<Vec<_>, _>>()?
            .into_iter()
            .unzip();
        // Sweeps over the run's cases: keyed by the basis, the sweep, the swept case's spec and
        // files, the scatter file, damping and coverage (a damping edit reruns them on the
        // same basis; a sea-state edit of another case does not).
        let mut sweeps = Vec::new();
        let mut sweep_keys = Vec::new();
        for spec in project.sweeps.iter().filter(|s| case.is_none_or(|c| c == s.case)) {
            let Some(swept) = project.cases.iter().find(|c| c.name == spec.case) else {
                return Err(ProjectError::project_file(format!(
                    "{}: [[sweep]] \"{}\": no case \"{}\"",
                    project.at(spec.loc),
                    spec.name,
                    spec.case
                ))
                .into());
            };
            let files = case_files(swept)?;
            let scatter = match &spec.grid {
                super::file::SweepGrid::Scatter { file } => Some((file.clone(), read(file)?)),
                _ => None,
            };
            let spec_bytes = json_bytes(spec);
            let case_bytes = json_bytes(&swept.kind);
            let mut parts: Vec<&[u8]> = vec![
                basis_key.as_bytes(),
                &spec_bytes,
                &case_bytes,
                &damping,
                &coverage,
                swept.name.as_bytes(),
            ];
            for (_, text) in files.iter().chain(scatter.iter()) {
                parts.push(text.as_bytes());
            }
            let key = hash_parts(&parts);
            cancel.check()?;
            let r = if let Some(r) = self.sweeps.get(&key) {
                Arc::clone(r)
            } else {
                let t0 = Instant::now();
                let (r, computed) =
                    super::sweep::through_disk(self.disk_cache, project, &key, &mut notices, || {
                        self.say(&format!("sweep \"{}\" over case \"{}\"", spec.name, spec.case));
                        sweep_stage(project, spec, swept, &files, scatter.as_ref(), &basis, &xi)
                    })?;
                let r = Arc::new(r);
                if computed {
                    t.sweep_s += t0.elapsed().as_secs_f64();
                    self.counters.sweep += 1;
                }
                self.sweeps.insert(key.clone(), Arc::clone(&r));
                r
            };
            sweep_keys.push(key);
            sweeps.push(r);
        }
        self.sweeps.retain(|k, _| sweep_keys.contains(k));
        let progress = self.progress.take();
        let say = |m: &str| {
            if let Some(p) = &progress {
                p(m);
            }
        };
        let lt = long_term_sets(
            &mut self.long_terms,
            project,
            case,
            &basis_key,
            &basis,
            &xi,
            &say,
            cancel,
            (self.disk_cache, &mut notices),
        );
        self.progress = progress;
        let (long_term, computed, seconds) = lt?;
        self.counters.long_term += computed;
        t.long_term_s += seconds;

        // Keep only what this run used (a watcher's edits would otherwise pile up).
        self.response.retain(|k, _| used.contains(k));
        let exc_keys: Vec<&String> = excitations.iter().map(|(k, _)| k).collect();
        self.excitation.retain(|k, _| exc_keys.contains(&k));

        Ok(RunResult {
            schema: RUN_SCHEMA,
            project: project.dir.display().to_string(),
            model: ModelSummary {
                file: project.model.file.display().to_string(),
                nodes: match &imported {
                    Some(f) => f.modes.nodes.as_ref().map_or(0, crate::modal::imported::NodeTable::len),
                    None => model.nodes.len(),
                },
                elements: model.elements.len(),
                free_dofs: modes.free_dofs(),
                modes: basis.len(),
                modes_source: source,
                reference_point_m: basis.reference_point,
                total_mass_kg: basis.total_mass[0].max(basis.total_mass[1]).max(basis.total_mass[2]),
                modes_from: imported.as_ref().map(|f| f.from.clone()),
                static_state: modes.solved().and_then(|a| a.static_state.as_ref()).map(|s| s.summary(&model)),
            },
            modes: ModeReport::table(&basis, &xi),
            cases: results,
            warnings,
            notices,
            timings: t,
            counters: self.counters,
            sweeps,
            long_term,
            artefacts: Artefacts {
                engines,
                xi,
                model,
                modes,
                basis,
                excitations: excitations.into_iter().map(|(_, e)| e).collect(),
            },
        })
    }
}
