//! What commands give the user: their findings as text or JSON, the files they write, and
//! failures: model-file errors with the offending line (through miette) or as JSON, and plain
//! command-line errors.

use miette::{
    GraphicalReportHandler, GraphicalTheme, LabeledSpan, MietteDiagnostic, NamedSource, Report,
};
use model_spec::LoadError;
use serde_json::json;
use std::io::IsTerminal;

/// Writes a command's output to standard output. A closed pipe (`exo derive … | head`) ends
/// the output quietly instead of panicking, as `print!` would.
pub fn output(text: &str) {
    use std::io::Write;
    let mut stdout = std::io::stdout().lock();
    let _ = stdout.write_all(text.as_bytes()).and_then(|()| stdout.flush());
}

/// What an analysis found, as a Markdown report and as JSON, printed as the user asked.
pub struct Findings {
    pub text: String,
    pub json: serde_json::Value,
}

impl Findings {
    /// Prints the JSON object (pretty) with `--json`, else the text.
    pub fn print(&self, json: bool) {
        if json {
            output(&format!("{}\n", serde_json::to_string_pretty(&self.json).unwrap_or_default()));
        } else {
            output(&self.text);
        }
    }
}

/// A progress bar on standard error for `count` jobs of a parallel run, "N/M `what`, … left".
pub fn progress(count: usize, what: &str) -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::new(count as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template(&format!(
            "{{bar:40}} {{pos}}/{{len}} {what}, {{eta}} left"
        ))
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    bar
}

/// Writes each named file (a figure, a CSV) into `folder`, which must exist; returns the
/// paths written, in order.
pub fn write_files(
    folder: &std::path::Path,
    files: impl IntoIterator<Item = (&'static str, String)>,
) -> Result<Vec<String>, String> {
    let mut written = Vec::new();
    for (name, text) in files {
        let path = folder.join(name);
        std::fs::write(&path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        written.push(path.display().to_string());
    }
    Ok(written)
}

/// Why a command failed, printed by `main` before it exits with code 1.
pub enum Failure {
    /// A model file that did not load.
    Model { error: LoadError, json: bool },
    /// A bad flag or an impossible request.
    Usage { message: String, json: bool },
}

impl Failure {
    /// A model that could not be opened for evaluation.
    pub fn opening(error: crate::backend::OpenError, json: bool) -> Failure {
        match error {
            crate::backend::OpenError::Model(error) => Failure::Model { error, json },
            crate::backend::OpenError::Usage(message) => Failure::Usage { message, json },
        }
    }

    pub fn print(&self) {
        match self {
            Failure::Model { error, json: true } => {
                output(&format!("{}\n", model_errors_json(error)))
            }
            Failure::Model { error, json: false } => eprint!("{}", render_model_errors(error)),
            Failure::Usage { message, json: true } => {
                let errors = json!({ "errors": [{ "message": message, "line": null, "column": null, "hint": null }] });
                output(&format!("{errors}\n"))
            }
            Failure::Usage { message, json: false } => eprintln!("error: {message}"),
        }
    }
}

/// `{"file": …, "errors": [{"code", "message", "line", "column", "hint"}, …]}`.
pub fn model_errors_json(error: &LoadError) -> serde_json::Value {
    let errors: Vec<serde_json::Value> = error
        .located()
        .iter()
        .map(|l| {
            json!({
                "code": l.diagnostic.kind.code(),
                "message": l.diagnostic.message,
                "line": l.line,
                "column": l.column,
                "hint": l.diagnostic.hint,
            })
        })
        .collect();
    json!({ "file": error.file, "errors": errors })
}

/// Every diagnostic with its source line and a caret, then a count.
pub fn render_model_errors(error: &LoadError) -> String {
    let colour = std::io::stderr().is_terminal() && std::env::var_os("NO_COLOR").is_none();
    let theme = if colour { GraphicalTheme::unicode() } else { GraphicalTheme::unicode_nocolor() };
    let handler = GraphicalReportHandler::new_themed(theme);
    let mut out = String::new();
    let located = error.located();
    for l in &located {
        let d = l.diagnostic;
        let mut diagnostic =
            MietteDiagnostic::new(format!("{}:{}:{}: {}", error.file, l.line, l.column, d.message))
                .with_code(d.kind.code())
                .with_label(LabeledSpan::at(d.span.offset..d.span.offset + d.span.len, "here"));
        if let Some(hint) = &d.hint {
            diagnostic = diagnostic.with_help(hint.clone());
        }
        let report = Report::new(diagnostic)
            .with_source_code(NamedSource::new(error.file.clone(), error.source.clone()));
        if handler.render_report(&mut out, report.as_ref()).is_err() {
            out.push_str(&format!("{}:{}:{}: {}\n", error.file, l.line, l.column, d.message));
        }
    }
    let count = located.len();
    out.push_str(&format!(
        "{} error{} in {}\n",
        count,
        if count == 1 { "" } else { "s" },
        error.file
    ));
    out
}
