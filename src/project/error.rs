//! What stops a project run, by cause, with the lower layer's typed error as its source.
//!
//! Every message is complete (with `file:line:col` where known) and reads as it always has:
//! a variant that wraps a typed error shows `"{context}{source}"`, where [`Context`] is the
//! list of prefixes (`"project.toml:3:1: [[case]] \"sea\": "`) the stages put in front of
//! it. [`ProjectError::within`] adds such a prefix and keeps the cause, so a sweep's
//! "sea state Hs = …" error is still the excitation or analysis error it wraps.

use std::fmt;
use std::path::PathBuf;
use std::sync::Arc;

use crate::eigen::EigenError;
use crate::excitation::ExcitationError;
use crate::excitation::tables::TableError;
use crate::model::ModelError;
use crate::modes::AnalysisError;
use crate::response::ResponseError;
use crate::response::longterm::LongTermError;
use crate::statics::StaticsError;

/// The prefixes of a message, outermost first; shown each followed by `": "` (nothing when
/// empty).
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Context(Vec<String>);

impl Context {
    /// No prefix.
    pub fn none() -> Self {
        Self(Vec::new())
    }

    /// One prefix.
    pub fn of(prefix: impl Into<String>) -> Self {
        Self(vec![prefix.into()])
    }

    /// The prefixes, outermost first.
    pub fn prefixes(&self) -> &[String] {
        &self.0
    }
}

impl fmt::Display for Context {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for p in &self.0 {
            write!(f, "{p}: ")?;
        }
        Ok(())
    }
}

/// An operating-system error, shared so a [`ProjectError`] stays `Clone`; equal when its
/// kind and text are (`std::io::Error` has no equality of its own).
#[derive(Debug, Clone)]
pub struct IoError(pub Arc<std::io::Error>);

impl IoError {
    /// The operating system's error.
    pub fn io(&self) -> &std::io::Error {
        &self.0
    }
}

impl PartialEq for IoError {
    fn eq(&self, other: &Self) -> bool {
        self.0.kind() == other.0.kind() && self.0.to_string() == other.0.to_string()
    }
}

impl fmt::Display for IoError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.0.fmt(f)
    }
}

impl std::error::Error for IoError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        Some(self.io())
    }
}

impl From<std::io::Error> for IoError {
    fn from(e: std::io::Error) -> Self {
        Self(Arc::new(e))
    }
}

/// Why an excitation input (sea state, vessel, RAO/PSD/amplitude/design table, scatter
/// diagram) is refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ExcitationFault {
    /// A table file's reader refused it (file:line:column in the message).
    #[error("{0}")]
    Table(#[from] TableError),
    /// The excitation layer refused a value or a range.
    #[error("{0}")]
    Excitation(#[from] ExcitationError),
    /// The long-term cell set of a scatter diagram is unusable.
    #[error("{0}")]
    LongTerm(#[from] LongTermError),
    /// A check of the project layer (no typed error below).
    #[error("{0}")]
    Message(String),
}

/// Why an `[[output]]` cannot be made on the model.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OutputFault {
    /// The output layer refused it (an element without recovery, a DOF not in the model, …).
    #[error("{0}")]
    Model(#[from] ModelError),
    /// A check of the project layer (no typed error below).
    #[error("{0}")]
    Message(String),
}

/// Why the analysis of valid input failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AnalysisFault {
    /// The eigen solve (definiteness, convergence, missed modes, residuals).
    #[error("{0}")]
    Eigen(#[from] EigenError),
    /// The modal analysis (rigid-body modes, mass checks, the basis).
    #[error("{0}")]
    Modal(#[from] AnalysisError),
    /// The static solve of a preload.
    #[error("{0}")]
    Statics(#[from] StaticsError),
    /// The response engine (coverage, damping, basis).
    #[error("{0}")]
    Response(#[from] ResponseError),
    /// The long-term and fatigue computation.
    #[error("{0}")]
    LongTerm(#[from] LongTermError),
    /// A check of the project layer (no typed error below).
    #[error("{0}")]
    Message(String),
}

macro_rules! message_from {
    ($($t:ty),*) => {$(
        impl From<String> for $t {
            fn from(m: String) -> Self {
                Self::Message(m)
            }
        }
        impl From<&str> for $t {
            fn from(m: &str) -> Self {
                Self::Message(m.to_string())
            }
        }
    )*};
}
message_from!(ExcitationFault, OutputFault, AnalysisFault);

/// `project.toml` is not TOML or does not fit its schema, at `file:line:col`; the source is
/// the TOML parser's error.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{context}{}:{line}:{col}: {message}", file.display())]
pub struct SyntaxError {
    pub context: Context,
    pub file: PathBuf,
    pub line: usize,
    pub col: usize,
    /// The parser's message as deckspec words it (naming the table).
    pub message: String,
    #[source]
    pub source: toml::de::Error,
}

/// What stops a project run. The message is complete (with `file:line:col` where known).
/// Exit code 2 for bad input (every variant but [`Self::Analysis`] and [`Self::Cancelled`]),
/// 1 for an analysis failure.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ProjectError {
    /// `project.toml` is not TOML or does not fit its schema (unknown key, wrong type).
    /// (Boxed: the TOML error is large, and every stage returns this type.)
    #[error(transparent)]
    Syntax(Box<SyntaxError>),
    /// A value of the project file is refused, or disagrees with the model it names (the
    /// base set, a preload target, a case name, an edit that would not load).
    #[error("{context}{message}")]
    ProjectFile { context: Context, message: String },
    /// A file cannot be read or written (`action`: "cannot read", …).
    #[error("{context}{}: {action}: {source}", path.display())]
    Io {
        context: Context,
        path: PathBuf,
        action: &'static str,
        #[source]
        source: IoError,
    },
    /// The model input: its reader (`.inp`, Nastran, imported modes) or the model's checks.
    #[error("{context}{source}")]
    Model {
        context: Context,
        #[source]
        source: ModelError,
    },
    /// An excitation input: sea state, vessel, spectrum/RAO/PSD table, scatter diagram.
    #[error("{context}{source}")]
    Excitation {
        context: Context,
        #[source]
        source: ExcitationFault,
    },
    /// An `[[output]]` that cannot be made on the model.
    #[error("{context}{source}")]
    Output {
        context: Context,
        #[source]
        source: OutputFault,
    },
    /// The analysis failed on valid input: eigen solve, coverage, rigid-body modes, …
    #[error("{context}{source}")]
    Analysis {
        context: Context,
        #[source]
        source: AnalysisFault,
    },
    /// A newer request superseded the run.
    #[error("run cancelled")]
    Cancelled,
}

impl ProjectError {
    /// Process exit code: 2 for input errors, 1 for analysis errors (and a cancelled run).
    pub fn exit_code(&self) -> u8 {
        match self {
            Self::Syntax(_)
            | Self::ProjectFile { .. }
            | Self::Io { .. }
            | Self::Model { .. }
            | Self::Excitation { .. }
            | Self::Output { .. } => 2,
            Self::Analysis { .. } | Self::Cancelled => 1,
        }
    }

    /// A refused project-file value (the message names file:line:col itself).
    pub fn project_file(message: impl Into<String>) -> Self {
        Self::ProjectFile { context: Context::none(), message: message.into() }
    }

    /// `"{path}: {action}: {e}"`.
    pub fn io(path: impl Into<PathBuf>, action: &'static str, e: std::io::Error) -> Self {
        Self::Io { context: Context::none(), path: path.into(), action, source: e.into() }
    }

    /// An excitation input refused by `fault`.
    pub fn excitation(fault: impl Into<ExcitationFault>) -> Self {
        Self::Excitation { context: Context::none(), source: fault.into() }
    }

    /// An `[[output]]` refused by `fault`.
    pub fn output(fault: impl Into<OutputFault>) -> Self {
        Self::Output { context: Context::none(), source: fault.into() }
    }

    /// An analysis failure of `fault`.
    pub fn analysis(fault: impl Into<AnalysisFault>) -> Self {
        Self::Analysis { context: Context::none(), source: fault.into() }
    }

    /// The same error (same cause, same source) with `prefix` put in front of its message
    /// (`"{prefix}: {message}"`); a cancelled run is returned as it is.
    #[must_use]
    pub fn within(self, prefix: impl Into<String>) -> Self {
        let prefix = prefix.into();
        let mut this = self;
        match &mut this {
            Self::Syntax(s) => s.context.0.insert(0, prefix),
            Self::ProjectFile { context, .. }
            | Self::Io { context, .. }
            | Self::Model { context, .. }
            | Self::Excitation { context, .. }
            | Self::Output { context, .. }
            | Self::Analysis { context, .. } => context.0.insert(0, prefix),
            Self::Cancelled => {}
        }
        this
    }
}

impl From<ModelError> for ProjectError {
    fn from(e: ModelError) -> Self {
        Self::Model { context: Context::none(), source: e }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::error::Error as _;

    fn all() -> Vec<ProjectError> {
        let toml_err = toml::from_str::<toml::Table>("a = ").expect_err("not TOML");
        vec![
            ProjectError::Syntax(Box::new(SyntaxError {
                context: Context::none(),
                file: "p.toml".into(),
                line: 1,
                col: 4,
                message: "m".into(),
                source: toml_err,
            })),
            ProjectError::project_file("p"),
            ProjectError::io("f", "cannot read", std::io::Error::from(std::io::ErrorKind::NotFound)),
            ProjectError::from(ModelError::new(None, None, "bad")),
            ProjectError::excitation("e"),
            ProjectError::output("o"),
            ProjectError::analysis(EigenError::NoModes),
            ProjectError::Cancelled,
        ]
    }

    #[test]
    fn exit_code_by_variant() {
        let codes: Vec<u8> = all().iter().map(ProjectError::exit_code).collect();
        assert_eq!(codes, [2, 2, 2, 2, 2, 2, 1, 1]);
        // a prefix keeps the cause and so the code
        let codes: Vec<u8> = all().into_iter().map(|e| e.within("x").exit_code()).collect();
        assert_eq!(codes, [2, 2, 2, 2, 2, 2, 1, 1]);
    }

    #[test]
    fn model_error_source_is_the_readers_error() {
        let reader = ModelError::new(None, Some("element 7".into()), "unknown type");
        let e = ProjectError::from(reader.clone()).within("deck.inp");
        assert_eq!(e.to_string(), "deck.inp: element 7: unknown type");
        let source = e.source().and_then(|s| s.downcast_ref::<ModelError>());
        assert_eq!(source, Some(&reader));
        assert!(matches!(e, ProjectError::Model { .. }));
    }

    #[test]
    fn analysis_chain_reaches_the_eigen_error() {
        let e = ProjectError::analysis(EigenError::NoModes).within("b").within("a");
        assert_eq!(e.to_string(), "a: b: no mode requested");
        let fault = e.source().and_then(|s| s.downcast_ref::<AnalysisFault>());
        assert_eq!(fault, Some(&AnalysisFault::Eigen(EigenError::NoModes)));
        let eigen = fault.and_then(|f| f.source()).and_then(|s| s.downcast_ref::<EigenError>());
        assert_eq!(eigen, Some(&EigenError::NoModes));
    }

    #[test]
    fn io_error_keeps_the_os_error_and_the_path() {
        let e = ProjectError::io("/p/x.csv", "cannot read", std::io::Error::other("gone"));
        assert_eq!(e.to_string(), "/p/x.csv: cannot read: gone");
        let io = e.source().and_then(|s| s.source()).and_then(|s| s.downcast_ref::<std::io::Error>());
        assert_eq!(io.map(ToString::to_string).as_deref(), Some("gone"));
        let ProjectError::Io { path, .. } = &e else { panic!("not Io: {e:?}") };
        assert_eq!(path, &PathBuf::from("/p/x.csv"));
    }

    #[test]
    fn syntax_error_names_file_line_col_and_keeps_the_toml_error() {
        let e = &all()[0];
        assert_eq!(e.to_string(), "p.toml:1:4: m");
        assert!(e.source().and_then(|s| s.downcast_ref::<toml::de::Error>()).is_some());
    }

    #[test]
    fn message_faults_have_no_source() {
        let e = ProjectError::excitation("not a sea case").within("c");
        assert_eq!(e.to_string(), "c: not a sea case");
        assert!(e.source().and_then(|s| s.source()).is_none());
    }
}
