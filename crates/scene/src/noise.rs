//! POV-Ray 3.7's solid noise, vector noise and turbulence, reproduced value
//! for value (the algorithm is described in `docs/noise.md`). Pure math:
//! the renderer's patterns and the scene language's `f_noise3d` and
//! friends share it.
//!
//! ```pov
//! global_settings { noise_generator 2 }          // 1, 2 (default) or 3
//! pigment { bozo turbulence 0.5 octaves 6 omega 0.5 lambda 2 }
//! ```

use glam::DVec3;
use std::mem::MaybeUninit;
use std::sync::OnceLock;

/// `noise_generator`: 1 is POV-Ray 3.1's noise, 2 its range-corrected form
/// (the default), 3 POV-Ray's "Perlin noise", a gradient noise on its own
/// lattice and tables.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum NoiseGenerator {
    Original,
    #[default]
    RangeCorrected,
    Perlin,
}

impl NoiseGenerator {
    pub fn from_number(n: u32) -> Self {
        match n {
            1 => NoiseGenerator::Original,
            3 => NoiseGenerator::Perlin,
            _ => NoiseGenerator::RangeCorrected,
        }
    }
}

/// Turbulence parameters (octaves, omega, lambda) and its amount.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Turbulence {
    pub amount: DVec3,
    pub octaves: u32,
    pub omega: f64,
    pub lambda: f64,
}

impl Turbulence {
    /// POV-Ray keeps omega and lambda in single precision.
    pub fn new(amount: DVec3, octaves: u32, omega: f64, lambda: f64) -> Self {
        Turbulence {
            amount,
            octaves,
            omega: omega as f32 as f64,
            lambda: lambda as f32 as f64,
        }
    }
}

const RTABLE_LEN: usize = 268;

struct Tables {
    hash: [u16; 8192],
    /// For each hash value `k` in 0..4096, the byte offset of its record
    /// in `scalar`: `(H[k] & 0xFF)·32` (the AVX2 lane sum's last lookup,
    /// which then needs no mask and shift per corner).
    record_offset: [u16; 4096],
    /// The gradient table itself (the tests' corner loop reads it).
    #[cfg(test)]
    rtable: [f64; RTABLE_LEN],
    /// `(R[m]·0.5, R[m+1], R[m+2], R[m+3])` for each record `m`.
    scalar: [[f64; 4]; 256],
    /// The vector noise's three sums side by side, for each record `m`:
    /// row `j` holds `R[m+j]`, `R[m+4+j]`, `R[m+8+j]` (halved, which is
    /// exact, for `j` = 0) and a 0, so that one four-lane product serves
    /// the three components.
    vector: [[[f64; 4]; 4]; 256],
    /// `noise_generator 3`'s permutation and unit gradients.
    perlin: PerlinTables,
}

fn tables() -> &'static Tables {
    static TABLES: OnceLock<Tables> = OnceLock::new();
    TABLES.get_or_init(|| {
        let rtable = gradient_table();
        let hash = hash_table();
        Tables {
            hash,
            record_offset: std::array::from_fn(|k| (hash[k] & 0xFF) << 5),
            scalar: std::array::from_fn(|m| {
                [rtable[m] * 0.5, rtable[m + 1], rtable[m + 2], rtable[m + 3]]
            }),
            vector: std::array::from_fn(|m| {
                std::array::from_fn(|j| {
                    // Times 1 is exact too.
                    let half = if j == 0 { 0.5 } else { 1.0 };
                    let [x, y, z] = [0, 4, 8].map(|c| rtable[m + c + j] * half);
                    [x, y, z, 0.0]
                })
            }),
            #[cfg(test)]
            rtable,
            perlin: perlin_tables(),
        }
    })
}

/// The permutation of 0..4096 that POV-Ray's generator, seeded with 0,
/// shuffles into, stored twice.
fn hash_table() -> [u16; 8192] {
    let mut h = [0u16; 8192];
    for (i, v) in h.iter_mut().take(4096).enumerate() {
        *v = i as u16;
    }
    let mut state: u32 = 0;
    for i in (0..4096).rev() {
        state = state.wrapping_mul(1812433253).wrapping_add(12345);
        let j = (((state >> 16) & 0x7FFF) % 4096) as usize;
        h.swap(i, j);
    }
    let (lo, hi) = h.split_at_mut(4096);
    hi.copy_from_slice(lo);
    h
}

/// POV-Ray's internal generator: a 32-bit linear congruential state,
/// 15 bits out per step.
struct PovRng(u32);

impl PovRng {
    fn next(&mut self) -> u32 {
        self.0 = self.0.wrapping_mul(1812433253).wrapping_add(12345);
        (self.0 >> 16) & 0x7FFF
    }
}

/// Size of `noise_generator 3`'s lattice tables (its period along each axis).
const PERLIN_LEN: usize = 2048;

struct PerlinTables {
    perm: [u16; PERLIN_LEN],
    grad: [[f64; 3]; PERLIN_LEN],
}

/// `noise_generator 3`'s tables (docs/noise.md, "Generator 3"): from one
/// stream of POV-Ray's generator seeded with 1, first 2048 gradients drawn
/// uniformly in the cube [-1, 1)³, keeping only those of length in (0, 1],
/// made unit; then a permutation of 0..2048 shuffled at every other entry.
fn perlin_tables() -> PerlinTables {
    let mut rng = PovRng(1);
    let half = PERLIN_LEN as f64;
    let mut grad = [[0.0; 3]; PERLIN_LEN];
    for g in grad.iter_mut() {
        loop {
            let v: [f64; 3] =
                std::array::from_fn(|_| (rng.next() % (2 * PERLIN_LEN as u32)) as f64 / half - 1.0);
            let len2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
            if len2 > 0.0 && len2 <= 1.0 {
                let len = len2.sqrt();
                *g = v.map(|c| c / len);
                break;
            }
        }
    }
    // Entries 2048, 2046, ..., 2 are each swapped with a random one; entry
    // 2048 starts as 2048, which reads as 0 modulo 2048.
    let mut perm: Vec<u16> = (0..=PERLIN_LEN as u16).collect();
    for i in (2..=PERLIN_LEN).rev().step_by(2) {
        let j = (rng.next() % PERLIN_LEN as u32) as usize;
        perm.swap(i, j);
    }
    PerlinTables {
        perm: std::array::from_fn(|i| perm[i] % PERLIN_LEN as u16),
        grad,
    }
}

/// CRC-16/ARC (reflected polynomial 0xA001, initial value 0).
fn crc16_arc(bytes: &[u8]) -> u16 {
    let mut crc: u16 = 0;
    for &b in bytes {
        crc ^= b as u16;
        for _ in 0..8 {
            crc = if crc & 1 != 0 {
                (crc >> 1) ^ 0xA001
            } else {
                crc >> 1
            };
        }
    }
    crc
}

fn gradient_table() -> [f64; RTABLE_LEN] {
    let mut t = [0.0; RTABLE_LEN];
    for (i, v) in t.iter_mut().enumerate() {
        let c = i as f64 * 0.12345;
        let mut bytes = [0u8; 24];
        for k in 0..3 {
            bytes[8 * k..8 * k + 8].copy_from_slice(&c.to_be_bytes());
        }
        let exact = crc16_arc(&bytes) as f64 * (2.0 / 65535.0) - 1.0;
        // POV-Ray's table holds these numbers printed with six significant
        // digits; the rounding shows in its output.
        *v = format!("{exact:.5e}")
            .parse()
            .expect("formatted float parses");
    }
    t
}

/// One axis of the lattice cell around a coordinate.
#[derive(Clone, Copy)]
struct Axis {
    i: usize,
    j: usize,
    /// Offsets from the lower and upper lattice planes.
    d0: f64,
    d1: f64,
    /// Smoothstep weight of the upper plane.
    s: f64,
}

#[inline]
fn axis(x: f64) -> Axis {
    // Negative coordinates within 1e-5 below an integer stay in the upper
    // cell, as in POV-Ray.
    let cell = if x >= 0.0 {
        x as i32
    } else {
        (x - (1.0 - 1e-5)) as i32
    };
    let i = (cell.wrapping_add(10000) & 0xFFF) as usize;
    let d0 = x - cell as f64;
    Axis {
        i,
        j: (i + 1) & 0xFFF,
        d0,
        d1: d0 - 1.0,
        s: d0 * d0 * (3.0 - 2.0 * d0),
    }
}

/// The hash of an integer lattice cell as crackle and cells use it:
/// `H[H[H[x & 0xFFF] ^ (y & 0xFFF)] ^ (z & 0xFFF)]`, in 0..4096 (the cell
/// indices are masked directly, without the noise's +10000 offset;
/// measured, docs/noise.md).
#[inline]
pub fn cell_hash(x: i64, y: i64, z: i64) -> usize {
    let h = &tables().hash;
    let a = h[(x & 0xFFF) as usize] as usize;
    let b = h[a ^ (y & 0xFFF) as usize] as usize;
    h[b ^ (z & 0xFFF) as usize] as usize
}

/// POV-Ray's solid noise in [0, 1].
#[inline]
pub fn noise(p: DVec3, generator: NoiseGenerator) -> f64 {
    if generator == NoiseGenerator::Perlin {
        return perlin_value(perlin_sum_lanes(&[p])[0]);
    }
    let sum = noise_sum(p);
    let v = match generator {
        NoiseGenerator::Original => sum + 0.5,
        _ => (sum + 1.05242) * 0.48985582,
    };
    v.clamp(0.0, 1.0)
}

/// The raw scalar noise sum: the same terms, summed in the same order, as
/// the corner loop in docs/noise.md (the tests' `for_corners` with
/// `corner_sum`, so the values are bit-identical), but
/// the eight corner hashes come from four shared lookups, each record's
/// four numbers (the first pre-halved, which is exact) sit together, and
/// the eight terms are computed independently before the sum, which lets
/// the compiler vectorise them (about 15% faster than `for_corners`).
#[inline]
fn noise_sum(p: DVec3) -> f64 {
    let t = tables();
    let (ax, ay, az) = (axis(p.x), axis(p.y), axis(p.z));
    let h = |k: usize| t.hash[k & 0x1FFF] as usize;
    let (hx0, hx1) = (h(ax.i), h(ax.j));
    let hxy = [h(hx0 ^ ay.i), h(hx0 ^ ay.j), h(hx1 ^ ay.i), h(hx1 ^ ay.j)];
    // Corner k: x from bit 2, y from bit 1, z from bit 0 (the order in
    // which the sum is taken).
    let mut rec = [[0.0; 4]; 8];
    for (k, r) in rec.iter_mut().enumerate() {
        let zi = if k & 1 == 0 { az.i } else { az.j };
        *r = t.scalar[h(hxy[k >> 1] ^ zi) & 0xFF];
    }
    let (wx, wy, wz) = ([1.0 - ax.s, ax.s], [1.0 - ay.s, ay.s], [1.0 - az.s, az.s]);
    let (dx, dy, dz) = ([ax.d0, ax.d1], [ay.d0, ay.d1], [az.d0, az.d1]);
    let mut term = [0.0; 8];
    for (k, v) in term.iter_mut().enumerate() {
        let (a, b, c) = (k >> 2, (k >> 1) & 1, k & 1);
        let r = &rec[k];
        *v = wx[a] * wy[b] * wz[c] * (r[0] + r[1] * dx[a] + r[2] * dy[b] + r[3] * dz[c]);
    }
    let mut sum = 0.0;
    for v in term {
        sum += v;
    }
    sum
}

/// For corner `k` of a lattice cell (bit 2: x, bit 1: y, bit 0: z; 0 the
/// lower plane, 1 the upper), each axis's per-lane weight and offset.
#[inline(always)]
fn corner_lanes<'a, const N: usize>(
    k: usize,
    w0: &'a [[f64; N]; 3],
    w1: &'a [[f64; N]; 3],
    d0: &'a [[f64; N]; 3],
    d1: &'a [[f64; N]; 3],
) -> [(&'a [f64; N], &'a [f64; N]); 3] {
    let pick = |upper: usize, a: usize| {
        if upper == 0 {
            (&w0[a], &d0[a])
        } else {
            (&w1[a], &d1[a])
        }
    };
    [pick(k >> 2, 0), pick((k >> 1) & 1, 1), pick(k & 1, 2)]
}

/// `noise_sum` at `N` points at once, each lane computed with exactly the
/// same operations in the same order as `noise_sum` (so the values are
/// bit-identical), laid out lane by lane so that the arithmetic runs in
/// SIMD registers.
#[inline(always)]
fn noise_sum_lanes<const N: usize>(p: &[DVec3; N]) -> [f64; N] {
    let t = tables();
    let h = |k: usize| t.hash[k & 0x1FFF] as usize;
    // Per axis and lane: the offsets from the two lattice planes and the
    // weight of the upper one.
    let mut d0 = [[0.0; N]; 3];
    let mut d1 = [[0.0; N]; 3];
    let mut w0 = [[0.0; N]; 3];
    let mut w1 = [[0.0; N]; 3];
    let mut cell = [[0usize; N]; 3];
    for a in 0..3 {
        for l in 0..N {
            let x = p[l][a];
            let c = if x >= 0.0 {
                x as i32
            } else {
                (x - (1.0 - 1e-5)) as i32
            };
            cell[a][l] = (c.wrapping_add(10000) & 0xFFF) as usize;
            let d = x - c as f64;
            let s = d * d * (3.0 - 2.0 * d);
            d0[a][l] = d;
            d1[a][l] = d - 1.0;
            w0[a][l] = 1.0 - s;
            w1[a][l] = s;
        }
    }
    // The records of the eight corners, component by component. Points
    // close together (a normal's samples) often share their cell, and then
    // its records. Every lane of every component is written below before
    // it is read, so the array is not zeroed first: for granite's 24 lanes
    // that zeroing (6 KiB per call) cost as many instructions as the noise.
    let mut rec = [[[MaybeUninit::<f64>::uninit(); N]; 4]; 8];
    for l in 0..N {
        let (xi, yi, zi) = (cell[0][l], cell[1][l], cell[2][l]);
        if l > 0 && (xi, yi, zi) == (cell[0][l - 1], cell[1][l - 1], cell[2][l - 1]) {
            for r in rec.iter_mut() {
                for c in r.iter_mut() {
                    c[l] = c[l - 1];
                }
            }
            continue;
        }
        let (xj, yj, zj) = ((xi + 1) & 0xFFF, (yi + 1) & 0xFFF, (zi + 1) & 0xFFF);
        let (hx0, hx1) = (h(xi), h(xj));
        let hxy = [h(hx0 ^ yi), h(hx0 ^ yj), h(hx1 ^ yi), h(hx1 ^ yj)];
        for (k, r) in rec.iter_mut().enumerate() {
            let z = if k & 1 == 0 { zi } else { zj };
            let v = t.scalar[h(hxy[k >> 1] ^ z) & 0xFF];
            for c in 0..4 {
                r[c][l] = MaybeUninit::new(v[c]);
            }
        }
    }
    let mut sum = [0.0; N];
    for (k, r) in rec.iter().enumerate() {
        let [(wx, dx), (wy, dy), (wz, dz)] = corner_lanes(k, &w0, &w1, &d0, &d1);
        for l in 0..N {
            // SAFETY: the loop above wrote lane `l` of every component of
            // every record (looked up, or copied from lane `l - 1`, which
            // was written before it).
            let [r0, r1, r2, r3] = r.each_ref().map(|c| unsafe { c[l].assume_init() });
            sum[l] += wx[l] * wy[l] * wz[l] * (r0 + r1 * dx[l] + r2 * dy[l] + r3 * dz[l]);
        }
    }
    sum
}

/// Defines `$many`, which runs the lane function `$lanes` compiled for
/// AVX2 (as `$avx2`) where the CPU has it and portably otherwise. AVX2 does
/// not include FMA, so no multiply-add is fused and both give the same bits.
macro_rules! avx2_dispatch {
    ($(#[$doc:meta])* $many:ident, $avx2:ident, $lanes:ident) => {
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx2")]
        fn $avx2<const N: usize>(p: &[DVec3; N]) -> [f64; N] {
            $lanes(p)
        }

        $(#[$doc])*
        #[inline]
        fn $many<const N: usize>(p: &[DVec3; N]) -> [f64; N] {
            #[cfg(target_arch = "x86_64")]
            if std::arch::is_x86_feature_detected!("avx2") {
                // SAFETY: the CPU has AVX2 (checked just above).
                return unsafe { $avx2(p) };
            }
            $lanes(p)
        }
    };
}

/// `noise_sum` at `N` points: `noise_sum_avx2` where the CPU has AVX2,
/// `noise_sum_lanes` otherwise (the same bits either way).
#[inline]
fn noise_sum_many<const N: usize>(p: &[DVec3; N]) -> [f64; N] {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU has AVX2 (checked just above).
        return unsafe { noise_sum_avx2(p) };
    }
    noise_sum_lanes(p)
}

/// `noise_sum_lanes` with AVX2 written out, four lanes at a time: each
/// lane's value comes from exactly the same operations in the same order
/// (so the bits are the same). A first pass finds every group of four
/// lanes' cells, weights and corner record numbers (the hash chains lane
/// by lane, one chain for four lanes in one cell); a second takes the
/// sums, loading the four lanes' records of a corner in half rows,
/// straight into the halves of four registers, so that two unpacks finish
/// the transpose (four lanes in one cell broadcast one record instead).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn noise_sum_avx2<const N: usize>(p: &[DVec3; N]) -> [f64; N] {
    use std::arch::x86_64::*;
    let t = tables();
    let (zero, one) = (_mm256_set1_pd(0.0), _mm256_set1_pd(1.0));
    let (two, three) = (_mm256_set1_pd(2.0), _mm256_set1_pd(3.0));
    let below = _mm256_set1_pd(1.0 - 1e-5);
    /// One group of four lanes between the passes.
    #[derive(Clone, Copy)]
    struct Group {
        /// Per axis, the offsets from the lower planes and the weights of
        /// the upper ones.
        d0: [__m256d; 3],
        w1: [__m256d; 3],
        /// Record byte offsets (a record's 32 bytes are too wide for an
        /// address's scale) by corner and lane; in one cell, lane 0's only.
        rec: [[u32; 4]; 8],
        /// All four lanes in one cell.
        same: bool,
    }
    // Two passes: the cells and hash chains of all groups first, then the
    // sums, so that the groups' dependent loads overlap (one group's sum is
    // too long for the next group's chain to start beside it). A group is
    // written by the first pass before the second reads it.
    let mut groups = [MaybeUninit::<Group>::uninit(); N];
    for (g, l) in (0..N).step_by(4).enumerate() {
        // Past the last lane, the last lane again (its results are dropped).
        let lane = |j: usize| (l + j).min(N - 1);
        let mut d0 = [zero; 3];
        let mut w1 = [zero; 3];
        // Per axis, the four lanes' lower and upper lattice planes (as
        // `axis` numbers them), and whether all four lanes lie in one cell.
        let mut cells = [[0i32; 4]; 3];
        let mut uppers = [[0i32; 4]; 3];
        let mut same = _mm_set1_epi32(-1);
        let fff = _mm_set1_epi32(0xFFF);
        for a in 0..3 {
            let x = _mm256_set_pd(p[lane(3)][a], p[lane(2)][a], p[lane(1)][a], p[lane(0)][a]);
            // Negative coordinates within 1e-5 below an integer stay in
            // the upper cell (as in `noise_sum`); NaN takes the lower
            // branch there too.
            let lower = _mm256_cmp_pd::<_CMP_NGE_UQ>(x, zero);
            let shifted = _mm256_blendv_pd(x, _mm256_sub_pd(x, below), lower);
            let mut c = _mm256_cvttpd_epi32(shifted);
            // Out of i32's range (or NaN) the instruction gives i32::MIN
            // where `as i32` saturates: take those lanes the Rust way.
            if _mm_movemask_epi8(_mm_cmpeq_epi32(c, _mm_set1_epi32(i32::MIN))) != 0 {
                let mut s = [0.0; 4];
                // SAFETY: `s` holds four f64.
                unsafe { _mm256_storeu_pd(s.as_mut_ptr(), shifted) };
                c = _mm_set_epi32(s[3] as i32, s[2] as i32, s[1] as i32, s[0] as i32);
            }
            let d = _mm256_sub_pd(x, _mm256_cvtepi32_pd(c));
            d0[a] = d;
            w1[a] = _mm256_mul_pd(
                _mm256_mul_pd(d, d),
                _mm256_sub_pd(three, _mm256_mul_pd(two, d)),
            );
            // The lower and upper lattice planes, offset and masked as in
            // `axis`, for four lanes at once (so the chains mask nothing).
            let lo = _mm_and_si128(_mm_add_epi32(c, _mm_set1_epi32(10000)), fff);
            let hi = _mm_and_si128(_mm_add_epi32(lo, _mm_set1_epi32(1)), fff);
            // SAFETY: `cells[a]` and `uppers[a]` hold four i32 each.
            unsafe {
                _mm_storeu_si128(cells[a].as_mut_ptr().cast(), lo);
                _mm_storeu_si128(uppers[a].as_mut_ptr().cast(), hi);
            }
            // Cells equal modulo 4096 have the same records.
            same = _mm_and_si128(same, _mm_cmpeq_epi32(lo, _mm_shuffle_epi32::<0>(lo)));
        }
        let same = _mm_movemask_epi8(same) == 0xFFFF;
        // The hash chains, lane by lane: 14 loads per lane measured faster
        // than the same lookups as three levels of gathers (8, 16 and 32
        // entries for four lanes), whose elements cost more than loads.
        // SAFETY (both lookups): every index is below 4096, the tables'
        // length or less: the planes are masked to 0..4096 above, hash
        // values are a permutation of 0..4096, and the xor of two numbers
        // below 4096 is below 4096.
        let h = |k: i32| unsafe { *t.hash.get_unchecked(k as usize) } as i32;
        let offset = |k: i32| unsafe { *t.record_offset.get_unchecked(k as usize) } as u32;
        let mut rec = [[0u32; 4]; 8];
        let mut chain = |j: usize| {
            let [xi, yi, zi] = [cells[0][j], cells[1][j], cells[2][j]];
            let [xj, yj, zj] = [uppers[0][j], uppers[1][j], uppers[2][j]];
            let (hx0, hx1) = (h(xi), h(xj));
            let hxy = [h(hx0 ^ yi), h(hx0 ^ yj), h(hx1 ^ yi), h(hx1 ^ yj)];
            for (k, r) in rec.iter_mut().enumerate() {
                r[j] = offset(hxy[k >> 1] ^ if k & 1 == 0 { zi } else { zj });
            }
        };
        // One cell (often so for a normal's samples at granite's low
        // octaves): one lane's chain.
        // Lanes past the last point keep record 0's offsets: their sums
        // are dropped (a 6-point batch, granite's pigment, walks 6 chains,
        // not 8).
        if same {
            chain(0);
        } else {
            for j in 0..(N - l).min(4) {
                chain(j);
            }
        }
        groups[g] = MaybeUninit::new(Group { d0, w1, rec, same });
    }
    let records = t.scalar.as_ptr().cast::<u8>();
    let mut sum = [0.0; N];
    for (g, l) in (0..N).step_by(4).enumerate() {
        let lanes = (N - l).min(4);
        // SAFETY: the first pass wrote group g.
        let Group { d0, w1, rec, same } = unsafe { groups[g].assume_init() };
        let d1 = d0.map(|d| _mm256_sub_pd(d, one));
        let w0 = w1.map(|s| _mm256_sub_pd(one, s));
        // Corner k's term (k as in `corner_lanes`), from its record's four
        // numbers lane by lane.
        let term = |k: usize, [r0, r1, r2, r3]: [__m256d; 4]| {
            let pick = |upper: usize, ax: usize| {
                if upper == 0 {
                    (w0[ax], d0[ax])
                } else {
                    (w1[ax], d1[ax])
                }
            };
            let ((wx, dx), (wy, dy), (wz, dz)) =
                (pick(k >> 2, 0), pick((k >> 1) & 1, 1), pick(k & 1, 2));
            let weight = _mm256_mul_pd(_mm256_mul_pd(wx, wy), wz);
            let mut v = _mm256_add_pd(r0, _mm256_mul_pd(r1, dx));
            v = _mm256_add_pd(v, _mm256_mul_pd(r2, dy));
            v = _mm256_add_pd(v, _mm256_mul_pd(r3, dz));
            _mm256_mul_pd(weight, v)
        };
        let mut acc = zero;
        for k in 0..8 {
            let offsets = &rec[k];
            let r = if same {
                // Lane 0's record, each number broadcast to the four lanes.
                // SAFETY: an offset is a record number below 256 times 32,
                // so its 32 bytes lie inside the 256 records.
                let number = |c: usize| unsafe {
                    _mm256_broadcast_sd(&*records.add(offsets[0] as usize + 8 * c).cast::<f64>())
                };
                [number(0), number(1), number(2), number(3)]
            } else {
                // Half a row (two numbers) of lane j's record. SAFETY: as
                // above, the half's 16 bytes lie inside the 256 records.
                let half = |j: usize, upper: usize| unsafe {
                    _mm_loadu_pd(records.add(offsets[j] as usize + 16 * upper).cast::<f64>())
                };
                // Halves loaded straight into place, so that two unpacks
                // finish the transpose: [a0 a1 c0 c1], [b0 b1 d0 d1],
                // [a2 a3 c2 c3], [b2 b3 d2 d3] for lanes a, b, c, d.
                let pair = |j: usize, upper: usize| {
                    _mm256_insertf128_pd::<1>(
                        _mm256_castpd128_pd256(half(j, upper)),
                        half(j + 2, upper),
                    )
                };
                let (ac01, bd01, ac23, bd23) = (pair(0, 0), pair(1, 0), pair(0, 1), pair(1, 1));
                [
                    _mm256_unpacklo_pd(ac01, bd01),
                    _mm256_unpackhi_pd(ac01, bd01),
                    _mm256_unpacklo_pd(ac23, bd23),
                    _mm256_unpackhi_pd(ac23, bd23),
                ]
            };
            acc = _mm256_add_pd(acc, term(k, r));
        }
        if lanes == 4 {
            // SAFETY: lanes l..l + 4 are inside `sum`.
            unsafe { _mm256_storeu_pd(sum.as_mut_ptr().add(l), acc) };
        } else {
            let mut out = [0.0; 4];
            // SAFETY: `out` holds four f64.
            unsafe { _mm256_storeu_pd(out.as_mut_ptr(), acc) };
            // Lane by lane (a slice copy of a variable length calls memcpy).
            for (j, v) in out.into_iter().enumerate() {
                if j < lanes {
                    sum[l + j] = v;
                }
            }
        }
    }
    sum
}

/// `noise_generator 3`'s output: its gradient sum `n` (within about
/// ±0.7) as `0.4925 + 0.795·n`, clamped to [0, 1] (measured).
#[inline]
fn perlin_value(sum: f64) -> f64 {
    (0.4925 + 0.795 * sum).clamp(0.0, 1.0)
}

/// The shift that takes a coordinate to `noise_generator 3`'s lattice
/// space: 10⁷ plus a fraction, so lattice planes lie at `k − 0.023157…`
/// and the fractions step by 2⁻²⁹, as in POV-Ray (measured; this double
/// is `10⁷ + 12432434·2⁻²⁹`).
const PERLIN_SHIFT: f64 = 10_000_000.023_157_213;

/// `noise_generator 3`'s gradient sum at `N` points (one point: the scalar
/// noise), lane by lane so that the arithmetic runs in SIMD registers;
/// each lane's value depends only on its own point.
#[inline(always)]
fn perlin_sum_lanes<const N: usize>(p: &[DVec3; N]) -> [f64; N] {
    const MASK: usize = PERLIN_LEN - 1;
    let t = &tables().perlin;
    let perm = |k: usize| t.perm[k & MASK] as usize;
    let mut d0 = [[0.0; N]; 3];
    let mut d1 = [[0.0; N]; 3];
    let mut w0 = [[0.0; N]; 3];
    let mut w1 = [[0.0; N]; 3];
    let mut cell = [[0usize; N]; 3];
    for a in 0..3 {
        for l in 0..N {
            let v = p[l][a] + PERLIN_SHIFT;
            let f = v.floor();
            // A C cast of a double outside int's range gives INT_MIN on
            // x86 (a huge fraction follows, and the clamp reads 0 or 1).
            let c = if (-2_147_483_648.0..2_147_483_648.0).contains(&f) {
                f as i32
            } else {
                i32::MIN
            };
            cell[a][l] = c as usize & MASK;
            let d = v - c as f64;
            let s = d * d * (3.0 - 2.0 * d);
            d0[a][l] = d;
            d1[a][l] = d - 1.0;
            w0[a][l] = 1.0 - s;
            w1[a][l] = s;
        }
    }
    // The gradients of the eight corners (x from bit 2, y from bit 1, z
    // from bit 0 of the corner's number), component by component.
    let mut grad = [[[0.0; N]; 3]; 8];
    for l in 0..N {
        let (xi, yi, zi) = (cell[0][l], cell[1][l], cell[2][l]);
        let hx = [perm(xi), perm(xi + 1)];
        for (k, g) in grad.iter_mut().enumerate() {
            let hxy = perm(hx[k >> 2] + yi + ((k >> 1) & 1));
            let v = &t.grad[(hxy + zi + (k & 1)) & MASK];
            for c in 0..3 {
                g[c][l] = v[c];
            }
        }
    }
    let mut sum = [0.0; N];
    for (k, g) in grad.iter().enumerate() {
        let [(wx, dx), (wy, dy), (wz, dz)] = corner_lanes(k, &w0, &w1, &d0, &d1);
        for l in 0..N {
            sum[l] += wx[l] * wy[l] * wz[l] * (g[0][l] * dx[l] + g[1][l] * dy[l] + g[2][l] * dz[l]);
        }
    }
    sum
}

avx2_dispatch!(
    /// `perlin_sum_lanes` at `N` points, with AVX2 where the CPU has it.
    perlin_sum_many, perlin_sum_avx2, perlin_sum_lanes
);

/// POV-Ray's solid noise at `N` points: `noise` of each, bit-identical,
/// about twice as fast per point as `noise` where the CPU has AVX2.
#[inline(always)]
pub fn noise_many<const N: usize>(p: &[DVec3; N], generator: NoiseGenerator) -> [f64; N] {
    if generator == NoiseGenerator::Perlin {
        let mut v = perlin_sum_many(p);
        for x in v.iter_mut() {
            *x = perlin_value(*x);
        }
        return v;
    }
    // In place: `array::map` over 24 lanes was a call of its own, which
    // cost a tenth of granite's noise.
    let mut v = noise_sum_many(p);
    for x in v.iter_mut() {
        let y = match generator {
            NoiseGenerator::Original => *x + 0.5,
            _ => (*x + 1.05242) * 0.48985582,
        };
        *x = y.clamp(0.0, 1.0);
    }
    v
}

/// `stretched_noise` at `N` points, bit-identical.
#[inline(always)]
pub fn stretched_noise_many<const N: usize>(p: &[DVec3; N], generator: NoiseGenerator) -> [f64; N] {
    let mut n = noise_many(p, generator);
    if generator != NoiseGenerator::Original {
        for v in n.iter_mut() {
            *v = (2.0 * *v - 0.5).clamp(0.0, 1.0);
        }
    }
    n
}

/// The noise as granite, wrinkles and scalar turbulence use it: generators
/// 2 and 3 stretch it to `2·noise − 0.5` (clamped to [0, 1]).
pub fn stretched_noise(p: DVec3, generator: NoiseGenerator) -> f64 {
    match generator {
        NoiseGenerator::Original => noise(p, generator),
        _ => (2.0 * noise(p, generator) - 0.5).clamp(0.0, 1.0),
    }
}

/// POV-Ray's vector noise (`DNoise`); independent of the noise generator.
pub fn dnoise(p: DVec3) -> DVec3 {
    dnoise_many(&[p])[0]
}

/// The cells of `N` points and their corners' record numbers (corner k:
/// x from bit 2, y from bit 1, z from bit 0), with the hash lookups shared
/// as in `noise_sum`. All points' chains come before any sum, so that
/// they overlap.
#[inline(always)]
fn dnoise_records<const N: usize>(p: &[DVec3; N]) -> ([[Axis; 3]; N], [[u8; 8]; N]) {
    let t = tables();
    let h = |k: usize| t.hash[k & 0x1FFF] as usize;
    let mut axes = [[axis(0.0); 3]; N];
    let mut rec = [[0u8; 8]; N];
    for l in 0..N {
        let a = [axis(p[l].x), axis(p[l].y), axis(p[l].z)];
        let (hx0, hx1) = (h(a[0].i), h(a[0].j));
        let hxy = [
            h(hx0 ^ a[1].i),
            h(hx0 ^ a[1].j),
            h(hx1 ^ a[1].i),
            h(hx1 ^ a[1].j),
        ];
        for (k, r) in rec[l].iter_mut().enumerate() {
            let zi = if k & 1 == 0 { a[2].i } else { a[2].j };
            *r = h(hxy[k >> 1] ^ zi) as u8;
        }
        axes[l] = a;
    }
    (axes, rec)
}

/// `dnoise` at `N` points, each bit-identical to the corner loop (the
/// tests' `for_corners` with three `corner_sum`s: the same terms in the
/// same order), the records from [`dnoise_records`] (four points take
/// 0.68 of the time of four calls of the corner loop, measured).
#[inline(always)]
fn dnoise_lanes<const N: usize>(p: &[DVec3; N]) -> [DVec3; N] {
    let t = tables();
    let (axes, rec) = dnoise_records(p);
    let mut out = [DVec3::ZERO; N];
    for l in 0..N {
        let [ax, ay, az] = axes[l];
        let (wx, wy, wz) = ([1.0 - ax.s, ax.s], [1.0 - ay.s, ay.s], [1.0 - az.s, az.s]);
        let (dx, dy, dz) = ([ax.d0, ax.d1], [ay.d0, ay.d1], [az.d0, az.d1]);
        let mut v = [0.0; 3];
        for (k, &m) in rec[l].iter().enumerate() {
            let (a, b, c) = (k >> 2, (k >> 1) & 1, k & 1);
            let r = &t.vector[m as usize];
            let w = wx[a] * wy[b] * wz[c];
            for (i, v) in v.iter_mut().enumerate() {
                *v += w * (r[0][i] + r[1][i] * dx[a] + r[2][i] * dy[b] + r[3][i] * dz[c]);
            }
        }
        out[l] = DVec3::from_array(v);
    }
    out
}

/// `dnoise_lanes` with AVX2, one point at a time, its three components in
/// the lanes of one register (the records' rows hold them side by side,
/// and a fourth lane that is dropped): each component's value comes from
/// exactly the same operations in the same order, so the bits are the
/// same, at about a third of the instructions.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
// Corner by index: `rec[l].iter().enumerate()` measured 4% more
// instructions here.
#[allow(clippy::needless_range_loop)]
fn dnoise_avx2<const N: usize>(p: &[DVec3; N]) -> [DVec3; N] {
    use std::arch::x86_64::*;
    let t = tables();
    let (axes, rec) = dnoise_records(p);
    let mut out = [DVec3::ZERO; N];
    for l in 0..N {
        let [ax, ay, az] = axes[l];
        let (wx, wy, wz) = ([1.0 - ax.s, ax.s], [1.0 - ay.s, ay.s], [1.0 - az.s, az.s]);
        // Written out, without closures or `map`: those are not compiled
        // for AVX2 and would not be inlined here.
        let dx = [_mm256_set1_pd(ax.d0), _mm256_set1_pd(ax.d1)];
        let dy = [_mm256_set1_pd(ay.d0), _mm256_set1_pd(ay.d1)];
        let dz = [_mm256_set1_pd(az.d0), _mm256_set1_pd(az.d1)];
        let mut acc = _mm256_setzero_pd();
        for k in 0..8 {
            let (a, b, c) = (k >> 2, (k >> 1) & 1, k & 1);
            let r = &t.vector[rec[l][k] as usize];
            // SAFETY: each row holds four f64.
            let [r0, r1, r2, r3] = unsafe {
                [
                    _mm256_loadu_pd(r[0].as_ptr()),
                    _mm256_loadu_pd(r[1].as_ptr()),
                    _mm256_loadu_pd(r[2].as_ptr()),
                    _mm256_loadu_pd(r[3].as_ptr()),
                ]
            };
            let w = _mm256_set1_pd(wx[a] * wy[b] * wz[c]);
            let mut v = _mm256_add_pd(r0, _mm256_mul_pd(r1, dx[a]));
            v = _mm256_add_pd(v, _mm256_mul_pd(r2, dy[b]));
            v = _mm256_add_pd(v, _mm256_mul_pd(r3, dz[c]));
            acc = _mm256_add_pd(acc, _mm256_mul_pd(w, v));
        }
        let mut v = [0.0; 4];
        // SAFETY: `v` holds four f64.
        unsafe { _mm256_storeu_pd(v.as_mut_ptr(), acc) };
        out[l] = DVec3::new(v[0], v[1], v[2]);
    }
    out
}

/// `dnoise` at `N` points: `dnoise_avx2` where the CPU has AVX2,
/// `dnoise_lanes` otherwise (the same bits either way).
#[inline]
fn dnoise_many<const N: usize>(p: &[DVec3; N]) -> [DVec3; N] {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU has AVX2 (checked just above).
        return unsafe { dnoise_avx2(p) };
    }
    dnoise_lanes(p)
}

/// Calls `f` with up to four octaves' points at a time (as many as
/// remain, padded with the last one) and how many of them count:
/// octave k's point is `p·l`, where `l` starts at `l0` and is multiplied
/// by `lambda` once per octave, as the octave loops take it.
#[inline(always)]
fn octave_points(
    p: DVec3,
    octaves: usize,
    l0: f64,
    lambda: f64,
    mut f: impl FnMut(&[DVec3; 4], usize),
) {
    let mut l = l0;
    let mut k = 0;
    while k < octaves {
        let count = (octaves - k).min(4);
        let mut q = [p; 4];
        for j in 0..4 {
            if j < count {
                q[j] = p * l;
                l *= lambda;
            } else {
                q[j] = q[j - 1];
            }
        }
        f(&q, count);
        k += count;
    }
}

/// Scalar turbulence: the noise summed over octaves, four octaves' noise
/// per `noise_many` call (each value bit-identical to `noise`'s).
pub fn turbulence(p: DVec3, t: &Turbulence, generator: NoiseGenerator) -> f64 {
    // Octave 1 is `p` itself (`p·1` is exact); the others `p·λ^(k-1)`.
    let mut value = 0.0;
    let mut o = t.omega;
    let mut first = true;
    octave_points(p, t.octaves.max(1) as usize, 1.0, t.lambda, |q, count| {
        let n = match count {
            4 => noise_many(q, generator),
            _ => {
                let mut n = [0.0; 4];
                for j in 0..count {
                    n[j] = noise(q[j], generator);
                }
                n
            }
        };
        for &n in &n[..count] {
            if first {
                // Only the first octave is clamped after stretching.
                value = match generator {
                    NoiseGenerator::Original => n,
                    _ => (2.0 * n - 0.5).clamp(0.0, 1.0),
                };
                first = false;
                continue;
            }
            value += o * if generator == NoiseGenerator::Original {
                n
            } else {
                2.0 * n - 0.5
            };
            o *= t.omega;
        }
    });
    value
}

/// Vector turbulence (`DTurbulence`): the vector noise summed over
/// octaves, four octaves at a time.
pub fn dturbulence(p: DVec3, t: &Turbulence) -> DVec3 {
    let mut v = DVec3::ZERO;
    let mut o = 1.0;
    octave_points(p, t.octaves as usize, 1.0, t.lambda, |q, count| {
        let d = match count {
            4 => dnoise_many(q),
            3 => {
                let d = dnoise_many(&[q[0], q[1], q[2]]);
                [d[0], d[1], d[2], d[2]]
            }
            2 => {
                let d = dnoise_many(&[q[0], q[1]]);
                [d[0], d[1], d[1], d[1]]
            }
            _ => [dnoise(q[0]); 4],
        };
        for d in &d[..count] {
            v += o * *d;
            o *= t.omega;
        }
    });
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Calls `f(record, weight, offset)` for each of the eight corners of the
    /// cell around `p`.
    fn for_corners(p: DVec3, mut f: impl FnMut(&[f64], f64, DVec3)) {
        let t = tables();
        let (ax, ay, az) = (axis(p.x), axis(p.y), axis(p.z));
        for (xi, xd, wx) in [(ax.i, ax.d0, 1.0 - ax.s), (ax.j, ax.d1, ax.s)] {
            let hx = t.hash[xi] as usize;
            for (yi, yd, wy) in [(ay.i, ay.d0, 1.0 - ay.s), (ay.j, ay.d1, ay.s)] {
                let hxy = t.hash[hx ^ yi] as usize;
                for (zi, zd, wz) in [(az.i, az.d0, 1.0 - az.s), (az.j, az.d1, az.s)] {
                    let m = (t.hash[hxy ^ zi] & 0xFF) as usize;
                    f(&t.rtable[m..m + 12], wx * wy * wz, DVec3::new(xd, yd, zd));
                }
            }
        }
    }

    fn corner_sum(r: &[f64], d: DVec3) -> f64 {
        r[0] * 0.5 + r[1] * d.x + r[2] * d.y + r[3] * d.z
    }

    /// The vector noise as the corner loop defines it.
    fn dnoise_reference(p: DVec3) -> DVec3 {
        let mut v = DVec3::ZERO;
        for_corners(p, |r, w, d| {
            v += w * DVec3::new(
                corner_sum(&r[0..4], d),
                corner_sum(&r[4..8], d),
                corner_sum(&r[8..12], d),
            );
        });
        v
    }

    /// Scalar turbulence as the octave loop defines it.
    fn turbulence_reference(p: DVec3, t: &Turbulence, generator: NoiseGenerator) -> f64 {
        let mut value = stretched_noise(p, generator);
        let (mut l, mut o) = (t.lambda, t.omega);
        for _ in 2..=t.octaves {
            let n = noise(p * l, generator);
            value += o * if generator == NoiseGenerator::Original {
                n
            } else {
                2.0 * n - 0.5
            };
            l *= t.lambda;
            o *= t.omega;
        }
        value
    }

    /// Vector turbulence as the octave loop defines it.
    fn dturbulence_reference(p: DVec3, t: &Turbulence) -> DVec3 {
        let mut v = DVec3::ZERO;
        let (mut l, mut o) = (1.0, 1.0);
        for _ in 0..t.octaves {
            v += o * dnoise_reference(p * l);
            l *= t.lambda;
            o *= t.omega;
        }
        v
    }

    /// `dnoise`, `turbulence` and `dturbulence` give the octave and corner
    /// loops' bits, for every octave count up to 10 (each remainder of the
    /// batches of four) and odd coordinates.
    #[test]
    fn batched_octaves_are_bit_identical() {
        let mut s: u64 = 11;
        let mut r = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64 * 40.0 - 20.0
        };
        let bits = |v: DVec3| v.to_array().map(f64::to_bits);
        let mut points: Vec<DVec3> = (0..300).map(|_| DVec3::new(r(), r(), r())).collect();
        points.extend([
            DVec3::new(3e9, -1.0, 0.5),
            DVec3::new(f64::NAN, 0.0, 1.0),
            DVec3::new(-1e-6, -3.000001, -4.0000001),
        ]);
        for p in &points {
            assert_eq!(bits(dnoise(*p)), bits(dnoise_reference(*p)));
            let four = [*p, *p * 2.0, *p * -0.3, *p + DVec3::splat(0.01)];
            for (d, q) in dnoise_lanes(&four).into_iter().zip(four) {
                assert_eq!(bits(d), bits(dnoise_reference(q)));
            }
            for (d, q) in dnoise_many(&four).into_iter().zip(four) {
                assert_eq!(bits(d), bits(dnoise_reference(q)));
            }
            for octaves in 0..=10 {
                let t = Turbulence::new(DVec3::ONE, octaves, 0.6, 2.3);
                assert_eq!(
                    bits(dturbulence(*p, &t)),
                    bits(dturbulence_reference(*p, &t))
                );
                for g in [
                    NoiseGenerator::Original,
                    NoiseGenerator::RangeCorrected,
                    NoiseGenerator::Perlin,
                ] {
                    assert_eq!(
                        turbulence(*p, &t, g).to_bits(),
                        turbulence_reference(*p, &t, g).to_bits()
                    );
                }
            }
        }
    }

    #[test]
    fn gradient_table_starts_like_povrays() {
        let t = tables();
        assert_eq!(t.rtable[0], -1.0);
        assert_eq!(t.rtable[1], 0.604974);
        assert_eq!(t.rtable[2], -0.937102);
        assert_eq!(t.rtable[5], -0.0161593);
    }

    /// Every lane-sum path (portable, and AVX2 where the CPU has it) gives
    /// each point's `noise_sum` bit for bit.
    fn check_lane_paths<const N: usize>(p: &[DVec3; N]) {
        let want = p.map(|q| noise_sum(q).to_bits());
        assert_eq!(noise_sum_lanes(p).map(f64::to_bits), want, "portable");
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU has AVX2 (checked just above).
            assert_eq!(unsafe { noise_sum_avx2(p) }.map(f64::to_bits), want, "avx2");
        }
    }

    /// The batched noise gives each point's `noise` bit for bit, for
    /// points in cells of their own and for points sharing a cell.
    #[test]
    fn batched_noise_is_bit_identical() {
        let mut s: u64 = 7;
        let mut r = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64 * 40.0 - 20.0
        };
        for g in [
            NoiseGenerator::Original,
            NoiseGenerator::RangeCorrected,
            NoiseGenerator::Perlin,
        ] {
            for _ in 0..500 {
                let c = DVec3::new(r(), r(), r());
                let p: [DVec3; 6] = std::array::from_fn(|i| {
                    if i < 3 {
                        c + DVec3::splat(0.01 * i as f64)
                    } else {
                        DVec3::new(r(), r(), r())
                    }
                });
                check_lane_paths(&p);
                let many = noise_many(&p, g);
                let stretched = stretched_noise_many(&p, g);
                for i in 0..6 {
                    assert_eq!(many[i].to_bits(), noise(p[i], g).to_bits());
                    assert_eq!(stretched[i].to_bits(), stretched_noise(p[i], g).to_bits());
                }
                // Granite's batch: four close points at six octaves.
                let q: [DVec3; 24] = std::array::from_fn(|k| {
                    (c + 0.02 * DVec3::new(k as f64 % 4.0, 0.5, -1.0)) * (4 << (k / 4)) as f64
                });
                check_lane_paths(&q);
                let many = noise_many(&q, g);
                for k in 0..24 {
                    assert_eq!(many[k].to_bits(), noise(q[k], g).to_bits());
                }
            }
            // Coordinates beyond i32's range, NaN, just below zero and an
            // integer, and an odd lane count.
            let odd = [
                DVec3::new(3e9, -1.0, 0.5),
                DVec3::new(-5e12, 2.0, -7.25),
                DVec3::new(f64::NAN, 0.0, 1.0),
                DVec3::new(-1e-6, -3.000001, -4.0000001),
                DVec3::new(1e300, -1e300, f64::INFINITY),
            ];
            check_lane_paths(&odd);
            let many = noise_many(&odd, g);
            for i in 0..odd.len() {
                assert_eq!(many[i].to_bits(), noise(odd[i], g).to_bits());
            }
            // Four lanes in cells 4096 apart (one cell modulo the hash's
            // period, as the AVX2 sum compares them), and at the period's
            // upper edge.
            let c = DVec3::new(0.3, -1.7, 2.2);
            let wrapped: [DVec3; 4] = std::array::from_fn(|i| {
                c + 4096.0 * DVec3::new(i as f64, -(i as f64), 2.0 * i as f64)
            });
            let edge: [DVec3; 4] =
                std::array::from_fn(|i| DVec3::splat(-10000.0 + 4095.5 + i as f64 * 0.25));
            for q in [wrapped, edge] {
                check_lane_paths(&q);
                let many = noise_many(&q, g);
                for i in 0..4 {
                    assert_eq!(many[i].to_bits(), noise(q[i], g).to_bits());
                }
            }
        }
    }

    /// Values of `function { pattern { bozo } }` printed by POV-Ray 3.7 at
    /// lattice points, with `global_settings { noise_generator 1 }`.
    #[test]
    fn lattice_values_match_povray() {
        let g = NoiseGenerator::Original;
        assert!((noise(DVec3::ZERO, g) - 0.0565805).abs() < 1e-9);
        assert!((noise(DVec3::new(1.0, 0.0, 0.0), g) - 0.198932).abs() < 1e-9);
        assert!((noise(DVec3::new(0.0, 1.0, 0.0), g) - 0.3831085).abs() < 1e-9);
        assert!((noise(DVec3::new(0.0, 0.0, 5.0), g) - 0.921233).abs() < 1e-9);
    }

    /// `noise_generator 3`: bozo as POV-Ray 3.7 printed it (14 decimals)
    /// at the origin and on the axes, and 0.4925 at a corner of its
    /// lattice, whose planes lie 0.023157213 below the integers.
    #[test]
    fn generator_3_matches_povray() {
        let g = NoiseGenerator::Perlin;
        for (p, want) in [
            (DVec3::ZERO, 0.51135430537304),
            (DVec3::new(0.5, 0.0, 0.0), 0.51531115031005),
            (DVec3::new(0.0, -0.3, 0.0), 0.46194321626050),
            (DVec3::new(0.0, 0.0, 1.9), 0.51828762608414),
            (DVec3::new(-1.7, 0.0, 0.0), 0.51573338146118),
        ] {
            assert!((noise(p, g) - want).abs() < 1e-13, "{p}");
        }
        let corner = DVec3::new(2.0, -3.0, 5.0) - DVec3::splat(0.023157213);
        assert!((noise(corner, g) - 0.4925).abs() < 1e-9);
        let t = &tables().perlin;
        assert!(t
            .grad
            .iter()
            .all(|g| (g[0] * g[0] + g[1] * g[1] + g[2] * g[2] - 1.0).abs() < 1e-15));
        // The shuffle moved entry 2048 (read as 0) into the table and one
        // index out of it: 0 appears twice (measured: cell 1017 reads 0).
        let mut seen = [0; PERLIN_LEN];
        for &v in &t.perm {
            seen[v as usize] += 1;
        }
        assert_eq!(seen[0], 2);
        assert_eq!(seen.iter().filter(|&&n| n == 0).count(), 1);
        assert_eq!(t.perm[1017], 0);
    }
}
