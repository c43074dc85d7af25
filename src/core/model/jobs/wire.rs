//! The bytes a [`super::Work`] and its [`super::Answer`] cross to the
//! page's Web Worker as: a tag byte per value, lengths as u64, numbers
//! little-endian, strings as UTF-8. The page and the worker pass these
//! bytes on without reading them; only this module writes or reads them,
//! on both sides of the same wasm module, so they cannot disagree.

/// Appends values to a buffer.
#[derive(Debug, Default)]
pub(super) struct Writer {
    pub bytes: Vec<u8>,
}

impl Writer {
    pub fn u8(&mut self, v: u8) -> &mut Self {
        self.bytes.push(v);
        self
    }

    pub fn u64(&mut self, v: u64) -> &mut Self {
        self.bytes.extend_from_slice(&v.to_le_bytes());
        self
    }

    pub fn usize(&mut self, v: usize) -> &mut Self {
        self.u64(v as u64)
    }

    pub fn f64(&mut self, v: f64) -> &mut Self {
        self.bytes.extend_from_slice(&v.to_le_bytes());
        self
    }

    pub fn str(&mut self, s: &str) -> &mut Self {
        self.usize(s.len());
        self.bytes.extend_from_slice(s.as_bytes());
        self
    }

    pub fn opt_str(&mut self, s: Option<&str>) -> &mut Self {
        match s {
            None => self.u8(0),
            Some(s) => self.u8(1).str(s),
        }
    }

    pub fn raw(&mut self, b: &[u8]) -> &mut Self {
        self.usize(b.len());
        self.bytes.extend_from_slice(b);
        self
    }

    /// RGB triples of f32, as a count of triples then the numbers.
    pub fn rgb32(&mut self, v: &[[f32; 3]]) -> &mut Self {
        self.usize(v.len());
        self.bytes.reserve(12 * v.len());
        for x in v.iter().flatten() {
            self.bytes.extend_from_slice(&x.to_le_bytes());
        }
        self
    }

    /// RGB triples of f64, as a count of triples then the numbers.
    pub fn rgb64(&mut self, v: &[[f64; 3]]) -> &mut Self {
        self.usize(v.len());
        self.bytes.reserve(24 * v.len());
        for x in v.iter().flatten() {
            self.bytes.extend_from_slice(&x.to_le_bytes());
        }
        self
    }

    pub fn f64s(&mut self, v: &[f64]) -> &mut Self {
        self.usize(v.len());
        for x in v {
            self.f64(*x);
        }
        self
    }
}

/// Reads values back in the order they were written; each error says what
/// was being read and where the bytes ended or went wrong.
#[derive(Debug)]
pub(super) struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    pub fn new(bytes: &'a [u8]) -> Self {
        Reader { bytes, at: 0 }
    }

    fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8], String> {
        let end = self.at.checked_add(n).filter(|&e| e <= self.bytes.len()).ok_or_else(|| {
            format!("{what}: the message ends at byte {} of {} (needs {n} more)", self.at, self.bytes.len())
        })?;
        let slice = &self.bytes[self.at..end];
        self.at = end;
        Ok(slice)
    }

    pub fn u8(&mut self, what: &str) -> Result<u8, String> {
        Ok(self.take(1, what)?[0])
    }

    pub fn u64(&mut self, what: &str) -> Result<u64, String> {
        let b = self.take(8, what)?;
        Ok(u64::from_le_bytes(b.try_into().map_err(|_| what.to_string())?))
    }

    pub fn usize(&mut self, what: &str) -> Result<usize, String> {
        usize::try_from(self.u64(what)?).map_err(|_| format!("{what}: too large for this machine"))
    }

    /// A count of `size`-byte items that must still fit in the message
    /// (so a corrupt length fails here instead of allocating).
    fn count(&mut self, size: usize, what: &str) -> Result<usize, String> {
        let n = self.usize(what)?;
        let left = self.bytes.len() - self.at;
        if n.checked_mul(size).is_none_or(|b| b > left) {
            return Err(format!("{what}: {n} items of {size} bytes, {left} bytes left"));
        }
        Ok(n)
    }

    pub fn f64(&mut self, what: &str) -> Result<f64, String> {
        let b = self.take(8, what)?;
        Ok(f64::from_le_bytes(b.try_into().map_err(|_| what.to_string())?))
    }

    pub fn str(&mut self, what: &str) -> Result<String, String> {
        let n = self.count(1, what)?;
        let b = self.take(n, what)?;
        String::from_utf8(b.to_vec()).map_err(|_| format!("{what}: not UTF-8"))
    }

    pub fn opt_str(&mut self, what: &str) -> Result<Option<String>, String> {
        match self.u8(what)? {
            0 => Ok(None),
            1 => self.str(what).map(Some),
            t => Err(format!("{what}: tag {t} is neither none (0) nor some (1)")),
        }
    }

    pub fn raw(&mut self, what: &str) -> Result<Vec<u8>, String> {
        let n = self.count(1, what)?;
        Ok(self.take(n, what)?.to_vec())
    }

    pub fn rgb32(&mut self, what: &str) -> Result<Vec<[f32; 3]>, String> {
        let n = self.count(12, what)?;
        let b = self.take(12 * n, what)?;
        let f = |c: &[u8]| f32::from_le_bytes([c[0], c[1], c[2], c[3]]);
        Ok(b.chunks_exact(12).map(|c| [f(&c[0..4]), f(&c[4..8]), f(&c[8..12])]).collect())
    }

    pub fn rgb64(&mut self, what: &str) -> Result<Vec<[f64; 3]>, String> {
        let n = self.count(24, what)?;
        let b = self.take(24 * n, what)?;
        let f = |c: &[u8]| f64::from_le_bytes([c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]]);
        Ok(b.chunks_exact(24).map(|c| [f(&c[0..8]), f(&c[8..16]), f(&c[16..24])]).collect())
    }

    pub fn f64s(&mut self, what: &str) -> Result<Vec<f64>, String> {
        let n = self.count(8, what)?;
        (0..n).map(|_| self.f64(what)).collect()
    }

    /// Fails unless every byte was read (a message with more than its
    /// values is as wrong as one with fewer).
    pub fn end(&self, what: &str) -> Result<(), String> {
        if self.at == self.bytes.len() {
            Ok(())
        } else {
            Err(format!("{what}: {} bytes after the end", self.bytes.len() - self.at))
        }
    }
}
