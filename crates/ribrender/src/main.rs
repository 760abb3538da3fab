//! `ribrender [OPTIONS] FILE.rib` (or `-` for standard input): renders a RIB
//! scene. Writes what the scene's `Display` says (`frame0001.tif` when it
//! says nothing), or `-o FILE` (TIFF, PNG or OpenEXR by extension).

use clap::Parser;
use ribtools_diag::SourceMap;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

#[derive(Parser)]
#[command(
    name = "ribrender",
    version,
    about = "Render RIB scenes with the ribtools-rs REYES renderer"
)]
struct Cli {
    /// The scene (`-` reads standard input).
    file: PathBuf,
    /// Output image (.tif, .tiff, .png or .exr), instead of the scene's Display.
    #[arg(short = 'o', value_name = "FILE")]
    output: Option<PathBuf>,
    /// Worker threads (default: all cores).
    #[arg(long, value_name = "N")]
    threads: Option<usize>,
    /// Scale the image so that its longer side is N pixels, keeping its aspect.
    #[arg(long, value_name = "N")]
    long_side: Option<u32>,
    /// Render only part of the image, in NDC: xmin xmax ymin ymax (like CropWindow).
    #[arg(long, num_args = 4, value_names = ["X0", "X1", "Y0", "Y1"], allow_hyphen_values = true)]
    crop: Option<Vec<f32>>,
    /// No progress bar and no statistics.
    #[arg(short = 'q', long)]
    quiet: bool,
}

fn peak_memory_kib() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    status
        .lines()
        .find(|l| l.starts_with("VmHWM:"))?
        .split_whitespace()
        .nth(1)?
        .parse()
        .ok()
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let start = Instant::now();
    let bar = (!cli.quiet && std::io::IsTerminal::is_terminal(&std::io::stderr())).then(|| {
        let b = indicatif::ProgressBar::new(0);
        b.set_style(
            indicatif::ProgressStyle::with_template(
                "{elapsed_precise} [{bar:40}] {pos}/{len} buckets",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b
    });
    let progress_bar = bar.clone();
    let config = reyes::Config {
        threads: cli
            .threads
            .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
            .max(1),
        output: cli.output.clone(),
        long_side: cli.long_side,
        crop: cli.crop.as_ref().map(|c| [c[0], c[1], c[2], c[3]]),
        progress: Box::new(move |done, total| {
            if let Some(b) = &progress_bar {
                b.set_length(total as u64);
                b.set_position(done as u64);
            }
        }),
        // Shader printf output goes to standard output, as with prman.
        print: std::sync::Arc::new(|s| print!("{s}")),
        // Relative file names are the current folder's, as with prman.
        output_dir: None,
        keep_images: false,
    };
    let mut map = SourceMap::new();
    let result = reyes::render_file(&mut map, &cli.file, &config);
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    match result {
        Ok(report) => {
            for w in &report.warnings {
                eprint!(
                    "{}",
                    map.render_with(w, ribtools_diag::RenderOptions { short: true })
                );
            }
            for m in &report.messages {
                eprintln!("{}", m.trim_end());
            }
            if !cli.quiet {
                for f in &report.frames {
                    eprintln!(
                        "{}: {}×{}, {} grids, {} micropolygons",
                        f.file.display(),
                        f.width,
                        f.height,
                        f.grids,
                        f.micropolygons
                    );
                }
                let mem = peak_memory_kib().map_or(String::new(), |k| {
                    format!(", peak memory {:.1} MiB", k as f64 / 1024.0)
                });
                eprintln!("rendered in {:.2} s{mem}", start.elapsed().as_secs_f64());
            }
            ExitCode::SUCCESS
        }
        Err(reyes::RenderError::Syntax(d)) => {
            eprint!("{}", map.render(&d));
            ExitCode::FAILURE
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
