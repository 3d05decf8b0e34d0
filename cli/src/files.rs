//! The files commands write (figures, CSV, reports), written so that a reader never sees half
//! of one, nor a folder of old and new ones mixed: each goes to a temporary file in its
//! folder, and once all of a folder's are written they are renamed over their targets
//! together, which replaces a symlink of that name instead of writing through it to wherever
//! it points, and leaves the old files whole if the run stops before; an interrupt removes
//! the temporary files ([`crate::interrupt`]).

use crate::failure::Problem;
use crate::interrupt::Pending;
use std::path::Path;

/// Writes `text` to `path` atomically, creating its folder.
pub fn write_file(path: &Path, text: &str) -> Result<(), Problem> {
    commit(vec![stage(path, text)?])
}

/// Writes each named file (a figure, a CSV) into `folder`, all of them or none: every file
/// is written to its temporary file first, then all are renamed together. Returns the paths
/// written, in order. The names are the command's own (or made of a model's names, which
/// are identifiers), never a path a user typed.
pub fn write_files<N: AsRef<str>>(
    folder: &Path,
    files: impl IntoIterator<Item = (N, String)>,
) -> Result<Vec<String>, Problem> {
    let mut staged = Vec::new();
    let mut written = Vec::new();
    for (name, text) in files {
        let path = folder.join(name.as_ref());
        staged.push(stage(&path, &text)?);
        written.push(path.display().to_string());
    }
    commit(staged)?;
    Ok(written)
}

/// `text` in a temporary file beside `path`, creating the folder.
fn stage(path: &Path, text: &str) -> Result<Pending, Problem> {
    let folder = match path.parent() {
        Some(folder) if !folder.as_os_str().is_empty() => folder,
        _ => Path::new("."),
    };
    std::fs::create_dir_all(folder)
        .map_err(|e| Problem::io(format!("cannot create {}: {e}", folder.display())))?;
    if path.symlink_metadata().is_ok_and(|m| m.is_dir()) {
        return Err(Problem::io(format!("cannot write {}: it is a folder", path.display())));
    }
    let cannot = |e: std::io::Error| Problem::io(format!("cannot write {}: {e}", path.display()));
    let mut builder = tempfile::Builder::new();
    builder.prefix(".exo-").suffix(".partial");
    // A temporary file is private (0600) by default; the output is an ordinary file, readable
    // as the user's umask allows.
    #[cfg(unix)]
    builder.permissions(std::os::unix::fs::PermissionsExt::from_mode(0o666));
    let mut staged = Pending::create(&builder, folder, path).map_err(cannot)?;
    staged.write_all(text.as_bytes()).map_err(cannot)?;
    Ok(staged)
}

/// Renames the staged files over their targets, together ([`crate::interrupt::commit`]).
fn commit(staged: Vec<Pending>) -> Result<(), Problem> {
    crate::interrupt::commit(staged)
        .map_err(|(path, e)| Problem::io(format!("cannot write {}: {e}", path.display())))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_symlink_in_the_output_folder_is_replaced_not_written_through() {
        let outside = tempfile::tempdir().expect("a folder");
        let victim = outside.path().join("precious.txt");
        std::fs::write(&victim, "keep me").expect("write");
        let folder = tempfile::tempdir().expect("a folder");
        let link = folder.path().join("motion.csv");
        std::os::unix::fs::symlink(&victim, &link).expect("symlink");
        write_files(folder.path(), [("motion.csv", "t,x\n0,1\n".to_string())]).expect("written");
        assert_eq!(std::fs::read_to_string(&victim).expect("read"), "keep me");
        assert!(!link.symlink_metadata().expect("metadata").file_type().is_symlink());
        assert_eq!(std::fs::read_to_string(&link).expect("read"), "t,x\n0,1\n");
    }

    #[test]
    fn no_temporary_file_is_left_behind() {
        let folder = tempfile::tempdir().expect("a folder");
        write_files(folder.path(), [("a.svg", "<svg/>".into()), ("b.csv", "1\n".into())])
            .expect("written");
        let mut names: Vec<String> = std::fs::read_dir(folder.path())
            .expect("listing")
            .map(|entry| entry.expect("entry").file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        assert_eq!(names, ["a.svg", "b.csv"]);
        #[cfg(unix)]
        {
            // The same mode as a file created the ordinary way, not a temporary file's 0600.
            use std::os::unix::fs::PermissionsExt;
            let mode = |name: &str| {
                std::fs::metadata(folder.path().join(name)).expect("metadata").permissions().mode()
            };
            std::fs::write(folder.path().join("ordinary"), "").expect("write");
            assert_eq!(mode("a.svg"), mode("ordinary"));
        }
    }

    #[test]
    fn a_folder_in_the_way_is_an_error() {
        let folder = tempfile::tempdir().expect("a folder");
        std::fs::create_dir(folder.path().join("report.md")).expect("mkdir");
        let error = write_file(&folder.path().join("report.md"), "x").expect_err("refused");
        assert_eq!(error.code, crate::failure::Code::Io);
        assert!(error.message.contains("it is a folder"), "{error}");
    }
}
