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
use crate::model::{Model, MAX_CONTACTS, MAX_COORDS};
use crate::state::State;

pub const MAGIC: [u8; 4] = *b"GLMS";
pub const VERSION: u16 = 1;
const HEADER: usize = 24;
/// larger than any character's snapshot: the boundary refuses bigger inputs before copying them
pub const MAX_BYTES: usize = 4096;
/// positions, momenta, angles larger than this are not physical here; the step refuses them too
pub const BOUND: f64 = 1.0e6;
/// the range of the performer's PD gain scale
pub const GAIN_SCALE_MIN: f64 = 0.1;
pub const GAIN_SCALE_MAX: f64 = 4.0;

/// the largest payload of any character the model limits allow, in f64 words
const MAX_PAYLOAD: usize = 1 + 2 + 2 + 2 + 2 * MAX_COORDS + MAX_COORDS + 2 * MAX_CONTACTS + 2 + 3;

/// the name of f64 payload word w (after the step count), for error messages
fn field_name(model: &Model, w: usize) -> String {
    let (nc, dof, nct) = (model.coords(), model.dof(), model.contacts.len());
    let spans = [("gravity", 2), ("com", 2), ("com momentum", 2), ("q", nc), ("p", nc), ("target", dof), ("contact flag", nct), ("anchor", nct), ("input", 2), ("mapping", 1), ("mirror", 1), ("gain scale", 1)];
    let mut start = 0;
    for (name, len) in spans {
        if w < start + len {
            return if len == 1 { name.to_string() } else { format!("{name}[{}]", w - start) };
        }
        start += len;
    }
    format!("#{w}")
}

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
    let mut s = State::zeroed(model);
    read_into(model, bytes, &mut s)?;
    Ok(s)
}

/// Like `read`, into an existing state, which is written only once every check has passed.
pub fn read_into(model: &Model, bytes: &[u8], out: &mut State) -> Result<(), String> {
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
    let step = word(HEADER);
    if step > (1u64 << 40) {
        return Err(format!("snapshot step count {step} is out of range"));
    }
    // every f64 field in one pass; fields are named only when one is bad
    let count = payload_words(model) - 1;
    let mut v = [0.0f64; MAX_PAYLOAD];
    for (w, chunk) in bytes[HEADER + 8..HEADER + 8 + 8 * count].chunks_exact(8).enumerate() {
        let x = f64::from_le_bytes([chunk[0], chunk[1], chunk[2], chunk[3], chunk[4], chunk[5], chunk[6], chunk[7]]);
        if !(x.abs() <= BOUND) {
            return Err(format!("snapshot field {} is {x}, not a finite value in range", field_name(model, w)));
        }
        v[w] = x;
    }
    let (q, p, t) = (6, 6 + nc, 6 + 2 * nc);
    let (flags, anchors) = (t + dof, t + dof + nct);
    let input = anchors + nct;
    let (mapping, mirror, gain) = (v[input + 2], v[input + 3], v[input + 4]);
    for c in 0..nct {
        let flag = v[flags + c];
        if flag != 0.0 && flag != 1.0 {
            return Err(format!("snapshot contact flag {c} is {flag}, not 0 or 1"));
        }
        if flag == 0.0 && v[anchors + c] != 0.0 {
            return Err(format!("snapshot anchor {c} is set on a point off the ground"));
        }
    }
    if !(0.0..=1.0).contains(&v[input]) || !(0.0..=1.0).contains(&v[input + 1]) {
        return Err("snapshot input lies outside [0, 1]²".into());
    }
    if mapping.fract() != 0.0 || mapping < 0.0 || mapping as usize >= model.mappings.len() {
        return Err(format!("snapshot mapping {mapping} is not one of the character's {}", model.mappings.len()));
    }
    if mirror != 0.0 && mirror != 1.0 {
        return Err(format!("snapshot mirror flag is {mirror}, not 0 or 1"));
    }
    if !(GAIN_SCALE_MIN..=GAIN_SCALE_MAX).contains(&gain) {
        return Err(format!("snapshot gain scale {gain} lies outside [{GAIN_SCALE_MIN}, {GAIN_SCALE_MAX}]"));
    }
    out.step = step;
    out.gravity.copy_from_slice(&v[0..2]);
    out.com.copy_from_slice(&v[2..4]);
    out.com_momentum.copy_from_slice(&v[4..6]);
    out.q[..nc].copy_from_slice(&v[q..q + nc]);
    out.p[..nc].copy_from_slice(&v[p..p + nc]);
    out.targets[..dof].copy_from_slice(&v[t..t + dof]);
    out.contact_active[..nct].copy_from_slice(&v[flags..flags + nct]);
    out.anchors[..nct].copy_from_slice(&v[anchors..anchors + nct]);
    out.input.copy_from_slice(&v[input..input + 2]);
    out.mapping = mapping as u32;
    out.mirror = mirror == 1.0;
    out.gain_scale = gain;
    Ok(())
}
