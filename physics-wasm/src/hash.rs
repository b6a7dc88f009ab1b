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
