//! Shadow maps: the depth a light's camera sees, with that camera's
//! transforms, written by the renderer (`Display ... "shadow"` or `"zfile"`,
//! or `MakeShadow`) and read back for `shadow()` lookups with
//! percentage-closer filtering.
//!
//! The file format is the project's own:
//! the 16 bytes `ribtools-shadow\n`, then little-endian u32 width and
//! height, a u32 flag (1: perspective), the 16 floats of world → camera and
//! the 16 of camera → raster (row-major as `Mat4`), then width × height
//! float depths (camera-space z; +infinity where nothing was seen), rows top
//! to bottom.

use ribtools_math::{Mat4, Vec3};
use std::path::Path;

const MAGIC: &[u8; 16] = b"ribtools-shadow\n";
/// The largest map side read (a corrupt header must not allocate absurdly).
const MAX_SIDE: u32 = 32768;

/// A depth map and the camera it was rendered from.
#[derive(Clone, Debug, PartialEq)]
pub struct ShadowMap {
    pub width: u32,
    pub height: u32,
    pub perspective: bool,
    pub world_to_camera: Mat4,
    pub camera_to_raster: Mat4,
    /// Camera-space depth per pixel, row by row.
    pub depth: Vec<f32>,
}

/// Why a shadow map could not be read or written.
#[derive(Debug, thiserror::Error)]
pub enum ShadowError {
    #[error("cannot read shadow map `{0}`: {1}")]
    Io(String, std::io::Error),
    #[error("`{0}` is not a shadow map: {1}")]
    Format(String, &'static str),
}

impl ShadowMap {
    /// The file's bytes.
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(16 + 12 + 128 + self.depth.len() * 4);
        out.extend_from_slice(MAGIC);
        for v in [self.width, self.height, u32::from(self.perspective)] {
            out.extend_from_slice(&v.to_le_bytes());
        }
        for f in self
            .world_to_camera
            .0
            .iter()
            .chain(&self.camera_to_raster.0)
            .chain(&self.depth)
        {
            out.extend_from_slice(&f.to_le_bytes());
        }
        out
    }

    /// Reads a map from its bytes (`name` for messages).
    pub fn from_bytes(name: &str, b: &[u8]) -> Result<ShadowMap, ShadowError> {
        let bad = |why| ShadowError::Format(name.to_string(), why);
        let rest = b.strip_prefix(MAGIC).ok_or_else(|| bad("no header"))?;
        let word = |i: usize| -> Option<[u8; 4]> { rest.get(i * 4..i * 4 + 4)?.try_into().ok() };
        let u = |i| {
            word(i)
                .map(u32::from_le_bytes)
                .ok_or_else(|| bad("truncated"))
        };
        let (width, height, persp) = (u(0)?, u(1)?, u(2)?);
        if width == 0 || height == 0 || width > MAX_SIDE || height > MAX_SIDE || persp > 1 {
            return Err(bad("bad size"));
        }
        let n = width as usize * height as usize;
        let floats = 32 + n;
        if rest.len() != (3 + floats) * 4 {
            return Err(bad("wrong length"));
        }
        let f = |i: usize| f32::from_le_bytes(word(3 + i).unwrap_or_default());
        let mat = |at: usize| Mat4(std::array::from_fn(|k| f(at + k)));
        let (world_to_camera, camera_to_raster) = (mat(0), mat(16));
        if !world_to_camera
            .0
            .iter()
            .chain(&camera_to_raster.0)
            .all(|v| v.is_finite())
        {
            return Err(bad("non-finite camera"));
        }
        Ok(ShadowMap {
            width,
            height,
            perspective: persp == 1,
            world_to_camera,
            camera_to_raster,
            depth: (0..n).map(|i| f(32 + i)).collect(),
        })
    }

    pub fn save(&self, path: &Path) -> Result<(), ShadowError> {
        std::fs::write(path, self.to_bytes())
            .map_err(|e| ShadowError::Io(path.display().to_string(), e))
    }

    pub fn load(path: &Path) -> Result<ShadowMap, ShadowError> {
        let name = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|e| ShadowError::Io(name.clone(), e))?;
        ShadowMap::from_bytes(&name, &bytes)
    }

    /// The fraction of a filter region around world point `p` that the map
    /// sees something in front of (by more than `bias`): 0 lit, 1 in
    /// shadow. The region is `blur` (a fraction of the map's width) wide,
    /// at least one pixel, sampled on a `samples`-point stratified pattern
    /// (the same for every point, so results are deterministic). Points
    /// outside the map or behind its camera are lit.
    pub fn occlusion(&self, p: Vec3, bias: f32, blur: f32, samples: usize) -> f32 {
        let c = self.world_to_camera.transform_point(p);
        if !c.0.iter().all(|v| v.is_finite()) || (self.perspective && c.z() <= 0.0) {
            return 0.0;
        }
        let r = self.camera_to_raster.transform_point(c);
        let half = (0.5 * blur.max(0.0) * self.width as f32).max(0.5);
        let k = (samples.clamp(1, 256) as f32).sqrt().ceil() as usize;
        let step = 2.0 * half / k as f32;
        let mut hidden = 0usize;
        for j in 0..k {
            for i in 0..k {
                let x = r.x() - half + (i as f32 + 0.5) * step;
                let y = r.y() - half + (j as f32 + 0.5) * step;
                if !(x >= 0.0 && y >= 0.0 && x < self.width as f32 && y < self.height as f32) {
                    continue;
                }
                let d = self.depth[y as usize * self.width as usize + x as usize];
                if c.z() - bias > d {
                    hidden += 1;
                }
            }
        }
        hidden as f32 / (k * k) as f32
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn map() -> ShadowMap {
        ShadowMap {
            width: 4,
            height: 2,
            perspective: false,
            world_to_camera: Mat4::IDENTITY,
            // Camera x, y in [0, 4) × [0, 2) map to raster directly.
            camera_to_raster: Mat4::IDENTITY,
            depth: vec![1.0, 1.0, 5.0, 5.0, 1.0, 1.0, 5.0, f32::INFINITY],
        }
    }

    #[test]
    fn bytes_round_trip_and_damage_is_an_error() {
        let m = map();
        let b = m.to_bytes();
        assert_eq!(ShadowMap::from_bytes("m", &b).unwrap(), m);
        for cut in [0, 10, 16, 20, 40, b.len() - 1] {
            assert!(ShadowMap::from_bytes("m", &b[..cut]).is_err(), "{cut}");
        }
        let mut huge = b.clone();
        huge[16..20].copy_from_slice(&u32::MAX.to_le_bytes());
        assert!(ShadowMap::from_bytes("m", &huge).is_err());
    }

    #[test]
    fn occlusion_compares_depths_with_the_bias() {
        let m = map();
        let at = |x, y, z| m.occlusion(Vec3::new(x, y, z), 0.1, 0.0, 1);
        assert_eq!(at(0.5, 0.5, 3.0), 1.0, "behind the near blocker");
        assert_eq!(at(0.5, 0.5, 1.05), 0.0, "within the bias");
        assert_eq!(at(2.5, 0.5, 3.0), 0.0, "in front of the far surface");
        assert_eq!(at(3.5, 1.5, 100.0), 0.0, "nothing seen there");
        assert_eq!(at(-1.0, 0.5, 3.0), 0.0, "outside the map");
        // A region across the edge between depth 1 and depth 5: half hidden.
        let half = m.occlusion(Vec3::new(2.0, 1.0, 3.0), 0.1, 0.5, 16);
        assert_eq!(half, 0.5);
    }
}
