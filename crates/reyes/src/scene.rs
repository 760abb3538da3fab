//! The RIB interpreter: the graphics state (options, the attribute and
//! transform stacks, lights, coordinate systems, object definitions) driven
//! by requests, collecting each frame's primitives for the renderer.

use crate::attributes::Attributes;
use crate::decl::Declarations;
use crate::options::{Display, FilterKind, Options, Projection};
use crate::prim::Piece;
use crate::shaders::Library;
use rib::{Request, Value};
use ribtools_diag::{Diagnostic, Span};
use ribtools_math::{Mat4, Vec3};
use shadevm::ShaderInstance;
use std::collections::HashMap;
use std::sync::Arc;

/// A frame ready to render.
pub struct Frame {
    pub options: Options,
    pub world_to_camera: Mat4,
    pub pieces: Vec<Piece>,
    pub coordsys: HashMap<String, Mat4>,
    pub number: u32,
}

/// The interpreter's state.
/// The requests that set or change the current transform.
pub fn is_transform(name: &str) -> bool {
    matches!(
        name,
        "Identity"
            | "Transform"
            | "ConcatTransform"
            | "Translate"
            | "Scale"
            | "Rotate"
            | "Skew"
            | "Perspective"
            | "CoordSysTransform"
    )
}

/// An open `MotionBegin` block.
struct MotionBlock {
    t0: f32,
    t1: f32,
    /// Requests seen in the block.
    seen: std::collections::HashSet<String>,
    /// The close transforms before the block's first transform sample.
    close_before: Option<(Mat4, Option<Mat4>)>,
    /// The block's last transform sample (when there is more than one).
    last: Option<Request>,
}

pub struct State<'l> {
    pub options: Options,
    /// Where relative names of files the scene writes (Display,
    /// MakeShadow, MakeTexture) go; `None`: the current folder.
    pub output_dir: Option<std::path::PathBuf>,
    /// `--long-side`, for the raster size of `Detail` bounds.
    pub long_side: Option<u32>,
    /// `RelativeDetail`.
    relative_detail: f32,
    pub attrs: Attributes,
    pub ctm: Mat4,
    stack: Vec<(Attributes, Mat4, Mat4, bool)>,
    pub decls: Declarations,
    lights: HashMap<String, Arc<ShaderInstance>>,
    pub coordsys: HashMap<String, Mat4>,
    objects: HashMap<String, Vec<Request>>,
    /// Requests being recorded into an object definition.
    recording: Option<(String, Vec<Request>)>,
    world_to_camera: Option<Mat4>,
    pub pieces: Vec<Piece>,
    frame: u32,
    /// The options saved by each open `FrameBegin`, restored at `FrameEnd`.
    frame_options: Vec<Options>,
    /// Inside MotionBegin/End: only the first of each request applies.
    motion: Option<MotionBlock>,
    /// The current transform at the end of the motion (shutter close):
    /// equal to `ctm` unless a `MotionBegin` block moved it.
    pub ctm_close: Mat4,
    world_to_camera_close: Option<Mat4>,
    /// The times of the motion block that last moved a transform.
    pub motion_times: (f32, f32),
    pub library: &'l Library,
    pub warnings: Vec<Diagnostic>,
    /// Frames completed (rendered by the caller as they come).
    pub frames: Vec<Frame>,
}

/// The largest image `Format` may ask for: 32768 pixels a side and 2^27
/// pixels in all (512 MiB of 8-bit RGBA, 2 GiB as floats); larger formats
/// are scaled down, keeping their shape.
pub const MAX_SIDE: f32 = 32768.0;
pub const MAX_PIXELS: f64 = (1u64 << 27) as f64;

/// The most requests an object definition may hold (instances within it included).
const MAX_OBJECT: usize = 1 << 20;

/// An object or light handle: a number (`1`, `[1]`) or a string.
fn handle(v: Option<&Value>) -> String {
    v.map(|v| {
        v.as_str()
            .map(str::to_string)
            .unwrap_or_else(|| v.as_float().map(|x| format!("{x}")).unwrap_or_default())
    })
    .unwrap_or_default()
}

fn floats(v: &Value) -> Vec<f32> {
    v.floats().map(<[f32]>::to_vec).unwrap_or_default()
}

impl<'l> State<'l> {
    pub fn new(library: &'l Library) -> State<'l> {
        State {
            options: Options::default(),
            output_dir: None,
            long_side: None,
            relative_detail: 1.0,
            attrs: Attributes::default(),
            ctm: Mat4::IDENTITY,
            stack: Vec::new(),
            decls: Declarations::default(),
            lights: HashMap::new(),
            coordsys: HashMap::new(),
            objects: HashMap::new(),
            recording: None,
            world_to_camera: None,
            pieces: Vec::new(),
            frame: 1,
            frame_options: Vec::new(),
            motion: None,
            ctm_close: Mat4::IDENTITY,
            world_to_camera_close: None,
            motion_times: (0.0, 1.0),
            library,
            warnings: Vec::new(),
            frames: Vec::new(),
        }
    }

    pub fn warn(&mut self, span: Span, msg: impl Into<String>) {
        self.warnings.push(Diagnostic::warning(msg).at(span, ""));
    }

    /// All positional arguments as one list of numbers (arrays flattened).
    fn nums(&self, r: &Request) -> Vec<f32> {
        r.args.iter().flat_map(floats).collect()
    }

    fn arg_str(&self, r: &Request, i: usize) -> Option<String> {
        r.args.get(i).and_then(|v| v.as_str()).map(str::to_string)
    }

    /// Runs `f` with the close transforms in place of the open ones.
    fn in_close(&mut self, f: impl FnOnce(&mut Self)) {
        std::mem::swap(&mut self.ctm, &mut self.ctm_close);
        std::mem::swap(&mut self.world_to_camera, &mut self.world_to_camera_close);
        f(self);
        std::mem::swap(&mut self.ctm, &mut self.ctm_close);
        std::mem::swap(&mut self.world_to_camera, &mut self.world_to_camera_close);
    }

    /// A transform request (see [`is_transform`]) applied to `ctm`.
    fn transform(&mut self, r: &Request, n: &[f32]) {
        match r.name.as_str() {
            "Identity" => self.ctm = self.world_to_camera.unwrap_or(Mat4::IDENTITY),
            "Transform" if n.len() >= 16 => {
                let m = Mat4(std::array::from_fn(|i| n[i]));
                self.ctm = m * self.world_to_camera.unwrap_or(Mat4::IDENTITY);
            }
            "ConcatTransform" if n.len() >= 16 => self.concat(Mat4(std::array::from_fn(|i| n[i]))),
            "Translate" if n.len() >= 3 => {
                self.concat(Mat4::translate(Vec3::new(n[0], n[1], n[2])))
            }
            "Scale" if n.len() >= 3 => self.concat(Mat4::scale(Vec3::new(n[0], n[1], n[2]))),
            "Rotate" if n.len() >= 4 => {
                self.concat(Mat4::rotate(n[0].to_radians(), Vec3::new(n[1], n[2], n[3])))
            }
            "Skew" => self.warn(r.span, "Skew is not supported; ignored"),
            "Perspective" if !n.is_empty() => {
                let f = 1.0 / (n[0].clamp(0.01, 179.0).to_radians() / 2.0).tan();
                self.concat(Mat4([
                    f, 0.0, 0.0, 0.0, 0.0, f, 0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0, -1.0, 0.0,
                ]));
            }
            "CoordSysTransform" => match self
                .arg_str(r, 0)
                .and_then(|n| self.coordsys.get(&n).copied())
            {
                Some(m) => self.ctm = m,
                None => self.warn(
                    r.span,
                    "CoordSysTransform names an unknown coordinate system",
                ),
            },
            _ => self.warn(r.span, format!("{}: wrong arguments; ignored", r.name)),
        }
    }

    fn concat(&mut self, m: Mat4) {
        // RIB composes new transforms so that they apply first.
        self.ctm = m * self.ctm;
    }

    /// Handles one request.
    pub fn request(&mut self, r: Request) {
        if let Some((_, list)) = &mut self.recording {
            match r.name.as_str() {
                "ObjectEnd" => {
                    if let Some((name, list)) = self.recording.take() {
                        self.objects.insert(name, list);
                    }
                }
                "ObjectBegin" => {
                    self.warn(r.span, "ObjectBegin inside an object definition; ignored")
                }
                // Instances inside a definition are expanded now, so that an
                // object is made of what its parts were when it was defined
                // (and cannot contain itself).
                "ObjectInstance" => match self.objects.get(&handle(r.args.first())) {
                    Some(inner) if list.len() + inner.len() < MAX_OBJECT => {
                        let bracket = |name: &str| Request {
                            name: name.into(),
                            args: Vec::new(),
                            params: Vec::new(),
                            span: r.span,
                            arg_spans: Vec::new(),
                            warning: None,
                        };
                        list.push(bracket("AttributeBegin"));
                        list.extend(inner.iter().cloned());
                        list.push(bracket("AttributeEnd"));
                    }
                    Some(_) => {
                        self.warn(r.span, "ObjectInstance: the object is too large; ignored")
                    }
                    None => self.warn(r.span, "ObjectInstance: no such object (yet); ignored"),
                },
                _ => list.push(r),
            }
            return;
        }
        if let Some(block) = &mut self.motion {
            match r.name.as_str() {
                "MotionEnd" => {
                    let block = self.motion.take();
                    if let Some((last, (close, w2c_close))) = block
                        .as_ref()
                        .and_then(|b| b.last.clone().zip(b.close_before))
                    {
                        // The last sample moves the close transform from
                        // where it was before the block.
                        self.ctm_close = close;
                        self.world_to_camera_close = w2c_close;
                        let n = self.nums(&last);
                        self.in_close(|s| s.transform(&last, &n));
                        if let Some(b) = &block {
                            self.motion_times = (b.t0, b.t1);
                        }
                    }
                    return;
                }
                // Requests that cannot move end a block whose MotionEnd is missing.
                "AttributeBegin" | "AttributeEnd" | "TransformBegin" | "TransformEnd"
                | "WorldBegin" | "WorldEnd" | "FrameBegin" | "FrameEnd" | "ObjectBegin"
                | "ObjectEnd" | "ObjectInstance" | "MotionBegin" | "SolidBegin" | "SolidEnd"
                | "Begin" | "End" => {
                    self.motion = None;
                    self.warn(
                        r.span,
                        format!("MotionBegin without MotionEnd before `{}`", r.name),
                    );
                }
                name => {
                    let first = block.seen.insert(name.to_string());
                    if is_transform(name) {
                        if first {
                            block.close_before = Some((self.ctm_close, self.world_to_camera_close));
                        } else {
                            block.last = Some(r);
                            return;
                        }
                    } else if !first {
                        // Moving primitives and attributes: the first sample.
                        return;
                    }
                }
            }
        }
        let n = self.nums(&r);
        match r.name.as_str() {
            "version"
            | "Hider"
            | "GeometricApproximation"
            | "Bound"
            | "SolidBegin"
            | "SolidEnd" => {}
            "Detail" => self.detail(&r, &n),
            "DetailRange" => {
                if n.len() >= 4 && n[..4].iter().all(|v| !v.is_nan()) {
                    self.attrs.detail_range = Some([n[0], n[1], n[2], n[3]]);
                } else {
                    self.warn(r.span, "DetailRange needs 4 numbers; ignored");
                }
            }
            "RelativeDetail" => {
                if let Some(&k) = n.first().filter(|k| k.is_finite() && **k >= 0.0) {
                    self.relative_detail = k;
                }
            }
            "Begin" | "End" | "WorldEnd" => {
                if r.name == "WorldEnd" {
                    self.end_world();
                }
            }
            "FrameBegin" => {
                self.frame = n.first().map_or(self.frame, |f| *f as u32);
                // Options set inside the frame last until its FrameEnd.
                self.frame_options.push(self.options.clone());
                self.push();
            }
            "FrameEnd" => {
                self.pop();
                if let Some(o) = self.frame_options.pop() {
                    self.options = o;
                }
            }
            "WorldBegin" => {
                self.world_to_camera = Some(self.ctm);
                self.world_to_camera_close = Some(self.ctm_close);
                self.coordsys.insert("world".into(), self.ctm);
                self.coordsys.insert("camera".into(), Mat4::IDENTITY);
                self.push();
            }
            "Format" => {
                if n.len() >= 2 {
                    let (x, y) = (n[0].max(1.0), n[1].max(1.0));
                    // At most MAX_PIXELS pixels (and MAX_SIDE a side), keeping the shape.
                    let k = (MAX_SIDE / x.max(y))
                        .min((MAX_PIXELS / (x as f64 * y as f64)).sqrt() as f32)
                        .min(1.0);
                    if k < 1.0 {
                        self.warn(
                            r.span,
                            format!(
                                "Format {x} {y} is too large; rendering {}x{}",
                                (x * k).max(1.0) as u32,
                                (y * k).max(1.0) as u32
                            ),
                        );
                    }
                    self.options.xres = (x * k).max(1.0) as u32;
                    self.options.yres = (y * k).max(1.0) as u32;
                }
                if let Some(a) = n.get(2).filter(|a| **a > 0.0) {
                    self.options.pixel_aspect = *a;
                }
            }
            "FrameAspectRatio" => {
                self.options.frame_aspect = n.first().copied().filter(|a| *a > 0.0)
            }
            "ScreenWindow" if n.len() >= 4 => {
                self.options.screen_window = Some([n[0], n[1], n[2], n[3]])
            }
            "CropWindow" if n.len() >= 4 => {
                self.options.crop = [
                    n[0].clamp(0.0, 1.0),
                    n[1].clamp(0.0, 1.0),
                    n[2].clamp(0.0, 1.0),
                    n[3].clamp(0.0, 1.0),
                ]
            }
            "Projection" => match self.arg_str(&r, 0).as_deref() {
                Some("perspective") => {
                    let fov = r
                        .params
                        .iter()
                        .find(|p| p.name.ends_with("fov"))
                        .and_then(|p| p.value.as_float())
                        .unwrap_or(90.0);
                    self.options.projection = Projection::Perspective { fov };
                }
                Some("orthographic") => self.options.projection = Projection::Orthographic,
                other => self.warn(
                    r.span,
                    format!("unknown projection {other:?}; using orthographic"),
                ),
            },
            "Clipping" if n.len() >= 2 => {
                self.options.near = n[0].max(1e-6);
                self.options.far = n[1].max(self.options.near * 1.0001);
            }
            "PixelSamples" if n.len() >= 2 => {
                self.options.samples = (
                    (n[0].round().clamp(1.0, 64.0)) as u32,
                    (n[1].round().clamp(1.0, 64.0)) as u32,
                )
            }
            "PixelFilter" => {
                let name = self.arg_str(&r, 0).unwrap_or_default();
                let name = name.trim_end_matches("filter").to_string();
                match FilterKind::parse(&name) {
                    Some(k) => self.options.filter = k,
                    None => self.warn(
                        r.span,
                        format!("unknown pixel filter `{name}`; using gaussian"),
                    ),
                }
                let w: Vec<f32> = r.args.iter().skip(1).flat_map(floats).collect();
                if w.len() >= 2 {
                    self.options.filter_width = (w[0].clamp(0.5, 16.0), w[1].clamp(0.5, 16.0));
                }
            }
            "Exposure" if n.len() >= 2 => {
                self.options.gain = n[0];
                self.options.gamma = n[1];
            }
            "Quantize" => {
                let q: Vec<f32> = r.args.iter().skip(1).flat_map(floats).collect();
                if q.len() >= 4 && self.arg_str(&r, 0).as_deref() == Some("rgba") {
                    // The image clamps each value to [min, max].
                    if q[1] <= q[2] {
                        self.options.quantize = (q[0], q[1], q[2], q[3]);
                    } else {
                        self.warn(r.span, "Quantize: min is above max; ignored");
                    }
                }
            }
            "Display" => {
                let name = self.arg_str(&r, 0).unwrap_or_else(|| "ri.tif".into());
                if name.starts_with('+') {
                    return; // extra displays: only the first is written
                }
                self.options.display = Some(Display {
                    name,
                    kind: self.arg_str(&r, 1).unwrap_or_else(|| "file".into()),
                    mode: self.arg_str(&r, 2).unwrap_or_else(|| "rgba".into()),
                });
            }
            "MakeShadow" => self.make_shadow(&r),
            // Textures are read from image files as they are (mipmaps are
            // built on load), so making one is a copy.
            "MakeTexture" | "MakeLatLongEnvironment" => self.copy_texture(&r),
            "Option" => self.option(&r),
            "Attribute" => self.attribute(&r),
            "Declare" => {
                let (Some(name), Some(ty)) = (self.arg_str(&r, 0), self.arg_str(&r, 1)) else {
                    return;
                };
                match rib::parse_type(&ty) {
                    Ok(d) => self.decls.declare(&name, d),
                    Err(e) => self.warn(r.span, format!("bad declaration of `{name}`: {e}")),
                }
            }
            "AttributeBegin" | "TransformBegin" => self.push(),
            "AttributeEnd" | "TransformEnd" => {
                let keep_attrs = r.name == "TransformEnd";
                let attrs = self.attrs.clone();
                self.pop();
                if keep_attrs {
                    self.attrs = attrs;
                }
            }
            name if is_transform(name) => {
                // The open transform, then the close one (warnings once).
                self.transform(&r, &n);
                let before = self.warnings.len();
                self.in_close(|s| s.transform(&r, &n));
                self.warnings.truncate(before);
            }
            "CoordinateSystem" | "ScopedCoordinateSystem" => {
                if let Some(name) = self.arg_str(&r, 0) {
                    self.coordsys.insert(name, self.ctm);
                }
            }
            "Color" if n.len() >= 3 => self.attrs.color = [n[0], n[1], n[2]],
            "Opacity" if n.len() >= 3 => self.attrs.opacity = [n[0], n[1], n[2]],
            "Sides" if !n.is_empty() => self.attrs.two_sided = n[0] != 1.0,
            "Orientation" => {
                let handed_rh = self.ctm.determinant() < 0.0;
                match self.arg_str(&r, 0).as_deref() {
                    Some("outside") => self.attrs.orientation_rh = handed_rh,
                    Some("inside") => self.attrs.orientation_rh = !handed_rh,
                    Some("lh") => self.attrs.orientation_rh = false,
                    Some("rh") => self.attrs.orientation_rh = true,
                    _ => self.warn(
                        r.span,
                        "Orientation takes \"outside\", \"inside\", \"lh\" or \"rh\"",
                    ),
                }
            }
            "ReverseOrientation" => self.attrs.orientation_rh = !self.attrs.orientation_rh,
            "ShadingRate" if !n.is_empty() => self.attrs.shading_rate = n[0].clamp(0.01, 10_000.0),
            "ShadingInterpolation" => {
                self.attrs.smooth = self.arg_str(&r, 0).as_deref() != Some("constant")
            }
            "TextureCoordinates" if n.len() >= 8 => self.attrs.st = std::array::from_fn(|i| n[i]),
            "Basis" => self.basis(&r),
            "Surface" | "Displacement" | "Atmosphere" | "Interior" | "Exterior" => {
                let inst = self.shader(&r);
                match r.name.as_str() {
                    "Surface" => self.attrs.surface = inst,
                    "Displacement" => self.attrs.displacement = inst,
                    "Atmosphere" => self.attrs.atmosphere = inst,
                    _ => {}
                }
            }
            "Imager" => self.options.imager = self.shader(&r),
            "LightSource" | "AreaLightSource" => {
                let r = self.swapped_light_handle(r);
                let handle = handle(r.args.get(1));
                if let Some(inst) = self.shader(&r) {
                    let mut list = (*self.attrs.lights).clone();
                    list.push(inst.clone());
                    self.attrs.lights = Arc::new(list);
                    self.lights.insert(handle, inst);
                }
            }
            "Illuminate" => {
                let handle = handle(r.args.first());
                let on = n.get(1).or(n.last()).copied().unwrap_or(1.0) != 0.0;
                let Some(light) = self.lights.get(&handle).cloned() else {
                    self.warn(r.span, format!("Illuminate: no light `{handle}`"));
                    return;
                };
                let mut list: Vec<_> = self
                    .attrs
                    .lights
                    .iter()
                    .filter(|l| !Arc::ptr_eq(l, &light))
                    .cloned()
                    .collect();
                if on {
                    list.push(light);
                }
                self.attrs.lights = Arc::new(list);
            }
            "MotionBegin" => {
                let t0 = n.first().copied().filter(|t| t.is_finite()).unwrap_or(0.0);
                let t1 = n.last().copied().filter(|t| t.is_finite()).unwrap_or(1.0);
                self.motion = Some(MotionBlock {
                    t0,
                    t1,
                    seen: Default::default(),
                    close_before: None,
                    last: None,
                });
            }
            "DepthOfField" => {
                self.options.dof = (n.len() >= 3
                    && n[..3].iter().all(|v| v.is_finite() && *v > 0.0))
                .then(|| (n[0], n[1], n[2]));
            }
            "Shutter" if n.len() >= 2 && n[0].is_finite() && n[1].is_finite() => {
                self.options.shutter = (n[0].min(n[1]), n[0].max(n[1]));
            }
            "MotionEnd" => {}
            "ObjectBegin" => self.recording = Some((handle(r.args.first()), Vec::new())),
            "ObjectEnd" => self.warn(r.span, "ObjectEnd without ObjectBegin; ignored"),
            "ObjectInstance" => {
                let name = handle(r.args.first());
                match self.objects.get(&name).cloned() {
                    Some(list) => {
                        self.push();
                        for req in list {
                            self.request(req);
                        }
                        self.pop();
                    }
                    None => self.warn(r.span, format!("ObjectInstance: no object `{name}`")),
                }
            }
            name if crate::build::is_primitive(name) => {
                if self.world_to_camera.is_none() {
                    self.warn(r.span, format!("{name} before WorldBegin is ignored"));
                    return;
                }
                if !self.detail_visible() {
                    return;
                }
                crate::build::primitive(self, &r);
            }
            name => {
                let known = rib::lookup(name).is_some();
                let msg = if known {
                    format!("`{name}` is not supported; ignored")
                } else {
                    format!("unknown request `{name}`; ignored")
                };
                self.warn(r.span, msg);
            }
        }
    }

    fn push(&mut self) {
        self.stack
            .push((self.attrs.clone(), self.ctm, self.ctm_close, false));
    }

    fn pop(&mut self) {
        if let Some((a, m, close, _)) = self.stack.pop() {
            self.attrs = a;
            self.ctm = m;
            self.ctm_close = close;
        }
    }

    fn end_world(&mut self) {
        self.pop();
        let world_to_camera = self.world_to_camera.take().unwrap_or(Mat4::IDENTITY);
        self.world_to_camera_close = None;
        let pieces = std::mem::take(&mut self.pieces);
        self.frames.push(Frame {
            options: self.options.clone(),
            world_to_camera,
            pieces,
            coordsys: std::mem::take(&mut self.coordsys),
            number: self.frame,
        });
        // Frame numbers come from the file (`FrameBegin 1e30` is u32::MAX).
        self.frame = self.frame.wrapping_add(1);
    }

    fn option(&mut self, r: &Request) {
        let Some(group) = self.arg_str(r, 0) else {
            return;
        };
        for p in &r.params {
            let (name, _) = self.decls.resolve(&p.name);
            if group == "searchpath" {
                let Some(spec) = p.value.as_str() else {
                    continue;
                };
                let default: Vec<std::path::PathBuf> = self.library.default_path.clone();
                match name.as_str() {
                    "shader" => {
                        self.options.shader_path =
                            Options::resolve_path(spec, &self.options.shader_path, &default)
                    }
                    "texture" => {
                        self.options.texture_path =
                            Options::resolve_path(spec, &self.options.texture_path, &default)
                    }
                    _ => {}
                }
                continue;
            }
            let key = format!("{group}:{name}");
            self.options.extra.retain(|(k, _)| *k != key);
            self.options.extra.push((key, to_value(&p.value)));
        }
    }

    fn attribute(&mut self, r: &Request) {
        let Some(group) = self.arg_str(r, 0) else {
            return;
        };
        let mut extra = (*self.attrs.extra).clone();
        for p in &r.params {
            let (name, _) = self.decls.resolve(&p.name);
            match (group.as_str(), name.as_str()) {
                ("identifier", "name") => {
                    self.attrs.name = p.value.as_str().unwrap_or_default().to_string()
                }
                ("displacementbound", "sphere") => {
                    self.attrs.displacement_bound = p.value.as_float().unwrap_or(0.0).max(0.0)
                }
                _ => {}
            }
            let key = format!("{group}:{name}");
            extra.retain(|(k, _)| *k != key);
            extra.push((key, to_value(&p.value)));
        }
        self.attrs.extra = Arc::new(extra);
    }

    fn basis(&mut self, r: &Request) {
        // Basis ubasis ustep vbasis vstep: each basis a name or 16 numbers.
        let mut parts = r.args.iter();
        let mut take = |this: &mut Self| -> Option<(Mat4, u32)> {
            let b = parts.next()?;
            let step = parts
                .next()
                .and_then(|s| s.as_float())
                .unwrap_or(3.0)
                .max(1.0) as u32;
            let m = match b.as_str() {
                Some(name) => match crate::geometry::patch::basis(name) {
                    Some((m, _)) => m,
                    None => {
                        this.warn(r.span, format!("unknown basis `{name}`"));
                        return None;
                    }
                },
                None => {
                    let f = floats(b);
                    if f.len() != 16 {
                        this.warn(r.span, "a basis matrix needs 16 numbers");
                        return None;
                    }
                    Mat4(std::array::from_fn(|i| f[i]))
                }
            };
            Some((m, step))
        };
        if let Some(u) = take(self) {
            self.attrs.ubasis = u;
        }
        if let Some(v) = take(self) {
            self.attrs.vbasis = v;
        }
    }

    /// A shader instance from `Surface "name" params…` (None: not found, warned).
    /// `Detail [xmin xmax ymin ymax zmin zmax]`: the raster area of that
    /// object-space box (its corners' bounding rectangle, at the resolution
    /// the frame will have), times `RelativeDetail`, is the current
    /// detail; a box reaching behind the eye has infinite detail.
    fn detail(&mut self, r: &Request, n: &[f32]) {
        if n.len() < 6 || !n[..6].iter().all(|v| v.is_finite()) {
            self.warn(r.span, "Detail needs a bound of 6 numbers; ignored");
            return;
        }
        let Some(w2c) = self.world_to_camera else {
            self.warn(r.span, "Detail before WorldBegin is ignored");
            return;
        };
        let camera = crate::camera::Camera::new(&self.options.scaled(self.long_side), w2c);
        let mut b = [
            f32::INFINITY,
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::NEG_INFINITY,
        ];
        let mut behind = false;
        for k in 0..8 {
            let p = Vec3::new(n[k & 1], n[2 + ((k >> 1) & 1)], n[4 + ((k >> 2) & 1)]);
            let c = self.ctm.transform_point(p);
            behind |= camera.perspective && c.z() <= camera.near;
            let q = camera.raster(c);
            b = [
                b[0].min(q.x()),
                b[1].min(q.y()),
                b[2].max(q.x()),
                b[3].max(q.y()),
            ];
        }
        let area = (b[2] - b[0]) * (b[3] - b[1]) * self.relative_detail;
        self.attrs.detail = if behind || !area.is_finite() {
            f32::INFINITY
        } else {
            area
        };
    }

    /// Whether the current `DetailRange` keeps primitives at the current
    /// detail. The range's transitions are not blended: a representation
    /// is drawn from the middle of its lower transition to the middle of
    /// its upper one, so that of two adjacent levels exactly one is drawn.
    /// Without `Detail` the detail is infinite.
    fn detail_visible(&self) -> bool {
        let Some([min, low, up, max]) = self.attrs.detail_range else {
            return true;
        };
        let d = self.attrs.detail;
        let from = if min == low { min } else { 0.5 * (min + low) };
        let to = if up == max { max } else { 0.5 * (up + max) };
        d >= from && (d < to || (d == f32::INFINITY && to == f32::INFINITY))
    }

    /// An input file of a `Make...` request: where the scene writes files
    /// (a zfile it rendered), then along the texture search path, else as
    /// given.
    fn input_file(&self, name: &str) -> std::path::PathBuf {
        let p = std::path::Path::new(name);
        let written = self.output_file(name);
        std::iter::once(written)
            .chain(
                self.options
                    .texture_path
                    .iter()
                    .map(|d| std::path::Path::new(d).join(p)),
            )
            .find(|c| c.is_file())
            .unwrap_or_else(|| p.to_path_buf())
    }

    /// Where the scene writes a file it names.
    pub fn output_file(&self, name: &str) -> std::path::PathBuf {
        match &self.output_dir {
            Some(d) => d.join(name),
            None => std::path::PathBuf::from(name),
        }
    }

    /// `MakeShadow "depth.z" "map.shd"`: a depth file (written by a
    /// `"zfile"` display) becomes a shadow map.
    fn make_shadow(&mut self, r: &Request) {
        let (Some(src), Some(dst)) = (self.arg_str(r, 0), self.arg_str(r, 1)) else {
            self.warn(
                r.span,
                "MakeShadow needs an input and an output file; ignored",
            );
            return;
        };
        let made = ribtools_texture::ShadowMap::load(&self.input_file(&src))
            .and_then(|m| m.save(&self.output_file(&dst)));
        if let Err(e) = made {
            self.warn(r.span, format!("MakeShadow: {e}"));
        }
    }

    /// `MakeTexture "in.tif" "out.tx" ...`: the image is copied as it is.
    fn copy_texture(&mut self, r: &Request) {
        let (Some(src), Some(dst)) = (self.arg_str(r, 0), self.arg_str(r, 1)) else {
            self.warn(
                r.span,
                format!("{} needs an input and an output file; ignored", r.name),
            );
            return;
        };
        if let Err(e) = std::fs::copy(self.input_file(&src), self.output_file(&dst)) {
            self.warn(
                r.span,
                format!("{}: cannot copy `{src}` to `{dst}`: {e}", r.name),
            );
        }
    }

    /// `LightSource "handle" "shadername" ...` (name and handle swapped,
    /// as some exporters wrote it): when the first argument names no shader
    /// and the second, a string, does, the two are swapped with a warning.
    fn swapped_light_handle(&mut self, mut r: Request) -> Request {
        let (Some(first), Some(second)) = (
            r.args.first().and_then(|a| a.as_str()).map(str::to_string),
            r.args.get(1).and_then(|a| a.as_str()).map(str::to_string),
        ) else {
            return r;
        };
        let path = &self.options.shader_path;
        if self.library.probe(&first, path).is_none() && self.library.probe(&second, path).is_some()
        {
            self.warn(
                r.span,
                format!(
                    "{}: no shader `{first}`, but the handle `{second}` names one; \
                     taking `{second}` as the shader and `{first}` as the handle",
                    r.name
                ),
            );
            r.args.swap(0, 1);
        }
        r
    }

    fn shader(&mut self, r: &Request) -> Option<Arc<ShaderInstance>> {
        let name = self.arg_str(r, 0)?;
        let (shader, _) = self.library.get(&name, &self.options.shader_path)?;
        let mut inst = ShaderInstance::new(shader);
        inst.shader_to_current = self.ctm;
        for p in &r.params {
            let (pname, _) = self.decls.resolve(&p.name);
            if inst.shader().param(&pname).is_none() {
                self.warn(
                    p.span,
                    format!("shader `{name}` has no parameter `{pname}`; ignored"),
                );
                continue;
            }
            // Points, vectors and normals are given in the current (object)
            // space of the call and used in camera space.
            let mut value = to_value(&p.value);
            if let (Some((_, param)), shadevm::Value::Floats(f)) =
                (inst.shader().param(&pname), &mut value)
            {
                use rrasm::StorageType as S;
                let m = self.ctm;
                let nm = m.normal_matrix();
                for c in f.chunks_mut(3).filter(|c| c.len() == 3) {
                    let v = Vec3::new(c[0], c[1], c[2]);
                    let t = match param.ty {
                        S::Point => m.transform_point(v),
                        S::Vector => m.transform_vector(v),
                        S::Normal => nm.transform_vector(v),
                        _ => continue,
                    };
                    c.copy_from_slice(&t.0);
                }
            }
            if let Err(e) = inst.set(&pname, value) {
                self.warn(p.span, format!("{e}; ignored"));
            }
        }
        Some(Arc::new(inst))
    }
}

pub fn to_value(v: &Value) -> shadevm::Value {
    match v.strings() {
        Some(s) if v.is_string() => shadevm::Value::Strings(s.to_vec()),
        _ => shadevm::Value::Floats(floats(v)),
    }
}
