//! FMU state: the byte format of `fmi2GetFMUstate` and serialization.
//!
//! An FMU state is always kept in its serialized form, so that get/set and
//! serialize/deserialize share one code path. Layout (little endian):
//!
//! | bytes | content |
//! |---|---|
//! | 8 | magic `PNFMUST\0` |
//! | 4 | format version ([`FORMAT_VERSION`]) |
//! | 4 + n | GUID of the FMU that wrote it (length, UTF-8) |
//! | 8 + m | payload (length, bytes): state machine, time, variables, model state |
//! | 8 | FNV-1a 64 checksum of the payload |
//!
//! Bytes that are truncated, longer than their header says, corrupted, of
//! another format version or of another FMU are refused with a
//! [`StateError`] that says which.

use std::fmt;

const MAGIC: &[u8; 8] = b"PNFMUST\0";
/// Version of the byte format; bytes of another version are refused.
pub const FORMAT_VERSION: u32 = 1;

/// Why bytes are not a usable FMU state.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct StateError(pub String);

impl fmt::Display for StateError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for StateError {}

/// Appends values to a state payload.
#[derive(Default)]
pub struct StateWriter {
    buf: Vec<u8>,
}

impl StateWriter {
    pub fn new() -> Self {
        Self::default()
    }
    pub fn f64(&mut self, x: f64) {
        self.buf.extend_from_slice(&x.to_le_bytes());
    }
    pub fn i32(&mut self, x: i32) {
        self.buf.extend_from_slice(&x.to_le_bytes());
    }
    pub fn u32(&mut self, x: u32) {
        self.buf.extend_from_slice(&x.to_le_bytes());
    }
    pub fn u64(&mut self, x: u64) {
        self.buf.extend_from_slice(&x.to_le_bytes());
    }
    pub fn bool(&mut self, x: bool) {
        self.buf.push(u8::from(x));
    }
    pub fn u8(&mut self, x: u8) {
        self.buf.push(x);
    }
    pub fn str(&mut self, s: &str) {
        self.bytes(s.as_bytes());
    }
    pub fn bytes(&mut self, b: &[u8]) {
        self.u64(b.len() as u64);
        self.buf.extend_from_slice(b);
    }
    pub fn f64s(&mut self, xs: &[f64]) {
        self.u64(xs.len() as u64);
        for &x in xs {
            self.f64(x);
        }
    }
    pub fn into_payload(self) -> Vec<u8> {
        self.buf
    }
}

/// Reads values back from a state payload; every read checks the length.
pub struct StateReader<'a> {
    buf: &'a [u8],
    pos: usize,
}

impl<'a> StateReader<'a> {
    pub fn new(payload: &'a [u8]) -> Self {
        StateReader {
            buf: payload,
            pos: 0,
        }
    }
    fn take(&mut self, n: usize) -> Result<&'a [u8], StateError> {
        let end = self
            .pos
            .checked_add(n)
            .filter(|&e| e <= self.buf.len())
            .ok_or_else(|| {
                StateError(format!(
                    "FMU state is truncated: wanted {n} bytes at offset {} of {}",
                    self.pos,
                    self.buf.len()
                ))
            })?;
        let s = &self.buf[self.pos..end];
        self.pos = end;
        Ok(s)
    }
    fn array<const N: usize>(&mut self) -> Result<[u8; N], StateError> {
        let mut a = [0u8; N];
        a.copy_from_slice(self.take(N)?);
        Ok(a)
    }
    pub fn f64(&mut self) -> Result<f64, StateError> {
        Ok(f64::from_le_bytes(self.array()?))
    }
    pub fn i32(&mut self) -> Result<i32, StateError> {
        Ok(i32::from_le_bytes(self.array()?))
    }
    pub fn u32(&mut self) -> Result<u32, StateError> {
        Ok(u32::from_le_bytes(self.array()?))
    }
    pub fn u64(&mut self) -> Result<u64, StateError> {
        Ok(u64::from_le_bytes(self.array()?))
    }
    pub fn u8(&mut self) -> Result<u8, StateError> {
        Ok(self.take(1)?[0])
    }
    pub fn bool(&mut self) -> Result<bool, StateError> {
        match self.u8()? {
            0 => Ok(false),
            1 => Ok(true),
            b => Err(StateError(format!(
                "FMU state is corrupted: boolean byte {b}"
            ))),
        }
    }
    pub fn bytes(&mut self) -> Result<&'a [u8], StateError> {
        let n = self.u64()?;
        let n =
            usize::try_from(n).map_err(|_| StateError("FMU state is corrupted: length".into()))?;
        self.take(n)
    }
    pub fn string(&mut self) -> Result<String, StateError> {
        let b = self.bytes()?;
        String::from_utf8(b.to_vec())
            .map_err(|_| StateError("FMU state is corrupted: a string is not UTF-8".into()))
    }
    pub fn f64s(&mut self) -> Result<Vec<f64>, StateError> {
        let n = self.u64()?;
        if n > (self.buf.len() - self.pos) as u64 / 8 {
            return Err(StateError(
                "FMU state is truncated: array longer than the bytes".into(),
            ));
        }
        (0..n).map(|_| self.f64()).collect()
    }
    /// Fails unless every byte was read.
    pub fn finish(&self) -> Result<(), StateError> {
        if self.pos == self.buf.len() {
            Ok(())
        } else {
            Err(StateError(format!(
                "FMU state has {} unexpected trailing bytes",
                self.buf.len() - self.pos
            )))
        }
    }
}

fn fnv1a64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325_u64, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// Wraps a payload into the serialized format.
pub fn seal(guid: &str, payload: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(payload.len() + guid.len() + 40);
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(&(guid.len() as u32).to_le_bytes());
    out.extend_from_slice(guid.as_bytes());
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(payload);
    out.extend_from_slice(&fnv1a64(payload).to_le_bytes());
    out
}

/// Checks serialized bytes and returns their payload.
pub fn unseal<'a>(guid: &str, bytes: &'a [u8]) -> Result<&'a [u8], StateError> {
    let mut r = StateReader::new(bytes);
    let magic = r.take(8).map_err(|_| {
        StateError(format!(
            "{} bytes are too short to be an FMU state",
            bytes.len()
        ))
    })?;
    if magic != MAGIC {
        return Err(StateError(
            "bytes are not an FMU state of this product (wrong magic number)".into(),
        ));
    }
    let version = r.u32()?;
    if version != FORMAT_VERSION {
        return Err(StateError(format!(
            "FMU state format version {version} is not supported (this binary reads version {FORMAT_VERSION})"
        )));
    }
    let n = r.u32()? as usize;
    let their_guid = r.take(n)?;
    if their_guid != guid.as_bytes() {
        return Err(StateError(format!(
            "FMU state belongs to another FMU (GUID {}), not to this one ({guid})",
            String::from_utf8_lossy(their_guid)
        )));
    }
    let payload = r.bytes()?;
    let checksum = r.u64()?;
    r.finish()?;
    if checksum != fnv1a64(payload) {
        return Err(StateError(
            "FMU state is corrupted (checksum mismatch)".into(),
        ));
    }
    Ok(payload)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_and_refusals() {
        let mut w = StateWriter::new();
        w.f64(1.5);
        w.i32(-3);
        w.bool(true);
        w.str("ä%s");
        w.f64s(&[1.0, 2.0]);
        let sealed = seal("{g}", &w.into_payload());
        let p = unseal("{g}", &sealed).unwrap();
        let mut r = StateReader::new(p);
        assert_eq!(r.f64().unwrap(), 1.5);
        assert_eq!(r.i32().unwrap(), -3);
        assert!(r.bool().unwrap());
        assert_eq!(r.string().unwrap(), "ä%s");
        assert_eq!(r.f64s().unwrap(), vec![1.0, 2.0]);
        r.finish().unwrap();
        assert!(r.f64().is_err());

        for cut in 0..sealed.len() {
            let e = unseal("{g}", &sealed[..cut]).unwrap_err();
            assert!(
                e.0.contains("short") || e.0.contains("truncated"),
                "{cut}: {e}"
            );
        }
        assert!(unseal("{other}", &sealed)
            .unwrap_err()
            .0
            .contains("another FMU"));
        let mut bad = sealed.clone();
        let last = bad.len() - 9;
        bad[last] ^= 1;
        assert!(unseal("{g}", &bad).unwrap_err().0.contains("checksum"));
        let mut longer = sealed.clone();
        longer.push(0);
        assert!(unseal("{g}", &longer).unwrap_err().0.contains("trailing"));
        let mut v2 = sealed;
        v2[8] = 2;
        assert!(unseal("{g}", &v2).unwrap_err().0.contains("version 2"));
        assert!(unseal("{g}", b"garbage!garbage!")
            .unwrap_err()
            .0
            .contains("magic"));
    }
}
