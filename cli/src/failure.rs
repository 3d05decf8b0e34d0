//! Why a command failed, and how the user is told: a model file's errors with the offending
//! line (through miette) or as JSON, and every other failure as a [`Problem`] with a code, the
//! flag or the file and line it is about, and a hint. With `--json` both are one object of
//! the same shape, `{"file", "errors": [{"code", "message", "line", "column", "hint"}]}`.

use exo_model_spec::LoadError;
use miette::{GraphicalReportHandler, GraphicalTheme};
use serde_json::json;
use std::io::IsTerminal;

/// Why a command failed, printed by `main` before it exits with code 1.
pub enum Failure {
    /// A model file that did not load.
    Model(LoadError),
    /// Anything else: a flag, an input file, a limit, a request the model cannot carry out.
    Problem(Problem),
}

/// What kind of failure a [`Problem`] is: its `code` in JSON.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Code {
    Flag,
    Input,
    Limit,
    NonFinite,
    Request,
    Io,
}

impl Code {
    /// Every code, in the order the README lists them.
    #[cfg(test)]
    pub const ALL: [Code; 6] =
        [Code::Flag, Code::Input, Code::Limit, Code::NonFinite, Code::Request, Code::Io];

    pub fn as_str(self) -> &'static str {
        match self {
            Code::Flag => "flag",
            Code::Input => "input",
            Code::Limit => "limit",
            Code::NonFinite => "non_finite",
            Code::Request => "request",
            Code::Io => "io",
        }
    }

    /// What the code means (the README's table).
    #[cfg(test)]
    pub fn meaning(self) -> &'static str {
        match self {
            Code::Flag => {
                "a flag's value cannot be used: not a number, a name the model lacks, out of range"
            }
            Code::Input => {
                "a row of a tables file or a case of a cases file cannot be run on the model (a pose out of reach, no neutral angle that finishes a step); the error is at the row's line"
            }
            Code::Limit => {
                "the work asked for is past a limit; the message names the flag that raises it"
            }
            Code::NonFinite => {
                "a result would not be a finite number; the message names the input that made it so"
            }
            Code::Request => {
                "the model cannot do what was asked: a singular system, a pose out of reach, no compiled code"
            }
            Code::Io => "a file cannot be read or written",
        }
    }
}

/// One failure that is not a model file's, with what the user needs to find and mend it.
#[derive(Debug)]
pub struct Problem {
    pub code: Code,
    pub message: String,
    /// Where it is and what to do, boxed: errors travel up through every command's
    /// `Result`, which should stay small.
    pub place: Box<Place>,
}

/// The flag or file a [`Problem`] is about, and a hint.
#[derive(Debug, Default)]
pub struct Place {
    /// The flag whose value is at fault (`--q`).
    pub flag: Option<String>,
    /// The input file at fault, and the line and column in it (1-based) when known.
    pub file: Option<String>,
    pub line: Option<u64>,
    pub column: Option<u64>,
    pub hint: Option<String>,
}

impl Problem {
    pub fn new(code: Code, message: impl Into<String>) -> Problem {
        Problem { code, message: message.into(), place: Box::default() }
    }

    /// The value of `flag` cannot be used.
    pub fn flag(flag: &str, message: impl Into<String>) -> Problem {
        let mut problem = Problem::new(Code::Flag, message);
        problem.place.flag = Some(flag.to_string());
        problem
    }

    /// An input file is at fault, at `location` (line, column) when known.
    pub fn input(file: &str, location: Option<(u64, u64)>, message: impl Into<String>) -> Problem {
        Problem::new(Code::Input, message).in_file(file, location)
    }

    /// The problem placed in an input file, at `location` (line, column) when known.
    pub fn in_file(mut self, file: &str, location: Option<(u64, u64)>) -> Problem {
        let place = &mut self.place;
        place.file = Some(file.to_string());
        place.line = location.map(|(line, _)| line);
        place.column = location.map(|(_, column)| column);
        self
    }

    /// The model cannot do what was asked.
    pub fn request(error: impl std::fmt::Display) -> Problem {
        Problem::new(Code::Request, error.to_string())
    }

    /// The work asked for is past a limit.
    pub fn limit(message: impl Into<String>) -> Problem {
        Problem::new(Code::Limit, message)
    }

    /// A result would not be finite.
    pub fn non_finite(message: impl Into<String>) -> Problem {
        Problem::new(Code::NonFinite, message)
    }

    /// A file cannot be read or written.
    pub fn io(message: impl Into<String>) -> Problem {
        Problem::new(Code::Io, message)
    }

    pub fn with_hint(mut self, hint: impl Into<String>) -> Problem {
        self.place.hint = Some(hint.into());
        self
    }

    /// The problem blamed on `flag`, unless it already names a flag or a file.
    pub fn for_flag(mut self, flag: &str) -> Problem {
        if self.place.flag.is_some() || self.place.file.is_some() {
            return self;
        }
        self.place.flag = Some(flag.to_string());
        if self.code == Code::Request {
            self.code = Code::Flag;
        }
        self
    }

    /// "file:line:column: --flag: message", as much of it as is known.
    fn to_text(&self) -> String {
        let place = &self.place;
        let mut text = String::new();
        if let Some(file) = &place.file {
            text.push_str(file);
            if let (Some(line), Some(column)) = (place.line, place.column) {
                text.push_str(&format!(":{line}:{column}"));
            }
            text.push_str(": ");
        }
        if let Some(flag) = &place.flag {
            text.push_str(&format!("{flag}: "));
        }
        text.push_str(&self.message);
        text
    }
}

impl std::fmt::Display for Problem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.to_text())
    }
}

impl From<Problem> for Failure {
    fn from(problem: Problem) -> Failure {
        Failure::Problem(problem)
    }
}

impl From<LoadError> for Failure {
    fn from(error: LoadError) -> Failure {
        Failure::Model(error)
    }
}

impl Failure {
    /// Diagnostics that point into `model`'s file (a value that cannot be computed at a pose),
    /// reported with their lines as the file's load errors are.
    pub fn in_model(
        model: &exo_model_spec::Model,
        diagnostics: Vec<exo_model_spec::Diagnostic>,
    ) -> Failure {
        Failure::Model(LoadError {
            file: model.source.path.clone(),
            source: model.source.text.clone(),
            diagnostics,
        })
    }

    /// The process's exit code: 2 for a flag's value that cannot be used, as for a command
    /// line that does not parse (clap's convention), whether clap or the model found it; 1
    /// for input the command refuses.
    pub fn exit_code(&self) -> u8 {
        match self {
            Failure::Problem(problem) if problem.code == Code::Flag => 2,
            _ => 1,
        }
    }

    /// On standard error for a person; as one JSON object on standard output with `--json`.
    pub fn print(&self, json: bool) {
        match (self, json) {
            (_, true) => crate::report::output(&format!("{}\n", self.to_json())),
            (Failure::Model(error), false) => {
                let colour =
                    std::io::stderr().is_terminal() && std::env::var_os("NO_COLOR").is_none();
                eprint!("{}", render_model_errors(error, colour));
            }
            (Failure::Problem(_), false) => eprint!("{}", self.to_text()),
        }
    }

    /// `{"file", "errors": [{"code", "message", "line", "column", "hint", "flag"}, …]}`, what
    /// `--json` prints.
    pub fn to_json(&self) -> serde_json::Value {
        match self {
            Failure::Model(error) => model_errors_json(error),
            Failure::Problem(problem) => problem_json(problem),
        }
    }

    /// What a person reads, without colour: a model file's errors with their lines and
    /// carets, or one problem and its hint.
    pub fn to_text(&self) -> String {
        match self {
            Failure::Model(error) => render_model_errors(error, false),
            Failure::Problem(problem) => match &problem.place.hint {
                Some(hint) => format!("error: {problem}\n  help: {hint}\n"),
                None => format!("error: {problem}\n"),
            },
        }
    }
}

/// `{"file", "errors": [{"code", "message", "line", "column", "hint", "flag"}]}`.
fn problem_json(problem: &Problem) -> serde_json::Value {
    let place = &problem.place;
    json!({
        "file": place.file,
        "errors": [{
            "code": problem.code.as_str(),
            "message": problem.to_text(),
            "line": place.line,
            "column": place.column,
            "hint": place.hint,
            "flag": place.flag,
        }],
    })
}

/// `{"file": …, "errors": [{"code", "message", "line", "column", "hint"}, …]}`.
pub fn model_errors_json(error: &LoadError) -> serde_json::Value {
    let errors: Vec<serde_json::Value> = error
        .located()
        .iter()
        .map(|l| {
            json!({
                "code": l.code(),
                "message": l.diagnostic.message,
                "line": l.line,
                "column": l.column,
                "hint": l.diagnostic.hint,
                "flag": null,
            })
        })
        .collect();
    json!({ "file": error.file, "errors": errors })
}

/// Every diagnostic with its source line and a caret, then a count; `colour` for a terminal.
fn render_model_errors(error: &LoadError, colour: bool) -> String {
    let theme = if colour { GraphicalTheme::unicode() } else { GraphicalTheme::unicode_nocolor() };
    let handler = GraphicalReportHandler::new_themed(theme);
    let mut out = String::new();
    let located = error.located();
    for l in &located {
        if handler.render_report(&mut out, l).is_err() {
            out.push_str(&format!("{l}\n"));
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_readme_lists_every_code_with_its_meaning() {
        let readme = include_str!("../../README.md");
        for code in Code::ALL {
            let row = format!("| `{}` | {} |", code.as_str(), code.meaning());
            assert!(readme.contains(&row), "README lacks the row {row}");
        }
    }

    #[test]
    fn json_errors_have_every_key_and_text_errors_their_place() {
        let problem = Problem::input("s.yaml", Some((7, 11)), "friction must be zero or positive")
            .with_hint("f >= 0");
        assert_eq!(problem.to_string(), "s.yaml:7:11: friction must be zero or positive");
        let value = problem_json(&problem);
        assert_eq!(value["file"], "s.yaml");
        let error = &value["errors"][0];
        assert_eq!((error["code"].as_str(), error["line"].as_u64()), (Some("input"), Some(7)));
        assert_eq!((error["column"].as_u64(), error["hint"].as_str()), (Some(11), Some("f >= 0")));
        assert!(error.get("flag").is_some_and(|flag| flag.is_null()));
        let flag = Problem::flag("--q", "`phi9` is not a coordinate");
        assert_eq!(flag.to_string(), "--q: `phi9` is not a coordinate");
        assert_eq!(problem_json(&flag)["errors"][0]["flag"], "--q");
        // A request's error blamed on a flag becomes that flag's, unless it names a file.
        let request = Problem::request("the pose is out of reach").for_flag("--h");
        assert_eq!((request.code, request.place.flag.as_deref()), (Code::Flag, Some("--h")));
        assert_eq!(problem.for_flag("--scenario").code, Code::Input);
    }
}
