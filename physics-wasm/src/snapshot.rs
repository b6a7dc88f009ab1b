//! State ⇄ bytes. A snapshot is whole or refused (Box2D's world_snapshot): on any defect restore
//! returns an error and the caller's state is untouched.
//!
//! Layout, little-endian, 8-byte words:
//!   0  magic "GLMS"   4  version u16   6  coords u8   7  contacts u8
//!   8  character identity u64 (hash of its JSON)       16  payload length u32, dof u32
//!   24 payload: step u64, then f64s — gravity 2, com 2, com momentum 2, q coords, p coords,
//!      targets dof, contact flags contacts, anchors contacts, input 2, mapping 1, mirror 1,
//!      gain scale 1
//!   .. checksum u64 = hash64 of everything before it

use crate::hash::hash64;
use crate::model::Model;
use crate::state::State;

pub const MAGIC: [u8; 4] = *b"GLMS";
pub const VERSION: u16 = 1;
const HEADER: usize = 24;
/// positions, momenta, angles larger than this are not physical here; the step refuses them too
pub const BOUND: f64 = 1.0e6;
/// the range of the performer's PD gain scale
pub const GAIN_SCALE_MIN: f64 = 0.1;
pub const GAIN_SCALE_MAX: f64 = 4.0;

pub fn payload_words(model: &Model) -> usize {
    1 + 2 + 2 + 2 + 2 * model.coords() + model.dof() + 2 * model.contacts.len() + 2 + 1 + 1 + 1
}

pub fn size(model: &Model) -> usize {
    HEADER + 8 * payload_words(model) + 8
}

pub fn write(model: &Model, s: &State, out: &mut Vec<u8>) {
    out.clear();
    out.reserve(size(model));
    out.extend_from_slice(&MAGIC);
    out.extend_from_slice(&VERSION.to_le_bytes());
    out.push(model.coords() as u8);
    out.push(model.contacts.len() as u8);
    out.extend_from_slice(&model.identity.to_le_bytes());
    out.extend_from_slice(&((8 * payload_words(model)) as u32).to_le_bytes());
    out.extend_from_slice(&(model.dof() as u32).to_le_bytes());
    out.extend_from_slice(&s.step.to_le_bytes());
    let mut put = |x: f64| out.extend_from_slice(&x.to_le_bytes());
    let (nc, dof, nct) = (model.coords(), model.dof(), model.contacts.len());
    s.gravity.iter().chain(&s.com).chain(&s.com_momentum).for_each(|&x| put(x));
    s.q[..nc].iter().chain(&s.p[..nc]).chain(&s.targets[..dof]).for_each(|&x| put(x));
    s.contact_active[..nct].iter().chain(&s.anchors[..nct]).chain(&s.input).for_each(|&x| put(x));
    put(f64::from(s.mapping));
    put(if s.mirror { 1.0 } else { 0.0 });
    put(s.gain_scale);
    let sum = hash64(out);
    out.extend_from_slice(&sum.to_le_bytes());
}

/// Decodes a snapshot of `model`, checking everything before anything is kept.
pub fn read(model: &Model, bytes: &[u8]) -> Result<State, String> {
    let expected = size(model);
    if bytes.len() < HEADER + 8 {
        return Err(format!("snapshot is {} bytes, too short for a header (character '{}' needs {expected})", bytes.len(), model.name));
    }
    if bytes[0..4] != MAGIC {
        return Err("not a Glimpse snapshot (bad magic)".into());
    }
    let version = u16::from_le_bytes([bytes[4], bytes[5]]);
    if version != VERSION {
        return Err(format!("snapshot version {version} is not supported (this build reads version {VERSION})"));
    }
    let word = |at: usize| u64::from_le_bytes(bytes[at..at + 8].try_into().unwrap_or([0; 8]));
    if word(8) != model.identity {
        return Err(format!("snapshot is of another character, not '{}'", model.name));
    }
    if bytes.len() != expected {
        return Err(format!("snapshot must have {expected} bytes for '{}', got {}", model.name, bytes.len()));
    }
    let sum = word(expected - 8);
    if hash64(&bytes[..expected - 8]) != sum {
        return Err("snapshot is corrupt (checksum mismatch)".into());
    }
    let (nc, dof, nct) = (model.coords(), model.dof(), model.contacts.len());
    if usize::from(bytes[6]) != nc || usize::from(bytes[7]) != nct
        || u32::from_le_bytes(bytes[16..20].try_into().unwrap_or([0; 4])) as usize != 8 * payload_words(model)
        || u32::from_le_bytes(bytes[20..24].try_into().unwrap_or([0; 4])) as usize != dof
    {
        return Err("snapshot layout does not match the character".into());
    }
    let mut s = State::zeroed(model);
    s.step = word(HEADER);
    let mut at = HEADER + 8;
    let mut next = |what: &str| -> Result<f64, String> {
        let x = f64::from_le_bytes(bytes[at..at + 8].try_into().unwrap_or([0; 8]));
        at += 8;
        if !x.is_finite() || x.abs() > BOUND {
            return Err(format!("snapshot field {what} is {x}, not a finite value in range"));
        }
        Ok(x)
    };
    for a in 0..2 { s.gravity[a] = next("gravity")?; }
    for a in 0..2 { s.com[a] = next("com")?; }
    for a in 0..2 { s.com_momentum[a] = next("com momentum")?; }
    for k in 0..nc { s.q[k] = next("q")?; }
    for k in 0..nc { s.p[k] = next("p")?; }
    for j in 0..dof { s.targets[j] = next("target")?; }
    for c in 0..nct { s.contact_active[c] = next("contact flag")?; }
    for c in 0..nct { s.anchors[c] = next("anchor")?; }
    for a in 0..2 { s.input[a] = next("input")?; }
    let mapping = next("mapping")?;
    let mirror = next("mirror")?;
    s.gain_scale = next("gain scale")?;
    if !(GAIN_SCALE_MIN..=GAIN_SCALE_MAX).contains(&s.gain_scale) {
        return Err(format!("snapshot gain scale {} lies outside [{GAIN_SCALE_MIN}, {GAIN_SCALE_MAX}]", s.gain_scale));
    }
    for c in 0..nct {
        let flag = s.contact_active[c];
        if flag != 0.0 && flag != 1.0 {
            return Err(format!("snapshot contact flag {c} is {flag}, not 0 or 1"));
        }
        if flag == 0.0 && s.anchors[c] != 0.0 {
            return Err(format!("snapshot anchor {c} is set on a point off the ground"));
        }
    }
    if !(0.0..=1.0).contains(&s.input[0]) || !(0.0..=1.0).contains(&s.input[1]) {
        return Err("snapshot input lies outside [0, 1]²".into());
    }
    if mapping.fract() != 0.0 || mapping < 0.0 || mapping as usize >= model.mappings.len() {
        return Err(format!("snapshot mapping {mapping} is not one of the character's {}", model.mappings.len()));
    }
    s.mapping = mapping as u32;
    if mirror != 0.0 && mirror != 1.0 {
        return Err(format!("snapshot mirror flag is {mirror}, not 0 or 1"));
    }
    s.mirror = mirror == 1.0;
    if s.step > (1u64 << 40) {
        return Err(format!("snapshot step count {} is out of range", s.step));
    }
    Ok(s)
}
