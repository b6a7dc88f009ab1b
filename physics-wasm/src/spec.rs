//! The character JSON schema (`characters/README.md`) and its checks: text in, a constant `Model`
//! and the character's own mappings out. Nothing else reads the JSON; the step never sees it.
//!
//! Every object refuses unknown fields (a typo is an error, not a silently default value), but
//! for `display`, the painter's, which the physics ignores and the front end may extend, and
//! `control`, the front end's automatic-control objectives.

use crate::mapping::{Mapping, MAX_NAME_BYTES};
use crate::model::{ContactPoint, Failure, Ground, Highlight, Joint, Link, Model, MAX_CONTACTS, MAX_LINKS, MAX_MAPPINGS};
use glam::DVec2;
use serde::Deserialize;

/// A parsed character: the constant model, and its own mappings, which start a Sim's table.
pub struct Character {
    pub model: Model,
    pub mappings: Vec<Mapping>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename_all = "camelCase")]
struct SpecFile {
    name: String,
    #[serde(default)]
    description: String,
    dt: f64,
    gravity: [f64; 2],
    root: SpecRoot,
    links: Vec<SpecLink>,
    joints: Vec<SpecJoint>,
    contacts: Vec<SpecContact>,
    ground: SpecGround,
    joint_limits: SpecLimits,
    #[serde(default)]
    failure: Option<SpecFailure>,
    #[serde(default)]
    highlight: Option<SpecHighlight>,
    initial_deg: Vec<f64>,
    /// the input that holds the initial pose under the first mapping
    #[serde(default = "centre")]
    neutral_input: [f64; 2],
    mappings: Vec<SpecMapping>,
    /// The painter's data (`style`, `shapes`, `far`, and whatever it adds later): any object,
    /// unknown fields and all, so that the front end can grow its drawing without a physics
    /// release. The physics reads none of it but checks that it is an object (or absent) and
    /// `style`, if given, a string.
    #[serde(default)]
    display: serde_json::Value,
    /// automatic-control objectives (paper §4), read by the front end only
    #[serde(default)]
    #[allow(dead_code)]
    control: serde_json::Value,
    /// the first-minute guide's words (what each mapping's directions do, what to try), read by
    /// the front end only
    #[serde(default)]
    #[allow(dead_code)]
    perform: serde_json::Value,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename_all = "camelCase")]
struct SpecRoot {
    link: String,
    position: [f64; 2],
    angle_deg: f64,
    floating: bool,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename_all = "camelCase")]
struct SpecLink {
    name: String,
    mass: f64,
    inertia: f64,
    #[serde(default)]
    #[allow(dead_code)]
    length: f64,
    #[serde(default)]
    #[allow(dead_code)]
    shape: serde_json::Value,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename_all = "camelCase")]
struct SpecJoint {
    name: String,
    parent: String,
    child: String,
    parent_anchor: [f64; 2],
    child_anchor: [f64; 2],
    min_deg: f64,
    max_deg: f64,
    ks: f64,
    kd: f64,
    torque_limit: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename_all = "camelCase")]
struct SpecContact {
    name: String,
    link: String,
    point: [f64; 2],
    #[serde(default)]
    fails: bool,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename_all = "camelCase")]
struct SpecGround {
    kn: f64,
    cn: f64,
    kt: f64,
    ct: f64,
    mu: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename_all = "camelCase")]
struct SpecLimits {
    ks: f64,
    kd: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename_all = "camelCase")]
struct SpecFailure {
    link: String,
    max_tilt_deg: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename_all = "camelCase")]
struct SpecHighlight {
    link: String,
    max_tilt_deg: f64,
    #[serde(default)]
    grounded: Vec<String>,
    #[serde(default)]
    com_over_support: bool,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename_all = "camelCase")]
struct SpecMapping {
    name: String,
    #[serde(default)]
    #[allow(dead_code)]
    description: String,
    nu: usize,
    nv: usize,
    /// poses[row][col] in degrees, rows along v from v = 0 (bottom of the input square) up
    poses_deg: Vec<Vec<Vec<f64>>>,
    #[serde(default)]
    mirror: Vec<[String; 2]>,
}

fn centre() -> [f64; 2] {
    [0.5, 0.5]
}

fn finite(what: &str, x: f64) -> Result<f64, String> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(format!("{what} must be finite, got {x}"))
    }
}

fn positive(what: &str, x: f64) -> Result<f64, String> {
    if x.is_finite() && x > 0.0 {
        Ok(x)
    } else {
        Err(format!("{what} must be positive, got {x}"))
    }
}

fn vec2(what: &str, v: [f64; 2]) -> Result<DVec2, String> {
    Ok(DVec2::new(finite(what, v[0])?, finite(what, v[1])?))
}

/// Parses and validates a character. Links must list the root first and every parent before
/// its children; each non-root link has exactly one joint.
pub fn parse(text: &str) -> Result<Character, String> {
    let s: SpecFile = serde_json::from_str(text).map_err(|e| format!("character JSON: {e}"))?;
    let name = s.name.clone();
    let err = |m: String| format!("character '{name}': {m}");
    let _ = &s.description;
    match &s.display {
        serde_json::Value::Null => {}
        serde_json::Value::Object(d) => {
            if let Some(style) = d.get("style").filter(|s| !s.is_string()) {
                return Err(err(format!("display.style must be a string, got {style}")));
            }
        }
        other => return Err(err(format!("display must be an object, got {other}"))),
    }

    let dt = positive("dt", s.dt).map_err(err)?;
    if dt > 0.05 {
        return Err(err(format!("dt {dt} s is too large")));
    }
    if s.links.is_empty() || s.links.len() > MAX_LINKS {
        return Err(err(format!("needs 1..={MAX_LINKS} links, got {}", s.links.len())));
    }
    if s.links[0].name != s.root.link {
        return Err(err(format!("the root '{}' must be the first link", s.root.link)));
    }
    let mut links: Vec<Link> = Vec::with_capacity(s.links.len());
    for l in &s.links {
        if links.iter().any(|o| o.name == l.name) {
            return Err(err(format!("link '{}' is listed twice", l.name)));
        }
        links.push(Link {
            name: l.name.clone(),
            mass: positive(&format!("link '{}' mass", l.name), l.mass).map_err(err)?,
            inertia: positive(&format!("link '{}' inertia", l.name), l.inertia).map_err(err)?,
            parent: None,
            parent_anchor: DVec2::ZERO,
            child_anchor: DVec2::ZERO,
        });
    }
    let names: Vec<String> = links.iter().map(|l| l.name.clone()).collect();
    let find = |n: &str| names.iter().position(|l| l == n);
    let mut joints = Vec::with_capacity(s.joints.len());
    let mut parent_of: Vec<Option<(usize, DVec2, DVec2)>> = vec![None; links.len()];
    for j in &s.joints {
        let p = find(&j.parent).ok_or_else(|| err(format!("joint '{}': no link '{}'", j.name, j.parent)))?;
        let c = find(&j.child).ok_or_else(|| err(format!("joint '{}': no link '{}'", j.name, j.child)))?;
        if c == 0 {
            return Err(err(format!("joint '{}' moves the root", j.name)));
        }
        if p >= c {
            return Err(err(format!("joint '{}': parent '{}' must be listed before child '{}'", j.name, j.parent, j.child)));
        }
        if parent_of[c].is_some() {
            return Err(err(format!("link '{}' has two joints", j.child)));
        }
        if joints.len() + 1 != c {
            return Err(err(format!("joint '{}' must be listed in the order of its child links", j.name)));
        }
        parent_of[c] = Some((p, vec2("parentAnchor", j.parent_anchor).map_err(err)?, vec2("childAnchor", j.child_anchor).map_err(err)?));
        let min = finite("minDeg", j.min_deg).map_err(err)?.to_radians();
        let max = finite("maxDeg", j.max_deg).map_err(err)?.to_radians();
        if min >= max {
            return Err(err(format!("joint '{}': minDeg must be below maxDeg", j.name)));
        }
        let nonneg = |w: &str, x: f64| if x.is_finite() && x >= 0.0 { Ok(x) } else { Err(err(format!("joint '{}' {w} must be ≥ 0, got {x}", j.name))) };
        joints.push(Joint {
            name: j.name.clone(),
            child: c,
            min,
            max,
            ks: nonneg("ks", j.ks)?,
            kd: nonneg("kd", j.kd)?,
            torque_limit: positive("torqueLimit", j.torque_limit).map_err(err)?,
        });
    }
    for (i, po) in parent_of.iter().enumerate().skip(1) {
        let (p, pa, ca) = po.ok_or_else(|| err(format!("link '{}' has no joint", links[i].name)))?;
        links[i].parent = Some(p);
        links[i].parent_anchor = pa;
        links[i].child_anchor = ca;
    }
    if s.contacts.len() > MAX_CONTACTS {
        return Err(err(format!("at most {MAX_CONTACTS} contact points")));
    }
    let mut contacts = Vec::with_capacity(s.contacts.len());
    for c in &s.contacts {
        let link = find(&c.link).ok_or_else(|| err(format!("contact '{}': no link '{}'", c.name, c.link)))?;
        contacts.push(ContactPoint { name: c.name.clone(), link, point: vec2("contact point", c.point).map_err(err)?, fails: c.fails });
    }
    let g = &s.ground;
    let ground = Ground {
        kn: positive("ground.kn", g.kn).map_err(err)?,
        cn: finite("ground.cn", g.cn).map_err(err)?.max(0.0),
        kt: positive("ground.kt", g.kt).map_err(err)?,
        ct: finite("ground.ct", g.ct).map_err(err)?.max(0.0),
        mu: finite("ground.mu", g.mu).map_err(err)?.max(0.0),
    };
    let failure = match &s.failure {
        None => None,
        Some(f) => Some(Failure {
            link: find(&f.link).ok_or_else(|| err(format!("failure: no link '{}'", f.link)))?,
            max_tilt: finite("failure.maxTiltDeg", f.max_tilt_deg).map_err(err)?.to_radians(),
        }),
    };
    let highlight = match &s.highlight {
        None => None,
        Some(h) => Some(Highlight {
            link: find(&h.link).ok_or_else(|| err(format!("highlight: no link '{}'", h.link)))?,
            max_tilt: finite("highlight.maxTiltDeg", h.max_tilt_deg).map_err(err)?.to_radians(),
            grounded: h.grounded.iter().map(|n| contacts.iter().position(|c| &c.name == n).ok_or_else(|| err(format!("highlight: no contact '{n}'")))).collect::<Result<_, _>>()?,
            com_over_support: h.com_over_support,
        }),
    };
    let dof = joints.len();
    if s.initial_deg.len() != dof {
        return Err(err(format!("initialDeg needs {dof} angles, got {}", s.initial_deg.len())));
    }
    let initial = s.initial_deg.iter().map(|a| finite("initialDeg", *a).map(f64::to_radians)).collect::<Result<Vec<_>, _>>().map_err(err)?;
    if s.mappings.is_empty() || s.mappings.len() > MAX_MAPPINGS {
        return Err(err(format!("needs 1..={MAX_MAPPINGS} mappings")));
    }
    let jfind = |n: &str| joints.iter().position(|j: &Joint| j.name == n);
    let mut mappings = Vec::with_capacity(s.mappings.len());
    for m in &s.mappings {
        mappings.push(Mapping::from_grid(&m.name, m.nu, m.nv, &m.poses_deg, dof, &m.mirror.iter().map(|[a, b]| {
            let ia = jfind(a).ok_or_else(|| format!("mirror: no joint '{a}'"))?;
            let ib = jfind(b).ok_or_else(|| format!("mirror: no joint '{b}'"))?;
            Ok((ia, ib))
        }).collect::<Result<Vec<_>, String>>().map_err(err)?).map_err(err)?);
    }
    let mass = links.iter().map(|l| l.mass).sum();
    let floating = s.root.floating;
    let gravity = vec2("gravity", s.gravity).map_err(err)?;
    let root_position = vec2("root.position", s.root.position).map_err(err)?;
    let root_angle = finite("root.angleDeg", s.root.angle_deg).map_err(err)?.to_radians();
    let limit_ks = finite("jointLimits.ks", s.joint_limits.ks).map_err(err)?.max(0.0);
    let limit_kd = finite("jointLimits.kd", s.joint_limits.kd).map_err(err)?.max(0.0);
    let [nu_, nv_] = s.neutral_input;
    if !(0.0..=1.0).contains(&nu_) || !(0.0..=1.0).contains(&nv_) {
        return Err(err(format!("neutralInput ({nu_}, {nv_}) must lie in [0, 1]²")));
    }
    let neutral_input = [nu_, nv_];
    // Debug formatting of f64 is exact and platform-independent, so this text pins the physics
    let physics = format!("{}|{dt:?}|{gravity:?}|{floating}|{root_position:?}|{root_angle:?}|{links:?}|{joints:?}|{contacts:?}|{ground:?}|{limit_ks:?}|{limit_kd:?}|{initial:?}|{neutral_input:?}", s.name);
    let coord_of_link = |i: usize| if floating { Some(i) } else { i.checked_sub(1) };
    let mut moving: Vec<Vec<usize>> = vec![Vec::new(); links.len()];
    for i in 0..links.len() {
        if let Some(p) = links[i].parent {
            moving[i] = moving[p].clone();
        }
        if let Some(k) = coord_of_link(i) {
            moving[i].push(k);
        }
    }
    let coords = joints.len() + usize::from(floating);
    let moved_by: Vec<Vec<usize>> = (0..coords).map(|k| (0..links.len()).filter(|&i| moving[i].contains(&k)).collect()).collect();
    let model = Model {
        name: s.name.clone(),
        spec: text.to_string(),
        dt,
        gravity,
        floating,
        root_position,
        root_angle,
        links,
        joints,
        contacts,
        ground,
        world: crate::world::flat(),
        limit_ks,
        limit_kd,
        failure,
        highlight,
        initial,
        neutral_input,
        mass,
        moving,
        moved_by,
        physics,
    };
    Ok(Character { model, mappings })
}

/// Parses a mapping added at run time, given as JSON in the same form as a character's
/// `mappings[]` entry (`name`, `nu`, `nv`, `posesDeg`, optional `mirror`, `description`), for
/// `model`'s joints. Its name must have 1 to MAX_NAME_BYTES bytes of UTF-8.
pub fn mapping(model: &Model, json: &str) -> Result<Mapping, String> {
    let m: SpecMapping = serde_json::from_str(json).map_err(|e| format!("addMapping: {e}"))?;
    if m.name.is_empty() || m.name.len() > MAX_NAME_BYTES {
        return Err(format!("addMapping: the name must have 1 to {MAX_NAME_BYTES} characters"));
    }
    let mirror = m.mirror.iter().map(|[a, b]| {
        let ia = model.joints.iter().position(|j| &j.name == a).ok_or_else(|| format!("addMapping: mirror: no joint '{a}'"))?;
        let ib = model.joints.iter().position(|j| &j.name == b).ok_or_else(|| format!("addMapping: mirror: no joint '{b}'"))?;
        Ok((ia, ib))
    }).collect::<Result<Vec<_>, String>>()?;
    Mapping::from_grid(&m.name, m.nu, m.nv, &m.poses_deg, model.dof(), &mirror).map_err(|e| format!("addMapping: {e}"))
}
