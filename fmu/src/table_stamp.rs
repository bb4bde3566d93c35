//! The variable-table stamp: a content hash of the source the variable table is generated from,
//! embedded in the library as a byte string with a marker, so that the packager can prove that a
//! binary it cannot load (a Windows DLL, an ARM library) was built from the same table as the
//! host library that writes modelDescription.xml.
//!
//! The table is code (`variables.rs`: the rows, value references, ranges; `setup.rs`: the setup the
//! rows are made from and the GUID), so the hash is over those two files' bytes, computed at
//! compile time (FNV-1a, 64 bit: a check against stale or mixed builds, not against forgery). Two
//! binaries with the same stamp generate the same table, the same value references and the same
//! GUID for every bearing file.
//!
//! In the file the stamp reads `TILTPAD-VARIABLE-TABLE-FNV1A64=` followed by 16 lowercase hex
//! digits and `;`. [`find_in`] scans a file's bytes for it.

/// What precedes the hash in the file.
pub const MARKER: &[u8] = b"TILTPAD-VARIABLE-TABLE-FNV1A64=";
const HEX_DIGITS: usize = 16;
const STAMP_LEN: usize = MARKER.len() + HEX_DIGITS + 1;

const fn fnv1a(mut hash: u64, bytes: &[u8]) -> u64 {
    let mut i = 0;
    while i < bytes.len() {
        hash ^= bytes[i] as u64;
        hash = hash.wrapping_mul(0x0000_0100_0000_01b3);
        i += 1;
    }
    hash
}

/// The hash of the table's source.
pub const TABLE_HASH: u64 = {
    let h = fnv1a(0xcbf2_9ce4_8422_2325, include_bytes!("variables.rs"));
    fnv1a(h, include_bytes!("setup.rs"))
};

const fn stamp() -> [u8; STAMP_LEN] {
    let mut out = [0u8; STAMP_LEN];
    let mut i = 0;
    while i < MARKER.len() {
        out[i] = MARKER[i];
        i += 1;
    }
    let digits = b"0123456789abcdef";
    let mut d = 0;
    while d < HEX_DIGITS {
        out[MARKER.len() + d] = digits[((TABLE_HASH >> (60 - 4 * d)) & 0xf) as usize];
        d += 1;
    }
    out[STAMP_LEN - 1] = b';';
    out
}

/// The stamp as it is in this library's file. `#[used]` and the read in [`own`] keep it there.
#[used]
static STAMP: [u8; STAMP_LEN] = stamp();

/// This library's table hash, as 16 hex digits, read from the embedded stamp (through
/// `black_box`, so that the linker cannot drop the static as unreferenced).
pub fn own() -> String {
    let s: &[u8; STAMP_LEN] = std::hint::black_box(&STAMP);
    String::from_utf8_lossy(&s[MARKER.len()..STAMP_LEN - 1]).into_owned()
}

/// The table hashes stamped in a file's bytes (normally exactly one), in the order found.
pub fn find_in(bytes: &[u8]) -> Vec<String> {
    let mut found: Vec<String> = Vec::new();
    let mut from = 0;
    while let Some(at) = find(&bytes[from..], MARKER) {
        let start = from + at + MARKER.len();
        from = start;
        let Some(tail) = bytes.get(start..start + HEX_DIGITS + 1) else { break };
        let (hex, end) = tail.split_at(HEX_DIGITS);
        // Only a whole stamp counts (the marker alone may occur elsewhere, e.g. in a message).
        if end == b";" && hex.iter().all(|c| c.is_ascii_digit() || (b'a'..=b'f').contains(c)) {
            let h = String::from_utf8_lossy(hex).into_owned();
            if !found.contains(&h) {
                found.push(h);
            }
        }
    }
    found
}

fn find(haystack: &[u8], needle: &[u8]) -> Option<usize> {
    haystack.windows(needle.len()).position(|w| w == needle)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_stamp_is_found_in_bytes_around_it_and_only_whole() {
        let mut file = b"\x7fELF junk".to_vec();
        file.extend_from_slice(MARKER);
        file.extend_from_slice(b"not-hex");
        file.extend_from_slice(&STAMP);
        file.extend_from_slice(b"\0more");
        assert_eq!(find_in(&file), vec![own()]);
        assert_eq!(own().len(), 16);
        assert_eq!(own(), format!("{TABLE_HASH:016x}"));
        assert!(find_in(b"no stamp here").is_empty());
        // A truncated stamp at the end of a file.
        assert!(find_in(&STAMP[..STAMP_LEN - 2]).is_empty());
    }

    #[test]
    fn fnv1a_matches_its_published_test_vectors() {
        // From the FNV reference (draft-eastlake-fnv): "" and "a" and "foobar".
        assert_eq!(fnv1a(0xcbf2_9ce4_8422_2325, b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a(0xcbf2_9ce4_8422_2325, b"a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(fnv1a(0xcbf2_9ce4_8422_2325, b"foobar"), 0x8594_4171_f739_67e8);
    }
}
