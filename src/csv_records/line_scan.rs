//! Where the commas of a plain CSV line are, found 64 bytes a step, with whether the line is
//! plain (no `"`, no `\r`) and ASCII.
//!
//! One pass over the line, where finding each comma by its own search (`memchr`) cost a search's
//! set-up per field (on 12-22, 1,080 instructions of a row of `gangway solve`'s 20 fields). On
//! x86-64 a step is four of SSE2's sixteen-byte comparisons, which every x86-64 has; elsewhere
//! it is a loop over the 64 bytes, which gives the same masks (a test checks the two against
//! each other).

/// The bytes a step takes.
const STEP: usize = 64;

/// Where in a chunk of [`STEP`] bytes the commas are, where a `"` or `\r` is (either), and where
/// a byte is not ASCII (0x80 and above): bit k for byte k.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Masks {
    commas: u64,
    quotes_or_returns: u64,
    not_ascii: u64,
}

/// The masks of `chunk` by SSE2, sixteen bytes at a time.
#[cfg(target_arch = "x86_64")]
fn masks(chunk: &[u8; STEP]) -> Masks {
    use std::arch::x86_64::{__m128i, _mm_cmpeq_epi8, _mm_loadu_si128, _mm_movemask_epi8, _mm_or_si128, _mm_set1_epi8};
    let mut m = Masks { commas: 0, quotes_or_returns: 0, not_ascii: 0 };
    for (k, part) in chunk.chunks_exact(16).enumerate() {
        // SAFETY: SSE2 is part of every x86-64 processor, and the load reads the sixteen bytes
        // of the part it borrows (an unaligned load: it needs no alignment).
        let (commas, quotes_or_returns, not_ascii) = unsafe {
            let bytes = _mm_loadu_si128(part.as_ptr().cast::<__m128i>());
            let equal = |b: u8| _mm_cmpeq_epi8(bytes, _mm_set1_epi8(b as i8));
            (
                _mm_movemask_epi8(equal(b',')),
                _mm_movemask_epi8(_mm_or_si128(equal(b'"'), equal(b'\r'))),
                // The mask of each byte's top bit, set from 0x80 up.
                _mm_movemask_epi8(bytes),
            )
        };
        // Each mask is sixteen bits, of a non-negative i32.
        m.commas |= (commas as u64) << (16 * k);
        m.quotes_or_returns |= (quotes_or_returns as u64) << (16 * k);
        m.not_ascii |= (not_ascii as u64) << (16 * k);
    }
    m
}

/// The masks of `chunk`, byte by byte: what [`masks`] is elsewhere, and its reference.
#[cfg_attr(target_arch = "x86_64", allow(dead_code))]
fn masks_byte_by_byte(chunk: &[u8; STEP]) -> Masks {
    let mut m = Masks { commas: 0, quotes_or_returns: 0, not_ascii: 0 };
    for (k, &b) in chunk.iter().enumerate() {
        m.commas |= u64::from(b == b',') << k;
        m.quotes_or_returns |= u64::from(b == b'"' || b == b'\r') << k;
        m.not_ascii |= u64::from(!b.is_ascii()) << k;
    }
    m
}

#[cfg(not(target_arch = "x86_64"))]
use masks_byte_by_byte as masks;

/// A plain line's fields: pushes onto `fields` each field of `body` (a line without its line
/// end) as its start and end, both offset by `first`, and returns whether every byte is ASCII;
/// `None`, with `fields` holding what was found so far, when `body` has a `"` or `\r` (the line
/// is not plain and must be parsed).
pub(super) fn plain_fields(body: &[u8], first: usize, fields: &mut Vec<(usize, usize)>) -> Option<bool> {
    let mut ascii = true;
    let mut start = first;
    let mut chunks = body.chunks_exact(STEP);
    let mut scan = |chunk: &[u8; STEP], offset: usize, fields: &mut Vec<(usize, usize)>| {
        let m = masks(chunk);
        if m.quotes_or_returns != 0 {
            return None;
        }
        ascii &= m.not_ascii == 0;
        let mut commas = m.commas;
        while commas != 0 {
            let comma = first + offset + commas.trailing_zeros() as usize;
            fields.push((start, comma));
            start = comma + 1;
            commas &= commas - 1;
        }
        Some(())
    };
    let mut offset = 0;
    for chunk in &mut chunks {
        scan(chunk.try_into().expect("a chunk of STEP bytes"), offset, fields)?;
        offset += STEP;
    }
    let rest = chunks.remainder();
    if !rest.is_empty() {
        // Zeros after the last bytes: no comma, quote or return, and ASCII.
        let mut padded = [0; STEP];
        padded[..rest.len()].copy_from_slice(rest);
        scan(&padded, offset, fields)?;
    }
    fields.push((start, first + body.len()));
    Some(ascii)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A random byte from the ones the scan tells apart, and others.
    fn byte(seed: &mut u64) -> u8 {
        *seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        let alphabet = b",,,\"\r\n 0.5e-x\x00\x7f\x80\xc3\xa9\xff";
        alphabet[(*seed >> 33) as usize % alphabet.len()]
    }

    #[test]
    fn the_sse2_masks_are_the_byte_by_byte_ones() {
        let mut seed = 7;
        for _ in 0..10_000 {
            let chunk: [u8; STEP] = std::array::from_fn(|_| byte(&mut seed));
            assert_eq!(masks(&chunk), masks_byte_by_byte(&chunk), "{chunk:?}");
        }
    }

    #[test]
    fn a_plain_lines_fields_are_its_text_split_at_commas_at_every_length_and_offset() {
        let mut seed = 11;
        for length in 0..200 {
            for _ in 0..50 {
                let body: Vec<u8> = (0..length).map(|_| byte(&mut seed)).filter(|b| !matches!(b, b'"' | b'\r')).collect();
                let first = (seed >> 40) as usize % 5;
                let mut fields = Vec::new();
                let ascii = plain_fields(&body, first, &mut fields).expect("no quote or return: plain");
                let mut expected = Vec::new();
                let mut start = 0;
                for piece in body.split(|&b| b == b',') {
                    expected.push((first + start, first + start + piece.len()));
                    start += piece.len() + 1;
                }
                assert_eq!(fields, expected, "{body:?}");
                assert_eq!(ascii, body.is_ascii(), "{body:?}");
            }
        }
    }

    #[test]
    fn a_quote_or_a_return_anywhere_makes_a_line_not_plain() {
        for special in [b'"', b'\r'] {
            for length in 1..140 {
                for at in 0..length {
                    let mut body = vec![b'1'; length];
                    body[at] = special;
                    assert_eq!(plain_fields(&body, 0, &mut Vec::new()), None, "{special} at {at} of {length}");
                }
            }
        }
    }
}
