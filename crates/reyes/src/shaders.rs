//! Finding shaders: the scene's search path, then `$RIBTOOLS_SHADERS`, then
//! the standard shaders built into the binary. In a folder, a hand-written
//! `X.rrasm` wins; else `X.autogen.rrasm` if it is newer than `X.sl`; else
//! `X.sl` is compiled and `X.autogen.rrasm` written beside it (atomically:
//! write, then rename; never over a hand-written file; in memory only if
//! the folder is read-only).

use ribtools_diag::SourceMap;
use shadevm::Shader;
use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

/// The standard shaders, compiled from their RSL on first use.
const BUILTIN: &[(&str, &str)] = &[
    ("null", include_str!("../../../shaders/null.sl")),
    ("constant", include_str!("../../../shaders/constant.sl")),
    ("matte", include_str!("../../../shaders/matte.sl")),
    ("metal", include_str!("../../../shaders/metal.sl")),
    ("shinymetal", include_str!("../../../shaders/shinymetal.sl")),
    ("plastic", include_str!("../../../shaders/plastic.sl")),
    (
        "paintedplastic",
        include_str!("../../../shaders/paintedplastic.sl"),
    ),
    (
        "ambientlight",
        include_str!("../../../shaders/ambientlight.sl"),
    ),
    (
        "distantlight",
        include_str!("../../../shaders/distantlight.sl"),
    ),
    ("pointlight", include_str!("../../../shaders/pointlight.sl")),
    ("spotlight", include_str!("../../../shaders/spotlight.sl")),
    ("depthcue", include_str!("../../../shaders/depthcue.sl")),
    ("fog", include_str!("../../../shaders/fog.sl")),
    ("bumpy", include_str!("../../../shaders/bumpy.sl")),
    ("background", include_str!("../../../shaders/background.sl")),
    (
        "defaultsurface",
        include_str!("../../../shaders/defaultsurface.sl"),
    ),
];

/// Where a shader came from (for messages and tests).
#[derive(Clone, Debug, PartialEq)]
pub enum Origin {
    Assembly(PathBuf),
    Autogen(PathBuf),
    Compiled(PathBuf),
    Builtin,
}

/// Shaders found so far, by name and search path (`None`: not found).
type Cache = HashMap<(String, Vec<String>), Option<(Arc<Shader>, Origin)>>;

pub struct Library {
    /// The default search path (`@`): the RIB file's folder, then the current folder.
    pub default_path: Vec<PathBuf>,
    env_path: Vec<PathBuf>,
    cache: Mutex<Cache>,
    /// Names (with their search path) already reported as not found.
    warned: Mutex<HashSet<(String, Vec<String>)>>,
    /// Messages (warnings and compile errors, rendered) for the caller.
    pub messages: Mutex<Vec<String>>,
}

impl Library {
    pub fn new(default_path: Vec<PathBuf>) -> Library {
        let env_path = std::env::var("RIBTOOLS_SHADERS")
            .map(|v| std::env::split_paths(&v).collect())
            .unwrap_or_default();
        Library {
            default_path,
            env_path,
            cache: Mutex::new(HashMap::new()),
            warned: Mutex::new(HashSet::new()),
            messages: Mutex::new(Vec::new()),
        }
    }

    fn note(&self, m: String) {
        if let Ok(mut v) = self.messages.lock() {
            v.push(m);
        }
    }

    /// The shader `name`, looked up along `search` (already resolved folders).
    /// Warns (once per name and path) when it is not found.
    pub fn get(&self, name: &str, search: &[String]) -> Option<(Arc<Shader>, Origin)> {
        let found = self.probe(name, search);
        let key = (name.to_string(), search.to_vec());
        if found.is_none() && self.warned.lock().is_ok_and(|mut w| w.insert(key)) {
            self.note(format!("warning: shader `{name}` not found (searched {}, $RIBTOOLS_SHADERS and the built-in shaders)", if search.is_empty() { "nothing".to_string() } else { search.join(":") }));
        }
        found
    }

    /// Like [`Library::get`] but silent when the shader is not found.
    pub fn probe(&self, name: &str, search: &[String]) -> Option<(Arc<Shader>, Origin)> {
        let key = (name.to_string(), search.to_vec());
        if let Some(hit) = self.cache.lock().ok().and_then(|c| c.get(&key).cloned()) {
            return hit;
        }
        let found = self.find(name, search);
        if let Ok(mut c) = self.cache.lock() {
            c.insert(key, found.clone());
        }
        found
    }

    fn find(&self, name: &str, search: &[String]) -> Option<(Arc<Shader>, Origin)> {
        let dirs: Vec<PathBuf> = search
            .iter()
            .map(PathBuf::from)
            .chain(self.env_path.iter().cloned())
            .collect();
        for dir in &dirs {
            if let Some(found) = self.in_folder(name, dir) {
                return found;
            }
        }
        let (_, source) = BUILTIN.iter().find(|(n, _)| *n == name)?;
        let mut map = SourceMap::new();
        match rsl::compile(
            &mut map,
            &format!("<built-in {name}.sl>"),
            source,
            &rsl::Options::default(),
        ) {
            Ok(c) => Some((Arc::new(Shader::new(name, c.program)), Origin::Builtin)),
            Err(f) => {
                for e in &f.errors {
                    self.note(map.render(e));
                }
                None
            }
        }
    }

    /// Looks for `name` in one folder: Some(result) if the folder decides.
    fn in_folder(&self, name: &str, dir: &Path) -> Option<Option<(Arc<Shader>, Origin)>> {
        let asm = dir.join(format!("{name}.rrasm"));
        let autogen = dir.join(format!("{name}.autogen.rrasm"));
        let source = dir.join(format!("{name}.sl"));
        if asm.is_file() {
            return Some(
                self.assemble(name, &asm)
                    .map(|s| (s, Origin::Assembly(asm.clone()))),
            );
        }
        let modified = |p: &Path| std::fs::metadata(p).and_then(|m| m.modified()).ok();
        if autogen.is_file() && (!source.exists() || modified(&autogen) >= modified(&source)) {
            if let Some(s) = self.assemble(name, &autogen) {
                return Some(Some((s, Origin::Autogen(autogen))));
            }
        }
        if !source.is_file() {
            return None;
        }
        let mut map = SourceMap::new();
        match rsl::compile_file(&mut map, &source, &rsl::Options::default()) {
            Ok(c) => {
                for w in &c.warnings {
                    self.note(map.render(w));
                }
                write_atomically(&autogen, &c.rrasm);
                Some(Some((
                    Arc::new(Shader::new(name, c.program)),
                    Origin::Compiled(source),
                )))
            }
            Err(f) => {
                for e in &f.errors {
                    self.note(map.render(e));
                }
                self.note(format!("warning: shader `{name}` failed to compile; objects that use it get the default shader"));
                Some(None)
            }
        }
    }

    fn assemble(&self, name: &str, path: &Path) -> Option<Arc<Shader>> {
        let text = std::fs::read_to_string(path).ok()?;
        let mut map = SourceMap::new();
        let id = map.add(path.display().to_string(), text.clone());
        match rrasm::assemble(id, &text) {
            Ok(p) => Some(Arc::new(Shader::new(name, p))),
            Err(e) => {
                for err in &e.0 {
                    self.note(map.render(&err.to_diagnostic()));
                }
                None
            }
        }
    }
}

/// Writes `text` to `path` through a temporary file and a rename, so a
/// reader never sees half a file; failures (a read-only folder) are fine.
fn write_atomically(path: &Path, text: &str) {
    let tmp = path.with_extension(format!("tmp{}", std::process::id()));
    if std::fs::write(&tmp, text).is_ok() && std::fs::rename(&tmp, path).is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
}
