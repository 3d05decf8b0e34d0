//! An interrupted command leaves no temporary file behind and no mixture: `exo feasibility`
//! on paper A's model, stopped by SIGINT at instants spread over a whole run (most of them
//! while it computes, some while it writes motion.csv and the figures) into a folder that
//! holds an older version of every file, exits with 130 through its handler (not killed by
//! the signal's default action) or finishes, and its output folder never holds a `.partial`
//! file, and holds either every old file or every new one.

mod support;

use std::process::{Command, Stdio};
use std::time::Instant;
use support::cli::Scratch;

const MODEL: &str = "model-spec/models/garcia2023_exoskeleton.yaml";

fn start(folder: &std::path::Path) -> std::process::Child {
    Command::new(env!("CARGO_BIN_EXE_exo"))
        .args(["feasibility", MODEL, "--out"])
        .arg(folder)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("the exo binary runs")
}

/// The names in `folder` that are temporary files.
fn leftovers(folder: &std::path::Path) -> Vec<String> {
    let Ok(entries) = std::fs::read_dir(folder) else { return Vec::new() };
    entries
        .map(|entry| entry.expect("an entry").file_name().to_string_lossy().into_owned())
        .filter(|name| name.ends_with(".partial"))
        .collect()
}

/// Each file's name and text in `folder`, sorted by name.
fn contents(folder: &std::path::Path) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<(String, Vec<u8>)> = std::fs::read_dir(folder)
        .expect("a folder")
        .map(|entry| {
            let path = entry.expect("an entry").path();
            let name = path.file_name().expect("a name").to_string_lossy().into_owned();
            (name, std::fs::read(&path).expect("readable"))
        })
        .collect();
    files.sort();
    files
}

#[test]
fn an_interrupted_run_leaves_no_partial_file_and_no_mixture() {
    let scratch = Scratch::new("interrupt");
    let began = Instant::now();
    let status = start(&scratch.0.join("whole")).wait().expect("a run");
    assert!(status.success(), "{status:?}");
    let whole = began.elapsed();
    let new = contents(&scratch.0.join("whole"));
    let old: Vec<(String, Vec<u8>)> =
        new.iter().map(|(name, _)| (name.clone(), b"an older run's file\n".to_vec())).collect();
    const RUNS: u32 = 24;
    let mut interrupted = 0;
    for k in 1..=RUNS {
        let folder = scratch.0.join(format!("run{k}"));
        std::fs::create_dir_all(&folder).expect("a folder");
        for (name, text) in &old {
            std::fs::write(folder.join(name), text).expect("an old file");
        }
        let mut child = start(&folder);
        std::thread::sleep(whole.mul_f64(f64::from(k) / f64::from(RUNS + 1)));
        let signal = Command::new("kill").args(["-INT", &child.id().to_string()]).status();
        assert!(
            signal.expect("kill runs").success() || child.try_wait().is_ok_and(|s| s.is_some())
        );
        let status = child.wait().expect("the run ends");
        if status.code() == Some(130) {
            interrupted += 1;
        } else {
            assert!(
                status.success(),
                "run {k}: neither finished nor stopped by the handler: {status:?}"
            );
        }
        assert_eq!(leftovers(&folder), Vec::<String>::new(), "run {k} left temporary files");
        let found = contents(&folder);
        assert!(found == old || found == new, "run {k} left a mixture of old and new files");
    }
    assert!(interrupted > RUNS / 2, "only {interrupted} of {RUNS} runs were interrupted");
}
