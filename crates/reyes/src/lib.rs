//! The ribtools-rs REYES renderer: reads a RIB scene, finds (or compiles)
//! its shaders, and renders each frame with the classic REYES pipeline —
//! bound, cull, split, dice into grids, shade the grids on the shading VM,
//! sample micropolygons, filter — in parallel buckets.
//!
//! Module map: `scene` (the RIB interpreter and graphics state), `build`
//! (primitives to pieces), `geometry` (parametric surfaces), `split`,
//! `dice`, `shade`, `hider`, `filter`, `render` (the bucket loop), `output`
//! (images), `shaders` (finding and compiling shaders), `host` (what
//! shaders ask of the renderer), `camera`, `options`, `attributes`,
//! `primvar`, `decl`.

pub mod attributes;
pub mod build;
pub mod camera;
pub mod decl;
pub mod dice;
pub mod filter;
pub mod geometry;
pub mod hider;
pub mod host;
pub mod imager;
pub mod options;
pub mod output;
pub mod prim;
pub mod primvar;
pub mod render;
pub mod scene;
pub mod shade;
pub mod shaders;
pub mod split;

use ribtools_diag::{Diagnostic, FileId, SourceMap};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// How to render.
pub struct Config {
    pub threads: usize,
    /// Write here instead of what `Display` says (format by extension).
    pub output: Option<PathBuf>,
    /// Scale the image so its longer side has this many pixels.
    pub long_side: Option<u32>,
    /// Override the crop window (xmin, xmax, ymin, ymax in NDC).
    pub crop: Option<[f32; 4]>,
    pub progress: Box<dyn Fn(usize, usize) + Sync>,
    /// Receives `printf` output of shaders.
    pub print: Arc<dyn Fn(&str) + Send + Sync>,
    /// Where relative names of files the scene writes (Display,
    /// MakeShadow, MakeTexture) go; `None`: the current folder. Shadow
    /// lookups look there too.
    pub output_dir: Option<PathBuf>,
    /// Keep each frame's pixels in its [`FrameReport`] (for tests and
    /// embedding); otherwise they are dropped once written.
    pub keep_images: bool,
}

impl Default for Config {
    fn default() -> Config {
        Config {
            threads: std::thread::available_parallelism().map_or(1, |n| n.get()),
            output: None,
            long_side: None,
            crop: None,
            progress: Box::new(|_, _| {}),
            print: Arc::new(|_| {}),
            output_dir: None,
            keep_images: false,
        }
    }
}

/// One rendered frame.
pub struct FrameReport {
    pub file: PathBuf,
    pub width: u32,
    pub height: u32,
    pub grids: u64,
    pub micropolygons: u64,
    pub image_bytes: usize,
    /// The image, when [`Config::keep_images`] asks for it.
    pub image: Option<output::Image>,
}

/// What a render did: frames written and messages for the user.
pub struct Report {
    pub frames: Vec<FrameReport>,
    /// Warnings (unknown requests, bad parameters, missing shaders, ...).
    pub warnings: Vec<Diagnostic>,
    /// Messages already rendered as text (shader compile errors, ...).
    pub messages: Vec<String>,
}

/// Why a render stopped.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    #[error("cannot read `{0}`: {1}")]
    Read(String, std::io::Error),
    #[error("{}", .0.message)]
    Syntax(Diagnostic),
    #[error("{0}")]
    Write(String),
}

/// Renders the RIB file at `path` (or standard input for `-`).
pub fn render_file(
    map: &mut SourceMap,
    path: &Path,
    config: &Config,
) -> Result<Report, RenderError> {
    let (name, text, dir) = if path == Path::new("-") {
        let mut s = String::new();
        std::io::Read::read_to_string(&mut std::io::stdin(), &mut s)
            .map_err(|e| RenderError::Read("<stdin>".into(), e))?;
        (
            "<stdin>".to_string(),
            s,
            std::env::current_dir().unwrap_or_default(),
        )
    } else {
        let bytes =
            std::fs::read(path).map_err(|e| RenderError::Read(path.display().to_string(), e))?;
        let dir = path
            .parent()
            .map(Path::to_path_buf)
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or_else(|| PathBuf::from("."));
        (
            path.display().to_string(),
            String::from_utf8_lossy(&bytes).into_owned(),
            dir,
        )
    };
    render_source(map, &name, &text, &dir, config)
}

/// Renders RIB text; `dir` is where relative shader, texture and archive paths start.
pub fn render_source(
    map: &mut SourceMap,
    name: &str,
    text: &str,
    dir: &Path,
    config: &Config,
) -> Result<Report, RenderError> {
    let cwd = std::env::current_dir().unwrap_or_else(|_| PathBuf::from("."));
    let library = shaders::Library::new(vec![dir.to_path_buf(), cwd]);
    let mut state = scene::State::new(&library);
    state.output_dir = config.output_dir.clone();
    state.long_side = config.long_side;
    state.options.shader_path = vec![dir.display().to_string(), ".".into()];
    state.options.texture_path = state.options.shader_path.clone();
    let mut report = Report {
        frames: Vec::new(),
        warnings: Vec::new(),
        messages: Vec::new(),
    };
    let id = map.add(name, text);
    // The files being read, to refuse an archive that reads itself.
    let mut open: Vec<PathBuf> = Path::new(name)
        .file_name()
        .and_then(|f| dir.join(f).canonicalize().ok())
        .into_iter()
        .collect();
    read(map, id, dir, &mut state, config, &mut report, &mut open)?;
    // A file without WorldEnd renders what it has.
    if !state.pieces.is_empty() {
        state.request(rib::Request {
            name: "WorldEnd".into(),
            args: Vec::new(),
            params: Vec::new(),
            span: Default::default(),
            arg_spans: Vec::new(),
            warning: None,
        });
        flush(&mut state, dir, config, &mut report)?;
    }
    report.warnings.append(&mut state.warnings);
    if let Ok(mut m) = library.messages.lock() {
        report.messages.append(&mut m);
    }
    Ok(report)
}

fn read(
    map: &mut SourceMap,
    id: FileId,
    dir: &Path,
    state: &mut scene::State,
    config: &Config,
    report: &mut Report,
    open: &mut Vec<PathBuf>,
) -> Result<(), RenderError> {
    let text = map.get(id).map(|f| f.text.clone()).unwrap_or_default();
    let mut reader = rib::Reader::new(id, &text);
    while let Some(r) = reader.next() {
        let mut r = r.map_err(RenderError::Syntax)?;
        if let Some(w) = r.warning.take() {
            state.warnings.push(w);
        }
        if r.name == "ReadArchive" {
            let Some(file) = r.args.first().and_then(|a| a.as_str()) else {
                continue;
            };
            let path = dir.join(file);
            if open.len() > 32 {
                state.warn(r.span, "ReadArchive nests too deeply; ignored");
                continue;
            }
            let canonical = path.canonicalize().unwrap_or_else(|_| path.clone());
            if open.contains(&canonical) {
                state.warn(
                    r.span,
                    format!("ReadArchive: `{}` reads itself; ignored", path.display()),
                );
                continue;
            }
            match std::fs::read(&path) {
                Ok(b) => {
                    let sub = map.add(
                        path.display().to_string(),
                        String::from_utf8_lossy(&b).into_owned(),
                    );
                    open.push(canonical);
                    let done = read(
                        map,
                        sub,
                        path.parent().unwrap_or(dir),
                        state,
                        config,
                        report,
                        open,
                    );
                    open.pop();
                    done?;
                }
                Err(e) => state.warn(
                    r.span,
                    format!("ReadArchive: cannot read `{}`: {e}", path.display()),
                ),
            }
            continue;
        }
        state.request(r);
        flush(state, dir, config, report)?;
    }
    Ok(())
}

/// Renders and writes every frame the interpreter has finished.
fn flush(
    state: &mut scene::State,
    dir: &Path,
    config: &Config,
    report: &mut Report,
) -> Result<(), RenderError> {
    let _ = dir;
    for mut frame in std::mem::take(&mut state.frames) {
        // A depth frame (`Display "x.shd" "shadow" "z"`, or a "zfile") makes
        // a shadow map: uncropped, written where the Display says (`-o` and
        // `--crop` are for pictures; `--long-side` scales every frame, so
        // that it bounds what any frame costs).
        let shadow_map = frame
            .options
            .display
            .as_ref()
            .is_some_and(|d| d.mode == "z" || d.kind == "shadow" || d.kind == "zfile");
        frame.options = frame.options.scaled(config.long_side);
        if shadow_map {
            frame.options.crop = [0.0, 1.0, 0.0, 1.0];
        }
        if let (Some(c), false) = (config.crop, shadow_map) {
            frame.options.crop = c;
        }
        let file = match (&config.output, &frame.options.display) {
            (Some(o), _) if !shadow_map => o.clone(),
            (_, Some(d)) if d.kind != "framebuffer" => state.output_file(&d.name),
            _ => state.output_file(&format!("frame{:04}.tif", frame.number)),
        };
        let exr = file
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("exr"));
        let mode = frame
            .options
            .display
            .as_ref()
            .map_or("rgba", |d| d.mode.as_str());
        let channels = if mode.contains('a') { 4 } else { 3 };
        let depth = match frame.options.quantize.0 {
            _ if exr => output::Depth::F32,
            0.0 => output::Depth::F32,
            o if o > 255.0 => output::Depth::U16,
            _ => output::Depth::U8,
        };
        let camera = camera::Camera::new(&frame.options, frame.world_to_camera);
        // Named systems were saved as object-to-camera matrices, which is
        // what shaders need (space to current).
        let coordsys = frame.coordsys.clone();
        let texture_dirs: Vec<PathBuf> = frame
            .options
            .texture_path
            .iter()
            .map(PathBuf::from)
            .chain(state.output_dir.clone())
            .collect();
        let host = host::RenderHost {
            camera: camera.clone(),
            coordsys,
            textures: ribtools_texture::TextureCache::new(texture_dirs),
            options: frame.options.clone(),
            print: config.print.clone(),
        };
        let default = state
            .library
            .get("defaultsurface", &[])
            .map(|(s, _)| Arc::new(shadevm::ShaderInstance::new(s)))
            .ok_or_else(|| {
                RenderError::Write("the built-in default surface shader is missing".into())
            })?;
        let stats = render::Stats::default();
        let pieces = std::mem::take(&mut frame.pieces);
        let image = render::render(
            pieces,
            &camera,
            &host,
            &default,
            config.threads,
            if shadow_map {
                render::Pixels::NearestDepth
            } else {
                render::Pixels::Color { channels, depth }
            },
            &*config.progress,
            &stats,
        );
        let dropped = stats.split_limit.load(std::sync::atomic::Ordering::Relaxed);
        if dropped > 0 {
            report.messages.push(format!(
                "warning: {dropped} primitive(s) needed more split pieces than covering the image many times over would (a degenerate transform or shape?); the rest of them was dropped"
            ));
        }
        for f in host.textures.take_failures() {
            report.messages.push(format!("warning: {f}"));
        }
        if let Ok(e) = stats.shader_errors.lock() {
            report
                .messages
                .extend(e.iter().map(|m| format!("warning: {m}")));
        }
        if shadow_map {
            let map = ribtools_texture::ShadowMap {
                width: image.width,
                height: image.height,
                perspective: camera.perspective,
                world_to_camera: camera.world_to_camera,
                camera_to_raster: camera.camera_to_raster,
                depth: image.floats().to_vec(),
            };
            map.save(&file)
                .map_err(|e| RenderError::Write(e.to_string()))?;
        } else {
            image.save(&file).map_err(RenderError::Write)?;
        }
        report.frames.push(FrameReport {
            file,
            width: image.width,
            height: image.height,
            grids: stats.grids.load(std::sync::atomic::Ordering::Relaxed),
            micropolygons: stats
                .micropolygons
                .load(std::sync::atomic::Ordering::Relaxed),
            image_bytes: image.byte_size(),
            image: config.keep_images.then_some(image),
        });
    }
    Ok(())
}
