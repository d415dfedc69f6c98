//! Names for inputs' contents in summaries and caches.

/// FNV-1a (64 bits) of `bytes`, as hex: names an input's content in the summary (not a
/// cryptographic hash).
pub fn content_hash(bytes: &[u8]) -> String {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for byte in bytes {
        hash ^= u64::from(*byte);
        hash = hash.wrapping_mul(0x0100_0000_01b3);
    }
    format!("{hash:016x}")
}
