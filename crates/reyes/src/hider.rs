//! The hider: samples micropolygons at stratified, jittered positions in
//! each pixel, keeps the nearest opaque surface and the transparent ones in
//! front of it, composites them front to back, and filters the samples into
//! pixels.
//!
//! The jitter of a sample depends only on its pixel (modulo a tile of
//! [`TILE`] pixels) and stratum, so every bucket and thread sees the same
//! samples, and the filter weights of every sample for each pixel it
//! reaches are computed once per frame ([`Pattern`]).

use crate::camera::Lens;
use crate::filter::Filter;
use crate::shade::ShadedGrid;
use wide::f32x4 as F4;

/// The jitter pattern repeats every `TILE` pixels in x and y.
pub const TILE: i32 = 32;

/// Weight tables larger than this many floats are not precomputed (the
/// weights are then evaluated per sample).
const MAX_TABLE: usize = 4 << 20;

/// What one sample sees besides its depth: the nearest opaque surface's
/// color and the transparent surfaces in front of it.
#[derive(Clone, Copy)]
struct Surface {
    color: [f32; 3],
    /// Index+1 into `transparent` of this sample's first fragment (0: none).
    frags: u32,
}

#[derive(Clone, Copy)]
struct Fragment {
    z: f32,
    color: [f32; 3],
    opacity: [f32; 3],
    next: u32,
}

/// A deterministic hash of integers to [0, 1).
pub fn hash01(a: u32, b: u32, c: u32) -> f32 {
    let h = shadevm::noise::mix(
        a.wrapping_mul(0x9e37_79b9)
            ^ shadevm::noise::mix(b.wrapping_add(0x85eb_ca6b) ^ shadevm::noise::mix(c)),
    );
    (h >> 8) as f32 / 16_777_216.0
}

/// `x.floor() as i32` without a call into libm (for values well inside
/// the i32 range; others saturate).
#[inline]
fn floor_i(x: f32) -> i32 {
    let i = x as i32;
    i.saturating_sub(i32::from(x < i as f32))
}

/// The sample positions of a frame and their filter weights.
///
/// A pixel's strata are stored padded to a multiple of four (the SIMD
/// width); padding samples sit at NaN, so nothing covers them, and weigh 0.
pub struct Pattern {
    pub sx: u32,
    pub sy: u32,
    filter: Filter,
    rx: i32,
    ry: i32,
    /// Strata per pixel, padded.
    per: usize,
    /// Per tile pixel and (padded) stratum: the offset inside the pixel.
    offsets: Vec<[f32; 2]>,
    /// Per tile pixel and (padded) stratum: the shutter time, stratified
    /// over the shutter and shuffled against the positions.
    times: Vec<f32>,
    /// Per tile pixel and time stratum (of `sx·sy`): the stratum that has it.
    by_time: Vec<u32>,
    /// Per tile pixel and (padded) stratum, with depth of field: the point
    /// of the unit lens disk (stratified, shuffled against time and place).
    lens: Vec<[f32; 2]>,
    /// Per tile pixel and lens stratum: the stratum (sample) that has it.
    by_lens: Vec<u32>,
    /// Per lens stratum: its bound on the disk (u min, u max, v min, v max).
    lens_cells: Vec<[f32; 4]>,
    shutter: (f32, f32),
    /// Per tile pixel, pixel reached (dy, dx from -r to r) and stratum: the
    /// filter weight. Empty when too large (weights are then computed per
    /// sample pixel).
    weights: Vec<f32>,
}

impl Pattern {
    pub fn new(sx: u32, sy: u32, filter: Filter, shutter: (f32, f32), dof: bool) -> Pattern {
        let (sx, sy) = (sx.clamp(1, 64), sy.clamp(1, 64));
        let (rx, ry) = filter.radius();
        let per = ((sx * sy) as usize).next_multiple_of(4);
        let real = (sx * sy) as usize;
        let mut offsets = Vec::with_capacity((TILE * TILE) as usize * per);
        let mut times = Vec::with_capacity((TILE * TILE) as usize * per);
        let mut order: Vec<u32> = Vec::with_capacity(real);
        let mut by_time = vec![0u32; (TILE * TILE) as usize * real];
        let mut lens = Vec::with_capacity(if dof { (TILE * TILE) as usize * per } else { 0 });
        let mut by_lens = vec![
            0u32;
            if dof {
                (TILE * TILE) as usize * real
            } else {
                0
            }
        ];
        let lens_cells: Vec<[f32; 4]> = if dof {
            (0..real as u32)
                .map(|o| lens_cell(o % sx, o / sx, sx, sy))
                .collect()
        } else {
            Vec::new()
        };
        for ty in 0..TILE {
            for tx in 0..TILE {
                // A shuffle of the time strata (Fisher–Yates on the hash).
                order.clear();
                order.extend(0..real as u32);
                for i in (1..real).rev() {
                    let h = hash01(tx as u32 ^ 0x5bd1_e995, ty as u32, i as u32);
                    let j = ((h * (i + 1) as f32) as usize).min(i);
                    order.swap(i, j);
                }
                let tile = (ty * TILE + tx) as usize;
                for (k, &o) in order.iter().enumerate() {
                    by_time[tile * real + o as usize] = k as u32;
                }
                if dof {
                    // Lens strata: the sx × sy grid again, in another order
                    // (the time order reversed and rotated).
                    for k in 0..per {
                        let Some(&o) = (k < real)
                            .then(|| order[(real - 1 - k + real / 2) % real])
                            .as_ref()
                        else {
                            lens.push([0.0, 0.0]);
                            continue;
                        };
                        by_lens[tile * real + o as usize] = k as u32;
                        let (i, j) = (o % sx, o / sx);
                        let ju = hash01(tx as u32, ty as u32, (k as u32) * 2 + 0x2000_0000);
                        let jv = hash01(tx as u32, ty as u32, (k as u32) * 2 + 0x2000_0001);
                        lens.push(concentric_disk(
                            (i as f32 + ju) / sx as f32,
                            (j as f32 + jv) / sy as f32,
                        ));
                    }
                }
                for k in 0..per {
                    let tj = hash01(tx as u32, ty as u32, (k as u32) * 2 + 0x4000_0000);
                    let f = match order.get(k) {
                        Some(&o) => (o as f32 + tj) / real as f32,
                        None => 0.0,
                    };
                    times.push(shutter.0 + (shutter.1 - shutter.0) * f);
                }
                for k in 0..per as u32 {
                    let (i, j) = (k % sx, k / sx);
                    if j >= sy {
                        offsets.push([f32::NAN; 2]);
                        continue;
                    }
                    let jx = hash01(tx as u32, ty as u32, k * 2);
                    let jy = hash01(tx as u32, ty as u32, k * 2 + 1);
                    offsets.push([(i as f32 + jx) / sx as f32, (j as f32 + jy) / sy as f32]);
                }
            }
        }
        let mut pattern = Pattern {
            sx,
            sy,
            filter,
            rx,
            ry,
            per,
            offsets,
            times,
            by_time,
            lens,
            by_lens,
            lens_cells,
            shutter,
            weights: Vec::new(),
        };
        let size = pattern.offsets.len() * pattern.reach();
        if size <= MAX_TABLE {
            let mut weights = vec![0.0; size];
            for t in 0..(TILE * TILE) as usize {
                let block = pattern.reach() * per;
                pattern.pixel_weights(t, &mut weights[t * block..(t + 1) * block]);
            }
            pattern.weights = weights;
        }
        pattern
    }

    /// How many pixels beyond a pixel its samples reach.
    pub fn radius(&self) -> (i32, i32) {
        (self.rx, self.ry)
    }

    /// How many pixels the samples of one pixel reach.
    fn reach(&self) -> usize {
        ((2 * self.rx + 1) * (2 * self.ry + 1)) as usize
    }

    /// The weights of tile pixel `t`'s samples for each pixel they reach
    /// (dy, dx from -r to r; strata innermost).
    fn pixel_weights(&self, t: usize, out: &mut [f32]) {
        let offsets = &self.offsets[t * self.per..(t + 1) * self.per];
        let mut k = 0;
        for dy in -self.ry..=self.ry {
            for dx in -self.rx..=self.rx {
                // The sample sits `dx` pixels right of the pixel it is
                // weighed for.
                for o in offsets {
                    out[k] = if o[0].is_nan() {
                        0.0
                    } else {
                        self.filter
                            .weight(o[0] - 0.5 + dx as f32, o[1] - 0.5 + dy as f32)
                    };
                    k += 1;
                }
            }
        }
    }

    fn tile_index(px: i32, py: i32) -> usize {
        (py.rem_euclid(TILE) * TILE + px.rem_euclid(TILE)) as usize
    }
}

/// A shaded grid ready for sampling: with the raster bound of each row of
/// micropolygons, so that a bucket skips the rows it cannot see.
pub struct SampledGrid {
    pub grid: ShadedGrid,
    /// Per row of micropolygons: x min, x max, y min, y max.
    rows: Vec<[f32; 4]>,
    /// Every point is opaque.
    opaque: bool,
}

impl SampledGrid {
    pub fn new(grid: ShadedGrid) -> SampledGrid {
        let (nu, nv) = (grid.nu, grid.nv);
        let point_rows: Vec<[f32; 4]> = (0..nv)
            .map(|j| {
                let mut b = [
                    f32::INFINITY,
                    f32::NEG_INFINITY,
                    f32::INFINITY,
                    f32::NEG_INFINITY,
                ];
                let close = grid.raster_close.get(j * nu..(j + 1) * nu).unwrap_or(&[]);
                for p in grid.raster[j * nu..(j + 1) * nu].iter().chain(close) {
                    let c = Lens::reach(grid.lens, p[2]);
                    b = [
                        b[0].min(p[0] - c[0]),
                        b[1].max(p[0] + c[0]),
                        b[2].min(p[1] - c[1]),
                        b[3].max(p[1] + c[1]),
                    ];
                }
                b
            })
            .collect();
        let rows = point_rows
            .windows(2)
            .map(|w| {
                [
                    w[0][0].min(w[1][0]),
                    w[0][1].max(w[1][1]),
                    w[0][2].min(w[1][2]),
                    w[0][3].max(w[1][3]),
                ]
            })
            .collect();
        let opaque = grid.opacity.iter().all(|o| o.iter().all(|&c| c >= OPAQUE));
        SampledGrid { grid, rows, opaque }
    }
}

/// The samples of a rectangle of pixels (reused from bucket to bucket).
pub struct Samples {
    /// Pixel rectangle: x0, y0 (inclusive), width, height.
    pub x0: i32,
    pub y0: i32,
    pub w: i32,
    pub h: i32,
    per: usize,
    /// Per sample (pixel by pixel, row by row, strata within a pixel): the
    /// position, the depth of the nearest opaque surface, what it sees.
    xs: Vec<f32>,
    ys: Vec<f32>,
    /// Per sample: the shutter time (for moving grids).
    ts: Vec<f32>,
    /// Per pixel and time stratum: which of the pixel's samples has it.
    by_time: Vec<u32>,
    /// Per sample, with depth of field: its point on the unit lens disk.
    lens: Vec<[f32; 2]>,
    /// Per pixel and lens stratum: which of the pixel's samples has it.
    by_lens: Vec<u32>,
    lens_cells: Vec<[f32; 4]>,
    /// Real (unpadded) strata per pixel, and the shutter.
    real: usize,
    shutter: (f32, f32),
    zs: Vec<f32>,
    surfaces: Vec<Surface>,
    /// Per sample: the grid (by `stamp`) that added its latest fragment.
    stamps: Vec<u32>,
    /// Counts the grids sampled since the last reset.
    stamp: u32,
    transparent: Vec<Fragment>,
    /// Each sample's composited red, green, blue and alpha.
    resolved: [Vec<f32>; 4],
    /// Per filtered pixel: weighted sums of the channels and the weights.
    sums: Vec<[F4; 5]>,
    /// Filter weights of one sample pixel, when the pattern has no table.
    weights: Vec<f32>,
    scratch: Vec<Fragment>,
}

impl Samples {
    pub fn new() -> Samples {
        Samples {
            x0: 0,
            y0: 0,
            w: 0,
            h: 0,
            per: 1,
            xs: Vec::new(),
            ys: Vec::new(),
            ts: Vec::new(),
            by_time: Vec::new(),
            lens: Vec::new(),
            by_lens: Vec::new(),
            lens_cells: Vec::new(),
            real: 1,
            shutter: (0.0, 0.0),
            zs: Vec::new(),
            surfaces: Vec::new(),
            stamps: Vec::new(),
            stamp: 0,
            transparent: Vec::new(),
            resolved: Default::default(),
            sums: Vec::new(),
            weights: Vec::new(),
            scratch: Vec::new(),
        }
    }

    /// Starts over on the pixels (x0, y0, w, h), with nothing visible.
    pub fn reset(&mut self, x0: i32, y0: i32, w: i32, h: i32, pattern: &Pattern) {
        let (w, h) = (w.max(0), h.max(0));
        (self.x0, self.y0, self.w, self.h) = (x0, y0, w, h);
        self.per = pattern.per;
        self.xs.clear();
        self.ys.clear();
        self.ts.clear();
        self.by_time.clear();
        self.lens.clear();
        self.by_lens.clear();
        self.lens_cells.clone_from(&pattern.lens_cells);
        self.real = (pattern.sx * pattern.sy) as usize;
        self.shutter = pattern.shutter;
        let timed = self.shutter.1 > self.shutter.0;
        self.transparent.clear();
        for py in y0..y0 + h {
            for px in x0..x0 + w {
                let t = Pattern::tile_index(px, py) * self.per;
                for o in &pattern.offsets[t..t + self.per] {
                    self.xs.push(px as f32 + o[0]);
                    self.ys.push(py as f32 + o[1]);
                }
                if !pattern.lens.is_empty() {
                    self.lens.extend_from_slice(&pattern.lens[t..t + self.per]);
                    let tile = Pattern::tile_index(px, py) * self.real;
                    self.by_lens
                        .extend_from_slice(&pattern.by_lens[tile..tile + self.real]);
                }
                // Times matter only with an open shutter.
                if timed {
                    self.ts.extend_from_slice(&pattern.times[t..t + self.per]);
                    let tile = Pattern::tile_index(px, py) * self.real;
                    self.by_time
                        .extend_from_slice(&pattern.by_time[tile..tile + self.real]);
                }
            }
        }
        let n = self.xs.len();
        self.stamps.clear();
        self.stamps.resize(n, 0);
        self.stamp = 0;
        self.zs.clear();
        self.zs.resize(n, f32::INFINITY);
        self.surfaces.clear();
        self.surfaces.resize(
            n,
            Surface {
                color: [0.0; 3],
                frags: 0,
            },
        );
    }

    fn index(&self, px: i32, py: i32) -> usize {
        (((py - self.y0) * self.w + (px - self.x0)) as usize) * self.per
    }

    /// Samples every micropolygon of a grid that can reach these samples.
    pub fn add_grid(&mut self, sg: &SampledGrid, near: f32) {
        self.stamp += 1;
        let g = &sg.grid;
        let nu = g.nu;
        let (bx0, by0) = (self.x0 as f32, self.y0 as f32);
        let (bx1, by1) = ((self.x0 + self.w) as f32, (self.y0 + self.h) as f32);
        for (j, r) in sg.rows.iter().enumerate() {
            if r[1] < bx0 || r[0] > bx1 || r[3] < by0 || r[2] > by1 {
                continue;
            }
            for i in 0..nu.saturating_sub(1) {
                let ids = [
                    j * nu + i,
                    j * nu + i + 1,
                    (j + 1) * nu + i,
                    (j + 1) * nu + i + 1,
                ];
                if !g.raster_close.is_empty() {
                    if ids.iter().any(|&k| g.raster_close[k][2] < near) {
                        continue;
                    }
                    if (!g.two_sided && !ids.iter().any(|&k| g.front[k]))
                        || ids.iter().any(|&k| g.raster[k][2] < near)
                    {
                        continue;
                    }
                    self.moving_quad(g, ids, sg.opaque);
                    continue;
                }
                let xs = ids.map(|k| g.raster[k][0]);
                if xs.iter().all(|&x| x < bx0) || xs.iter().all(|&x| x > bx1) {
                    continue;
                }
                if !g.two_sided && !ids.iter().any(|&k| g.front[k]) {
                    continue;
                }
                if ids.iter().any(|&k| g.raster[k][2] < near) {
                    continue;
                }
                self.quad(g, ids, sg.opaque);
            }
        }
    }

    /// Samples the micropolygon with corners `ids` (0, 1 along u; 2, 3 the
    /// next row) as the two triangles 0-1-3 and 0-3-2.
    fn quad(&mut self, g: &ShadedGrid, ids: [usize; 4], opaque: bool) {
        let p = ids.map(|k| g.raster[k]);
        let xmin = p[0][0].min(p[1][0]).min(p[2][0]).min(p[3][0]);
        let xmax = p[0][0].max(p[1][0]).max(p[2][0]).max(p[3][0]);
        let ymin = p[0][1].min(p[1][1]).min(p[2][1]).min(p[3][1]);
        let ymax = p[0][1].max(p[1][1]).max(p[2][1]).max(p[3][1]);
        if !(xmin.is_finite() && xmax.is_finite() && ymin.is_finite() && ymax.is_finite()) {
            return;
        }
        let px0 = floor_i(xmin).max(self.x0);
        let px1 = floor_i(xmax).min(self.x0 + self.w - 1);
        let py0 = floor_i(ymin).max(self.y0);
        let py1 = floor_i(ymax).min(self.y0 + self.h - 1);
        if px0 > px1 || py0 > py1 {
            return;
        }
        let tris = [Edges::new(p[0], p[1], p[3]), Edges::new(p[0], p[3], p[2])];
        if tris[0].is_none() && tris[1].is_none() {
            return;
        }
        let corners = [[ids[0], ids[1], ids[3]], [ids[0], ids[3], ids[2]]];
        let flat = (!g.smooth).then_some(ids[0]);
        for py in py0..=py1 {
            // The samples of pixels px0..=px1 of this row lie together.
            let (start, end) = (self.index(px0, py), self.index(px1 + 1, py));
            let mut s = start;
            while s < end {
                // Rows hold whole pixels, padded to fours.
                let x = load4(&self.xs, s);
                let y = load4(&self.ys, s);
                let zs = load4(&self.zs, s);
                let mut hits = 0;
                for e in tris.iter().flatten() {
                    hits |= e.covers(x, y, zs).to_bitmask();
                }
                let mut bits = hits;
                while bits != 0 {
                    let k = bits.trailing_zeros() as usize;
                    bits &= bits - 1;
                    self.hit(g, s + k, &tris, &corners, flat, opaque);
                }
                s += 4;
            }
        }
    }

    /// Samples a micropolygon of a moving grid: each sample sees its
    /// corners where they are at the sample's time (linearly between the
    /// grid's open and close positions). The motion is cut into time
    /// slices about a micropolygon's size long, each with its own bound,
    /// so that the cost does not grow with the length of the path; within
    /// a slice, samples are tested one at a time (only moving grids pay).
    fn moving_quad(&mut self, g: &ShadedGrid, ids: [usize; 4], opaque: bool) {
        let fraction = |t: f32| g.motion.map_or(0.0, |m| m.fraction(t));
        let (t0, t1) = g.motion.map_or((0.0, 1.0), |m| (m.t0, m.t1));
        let (p, q) = (ids.map(|k| g.raster[k]), ids.map(|k| g.raster_close[k]));
        let at = |k: usize, f: f32| -> [f32; 3] {
            std::array::from_fn(|c| p[k][c] + f * (q[k][c] - p[k][c]))
        };
        let size = (0..4)
            .flat_map(|a| (0..4).map(move |b| (a, b)))
            .map(|(a, b)| (p[a][0] - p[b][0]).abs().max((p[a][1] - p[b][1]).abs()))
            .fold(1.0f32, f32::max);
        let travel = (0..4)
            .map(|k| (q[k][0] - p[k][0]).abs().max((q[k][1] - p[k][1]).abs()))
            .fold(0.0f32, f32::max);
        // The whole path (and blur) against this rectangle first.
        let blur = p
            .iter()
            .chain(q.iter())
            .map(|v| Lens::reach(g.lens, v[2]))
            .fold([0.0f32; 2], |a, c| [a[0].max(c[0]), a[1].max(c[1])]);
        let path = || p.iter().chain(q.iter());
        let (bx0, by0) = (self.x0 as f32 - blur[0], self.y0 as f32 - blur[1]);
        let (bx1, by1) = (
            (self.x0 + self.w) as f32 + blur[0],
            (self.y0 + self.h) as f32 + blur[1],
        );
        if path().all(|v| v[0] < bx0)
            || path().all(|v| v[0] > bx1)
            || path().all(|v| v[1] < by0)
            || path().all(|v| v[1] > by1)
        {
            return;
        }
        let slices = ((travel / size).ceil() as usize).clamp(1, 256);
        let corners = [[ids[0], ids[1], ids[3]], [ids[0], ids[3], ids[2]]];
        let flat = (!g.smooth).then_some(ids[0]);
        // With depth of field, the lens is cut into its strata: for each,
        // the corners move over a small part of their circle of confusion,
        // and each pixel has one sample there. Without, one cell that
        // moves nothing, and the time strata of the slice.
        let dof = g.lens.is_some() && !self.by_lens.is_empty();
        // Taken out for the loop (hits write to the samples).
        let taken = if dof {
            std::mem::take(&mut self.lens_cells)
        } else {
            Vec::new()
        };
        let one = [[0.0f32; 4]];
        let cells: &[[f32; 4]] = if dof { &taken } else { &one };
        let lens_of = |z: f32| g.lens.map_or([0.0; 2], |l| l.spread(z));
        for k in 0..slices {
            let (f0, f1) = (k as f32 / slices as f32, (k + 1) as f32 / slices as f32);
            let ends = [f0, f1].map(|f| [0, 1, 2, 3].map(|c| at(c, f)));
            // The time strata that can fall in this slice (the first and
            // last slices also take the times before and after the motion).
            let (lo, hi) = self.strata_between(
                if k == 0 {
                    f32::NEG_INFINITY
                } else {
                    t0 + f0 * (t1 - t0)
                },
                if k + 1 == slices {
                    f32::INFINITY
                } else {
                    t0 + f1 * (t1 - t0)
                },
            );
            for (li, cell) in cells.iter().enumerate() {
                // The corners' reach through this lens cell: x moves by
                // kx·lu·b with lu in [cell[0], cell[1]], b = 1/fd − 1/z.
                let (mut xmin, mut xmax) = (f32::INFINITY, f32::NEG_INFINITY);
                let (mut ymin, mut ymax) = (f32::INFINITY, f32::NEG_INFINITY);
                for v in ends.iter().flatten() {
                    let [sx, sy] = lens_of(v[2]);
                    let (dx0, dx1) = (sx * cell[0], sx * cell[1]);
                    let (dy0, dy1) = (sy * cell[2], sy * cell[3]);
                    xmin = xmin.min(v[0] + dx0.min(dx1));
                    xmax = xmax.max(v[0] + dx0.max(dx1));
                    ymin = ymin.min(v[1] + dy0.min(dy1));
                    ymax = ymax.max(v[1] + dy0.max(dy1));
                }
                let px0 = floor_i(xmin).max(self.x0);
                let px1 = floor_i(xmax).min(self.x0 + self.w - 1);
                let py0 = floor_i(ymin).max(self.y0);
                let py1 = floor_i(ymax).min(self.y0 + self.h - 1);
                if px0 > px1 || py0 > py1 {
                    continue;
                }
                for py in py0..=py1 {
                    for px in px0..=px1 {
                        let base = self.index(px, py);
                        let pixel = base / self.per * self.real;
                        let (from, to) = if dof { (li, li) } else { (lo, hi) };
                        for m in from..=to {
                            let s = if dof {
                                base + self.by_lens[pixel + m] as usize
                            } else {
                                // A closed shutter: strata are samples.
                                self.by_time
                                    .get(pixel + m)
                                    .map_or(base + m, |&k| base + k as usize)
                            };
                            let f = fraction(self.ts.get(s).copied().unwrap_or(self.shutter.0));
                            if ((f * slices as f32) as usize).min(slices - 1) != k {
                                continue;
                            }
                            // Where the corner is at this sample's time,
                            // seen through this sample's point of the lens.
                            let lens = self.lens.get(s).copied().unwrap_or([0.0; 2]);
                            let seen = |c: usize| -> [f32; 3] {
                                let v = at(c, f);
                                if !dof {
                                    return v;
                                }
                                let [sx, sy] = lens_of(v[2]);
                                [v[0] + sx * lens[0], v[1] + sy * lens[1], v[2]]
                            };
                            let tris = [
                                Edges::new(seen(0), seen(1), seen(3)),
                                Edges::new(seen(0), seen(3), seen(2)),
                            ];
                            self.hit(g, s, &tris, &corners, flat, opaque);
                        }
                    }
                }
            }
        }
        if dof {
            self.lens_cells = taken;
        }
    }

    /// The range of time strata (of a pixel's `real`) whose times may lie
    /// between shutter times `a` and `b` (either order).
    fn strata_between(&self, a: f32, b: f32) -> (usize, usize) {
        let (s0, s1) = self.shutter;
        let n = self.real;
        if s1 - s0 <= 0.0 || !(s1 - s0).is_finite() {
            return (0, n - 1);
        }
        let stratum = |t: f32| {
            let u = ((t - s0) / (s1 - s0)).clamp(0.0, 1.0);
            ((u * n as f32) as usize).min(n - 1)
        };
        (stratum(a.min(b)), stratum(a.max(b)))
    }

    /// Records the surface at sample `s`, which lies in one of the
    /// triangles `tris` (the first that holds it, so that a sample on the
    /// shared edge counts once) in front of what the sample had.
    fn hit(
        &mut self,
        g: &ShadedGrid,
        s: usize,
        tris: &[Option<Edges>; 2],
        corners: &[[usize; 3]; 2],
        flat: Option<usize>,
        opaque: bool,
    ) {
        let (x, y) = (self.xs[s], self.ys[s]);
        for (tri, t) in tris.iter().zip(corners) {
            let Some(e) = tri else { continue };
            let Some((w0, w1, w2)) = e.weights(x, y) else {
                continue;
            };
            let z = e.depth(x, y);
            if z >= self.zs[s] {
                return;
            }
            let mix = |v: &[[f32; 3]]| -> [f32; 3] {
                match flat {
                    Some(k) => v[k],
                    None => {
                        std::array::from_fn(|c| w0 * v[t[0]][c] + w1 * v[t[1]][c] + w2 * v[t[2]][c])
                    }
                }
            };
            let color = mix(&g.color);
            let opacity = if opaque { [1.0; 3] } else { mix(&g.opacity) };
            if opacity.iter().all(|&o| o >= OPAQUE) {
                self.zs[s] = z;
                self.surfaces[s].color = color;
            } else {
                let next = self.surfaces[s].frags;
                // A sample on (or, within the crack tolerance, near) the
                // edge between two micropolygons of the same grid is in
                // both: the surface must count once.
                if next != 0 && self.stamps[s] == self.stamp {
                    let last = &self.transparent[next as usize - 1];
                    if (last.z - z).abs() <= 1e-4 * z.abs().max(1e-6) {
                        return;
                    }
                }
                self.stamps[s] = self.stamp;
                self.transparent.push(Fragment {
                    z,
                    color,
                    opacity,
                    next,
                });
                self.surfaces[s].frags = self.transparent.len() as u32;
            }
            return;
        }
    }

    /// The composited color and alpha of sample `s`.
    fn resolve(&mut self, s: usize) -> [f32; 4] {
        let smp = self.surfaces[s];
        let z = self.zs[s];
        let hit = z.is_finite();
        if smp.frags == 0 {
            return if hit {
                [smp.color[0], smp.color[1], smp.color[2], 1.0]
            } else {
                [0.0; 4]
            };
        }
        self.scratch.clear();
        let mut f = smp.frags;
        while f != 0 {
            let frag = self.transparent[f as usize - 1];
            if frag.z < z {
                self.scratch.push(frag);
            }
            f = frag.next;
        }
        // Ties keep the order of arrival (a stable sort), so the result
        // does not depend on the sorting algorithm.
        self.scratch.sort_by(|a, b| a.z.total_cmp(&b.z));
        let mut out = [0.0f32; 3];
        let mut trans = [1.0f32; 3];
        for fr in self.scratch.iter() {
            for c in 0..3 {
                out[c] += trans[c] * fr.color[c];
                trans[c] *= 1.0 - fr.opacity[c].clamp(0.0, 1.0);
            }
        }
        if hit {
            for c in 0..3 {
                out[c] += trans[c] * smp.color[c];
                trans[c] = 0.0;
            }
        }
        let alpha = 1.0 - (trans[0] + trans[1] + trans[2]) / 3.0;
        [out[0], out[1], out[2], alpha]
    }

    /// The depth of the nearest opaque surface over each pixel of `rect`
    /// (x0, y0, w, h): the least of its samples' (infinity where none is
    /// covered), as shadow maps want, in `out[..][0]`. Transparent surfaces
    /// cast no shadow.
    pub fn nearest_depth(&self, rect: (i32, i32, i32, i32), out: &mut Vec<[f32; 4]>) {
        out.clear();
        for py in rect.1..rect.1 + rect.3 {
            for px in rect.0..rect.0 + rect.2 {
                let base = self.index(px, py);
                let z = self.zs[base..base + self.per]
                    .iter()
                    .fold(f32::INFINITY, |a, &b| a.min(b));
                out.push([z, 0.0, 0.0, 0.0]);
            }
        }
    }

    /// Filters the samples into the pixels of `rect` (x0, y0, w, h), which
    /// must lie inside the sampled rectangle less the filter's radius,
    /// writing them to `out` row by row.
    pub fn filter(
        &mut self,
        rect: (i32, i32, i32, i32),
        pattern: &Pattern,
        out: &mut Vec<[f32; 4]>,
    ) {
        let (rx, ry) = pattern.radius();
        let per = self.per;
        let reach = pattern.reach();
        // Resolve each sample once, into one array per channel.
        let mut resolved = std::mem::take(&mut self.resolved);
        for ch in resolved.iter_mut() {
            ch.clear();
        }
        for s in 0..self.xs.len() {
            let v = self.resolve(s);
            for c in 0..4 {
                resolved[c].push(v[c]);
            }
        }
        // Each sample pixel adds its samples, weighted, to the pixels of
        // `rect` it reaches: sums of the four channels and of the weights.
        let (rw, rh) = (rect.2.max(0) as usize, rect.3.max(0) as usize);
        let mut acc = std::mem::take(&mut self.sums);
        acc.clear();
        acc.resize(rw * rh, [F4::splat(0.0); 5]);
        let mut computed = std::mem::take(&mut self.weights);
        for qy in self.y0..self.y0 + self.h {
            for qx in self.x0..self.x0 + self.w {
                let base = self.index(qx, qy);
                let tile = Pattern::tile_index(qx, qy);
                let weights = if pattern.weights.is_empty() {
                    computed.resize(reach * per, 0.0);
                    pattern.pixel_weights(tile, &mut computed);
                    &computed[..]
                } else {
                    &pattern.weights[tile * reach * per..(tile + 1) * reach * per]
                };
                for k in (0..per).step_by(4) {
                    let v = [0, 1, 2, 3].map(|c| load4(&resolved[c], base + k));
                    let mut reached = 0;
                    for dy in -ry..=ry {
                        let py = qy - dy - rect.1;
                        for dx in -rx..=rx {
                            let px = qx - dx - rect.0;
                            let w = load4(weights, reached * per + k);
                            reached += 1;
                            if py < 0 || px < 0 || py >= rh as i32 || px >= rw as i32 {
                                continue;
                            }
                            let a = &mut acc[py as usize * rw + px as usize];
                            for c in 0..4 {
                                a[c] += w * v[c];
                            }
                            a[4] += w;
                        }
                    }
                }
            }
        }
        out.clear();
        out.extend(acc.iter().map(|a| {
            let wsum = a[4].reduce_add();
            if wsum != 0.0 {
                [0, 1, 2, 3].map(|c| a[c].reduce_add() / wsum)
            } else {
                [0.0; 4]
            }
        }));
        self.resolved = resolved;
        self.sums = acc;
        self.weights = computed;
    }
}

/// The bound on the lens disk of stratum (i, j) of an sx × sy grid under
/// [`concentric_disk`]: its image's extremes over a fine sampling of the
/// cell, padded for what falls between.
fn lens_cell(i: u32, j: u32, sx: u32, sy: u32) -> [f32; 4] {
    let mut b = [
        f32::INFINITY,
        f32::NEG_INFINITY,
        f32::INFINITY,
        f32::NEG_INFINITY,
    ];
    const N: u32 = 8;
    for a in 0..=N {
        for c in 0..=N {
            let u = (i as f32 + a as f32 / N as f32) / sx as f32;
            let v = (j as f32 + c as f32 / N as f32) / sy as f32;
            let [x, y] = concentric_disk(u, v);
            b = [b[0].min(x), b[1].max(x), b[2].min(y), b[3].max(y)];
        }
    }
    let pad = 0.02;
    [b[0] - pad, b[1] + pad, b[2] - pad, b[3] + pad]
}

/// Maps the unit square onto the unit disk keeping strata compact
/// (Shirley and Chiu's concentric mapping).
fn concentric_disk(u: f32, v: f32) -> [f32; 2] {
    let (a, b) = (2.0 * u - 1.0, 2.0 * v - 1.0);
    if a == 0.0 && b == 0.0 {
        return [0.0, 0.0];
    }
    let (r, phi) = if a.abs() > b.abs() {
        (a, std::f32::consts::FRAC_PI_4 * (b / a))
    } else {
        (
            b,
            std::f32::consts::FRAC_PI_2 - std::f32::consts::FRAC_PI_4 * (a / b),
        )
    };
    [r * phi.cos(), r * phi.sin()]
}

/// Four floats from `v[k..k + 4]`.
#[inline(always)]
fn load4(v: &[f32], k: usize) -> F4 {
    // One bounds check for the four.
    let q = &v[k..k + 4];
    F4::new([q[0], q[1], q[2], q[3]])
}

impl Default for Samples {
    fn default() -> Samples {
        Samples::new()
    }
}

/// How far outside a triangle (in barycentric units, about pixels for
/// micropolygons) a sample still counts as covered: neighbouring grids
/// diced at different rates meet at T-junctions whose points do not quite
/// line up, and rounding leaves hairline cracks that would let samples
/// through.
const EDGE_EPS: f32 = 2e-3;

/// Opacity at or above this counts as opaque.
const OPAQUE: f32 = 0.999;

/// A triangle's barycentric coordinates and depth as linear functions of
/// the raster position (x, y) relative to the triangle's first corner.
struct Edges {
    ox: f32,
    oy: f32,
    /// w0 = a0 x + b0 y + c0, w1 = a1 x + b1 y; w2 = 1 - w0 - w1.
    a0: f32,
    b0: f32,
    c0: f32,
    a1: f32,
    b1: f32,
    /// z = w0 z0 + w1 z1 + w2 z2, as az x + bz y + cz.
    az: f32,
    bz: f32,
    cz: f32,
}

impl Edges {
    /// `None` for a triangle without area.
    fn new(p0: [f32; 3], p1: [f32; 3], p2: [f32; 3]) -> Option<Edges> {
        // Work relative to the first corner: raster coordinates run to
        // thousands, and products of them would lose the bits that decide
        // which side of an edge a sample is on.
        let (ox, oy) = (p0[0], p0[1]);
        let q1 = [p1[0] - ox, p1[1] - oy];
        let q2 = [p2[0] - ox, p2[1] - oy];
        let area = q1[0] * q2[1] - q2[0] * q1[1];
        if area.abs() < 1e-12 || !area.is_finite() {
            return None;
        }
        let inv = 1.0 / area;
        // w0 = ((q1 - s) × (q2 - s)) / area, w1 = ((q2 - s) × (0 - s)) / area,
        // expanded in s = (x, y) relative to the first corner.
        let a0 = (q1[1] - q2[1]) * inv;
        let b0 = (q2[0] - q1[0]) * inv;
        let c0 = (q1[0] * q2[1] - q2[0] * q1[1]) * inv;
        let a1 = q2[1] * inv;
        let b1 = -q2[0] * inv;
        let (d0, d1) = (p0[2] - p2[2], p1[2] - p2[2]);
        Some(Edges {
            ox,
            oy,
            a0,
            b0,
            c0,
            a1,
            b1,
            az: a0 * d0 + a1 * d1,
            bz: b0 * d0 + b1 * d1,
            cz: c0 * d0 + p2[2],
        })
    }

    /// The barycentric coordinates of (x, y), if it lies inside (the
    /// triangle's winding does not matter).
    #[inline]
    fn weights(&self, x: f32, y: f32) -> Option<(f32, f32, f32)> {
        let (x, y) = (x - self.ox, y - self.oy);
        let w0 = self.a0 * x + self.b0 * y + self.c0;
        let w1 = self.a1 * x + self.b1 * y;
        let w2 = 1.0 - w0 - w1;
        (w0 >= -EDGE_EPS && w1 >= -EDGE_EPS && w2 >= -EDGE_EPS).then_some((w0, w1, w2))
    }

    #[inline]
    fn depth(&self, x: f32, y: f32) -> f32 {
        self.az * (x - self.ox) + self.bz * (y - self.oy) + self.cz
    }

    /// A mask of the four samples (x, y) inside the triangle and nearer
    /// than `z`.
    #[inline]
    fn covers(&self, x: F4, y: F4, z: F4) -> F4 {
        let zero = F4::splat(-EDGE_EPS);
        let (x, y) = (x - F4::splat(self.ox), y - F4::splat(self.oy));
        let w0 = F4::splat(self.a0) * x + F4::splat(self.b0) * y + F4::splat(self.c0);
        let w1 = F4::splat(self.a1) * x + F4::splat(self.b1) * y;
        let w2 = F4::splat(1.0) - w0 - w1;
        let d = F4::splat(self.az) * x + F4::splat(self.bz) * y + F4::splat(self.cz);
        w0.simd_ge(zero) & w1.simd_ge(zero) & w2.simd_ge(zero) & d.simd_lt(z)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::options::FilterKind;

    #[test]
    fn floor_matches_std() {
        for x in [-2.5f32, -1.0, -0.2, 0.0, 0.3, 1.0, 7.9, -7.9, 1e6, -1e6] {
            assert_eq!(floor_i(x), x.floor() as i32, "{x}");
        }
    }

    #[test]
    fn barycentric_weights() {
        let e = Edges::new([0.0, 0.0, 0.0], [4.0, 0.0, 0.0], [0.0, 4.0, 0.0]).unwrap();
        let (w0, w1, w2) = e.weights(1.0, 1.0).unwrap();
        assert!((w0 - 0.5).abs() < 1e-6 && (w1 - 0.25).abs() < 1e-6 && (w2 - 0.25).abs() < 1e-6);
        assert!(e.weights(3.0, 3.0).is_none());
        // Either winding.
        let f = Edges::new([0.0, 0.0, 0.0], [0.0, 4.0, 0.0], [4.0, 0.0, 0.0]).unwrap();
        assert!(f.weights(1.0, 1.0).is_some());
        assert!(Edges::new([0.0; 3], [1.0, 1.0, 0.0], [2.0, 2.0, 0.0]).is_none());
        // Depth is the barycentric mix of the corners' depths.
        let d = Edges::new([0.0, 0.0, 1.0], [4.0, 0.0, 3.0], [0.0, 4.0, 5.0]).unwrap();
        let (w0, w1, w2) = d.weights(1.0, 2.0).unwrap();
        assert!((d.depth(1.0, 2.0) - (w0 + 3.0 * w1 + 5.0 * w2)).abs() < 1e-5);
    }

    #[test]
    fn table_weights_match_the_filter() {
        let filter = Filter {
            kind: FilterKind::Gaussian,
            xwidth: 2.0,
            ywidth: 2.0,
        };
        let p = Pattern::new(2, 2, filter, (0.0, 0.0), false);
        assert!(!p.weights.is_empty());
        assert_eq!(p.per, 4);
        let mut s = Samples::new();
        s.reset(3, 5, 3, 3, &p);
        // The sample's weight for the pixel (4, 6) at the centre.
        for n in 0..s.xs.len() {
            let pixel = n / 4;
            let (qx, qy) = (3 + (pixel % 3) as i32, 5 + (pixel / 3) as i32);
            let k = n % 4;
            let reached = ((qy - 6 + 1) * 3 + (qx - 4 + 1)) as usize;
            let w = p.weights[(Pattern::tile_index(qx, qy) * 9 + reached) * 4 + k];
            let direct = filter.weight(s.xs[n] - 4.5, s.ys[n] - 6.5);
            assert!((w - direct).abs() < 1e-6, "{w} {direct}");
        }
    }
}
