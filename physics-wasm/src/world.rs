//! Worlds as data (`worlds/*.json`, the format in `worlds/README.md`): the static pieces a
//! character stands on — the ground (with gaps), boxes, a flight of steps, ramps — each surface
//! with its own friction.
//!
//! Every piece becomes a convex *solid*: an intersection of half-planes, one per face, each face
//! a line with its outward unit normal n, its tangent t = (n.y, −n.x) and its offset c = n·x on
//! the line. A point x is inside a solid when every face's depth c − n·x is positive. The ground
//! and a gap's pit are solids with unbounded faces; a box, a step or a ramp is a polygon.
//!
//! A face hidden by another solid (a box's bottom on the ground, the riser between two steps
//! under the higher one) is *buried*: it still bounds its solid, but no point is pushed out
//! through it (a point there is pushed out of the top instead, where the surface continues).
//!
//! Contact (`touch`): a point inside solids touches the unburied face it crossed last (nearest, for
//! a point at rest), over all the solids it is inside; it keeps the face it touched the step before while that face is within
//! KEEP of the nearest, so a point near a corner does not flip between the top and the side and
//! lose its stick anchor each time. A world with nothing in it is today's flat ground exactly: one
//! solid y ≤ 0 whose face gives depth −y, tangent coordinate x, normal +Y, bit for bit.

use crate::hash::hash64;
use glam::DVec2;
use serde::{Deserialize, Serialize};

include!(concat!(env!("OUT_DIR"), "/worlds.rs"));

/// a point keeps the face it touched while that face is at most this much deeper than the nearest, m
const KEEP: f64 = 0.004;
/// the slowest entry `touch` tells faces apart by, m/s (slower, the nearest face is touched)
const ENTRY_SPEED: f64 = 0.05;
/// pieces leave the character's start clear: nothing within this of x = 0, m
pub const START_CLEAR: f64 = 0.25;
/// a world reaches this far from the start at most, m; pieces are at most this many
pub const MAX_EXTENT: f64 = 100.0;
pub const MAX_PIECES: usize = 32;
/// a gap's pit floor, when the world does not say, m below the ground
const PIT_DEPTH: f64 = 0.3;

/// One face of a solid: the half-plane n·x ≤ c.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Face {
    /// outward unit normal
    pub n: DVec2,
    /// tangent, (n.y, −n.x): +X on a level top
    pub t: DVec2,
    /// n·x for a point x on the face's line
    pub c: f64,
    /// friction coefficient; None is the character's own ground μ
    pub mu: Option<f64>,
    /// never touched: covered by another solid, it only bounds its own
    pub buried: bool,
}

impl Face {
    fn new(n: DVec2, on: DVec2, mu: Option<f64>) -> Face {
        Face { n, t: DVec2::new(n.y, -n.x), c: n.dot(on), mu, buried: false }
    }

    /// c − n·x: positive inside
    #[inline]
    pub fn depth(&self, x: DVec2) -> f64 {
        self.c - x.dot(self.n)
    }
}

/// A convex solid: its faces are `World::faces[first..first + count]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Solid {
    pub first: usize,
    pub count: usize,
}

/// What a penetrating point touches.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Touch {
    /// index into `World::faces`
    pub face: usize,
    /// how deep the point is below that face, m (> 0)
    pub depth: f64,
}

/// The outline the front end draws, in world metres.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Outline {
    pub id: String,
    pub description: String,
    /// ground level (y = 0) from..to, the gaps left out; ±MAX_EXTENT stands for no end
    pub ground: Vec<[f64; 2]>,
    /// a gap's pit: from, to, floor depth (m below the ground)
    pub pits: Vec<[f64; 3]>,
    /// each piece's polygon, counter-clockwise, and its μ (null: the character's)
    pub polygons: Vec<OutlinePolygon>,
}

#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct OutlinePolygon {
    pub kind: String,
    pub points: Vec<[f64; 2]>,
    pub mu: Option<f64>,
}

#[derive(Clone, Debug)]
pub struct World {
    pub id: String,
    /// 0 for the flat world (nothing in it), else a hash of everything that shapes contact
    pub identity: u64,
    pub faces: Vec<Face>,
    pub solids: Vec<Solid>,
    pub outline: Outline,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SpecWorld {
    id: String,
    #[serde(default)]
    description: String,
    #[serde(default)]
    ground: SpecGround,
    #[serde(default)]
    pieces: Vec<SpecPiece>,
}

#[derive(Deserialize, Default, Debug)]
#[serde(deny_unknown_fields)]
struct SpecGround {
    mu: Option<f64>,
    #[serde(default)]
    gaps: Vec<SpecGap>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct SpecGap {
    from: f64,
    to: f64,
    depth: Option<f64>,
}

/// One piece; which fields it takes depends on its kind (checked in `piece`, with the reason).
#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct SpecPiece {
    kind: String,
    from: Option<[f64; 2]>,
    to: Option<[f64; 2]>,
    at: Option<f64>,
    rise: Option<f64>,
    run: Option<f64>,
    count: Option<u32>,
    top: Option<f64>,
    mu: Option<f64>,
}

pub fn world_ids() -> Vec<String> {
    WORLDS.iter().map(|(n, _)| (*n).to_string()).collect()
}

pub fn world_json(id: &str) -> Result<&'static str, String> {
    WORLDS.iter().find(|(n, _)| *n == id).map(|(_, j)| *j).ok_or_else(|| format!("unknown world '{id}'; the worlds are: {}", world_ids().join(", ")))
}

/// An embedded world by id.
pub fn embedded(id: &str) -> Result<World, String> {
    parse(world_json(id)?)
}

/// The flat ground: y ≤ 0, nothing else.
pub fn flat() -> World {
    World::build("flat".into(), String::new(), None, &[], Vec::new(), 0)
}

fn number(what: &str, x: f64) -> Result<f64, String> {
    if !x.is_finite() || x.abs() > MAX_EXTENT {
        return Err(format!("{what} is {x}, not a finite number within ±{MAX_EXTENT} m"));
    }
    Ok(x)
}

fn mu(what: &str, m: Option<f64>) -> Result<Option<f64>, String> {
    match m {
        Some(m) if !(m.is_finite() && (0.0..=10.0).contains(&m)) => Err(format!("{what}.mu is {m}, not in [0, 10]")),
        _ => Ok(m),
    }
}

/// World JSON → World, every value checked; the error names the world and the field.
pub fn parse(text: &str) -> Result<World, String> {
    let w: SpecWorld = serde_json::from_str(text).map_err(|e| format!("world JSON: {e}"))?;
    let id_ok = !w.id.is_empty() && w.id.len() <= 40 && w.id.bytes().all(|b| b.is_ascii_lowercase() || b.is_ascii_digit() || b == b'-');
    if !id_ok {
        return Err(format!("world id {:?} must be 1 to 40 of a-z, 0-9 and '-'", w.id));
    }
    let err = |e: String| format!("world '{}': {e}", w.id);
    let ground_mu = mu("ground", w.ground.mu).map_err(err)?;
    if w.pieces.len() > MAX_PIECES {
        return Err(err(format!("{} pieces, at most {MAX_PIECES}", w.pieces.len())));
    }
    let mut gaps = Vec::new();
    for (i, g) in w.ground.gaps.iter().enumerate() {
        let what = format!("ground.gaps[{i}]");
        let (a, b) = (number(&format!("{what}.from"), g.from).map_err(err)?, number(&format!("{what}.to"), g.to).map_err(err)?);
        let depth = g.depth.unwrap_or(PIT_DEPTH);
        if b <= a || !(depth.is_finite() && depth > 0.0 && depth <= 10.0) {
            return Err(err(format!("{what} must have from < to and a depth in (0, 10] m")));
        }
        gaps.push([a, b, depth]);
    }
    gaps.sort_by(|a, b| a[0].total_cmp(&b[0]));
    if gaps.windows(2).any(|p| p[1][0] <= p[0][1]) {
        return Err(err("ground.gaps overlap".into()));
    }
    let mut polygons = Vec::new();
    for (i, p) in w.pieces.iter().enumerate() {
        piece(p, &format!("pieces[{i}]"), &mut polygons).map_err(err)?;
    }
    for (what, lo, hi) in polygons.iter().map(|p| (p.kind.as_str(), p.points.iter().map(|q| q[0]).fold(f64::INFINITY, f64::min), p.points.iter().map(|q| q[0]).fold(f64::NEG_INFINITY, f64::max))).chain(gaps.iter().map(|g| ("gap", g[0], g[1]))) {
        if lo < START_CLEAR && hi > -START_CLEAR {
            return Err(err(format!("a {what} reaches within {START_CLEAR} m of the start (x = 0), where the character stands")));
        }
    }
    // the identity: everything that shapes contact, as text (not the description)
    let physics = format!("{}|{ground_mu:?}|{gaps:?}|{:?}", w.id, polygons.iter().map(|p| (&p.points, p.mu)).collect::<Vec<_>>());
    let identity = if ground_mu.is_none() && gaps.is_empty() && polygons.is_empty() { 0 } else { hash64(physics.as_bytes()) | 1 };
    Ok(World::build(w.id, w.description, ground_mu, &gaps, polygons, identity))
}

fn need<T: Copy>(what: &str, kind: &str, field: &str, v: Option<T>) -> Result<T, String> {
    v.ok_or_else(|| format!("{what}: a {kind} needs '{field}'"))
}

/// One piece's polygons (a flight of steps is several), with the fields its kind does not take refused.
fn piece(p: &SpecPiece, what: &str, out: &mut Vec<OutlinePolygon>) -> Result<(), String> {
    let m = mu(what, p.mu)?;
    let takes: &[&str] = match p.kind.as_str() {
        "box" | "ramp" => &["from", "to"],
        "steps" => &["at", "rise", "run", "count", "top"],
        k => return Err(format!("{what}: kind {k:?} is not one of box, ramp, steps")),
    };
    let given = [("from", p.from.is_some()), ("to", p.to.is_some()), ("at", p.at.is_some()), ("rise", p.rise.is_some()), ("run", p.run.is_some()), ("count", p.count.is_some()), ("top", p.top.is_some())];
    if let Some((f, _)) = given.iter().find(|(f, set)| *set && !takes.contains(f)) {
        return Err(format!("{what}: a {} does not take '{f}'", p.kind));
    }
    let poly = |kind: &str, points: Vec<[f64; 2]>| OutlinePolygon { kind: kind.into(), points, mu: m };
    match p.kind.as_str() {
        "box" => {
            let (a, b) = (need(what, "box", "from", p.from)?, need(what, "box", "to", p.to)?);
            for (k, v) in [("from[0]", a[0]), ("from[1]", a[1]), ("to[0]", b[0]), ("to[1]", b[1])] {
                number(&format!("{what}.{k}"), v)?;
            }
            if !(b[0] > a[0] && b[1] > a[1] && b[1] > 0.0 && a[1] >= 0.0) {
                return Err(format!("{what}: a box needs from < to in x and y, from[1] ≥ 0 (resting on the ground or above it)"));
            }
            out.push(poly("box", vec![[a[0], a[1]], [b[0], a[1]], [b[0], b[1]], [a[0], b[1]]]));
        }
        "ramp" => {
            let (a, b) = (need(what, "ramp", "from", p.from)?, need(what, "ramp", "to", p.to)?);
            for (k, v) in [("from[0]", a[0]), ("from[1]", a[1]), ("to[0]", b[0]), ("to[1]", b[1])] {
                number(&format!("{what}.{k}"), v)?;
            }
            if !(b[0] > a[0] && a[1] >= 0.0 && b[1] >= 0.0 && (a[1] > 0.0 || b[1] > 0.0)) {
                return Err(format!("{what}: a ramp runs from < to in x over the ground, both ends at y ≥ 0 and one above it"));
            }
            let mut pts = vec![[a[0], 0.0], [b[0], 0.0]];
            if b[1] > 0.0 {
                pts.push([b[0], b[1]]);
            }
            if a[1] > 0.0 {
                pts.push([a[0], a[1]]);
            }
            out.push(poly("ramp", pts));
        }
        _ => {
            let at = number(&format!("{what}.at"), need(what, "steps", "at", p.at)?)?;
            let (rise, run, count) = (need(what, "steps", "rise", p.rise)?, need(what, "steps", "run", p.run)?, need(what, "steps", "count", p.count)?);
            let top = p.top.unwrap_or(run);
            if !(rise > 0.0 && rise <= 1.0 && run > 0.0 && run <= 5.0 && top > 0.0 && top <= 20.0 && (1..=8).contains(&count)) {
                return Err(format!("{what}: steps need rise in (0, 1] m, run in (0, 5] m, top in (0, 20] m and count 1 to 8"));
            }
            for i in 0..count {
                let x0 = at + f64::from(i) * run;
                let x1 = if i + 1 == count { x0 + top } else { x0 + run };
                let y = f64::from(i + 1) * rise;
                number(&format!("{what}: its end"), x1)?;
                out.push(poly("step", vec![[x0, 0.0], [x1, 0.0], [x1, y], [x0, y]]));
            }
        }
    }
    Ok(())
}

impl World {
    fn build(id: String, description: String, ground_mu: Option<f64>, gaps: &[[f64; 3]], polygons: Vec<OutlinePolygon>, identity: u64) -> World {
        let mut w = World { id: id.clone(), identity, faces: Vec::new(), solids: Vec::new(), outline: Outline { id, description, ground: Vec::new(), pits: Vec::new(), polygons: Vec::new() } };
        let up = DVec2::Y;
        // the ground: y ≤ 0 between the gaps; each gap's pit floor at its depth, walled by the
        // ground on either side (the pit's own walls are buried in it)
        let mut left = -MAX_EXTENT;
        for g in gaps {
            let mut faces = vec![Face::new(up, DVec2::ZERO, ground_mu)];
            if left > -MAX_EXTENT {
                faces.push(Face::new(-DVec2::X, DVec2::new(left, 0.0), ground_mu));
            }
            faces.push(Face::new(DVec2::X, DVec2::new(g[0], 0.0), ground_mu));
            w.add(faces);
            w.outline.ground.push([left, g[0]]);
            let walls = [Face { buried: true, ..Face::new(-DVec2::X, DVec2::new(g[0], 0.0), ground_mu) }, Face { buried: true, ..Face::new(DVec2::X, DVec2::new(g[1], 0.0), ground_mu) }];
            w.add(vec![Face::new(up, DVec2::new(0.0, -g[2]), ground_mu), walls[0], walls[1]]);
            w.outline.pits.push(*g);
            left = g[1];
        }
        let mut faces = vec![Face::new(up, DVec2::ZERO, ground_mu)];
        if left > -MAX_EXTENT {
            faces.push(Face::new(-DVec2::X, DVec2::new(left, 0.0), ground_mu));
        }
        w.add(faces);
        w.outline.ground.push([left, MAX_EXTENT]);
        // the pieces: one face per edge of each counter-clockwise polygon
        let first_piece = w.solids.len();
        for p in &polygons {
            let n = p.points.len();
            let faces = (0..n)
                .map(|i| {
                    let (a, b) = (DVec2::from(p.points[i]), DVec2::from(p.points[(i + 1) % n]));
                    let d = (b - a).normalize();
                    Face::new(DVec2::new(d.y, -d.x), a, p.mu)
                })
                .collect();
            w.add(faces);
        }
        // a piece's face is buried where a point just outside its middle is inside another solid
        // (probed at eight points along it: a riser half hidden by the step below is not buried)
        for s in first_piece..w.solids.len() {
            let Solid { first, count } = w.solids[s];
            let pts = &polygons[s - first_piece].points;
            for i in 0..count {
                let (a, b) = (DVec2::from(pts[i]), DVec2::from(pts[(i + 1) % pts.len()]));
                let n = w.faces[first + i].n;
                let covered = (0..8).all(|k| {
                    let probe = a + (b - a) * ((f64::from(k) + 0.5) / 8.0) + 1e-6 * n;
                    (0..w.solids.len()).any(|o| o != s && w.inside(o, probe))
                });
                w.faces[first + i].buried = covered;
            }
        }
        w.outline.polygons = polygons;
        w
    }

    fn add(&mut self, faces: Vec<Face>) {
        self.solids.push(Solid { first: self.faces.len(), count: faces.len() });
        self.faces.extend(faces);
    }

    fn inside(&self, s: usize, x: DVec2) -> bool {
        let Solid { first, count } = self.solids[s];
        self.faces[first..first + count].iter().all(|f| f.depth(x) > 0.0)
    }

    /// The flat ground and nothing else: contact there is the ground's of before worlds, bit for bit.
    pub fn is_flat(&self) -> bool {
        self.identity == 0
    }

    /// The face a point at x moving at v penetrates, if any; `held` is the face it touched the
    /// step before. Of the unburied faces of the solids it is inside, the one it crossed last:
    /// the least depth over the speed it moves in through it (at least ENTRY_SPEED, so a point at
    /// rest takes the nearest face). A point driven into a step's side 2 mm under the edge is then
    /// pushed back by the side, not up onto the top, as depth alone would choose at the corner.
    pub fn touch(&self, x: DVec2, v: DVec2, held: Option<usize>) -> Option<Touch> {
        let mut best: Option<(Touch, f64)> = None;
        for (s, solid) in self.solids.iter().enumerate() {
            if !self.inside(s, x) {
                continue;
            }
            for face in solid.first..solid.first + solid.count {
                let f = &self.faces[face];
                let d = f.depth(x);
                let since = d / (-v.dot(f.n)).max(ENTRY_SPEED);
                if !f.buried && best.is_none_or(|(_, b)| since < b) {
                    best = Some((Touch { face, depth: d }, since));
                }
            }
        }
        let (b, _) = best?;
        // the face touched before, while the point is still inside its solid and it is nearly the nearest
        if let Some(h) = held.filter(|&h| h != b.face && h < self.faces.len()) {
            let s = self.solids.iter().position(|s| (s.first..s.first + s.count).contains(&h)).unwrap_or(0);
            let d = self.faces[h].depth(x);
            if self.inside(s, x) && d <= b.depth + KEEP {
                return Some(Touch { face: h, depth: d });
            }
        }
        Some(b)
    }

    /// How far x is above the world's surface, m: negative inside a solid. Exact on a face's
    /// side of a solid, a lower bound past its corners; on the flat ground it is x.y.
    pub fn clearance(&self, x: DVec2) -> f64 {
        let mut out = f64::INFINITY;
        for s in &self.solids {
            let faces = &self.faces[s.first..s.first + s.count];
            let out_of = faces.iter().map(|f| -f.depth(x)).fold(f64::NEG_INFINITY, f64::max);
            out = out.min(out_of);
        }
        out
    }

    /// Would a point at x moving at v for `dt` strike a surface? Then the approach along that
    /// surface's normal over the step, m (the sub-steps' measure); None if it strikes nothing.
    /// A swept test: the segment x → x + v·dt clipped against each solid it starts outside of.
    pub fn strike(&self, x: DVec2, v: DVec2, dt: f64) -> Option<f64> {
        let mut fall: Option<f64> = None;
        let e = x + v * dt;
        for s in &self.solids {
            let faces = &self.faces[s.first..s.first + s.count];
            // Cyrus–Beck: the part of the segment inside every half-plane
            let (mut t0, mut t1, mut entry) = (0.0f64, 1.0f64, None);
            for f in faces {
                let (d0, d1) = (f.depth(x), f.depth(e));
                if d0 <= 0.0 && d1 <= 0.0 {
                    t0 = 2.0;
                    break;
                }
                if d0 <= 0.0 {
                    let t = d0 / (d0 - d1);
                    if t > t0 {
                        t0 = t;
                        entry = Some(f);
                    }
                } else if d1 <= 0.0 {
                    t1 = t1.min(d0 / (d0 - d1));
                }
            }
            if t0 > t1 {
                continue;
            }
            if let Some(f) = entry {
                let approach = -v.dot(f.n) * dt;
                fall = Some(fall.map_or(approach, |a: f64| a.max(approach)));
            }
        }
        fall
    }

    /// The JSON the front end draws from (`Sim.worldOutline`).
    pub fn outline_json(&self) -> String {
        serde_json::to_string(&self.outline).unwrap_or_else(|_| "{}".into())
    }
}

/// The identity a snapshot carries: the character's and mappings' (`MappingTable::identity`),
/// mixed with the world's unless the world is flat, so a flat world's snapshots are those of
/// before worlds existed.
pub fn mix(character: u64, world: &World) -> u64 {
    if world.is_flat() {
        character
    } else {
        let mut bytes = [0u8; 16];
        bytes[..8].copy_from_slice(&character.to_le_bytes());
        bytes[8..].copy_from_slice(&world.identity.to_le_bytes());
        hash64(&bytes)
    }
}
