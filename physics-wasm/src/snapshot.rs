//! State ⇄ bytes. A snapshot is whole or refused (Box2D's world_snapshot): on any defect restore
//! returns an error and the caller's state is untouched.
//!
//! Layout, little-endian, 8-byte words:
//!   0  magic "GLMS"   4  version u16   6  coords u8   7  contacts u8
//!   8  identity u64 (the character's physics and the Sim's mapping table, `MappingTable::identity`,
//!      mixed with the world's unless it is flat: `world::mix`)
//!   16 payload length u32, dof u32
//!   24 payload: step u64, then one f64 word per entry of each `FIELDS` row, in the table's order
//!   .. checksum u64 = hash64 of everything before it
//!
//! `FIELDS` is the one place the payload is described: writing, reading, the field names in
//! error messages and the sizes all walk it. A State field added means its row here; the size
//! check below trips until it has one.

use crate::hash::hash64;
use crate::mapping::MappingTable;
use crate::model::{Model, MAX_CONTACTS, MAX_COORDS};
use crate::state::State;

pub const MAGIC: [u8; 4] = *b"GLMS";
pub const VERSION: u16 = 2;
const HEADER: usize = 24;
/// larger than any character's snapshot: the boundary refuses bigger inputs before copying them
pub const MAX_BYTES: usize = 4096;
/// positions, momenta, angles larger than this are not physical here; the step refuses them too
pub const BOUND: f64 = 1.0e6;
/// the range of the performer's PD gain scale
pub const GAIN_SCALE_MIN: f64 = 0.1;
pub const GAIN_SCALE_MAX: f64 = 4.0;

/// How many payload words a field takes.
#[derive(Clone, Copy, Debug)]
pub enum Len {
    Fixed(usize),
    /// one per generalised coordinate besides the COM (root angle if floating, then the joints)
    Coords,
    /// one per actuated joint
    Dof,
    /// one per contact point
    Contacts,
}

impl Len {
    #[must_use]
    pub fn of(self, model: &Model) -> usize {
        match self {
            Len::Fixed(n) => n,
            Len::Coords => model.coords(),
            Len::Dof => model.dof(),
            Len::Contacts => model.contacts.len(),
        }
    }

    /// for any character the model limits allow (dof ≤ coords ≤ MAX_COORDS)
    const fn max(self) -> usize {
        match self {
            Len::Fixed(n) => n,
            Len::Coords | Len::Dof => MAX_COORDS,
            Len::Contacts => MAX_CONTACTS,
        }
    }
}

/// One row of the payload.
pub struct Field {
    /// in error messages, with the index when the field has more than one word: "q[3]"
    pub name: &'static str,
    pub len: Len,
    /// the field's words from the state
    save: fn(&State, &mut [f64]),
    /// the field's words into the state; called only once every field has passed its check
    load: fn(&mut State, &[f64]),
    /// what the words must hold besides being finite and within BOUND
    check: fn(&[f64], &Payload) -> Result<(), String>,
}

/// A decoded payload being checked: the words of every field, for checks that span two fields.
struct Payload<'a> {
    model: &'a Model,
    mappings: usize,
    words: &'a [f64],
}

impl Payload<'_> {
    /// the words of the field named `name`
    fn field(&self, name: &str) -> &[f64] {
        let mut at = 0;
        for f in FIELDS {
            let n = f.len.of(self.model);
            if f.name == name {
                return &self.words[at..at + n];
            }
            at += n;
        }
        &[]
    }
}

fn any(_: &[f64], _: &Payload) -> Result<(), String> {
    Ok(())
}

/// The payload after the step count, in order. Every row's words are f64 (flags and indices
/// too), so that one bound check covers every word and names the bad one.
pub const FIELDS: &[Field] = &[
    Field { name: "gravity", len: Len::Fixed(2), save: |s, w| w.copy_from_slice(&s.gravity), load: |s, w| s.gravity.copy_from_slice(w), check: any },
    Field { name: "com", len: Len::Fixed(2), save: |s, w| w.copy_from_slice(&s.com), load: |s, w| s.com.copy_from_slice(w), check: any },
    Field { name: "com momentum", len: Len::Fixed(2), save: |s, w| w.copy_from_slice(&s.com_momentum), load: |s, w| s.com_momentum.copy_from_slice(w), check: any },
    Field { name: "q", len: Len::Coords, save: |s, w| w.copy_from_slice(&s.q[..w.len()]), load: |s, w| s.q[..w.len()].copy_from_slice(w), check: any },
    Field { name: "p", len: Len::Coords, save: |s, w| w.copy_from_slice(&s.p[..w.len()]), load: |s, w| s.p[..w.len()].copy_from_slice(w), check: any },
    Field { name: "com lag", len: Len::Fixed(2), save: |s, w| w.copy_from_slice(&s.com_lag), load: |s, w| s.com_lag.copy_from_slice(w), check: any },
    Field { name: "lag", len: Len::Coords, save: |s, w| w.copy_from_slice(&s.lag[..w.len()]), load: |s, w| s.lag[..w.len()].copy_from_slice(w), check: any },
    Field { name: "target", len: Len::Dof, save: |s, w| w.copy_from_slice(&s.targets[..w.len()]), load: |s, w| s.targets[..w.len()].copy_from_slice(w), check: any },
    Field { name: "contact flag", len: Len::Contacts, save: |s, w| w.copy_from_slice(&s.contact_active[..w.len()]), load: |s, w| s.contact_active[..w.len()].copy_from_slice(w), check: contact_flags },
    Field { name: "anchor", len: Len::Contacts, save: |s, w| w.copy_from_slice(&s.anchors[..w.len()]), load: |s, w| s.anchors[..w.len()].copy_from_slice(w), check: any },
    Field { name: "input", len: Len::Fixed(2), save: |s, w| w.copy_from_slice(&s.input), load: |s, w| s.input.copy_from_slice(w), check: input },
    Field { name: "mapping", len: Len::Fixed(1), save: |s, w| w[0] = f64::from(s.mapping), load: |s, w| s.mapping = w[0] as u32, check: mapping },
    Field { name: "mirror", len: Len::Fixed(1), save: |s, w| w[0] = if s.mirror { 1.0 } else { 0.0 }, load: |s, w| s.mirror = w[0] == 1.0, check: mirror },
    Field { name: "gain scale", len: Len::Fixed(1), save: |s, w| w[0] = s.gain_scale, load: |s, w| s.gain_scale = w[0], check: gain_scale },
];

/// Contact by contact: the flag is 0 (off) or the touched face's index + 1 (1 on the flat
/// ground), and a point off every surface (0) has no anchor.
fn contact_flags(flags: &[f64], p: &Payload) -> Result<(), String> {
    let anchors = p.field("anchor");
    let faces = p.model.world.faces.len() as f64;
    for (c, (&flag, &anchor)) in flags.iter().zip(anchors).enumerate() {
        if flag.fract() != 0.0 || !(0.0..=faces).contains(&flag) {
            let range = if faces == 1.0 { "0 or 1".to_string() } else { format!("0 or a face of world '{}' (1 to {faces})", p.model.world.id) };
            return Err(format!("snapshot contact flag {c} is {flag}, not {range}"));
        }
        if flag == 0.0 && anchor != 0.0 {
            return Err(format!("snapshot anchor {c} is set on a point off the ground"));
        }
    }
    Ok(())
}

fn input(w: &[f64], _: &Payload) -> Result<(), String> {
    if !(0.0..=1.0).contains(&w[0]) || !(0.0..=1.0).contains(&w[1]) {
        return Err("snapshot input lies outside [0, 1]²".into());
    }
    Ok(())
}

fn mapping(w: &[f64], p: &Payload) -> Result<(), String> {
    let m = w[0];
    if m.fract() != 0.0 || m < 0.0 || m as usize >= p.mappings {
        return Err(format!("snapshot mapping {m} is not one of the character's {}", p.mappings));
    }
    Ok(())
}

fn mirror(w: &[f64], _: &Payload) -> Result<(), String> {
    if w[0] != 0.0 && w[0] != 1.0 {
        return Err(format!("snapshot mirror flag is {}, not 0 or 1", w[0]));
    }
    Ok(())
}

fn gain_scale(w: &[f64], _: &Payload) -> Result<(), String> {
    if !(GAIN_SCALE_MIN..=GAIN_SCALE_MAX).contains(&w[0]) {
        return Err(format!("snapshot gain scale {} lies outside [{GAIN_SCALE_MIN}, {GAIN_SCALE_MAX}]", w[0]));
    }
    Ok(())
}

/// the largest payload of any character the model limits allow, in words (the step count and
/// every row at its largest)
const MAX_PAYLOAD: usize = {
    let mut n = 1;
    let mut i = 0;
    while i < FIELDS.len() {
        n += FIELDS[i].len.max();
        i += 1;
    }
    n
};

// Box2D's tripwire: a State field added or resized changes the size, and then it needs its row
// in FIELDS (and VERSION a bump) before this number is updated.
const _: () = assert!(std::mem::size_of::<State>() == 872, "State changed: give the new field a row in snapshot::FIELDS, bump VERSION, then update this size");
// every snapshot the limits allow fits the buffer the boundary accepts
const _: () = assert!(HEADER + 8 * MAX_PAYLOAD + 8 <= MAX_BYTES);

/// the name of f64 payload word w (after the step count), for error messages
fn field_name(model: &Model, w: usize) -> String {
    let mut start = 0;
    for f in FIELDS {
        let len = f.len.of(model);
        if w < start + len {
            return if len == 1 { f.name.to_string() } else { format!("{}[{}]", f.name, w - start) };
        }
        start += len;
    }
    format!("#{w}")
}

/// the identity the header carries: the character's and its mappings', and the world's
pub fn identity(model: &Model, mappings: &MappingTable) -> u64 {
    crate::world::mix(mappings.identity(), &model.world)
}

/// Why a snapshot's identity is not this Sim's: the same character in another (embedded) world,
/// said so by name, or another character.
fn other_identity(model: &Model, mappings: &MappingTable, found: u64) -> String {
    let here = &model.world.id;
    let flat = crate::world::flat();
    let worlds = crate::world::world_ids().into_iter().filter_map(|id| crate::world::embedded(&id).ok());
    for w in std::iter::once(flat).chain(worlds) {
        if crate::world::mix(mappings.identity(), &w) == found {
            return format!("snapshot is of '{}' in world '{}', not in world '{here}'", model.name, w.id);
        }
    }
    format!("snapshot is of another character (or world), not '{}' in world '{here}'", model.name)
}

pub fn payload_words(model: &Model) -> usize {
    1 + FIELDS.iter().map(|f| f.len.of(model)).sum::<usize>()
}

pub fn size(model: &Model) -> usize {
    HEADER + 8 * payload_words(model) + 8
}

pub fn write(model: &Model, mappings: &MappingTable, s: &State, out: &mut Vec<u8>) {
    out.clear();
    out.reserve(size(model));
    out.extend_from_slice(&MAGIC);
    out.extend_from_slice(&VERSION.to_le_bytes());
    out.push(model.coords() as u8);
    out.push(model.contacts.len() as u8);
    out.extend_from_slice(&identity(model, mappings).to_le_bytes());
    out.extend_from_slice(&((8 * payload_words(model)) as u32).to_le_bytes());
    out.extend_from_slice(&(model.dof() as u32).to_le_bytes());
    out.extend_from_slice(&s.step.to_le_bytes());
    let mut v = [0.0f64; MAX_PAYLOAD];
    let mut at = 0;
    for f in FIELDS {
        let n = f.len.of(model);
        (f.save)(s, &mut v[at..at + n]);
        at += n;
    }
    for x in &v[..at] {
        out.extend_from_slice(&x.to_le_bytes());
    }
    let sum = hash64(out);
    out.extend_from_slice(&sum.to_le_bytes());
}

/// Decodes a snapshot of `model` with `mappings`, checking everything before anything is kept.
pub fn read(model: &Model, mappings: &MappingTable, bytes: &[u8]) -> Result<State, String> {
    let mut s = State::zeroed(model);
    read_into(model, mappings, bytes, &mut s)?;
    Ok(s)
}

/// Like `read`, into an existing state, which is written only once every check has passed.
pub fn read_into(model: &Model, mappings: &MappingTable, bytes: &[u8], out: &mut State) -> Result<(), String> {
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
    if word(8) != identity(model, mappings) {
        return Err(other_identity(model, mappings, word(8)));
    }
    if bytes.len() != expected {
        return Err(format!("snapshot must have {expected} bytes for '{}', got {}", model.name, bytes.len()));
    }
    let sum = word(expected - 8);
    if hash64(&bytes[..expected - 8]) != sum {
        return Err("snapshot is corrupt (checksum mismatch)".into());
    }
    if usize::from(bytes[6]) != model.coords() || usize::from(bytes[7]) != model.contacts.len()
        || u32::from_le_bytes(bytes[16..20].try_into().unwrap_or([0; 4])) as usize != 8 * payload_words(model)
        || u32::from_le_bytes(bytes[20..24].try_into().unwrap_or([0; 4])) as usize != model.dof()
    {
        return Err("snapshot layout does not match the character".into());
    }
    let step = word(HEADER);
    if step > (1u64 << 40) {
        return Err(format!("snapshot step count {step} is out of range"));
    }
    // every word in one pass, named only when one is bad; then each row's own check
    let count = payload_words(model) - 1;
    let mut v = [0.0f64; MAX_PAYLOAD];
    for (w, chunk) in bytes[HEADER + 8..HEADER + 8 + 8 * count].chunks_exact(8).enumerate() {
        let x = f64::from_le_bytes([chunk[0], chunk[1], chunk[2], chunk[3], chunk[4], chunk[5], chunk[6], chunk[7]]);
        if !(x.abs() <= BOUND) {
            return Err(format!("snapshot field {} is {x}, not a finite value in range", field_name(model, w)));
        }
        v[w] = x;
    }
    let payload = Payload { model, mappings: mappings.len(), words: &v[..count] };
    let mut at = 0;
    for f in FIELDS {
        let n = f.len.of(model);
        (f.check)(&v[at..at + n], &payload)?;
        at += n;
    }
    out.step = step;
    let mut at = 0;
    for f in FIELDS {
        let n = f.len.of(model);
        (f.load)(out, &v[at..at + n]);
        at += n;
    }
    Ok(())
}
