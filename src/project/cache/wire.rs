//! The byte layout of the cache payloads: little-endian integers, every `f64` as its IEEE
//! bits (so a value read back is the value written, bit for bit: NaN payloads, −0 and
//! subnormals included), strings and sequences length-prefixed. A payload that ends early,
//! holds an impossible length or a tag out of range is [`CacheMiss::Corrupt`], never a panic.

use serde::Serialize;
use serde::de::DeserializeOwned;

/// Why a cache file was not used.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum CacheMiss {
    /// No file for this key.
    Absent,
    /// The file exists but is unreadable, truncated, of another version or fails its
    /// checksum; it will be rebuilt.
    Corrupt(String),
}

fn truncated() -> CacheMiss {
    CacheMiss::Corrupt("truncated".into())
}

/// A cursor over a payload.
pub(crate) struct Reader<'a> {
    b: &'a [u8],
    p: usize,
}

impl<'a> Reader<'a> {
    pub(crate) fn new(b: &'a [u8]) -> Self {
        Self { b, p: 0 }
    }

    /// Bytes read so far.
    pub(crate) fn position(&self) -> usize {
        self.p
    }

    pub(crate) fn take(&mut self, n: usize) -> Result<&'a [u8], CacheMiss> {
        let end = self.p.checked_add(n).filter(|&e| e <= self.b.len()).ok_or_else(truncated)?;
        let s = &self.b[self.p..end];
        self.p = end;
        Ok(s)
    }

    pub(crate) fn u32(&mut self) -> Result<u32, CacheMiss> {
        Ok(u32::from_le_bytes(self.take(4)?.try_into().map_err(|_| truncated())?))
    }

    pub(crate) fn u64(&mut self) -> Result<u64, CacheMiss> {
        Ok(u64::from_le_bytes(self.take(8)?.try_into().map_err(|_| truncated())?))
    }

    pub(crate) fn f64s(&mut self, n: usize) -> Result<Vec<f64>, CacheMiss> {
        let s = self.take(n.checked_mul(8).ok_or_else(truncated)?)?;
        Ok(s.chunks_exact(8)
            .map(|c| f64::from_le_bytes([c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]]))
            .collect())
    }

    /// A length that the rest of the payload can hold at `min_size` bytes per element (a
    /// corrupted length must not allocate gigabytes before failing).
    fn len(&mut self, min_size: usize) -> Result<usize, CacheMiss> {
        let n = usize::try_from(self.u64()?).map_err(|_| truncated())?;
        if n.checked_mul(min_size.max(1)).is_none_or(|bytes| bytes > self.b.len() - self.p) {
            return Err(truncated());
        }
        Ok(n)
    }

    /// Every byte read: trailing bytes are a corrupt payload.
    pub(crate) fn finish(&self) -> Result<(), CacheMiss> {
        if self.p == self.b.len() { Ok(()) } else { Err(CacheMiss::Corrupt("trailing bytes".into())) }
    }
}

/// A value with a cache layout.
pub(crate) trait Wire: Sized {
    /// Fewest bytes one value takes (bounds the lengths read).
    const MIN_SIZE: usize = 1;
    fn put(&self, b: &mut Vec<u8>);
    fn get(r: &mut Reader<'_>) -> Result<Self, CacheMiss>;
}

impl Wire for f64 {
    const MIN_SIZE: usize = 8;
    fn put(&self, b: &mut Vec<u8>) {
        b.extend_from_slice(&self.to_bits().to_le_bytes());
    }
    fn get(r: &mut Reader<'_>) -> Result<Self, CacheMiss> {
        Ok(f64::from_bits(r.u64()?))
    }
}

impl Wire for usize {
    const MIN_SIZE: usize = 8;
    fn put(&self, b: &mut Vec<u8>) {
        b.extend_from_slice(&(*self as u64).to_le_bytes());
    }
    fn get(r: &mut Reader<'_>) -> Result<Self, CacheMiss> {
        usize::try_from(r.u64()?).map_err(|_| truncated())
    }
}

impl Wire for String {
    const MIN_SIZE: usize = 8;
    fn put(&self, b: &mut Vec<u8>) {
        self.len().put(b);
        b.extend_from_slice(self.as_bytes());
    }
    fn get(r: &mut Reader<'_>) -> Result<Self, CacheMiss> {
        let n = r.len(1)?;
        String::from_utf8(r.take(n)?.to_vec()).map_err(|_| CacheMiss::Corrupt("not UTF-8".into()))
    }
}

impl<T: Wire> Wire for Vec<T> {
    const MIN_SIZE: usize = 8;
    fn put(&self, b: &mut Vec<u8>) {
        self.len().put(b);
        for x in self {
            x.put(b);
        }
    }
    fn get(r: &mut Reader<'_>) -> Result<Self, CacheMiss> {
        let n = r.len(T::MIN_SIZE)?;
        (0..n).map(|_| T::get(r)).collect()
    }
}

impl<T: Wire> Wire for Option<T> {
    fn put(&self, b: &mut Vec<u8>) {
        match self {
            None => b.push(0),
            Some(x) => {
                b.push(1);
                x.put(b);
            }
        }
    }
    fn get(r: &mut Reader<'_>) -> Result<Self, CacheMiss> {
        match r.take(1)?[0] {
            0 => Ok(None),
            1 => Ok(Some(T::get(r)?)),
            t => Err(CacheMiss::Corrupt(format!("option tag {t}"))),
        }
    }
}

impl<T: Wire, const N: usize> Wire for [T; N] {
    const MIN_SIZE: usize = N * T::MIN_SIZE;
    fn put(&self, b: &mut Vec<u8>) {
        for x in self {
            x.put(b);
        }
    }
    fn get(r: &mut Reader<'_>) -> Result<Self, CacheMiss> {
        let v = (0..N).map(|_| T::get(r)).collect::<Result<Vec<T>, _>>()?;
        v.try_into().map_err(|_| truncated())
    }
}

/// A unit enum by its serde name (`"dirlik"`, `"abs_y"`, …): the names are the JSON's, so
/// a renamed or removed variant reads as a miss, never as another variant.
pub(crate) fn put_named<T: Serialize>(v: &T, b: &mut Vec<u8>) {
    // Unit enums serialise infallibly.
    serde_json::to_string(v).unwrap_or_default().put(b);
}

pub(crate) fn get_named<T: DeserializeOwned>(r: &mut Reader<'_>) -> Result<T, CacheMiss> {
    let s = String::get(r)?;
    serde_json::from_str(&s).map_err(|_| CacheMiss::Corrupt(format!("unknown name {s}")))
}

/// One of the `names` (a `&'static str` field).
pub(crate) fn get_static(r: &mut Reader<'_>, names: &[&'static str]) -> Result<&'static str, CacheMiss> {
    let s = String::get(r)?;
    names.iter().copied().find(|n| *n == s).ok_or_else(|| CacheMiss::Corrupt(format!("unknown name {s}")))
}
