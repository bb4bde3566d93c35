//! Errors: every rejected input names the field, the value and the allowed range.

use std::fmt;

/// An input that is outside the range the model accepts.
#[derive(Debug, Clone, PartialEq)]
pub struct InputError {
    /// Dotted path of the offending field as the user wrote it: `pads[2].preload` in a file,
    /// `--speed-rpm` on the command line. Empty for a file that is not valid JSON.
    pub field: String,
    /// The value as given (or a short description of it).
    pub value: String,
    /// The allowed range or form, in words.
    pub allowed: String,
    /// The file the field was read from, with the line and column where the parser knows them.
    pub file: Option<String>,
    pub position: Option<(usize, usize)>,
}

impl InputError {
    pub fn new(field: impl Into<String>, value: impl fmt::Display, allowed: impl Into<String>) -> Self {
        let mut value = value.to_string();
        // A float's Display writes 1e300 with 300 digits: show long numbers in exponent form.
        if value.len() > 24
            && let Ok(v) = value.parse::<f64>()
        {
            value = format!("{v:e}");
        }
        Self { field: field.into(), value, allowed: allowed.into(), file: None, position: None }
    }

    /// The same error, located in `file` (kept if it already names one).
    pub fn in_file(mut self, file: impl fmt::Display) -> Self {
        if self.file.is_none() {
            self.file = Some(file.to_string());
        }
        self
    }
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        // `file:line:column: ` as compilers print it, so that editors can jump there.
        if let Some(file) = &self.file {
            write!(f, "{file}:")?;
            if let Some((line, column)) = self.position {
                write!(f, "{line}:{column}:")?;
            }
            write!(f, " ")?;
        } else if let Some((line, column)) = self.position {
            write!(f, "line {line}, column {column}: ")?;
        }
        if self.field.is_empty() {
            write!(f, "{}: {}", self.value, self.allowed)
        } else {
            write!(f, "invalid `{}` = {}: allowed {}", self.field, self.value, self.allowed)
        }
    }
}

impl std::error::Error for InputError {}

/// A computation that could not produce a physically valid answer.
#[derive(Debug, Clone, PartialEq)]
pub enum SolveError {
    /// The film cannot carry the load: the journal would touch a pad.
    FilmCollapse { detail: String },
    /// An iteration did not converge within its budget.
    NoConvergence { what: String, iterations: usize, residual: f64 },
    /// The operating point itself is outside what the model can do (e.g. zero speed for statics).
    Invalid(InputError),
    /// The wall-clock budget of the step under way ran out (inside an integrator step: the step
    /// is abandoned, the state stays that of the last accepted one).
    Deadline,
}

impl fmt::Display for SolveError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SolveError::FilmCollapse { detail } => write!(f, "film collapse: {detail}"),
            SolveError::NoConvergence { what, iterations, residual } => {
                write!(f, "{what} did not converge in {iterations} iterations (residual {residual:.3e})")
            }
            SolveError::Invalid(e) => e.fmt(f),
            SolveError::Deadline => write!(f, "the step's wall-clock budget ran out"),
        }
    }
}

impl std::error::Error for SolveError {}

impl From<InputError> for SolveError {
    fn from(e: InputError) -> Self {
        SolveError::Invalid(e)
    }
}

/// Check that `value` is finite and strictly positive.
pub fn positive(field: &str, value: f64) -> Result<f64, InputError> {
    if value.is_finite() && value > 0.0 { Ok(value) } else { Err(InputError::new(field, value, "a finite number > 0")) }
}

/// Check that `value` is finite and not negative.
pub fn non_negative(field: &str, value: f64) -> Result<f64, InputError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(InputError::new(field, value, "a finite number >= 0"))
    }
}

/// Check that `value` is finite.
pub fn finite(field: &str, value: f64) -> Result<f64, InputError> {
    if value.is_finite() { Ok(value) } else { Err(InputError::new(field, value, "a finite number")) }
}
