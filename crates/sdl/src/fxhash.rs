//! A small, fast, non-cryptographic hasher for the parser's maps (symbol
//! tables keyed by interned ids, the identifier interner). The keys come
//! from the scene being parsed, never from an adversary who profits from
//! collisions beyond slowing their own parse, and SipHash showed up at
//! several percent of parse time.

use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

/// Multiply-rotate hashing in the style of rustc's FxHasher.
#[derive(Default, Clone, Copy)]
pub struct FxHasher {
    hash: u64,
}

const SEED: u64 = 0x51_7c_c1_b7_27_22_0a_95;

impl FxHasher {
    #[inline]
    fn add(&mut self, word: u64) {
        self.hash = (self.hash.rotate_left(5) ^ word).wrapping_mul(SEED);
    }
}

impl Hasher for FxHasher {
    #[inline]
    fn write(&mut self, bytes: &[u8]) {
        let mut chunks = bytes.chunks_exact(8);
        for c in &mut chunks {
            self.add(u64::from_le_bytes(c.try_into().expect("8 bytes")));
        }
        // The last 1-7 bytes as a little-endian word padded with zeros,
        // read in fixed-size pieces: a copy into a buffer was a call to
        // memmove for every identifier the interner hashed.
        let mut rest = chunks.remainder();
        if !rest.is_empty() {
            let mut word = 0u64;
            let mut shift = 0;
            if let Some((four, tail)) = rest.split_first_chunk::<4>() {
                word = u64::from(u32::from_le_bytes(*four));
                shift = 32;
                rest = tail;
            }
            if let Some((two, tail)) = rest.split_first_chunk::<2>() {
                word |= u64::from(u16::from_le_bytes(*two)) << shift;
                shift += 16;
                rest = tail;
            }
            if let Some(&one) = rest.first() {
                word |= u64::from(one) << shift;
            }
            self.add(word);
        }
    }

    #[inline]
    fn write_u8(&mut self, i: u8) {
        self.add(u64::from(i));
    }

    #[inline]
    fn write_u32(&mut self, i: u32) {
        self.add(u64::from(i));
    }

    #[inline]
    fn write_u64(&mut self, i: u64) {
        self.add(i);
    }

    #[inline]
    fn write_usize(&mut self, i: usize) {
        self.add(i as u64);
    }

    #[inline]
    fn finish(&self) -> u64 {
        self.hash
    }
}

/// A `HashMap` with [`FxHasher`].
pub type FxHashMap<K, V> = HashMap<K, V, BuildHasherDefault<FxHasher>>;

/// A `HashSet` with [`FxHasher`].
pub type FxHashSet<K> = std::collections::HashSet<K, BuildHasherDefault<FxHasher>>;

/// A `HashMap` with SipHash under fixed keys: well mixed for keys whose low
/// bits say little (aligned pointers, the bits of round floats), where
/// [`FxHasher`] would crowd a few buckets, and, unlike std's `RandomState`,
/// the same probing in every run, so a fuzzing run of a commit repeats.
pub type StableHashMap<K, V> = HashMap<K, V, BuildHasherDefault<std::hash::DefaultHasher>>;

/// A `HashSet` with the hashing of [`StableHashMap`] (no system call for
/// random keys either: std's first `RandomState` asks the kernel).
pub type StableHashSet<K> =
    std::collections::HashSet<K, BuildHasherDefault<std::hash::DefaultHasher>>;

#[cfg(test)]
mod tests {
    use super::*;

    /// The tail of a byte string hashes as one zero-padded little-endian
    /// word, whatever its length.
    #[test]
    fn tail_bytes_are_one_padded_word() {
        let bytes: Vec<u8> = (1..=23).collect();
        for len in 0..=bytes.len() {
            let s = &bytes[..len];
            let mut h = FxHasher::default();
            h.write(s);
            let mut want = FxHasher::default();
            for c in s.chunks(8) {
                let mut buf = [0u8; 8];
                buf[..c.len()].copy_from_slice(c);
                want.add(u64::from_le_bytes(buf));
            }
            assert_eq!(h.finish(), want.finish(), "length {len}");
        }
    }
}
