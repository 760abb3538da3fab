//! Runs every test file under `crates/filetests/rrasm` (RRASM) and
//! `crates/filetests/rsl` (RSL, compiled first).

use std::path::{Path, PathBuf};

fn collect(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let mut entries: Vec<_> = entries.flatten().map(|e| e.path()).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            collect(&p, out);
        } else if p.extension().is_some_and(|e| e == "rrasm" || e == "sl")
            && !p.to_string_lossy().contains("/lights/")
            && !p.to_string_lossy().contains("/include/")
            && !p.to_string_lossy().contains("/stages/")
        {
            out.push(p);
        }
    }
}

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let filter = std::env::args().nth(1).filter(|a| !a.starts_with('-'));
    let mut files = Vec::new();
    collect(&root.join("rrasm"), &mut files);
    collect(&root.join("rsl"), &mut files);
    let mut failed = Vec::new();
    let mut ran = 0;
    for f in &files {
        let rel = f.strip_prefix(root).unwrap_or(f).display().to_string();
        if filter.as_deref().is_some_and(|flt| !rel.contains(flt)) {
            continue;
        }
        ran += 1;
        if let Err(e) = filetests::run_file(f) {
            failed.push(format!("FAIL {rel}\n{e}\n"));
        }
    }
    for f in &failed {
        eprintln!("{f}");
    }
    println!(
        "filetests: {} run, {} passed, {} failed",
        ran,
        ran - failed.len(),
        failed.len()
    );
    if !failed.is_empty() {
        std::process::exit(1);
    }
}
