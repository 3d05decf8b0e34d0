//! What commands give the user: their findings as text or JSON, and a progress bar for long
//! parallel runs. Failures are `crate::failure`'s.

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
    /// A report of `text` and `json` (an object) with the files written and the backend that
    /// ran: "wrote …" after the text, `backend` and `files` in the JSON.
    pub fn with_files(
        mut text: String,
        mut json: serde_json::Value,
        backend: &str,
        files: Vec<String>,
    ) -> Findings {
        text.push_str(&format!("\nwrote {}\n", files.join(", ")));
        if let serde_json::Value::Object(map) = &mut json {
            map.insert("backend".into(), serde_json::json!(backend));
            map.insert("files".into(), serde_json::json!(files));
        }
        Findings { text, json }
    }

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

/// A spinner on standard error with `what` and the time so far, for work of unknown length.
pub fn spinner(what: &str) -> indicatif::ProgressBar {
    let spinner = indicatif::ProgressBar::new_spinner();
    spinner.set_style(
        indicatif::ProgressStyle::with_template("{spinner} {msg}, {elapsed}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_spinner()),
    );
    spinner.set_message(what.to_string());
    spinner.enable_steady_tick(std::time::Duration::from_millis(100));
    spinner
}
