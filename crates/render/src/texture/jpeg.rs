//! A baseline JPEG decoder (ITU-T T.81 sequential Huffman, 8-bit, one to
//! three components with any sampling factors), for `image_map { jpeg }`
//! and height fields. Progressive and arithmetic-coded files are refused
//! with an error.
//!
//! Written from the standard: marker segments, canonical Huffman tables,
//! run-length coded blocks in zigzag order, dequantisation, the 8×8
//! inverse DCT, nearest-neighbour chroma upsampling and the JFIF YCbCr to
//! RGB conversion.

use std::f32::consts::PI;

const ZIGZAG: [usize; 64] = [
    0, 1, 8, 16, 9, 2, 3, 10, 17, 24, 32, 25, 18, 11, 4, 5, 12, 19, 26, 33, 40, 48, 41, 34, 27, 20,
    13, 6, 7, 14, 21, 28, 35, 42, 49, 56, 57, 50, 43, 36, 29, 22, 15, 23, 30, 37, 44, 51, 58, 59,
    52, 45, 38, 31, 39, 46, 53, 60, 61, 54, 47, 55, 62, 63,
];

/// A canonical Huffman table: for each code length, the largest code and
/// where its symbols start.
#[derive(Clone, Default)]
struct Huffman {
    max_code: [i32; 17],
    val_offset: [i32; 17],
    symbols: Vec<u8>,
}

impl Huffman {
    fn new(counts: &[u8; 16], symbols: Vec<u8>) -> Huffman {
        let mut h = Huffman {
            max_code: [-1; 17],
            val_offset: [0; 17],
            symbols,
        };
        let mut code = 0i32;
        let mut k = 0i32;
        for len in 1..=16 {
            let n = counts[len - 1] as i32;
            h.val_offset[len] = k - code;
            code += n;
            k += n;
            h.max_code[len] = if n > 0 { code - 1 } else { -1 };
            code <<= 1;
        }
        h
    }
}

struct Component {
    id: u8,
    h: usize,
    v: usize,
    quant: usize,
    dc_table: usize,
    ac_table: usize,
    /// Blocks across and down (padded to whole MCUs).
    bw: usize,
    bh: usize,
    samples: Vec<u8>,
    pred: i32,
}

struct Bits<'a> {
    data: &'a [u8],
    pos: usize,
    acc: u32,
    n: u32,
}

impl<'a> Bits<'a> {
    fn bit(&mut self) -> Result<u32, String> {
        if self.n == 0 {
            // Past the end, or at a marker, the data is over: pad with ones.
            let mut b = 0xFF;
            if let Some(&byte) = self.data.get(self.pos) {
                match (byte, self.data.get(self.pos + 1)) {
                    (0xFF, Some(0)) => self.pos += 2,
                    (0xFF, _) => {}
                    _ => {
                        b = byte as u32;
                        self.pos += 1;
                    }
                }
            }
            self.acc = b;
            self.n = 8;
        }
        self.n -= 1;
        Ok((self.acc >> self.n) & 1)
    }

    fn bits(&mut self, count: u32) -> Result<i32, String> {
        let mut v = 0i32;
        for _ in 0..count {
            v = (v << 1) | self.bit()? as i32;
        }
        Ok(v)
    }

    fn decode(&mut self, h: &Huffman) -> Result<u8, String> {
        let mut code = 0i32;
        for len in 1..=16 {
            code = (code << 1) | self.bit()? as i32;
            if code <= h.max_code[len] {
                let i = (code + h.val_offset[len]) as usize;
                return h.symbols.get(i).copied().ok_or("bad Huffman code".into());
            }
        }
        Err("bad Huffman code".into())
    }

    /// Skips to the byte after a restart marker.
    fn restart(&mut self) {
        self.n = 0;
        while self.pos + 1 < self.data.len()
            && !(self.data[self.pos] == 0xFF && (0xD0..=0xD7).contains(&self.data[self.pos + 1]))
        {
            self.pos += 1;
        }
        self.pos += 2;
    }
}

fn extend(v: i32, t: u32) -> i32 {
    if t == 0 {
        0
    } else if v < (1 << (t - 1)) {
        v - (1 << t) + 1
    } else {
        v
    }
}

/// The decoded image: width, height and RGB bytes, rows from the top.
pub struct Decoded {
    pub width: usize,
    pub height: usize,
    pub rgb: Vec<[u8; 3]>,
}

pub fn decode(data: &[u8]) -> Result<Decoded, String> {
    if !data.starts_with(&[0xFF, 0xD8]) {
        return Err("not a JPEG file".into());
    }
    let mut quant = [[0u16; 64]; 4];
    let mut dc = vec![Huffman::default(); 4];
    let mut ac = vec![Huffman::default(); 4];
    let mut comps: Vec<Component> = Vec::new();
    let (mut width, mut height) = (0usize, 0usize);
    let mut restart_interval = 0usize;
    let mut pos = 2;
    let cos_table = idct_table();
    loop {
        while pos < data.len() && data[pos] != 0xFF {
            pos += 1;
        }
        while pos < data.len() && data[pos] == 0xFF {
            pos += 1;
        }
        let Some(&marker) = data.get(pos) else {
            return Err("the file ends before its image".into());
        };
        pos += 1;
        if marker == 0xD9 {
            return Err("no image data".into());
        }
        if (0xD0..=0xD7).contains(&marker) || marker == 0x01 {
            continue;
        }
        let len = match data.get(pos..pos + 2) {
            Some(b) => u16::from_be_bytes([b[0], b[1]]) as usize,
            None => return Err("truncated marker segment".into()),
        };
        let seg = data
            .get(pos + 2..pos + len)
            .ok_or("truncated marker segment")?;
        pos += len;
        match marker {
            0xDB => {
                let mut s = seg;
                while !s.is_empty() {
                    let (prec, id) = ((s[0] >> 4) as usize, (s[0] & 3) as usize);
                    let n = if prec == 0 { 64 } else { 128 };
                    let t = s.get(1..1 + n).ok_or("truncated quantisation table")?;
                    for k in 0..64 {
                        quant[id][ZIGZAG[k]] = if prec == 0 {
                            t[k] as u16
                        } else {
                            u16::from_be_bytes([t[2 * k], t[2 * k + 1]])
                        };
                    }
                    s = &s[1 + n..];
                }
            }
            0xC4 => {
                let mut s = seg;
                while s.len() >= 17 {
                    let (class, id) = (s[0] >> 4, (s[0] & 3) as usize);
                    let mut counts = [0u8; 16];
                    counts.copy_from_slice(&s[1..17]);
                    let total: usize = counts.iter().map(|&c| c as usize).sum();
                    let symbols = s.get(17..17 + total).ok_or("truncated Huffman table")?;
                    let h = Huffman::new(&counts, symbols.to_vec());
                    if class == 0 {
                        dc[id] = h;
                    } else {
                        ac[id] = h;
                    }
                    s = &s[17 + total..];
                }
            }
            0xDD => {
                restart_interval = u16::from_be_bytes([seg[0], seg[1]]) as usize;
            }
            0xC0 | 0xC1 => {
                if seg.len() < 6 || seg[0] != 8 {
                    return Err("only 8-bit JPEG files are read".into());
                }
                height = u16::from_be_bytes([seg[1], seg[2]]) as usize;
                width = u16::from_be_bytes([seg[3], seg[4]]) as usize;
                let n = seg[5] as usize;
                for i in 0..n {
                    let c = seg
                        .get(6 + 3 * i..9 + 3 * i)
                        .ok_or("truncated frame header")?;
                    comps.push(Component {
                        id: c[0],
                        h: (c[1] >> 4).max(1) as usize,
                        v: (c[1] & 15).max(1) as usize,
                        quant: (c[2] & 3) as usize,
                        dc_table: 0,
                        ac_table: 0,
                        bw: 0,
                        bh: 0,
                        samples: Vec::new(),
                        pred: 0,
                    });
                }
                if width == 0 || height == 0 || !(n == 1 || n == 3) {
                    return Err("unsupported JPEG frame".into());
                }
            }
            0xC2 | 0xC3 | 0xC5..=0xC7 | 0xC9..=0xCB | 0xCD..=0xCF => {
                return Err("progressive, lossless and arithmetic-coded JPEG files are not read; save it as baseline".into());
            }
            0xDA => {
                if comps.is_empty() {
                    return Err("scan before frame header".into());
                }
                let n = seg[0] as usize;
                for i in 0..n {
                    let (id, t) = (seg[1 + 2 * i], seg[2 + 2 * i]);
                    if let Some(c) = comps.iter_mut().find(|c| c.id == id) {
                        c.dc_table = (t >> 4) as usize & 3;
                        c.ac_table = (t & 15) as usize & 3;
                    }
                }
                decode_scan(
                    &data[pos..],
                    &mut comps,
                    width,
                    height,
                    &quant,
                    &dc,
                    &ac,
                    restart_interval,
                    &cos_table,
                )?;
                return Ok(to_rgb(&comps, width, height));
            }
            _ => {}
        }
    }
}

#[allow(clippy::too_many_arguments)]
fn decode_scan(
    data: &[u8],
    comps: &mut [Component],
    width: usize,
    height: usize,
    quant: &[[u16; 64]; 4],
    dc: &[Huffman],
    ac: &[Huffman],
    restart_interval: usize,
    cos_table: &[[f32; 8]; 8],
) -> Result<(), String> {
    let hmax = comps.iter().map(|c| c.h).max().unwrap_or(1);
    let vmax = comps.iter().map(|c| c.v).max().unwrap_or(1);
    let single = comps.len() == 1;
    let (mcux, mcuy) = if single {
        (width.div_ceil(8), height.div_ceil(8))
    } else {
        (width.div_ceil(8 * hmax), height.div_ceil(8 * vmax))
    };
    for c in comps.iter_mut() {
        if single {
            c.bw = mcux;
            c.bh = mcuy;
        } else {
            c.bw = mcux * c.h;
            c.bh = mcuy * c.v;
        }
        c.samples = vec![0; c.bw * 8 * c.bh * 8];
    }
    let mut bits = Bits {
        data,
        pos: 0,
        acc: 0,
        n: 0,
    };
    let mut block = [0i32; 64];
    let mut mcu = 0;
    for my in 0..mcuy {
        for mx in 0..mcux {
            if restart_interval > 0 && mcu > 0 && mcu % restart_interval == 0 {
                bits.restart();
                for c in comps.iter_mut() {
                    c.pred = 0;
                }
            }
            mcu += 1;
            for c in comps.iter_mut() {
                let (bh, bv) = if single { (1, 1) } else { (c.h, c.v) };
                for by in 0..bv {
                    for bx in 0..bh {
                        block.fill(0);
                        let t = bits.decode(&dc[c.dc_table])? as u32;
                        let diff = extend(bits.bits(t)?, t);
                        c.pred += diff;
                        block[0] = c.pred * quant[c.quant][0] as i32;
                        let mut k = 1;
                        while k < 64 {
                            let rs = bits.decode(&ac[c.ac_table])?;
                            let (r, s) = ((rs >> 4) as usize, (rs & 15) as u32);
                            if s == 0 {
                                if r != 15 {
                                    break;
                                }
                                k += 16;
                                continue;
                            }
                            k += r;
                            if k > 63 {
                                return Err("corrupt JPEG block".into());
                            }
                            let z = ZIGZAG[k];
                            block[z] = extend(bits.bits(s)?, s) * quant[c.quant][z] as i32;
                            k += 1;
                        }
                        let x0 = (mx * bh + bx) * 8;
                        let y0 = (my * bv + by) * 8;
                        idct_block(&block, cos_table, &mut c.samples, c.bw * 8, x0, y0);
                    }
                }
            }
        }
    }
    Ok(())
}

/// `cos((2x + 1)uπ/16)·C(u)/2` for the separable inverse DCT.
fn idct_table() -> [[f32; 8]; 8] {
    let mut t = [[0f32; 8]; 8];
    for (x, row) in t.iter_mut().enumerate() {
        for (u, v) in row.iter_mut().enumerate() {
            let cu = if u == 0 { 1.0 / 2f32.sqrt() } else { 1.0 };
            *v = cu / 2.0 * ((2 * x + 1) as f32 * u as f32 * PI / 16.0).cos();
        }
    }
    t
}

fn idct_block(
    coef: &[i32; 64],
    t: &[[f32; 8]; 8],
    out: &mut [u8],
    stride: usize,
    x0: usize,
    y0: usize,
) {
    let mut tmp = [0f32; 64];
    // Rows: for each frequency row v, the 1-D transform along u.
    for v in 0..8 {
        for x in 0..8 {
            let mut s = 0.0;
            for u in 0..8 {
                s += t[x][u] * coef[v * 8 + u] as f32;
            }
            tmp[v * 8 + x] = s;
        }
    }
    for x in 0..8 {
        for y in 0..8 {
            let mut s = 0.0;
            for v in 0..8 {
                s += t[y][v] * tmp[v * 8 + x];
            }
            let value = (s + 128.0).round().clamp(0.0, 255.0) as u8;
            out[(y0 + y) * stride + x0 + x] = value;
        }
    }
}

fn to_rgb(comps: &[Component], width: usize, height: usize) -> Decoded {
    let hmax = comps.iter().map(|c| c.h).max().unwrap_or(1);
    let vmax = comps.iter().map(|c| c.v).max().unwrap_or(1);
    let sample = |c: &Component, x: usize, y: usize| {
        let sx = x * c.h / hmax;
        let sy = y * c.v / vmax;
        c.samples[sy * c.bw * 8 + sx] as f32
    };
    let mut rgb = Vec::with_capacity(width * height);
    for y in 0..height {
        for x in 0..width {
            if comps.len() == 1 {
                let g = sample(&comps[0], x, y) as u8;
                rgb.push([g, g, g]);
                continue;
            }
            let yy = sample(&comps[0], x, y);
            let cb = sample(&comps[1], x, y) - 128.0;
            let cr = sample(&comps[2], x, y) - 128.0;
            let to = |v: f32| v.round().clamp(0.0, 255.0) as u8;
            rgb.push([
                to(yy + 1.402 * cr),
                to(yy - 0.344136 * cb - 0.714136 * cr),
                to(yy + 1.772 * cb),
            ]);
        }
    }
    Decoded { width, height, rgb }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn idct_of_a_dc_block_is_flat() {
        let mut coef = [0i32; 64];
        coef[0] = 80;
        let mut out = vec![0u8; 64];
        idct_block(&coef, &idct_table(), &mut out, 8, 0, 0);
        assert!(out.iter().all(|&v| v == 138), "{out:?}");
    }

    #[test]
    fn refuses_what_is_not_a_jpeg() {
        assert!(decode(b"\x89PNG....").is_err());
        assert!(decode(&[0xFF, 0xD8, 0xFF, 0xD9]).is_err());
    }
}
