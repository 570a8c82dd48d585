//! Exact snapshots of state, for checkpoints that resume training bit for bit.
//!
//! Every number is written as its little-endian bits (a decimal round trip
//! through JSON can move an f32 by one ulp), and the bytes travel as base64
//! inside the checkpoint's JSON. Each stateful type saves and loads itself
//! next to its definition; `load` fills an object freshly built from the same
//! config, so shapes come from the config and are only checked here.
use crate::error::{Error, Result};

/// State that can be written out and read back into a like-shaped object.
pub trait Snapshot {
    fn save(&self, w: &mut Writer);
    fn load(&mut self, r: &mut Reader) -> Result<()>;
}

#[derive(Default)]
pub struct Writer {
    bytes: Vec<u8>,
}

impl Writer {
    pub fn u64(&mut self, v: u64) {
        self.bytes.extend_from_slice(&v.to_le_bytes());
    }
    pub fn f64(&mut self, v: f64) {
        self.u64(v.to_bits());
    }
    pub fn f32(&mut self, v: f32) {
        self.u64(v.to_bits() as u64);
    }
    pub fn bool(&mut self, v: bool) {
        self.u64(v as u64);
    }
    pub fn opt_f64(&mut self, v: Option<f64>) {
        self.bool(v.is_some());
        self.f64(v.unwrap_or(0.0));
    }
    pub fn str(&mut self, s: &str) {
        self.u64(s.len() as u64);
        self.bytes.extend_from_slice(s.as_bytes());
    }
    pub fn f32s(&mut self, xs: &[f32]) {
        self.u64(xs.len() as u64);
        xs.iter().for_each(|&x| self.f32(x));
    }
    pub fn bools(&mut self, xs: &[bool]) {
        self.u64(xs.len() as u64);
        xs.iter().for_each(|&x| self.bool(x));
    }
    pub fn into_base64(self) -> String {
        base64_encode(&self.bytes)
    }
}

pub struct Reader {
    bytes: Vec<u8>,
    pos: usize,
}

fn corrupt(what: &str) -> Error {
    Error::new(format!("checkpoint: the state is damaged or from another config ({what})"))
}

impl Reader {
    pub fn from_base64(text: &str) -> Result<Reader> {
        let bytes = base64_decode(text).ok_or_else(|| Error::new("checkpoint: \"state\" is not valid base64"))?;
        Ok(Reader { bytes, pos: 0 })
    }
    pub fn u64(&mut self) -> Result<u64> {
        let end = self.pos + 8;
        let chunk = self.bytes.get(self.pos..end).ok_or_else(|| corrupt("it ends early"))?;
        self.pos = end;
        Ok(u64::from_le_bytes(chunk.try_into().expect("8 bytes")))
    }
    pub fn f64(&mut self) -> Result<f64> {
        Ok(f64::from_bits(self.u64()?))
    }
    pub fn f32(&mut self) -> Result<f32> {
        let bits = self.u64()?;
        u32::try_from(bits).map(f32::from_bits).map_err(|_| corrupt("an f32 out of range"))
    }
    pub fn bool(&mut self) -> Result<bool> {
        match self.u64()? {
            0 => Ok(false),
            1 => Ok(true),
            _ => Err(corrupt("a flag that is neither 0 nor 1")),
        }
    }
    pub fn opt_f64(&mut self) -> Result<Option<f64>> {
        let some = self.bool()?;
        let v = self.f64()?;
        Ok(some.then_some(v))
    }
    /// A length, checked against what the config makes (`want`), or at most `max` when it can vary.
    pub fn len(&mut self, want: Option<usize>, max: usize) -> Result<usize> {
        let n = self.u64()?;
        let ok = match want {
            Some(w) => n == w as u64,
            None => n <= max as u64 && n <= (self.bytes.len() - self.pos) as u64,
        };
        if ok { Ok(n as usize) } else { Err(corrupt("a length that does not fit")) }
    }
    pub fn str(&mut self) -> Result<String> {
        let n = self.len(None, usize::MAX)?;
        let s = self.bytes[self.pos..self.pos + n].to_vec();
        self.pos += n;
        String::from_utf8(s).map_err(|_| corrupt("text that is not UTF-8"))
    }
    /// Fills `xs`, whose length the config fixed.
    pub fn f32s_into(&mut self, xs: &mut [f32]) -> Result<()> {
        self.len(Some(xs.len()), 0)?;
        for x in xs {
            *x = self.f32()?;
        }
        Ok(())
    }
    /// A list of any length (episode records).
    pub fn f32s(&mut self) -> Result<Vec<f32>> {
        let n = self.len(None, usize::MAX)?;
        (0..n).map(|_| self.f32()).collect()
    }
    pub fn bools_into(&mut self, xs: &mut [bool]) -> Result<()> {
        self.len(Some(xs.len()), 0)?;
        for x in xs {
            *x = self.bool()?;
        }
        Ok(())
    }
    /// Every byte must have been read: trailing bytes mean another layout.
    pub fn finish(&self) -> Result<()> {
        if self.pos == self.bytes.len() { Ok(()) } else { Err(corrupt("bytes left over")) }
    }
}

const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

/// Standard base64 with `=` padding: how a checkpoint's state bytes travel in JSON.
pub fn base64_encode(bytes: &[u8]) -> String {
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [chunk[0], *chunk.get(1).unwrap_or(&0), *chunk.get(2).unwrap_or(&0)];
        let n = (b[0] as u32) << 16 | (b[1] as u32) << 8 | b[2] as u32;
        for i in 0..4 {
            if i <= chunk.len() {
                out.push(ALPHABET[(n >> (18 - 6 * i) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

/// The inverse of [`base64_encode`]; `None` for anything it could not have written.
pub fn base64_decode(text: &str) -> Option<Vec<u8>> {
    let text = text.as_bytes();
    if text.len() % 4 != 0 {
        return None;
    }
    let mut out = Vec::with_capacity(text.len() / 4 * 3);
    for (q, quad) in text.chunks(4).enumerate() {
        let last = q + 1 == text.len() / 4;
        let pad = quad.iter().rev().take_while(|&&c| c == b'=').count();
        if pad > 2 || (pad > 0 && !last) {
            return None;
        }
        let mut n = 0u32;
        for &c in &quad[..4 - pad] {
            n = n << 6 | ALPHABET.iter().position(|&a| a == c)? as u32;
        }
        n <<= 6 * pad as u32;
        out.extend_from_slice(&n.to_be_bytes()[1..4 - pad]);
    }
    Some(out)
}
