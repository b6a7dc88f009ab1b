//! 64-bit hash of byte images (snapshots), word at a time.
//!
//! h ← rotl(h ⊕ w, 29)·K per 8-byte word (K odd), then MurmurHash3's fmix64 once. Each round is a
//! bijection of h, so a change to exactly one word always changes the result: a snapshot's
//! checksum catches every single-byte flip, not just most of them. One multiply per word keeps
//! restore (which checks the sum) well under a microsecond.

#[inline]
#[must_use]
fn fmix64(mut h: u64) -> u64 {
    h ^= h >> 33;
    h = h.wrapping_mul(0xff51_afd7_ed55_8ccd);
    h ^= h >> 33;
    h = h.wrapping_mul(0xc4ce_b9fe_1a85_ec53);
    h ^= h >> 33;
    h
}

#[inline]
#[must_use]
fn round(h: u64, w: u64) -> u64 {
    (h ^ w).rotate_left(29).wrapping_mul(0x9fb2_1c65_1e98_df25)
}

#[must_use]
pub fn hash64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0x9e37_79b9_7f4a_7c15 ^ bytes.len() as u64;
    let mut chunks = bytes.chunks_exact(8);
    for c in &mut chunks {
        let w = u64::from_le_bytes([c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]]);
        h = round(h, w);
    }
    let rest = chunks.remainder();
    if !rest.is_empty() {
        let mut tail = [0u8; 8];
        tail[..rest.len()].copy_from_slice(rest);
        h = round(h, u64::from_le_bytes(tail));
    }
    fmix64(h)
}

#[must_use]
pub fn hex(h: u64) -> String {
    format!("{h:016x}")
}

/// 64-bit FNV-1a, fed through `fmt::Write` so that a value's `Debug` text can be hashed as it is
/// written, without building the string. Hashes the identity a snapshot's header carries; a text
/// hash (not `hash64`) because the identity is defined over text: Debug formatting of f64 is
/// exact and the same on every platform.
#[derive(Clone, Copy, Debug)]
pub struct Fnv1a(u64);

impl Fnv1a {
    #[must_use]
    pub const fn new() -> Fnv1a {
        Fnv1a(0xcbf2_9ce4_8422_2325)
    }

    #[must_use]
    pub const fn finish(self) -> u64 {
        self.0
    }
}

impl Default for Fnv1a {
    fn default() -> Self {
        Self::new()
    }
}

impl std::fmt::Write for Fnv1a {
    fn write_str(&mut self, s: &str) -> std::fmt::Result {
        for b in s.bytes() {
            self.0 ^= u64::from(b);
            self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
        }
        Ok(())
    }
}
