//! Deterministic input generation for the stable smoke tests: a splitmix64 generator and a
//! small mutator (bit flips, interesting bytes, truncation, deletion, duplication, insertion,
//! splicing) over a pool of valid encodings. libFuzzer does this far better; this exists so
//! that CI, which may have no nightly toolchain, still runs the fuzz bodies on every build.

/// splitmix64 (Steele, Lea & Flood): tiny, fast, full period, good enough to pick mutations.
#[derive(Clone, Debug)]
pub struct Rng(u64);

impl Rng {
    /// A generator from a fixed seed: the same seed gives the same inputs on every machine.
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in 0..n (n > 0; the modulo bias is irrelevant here).
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n.max(1) as u64) as usize
    }
}

const INTERESTING: [u8; 8] = [0x00, 0x01, 0x7F, 0x80, 0xFE, 0xFF, b'\n', b'='];

/// `count` inputs: first every seed unchanged, then mutants of random seeds with 1…4
/// stacked mutations each (the result may be empty or longer than any seed).
pub fn mutants(seeds: &[Vec<u8>], count: usize, seed: u64) -> Vec<Vec<u8>> {
    let mut rng = Rng::new(seed);
    let mut out: Vec<Vec<u8>> = seeds.to_vec();
    while out.len() < count && !seeds.is_empty() {
        let mut d = seeds[rng.below(seeds.len())].clone();
        for _ in 0..1 + rng.below(4) {
            mutate_once(&mut rng, &mut d, seeds);
        }
        out.push(d);
    }
    out
}

/// One mutation of `d` in place.
pub fn mutate_once(rng: &mut Rng, d: &mut Vec<u8>, pool: &[Vec<u8>]) {
    let len = d.len();
    match rng.below(8) {
        // Flip one to three bits.
        0 if len > 0 => {
            for _ in 0..1 + rng.below(3) {
                let i = rng.below(len);
                d[i] ^= 1 << rng.below(8);
            }
        }
        // Overwrite a byte with a boundary value or a random one.
        1 if len > 0 => {
            let i = rng.below(len);
            d[i] = if rng.below(2) == 0 {
                INTERESTING[rng.below(INTERESTING.len())]
            } else {
                rng.next_u64() as u8
            };
        }
        // Truncate.
        2 => d.truncate(rng.below(len + 1)),
        // Delete a range.
        3 if len > 0 => {
            let a = rng.below(len);
            let b = (a + 1 + rng.below(16)).min(len);
            d.drain(a..b);
        }
        // Duplicate a range in place.
        4 if len > 0 => {
            let a = rng.below(len);
            let b = (a + 1 + rng.below(64)).min(len);
            let chunk: Vec<u8> = d[a..b].to_vec();
            let at = rng.below(len + 1);
            d.splice(at..at, chunk);
        }
        // Insert random bytes.
        5 => {
            let at = rng.below(len + 1);
            let n = 1 + rng.below(8);
            let bytes: Vec<u8> = (0..n).map(|_| rng.next_u64() as u8).collect();
            d.splice(at..at, bytes);
        }
        // Splice: a prefix of this input and a suffix of another (or the same) one.
        6 if !pool.is_empty() => {
            let other = &pool[rng.below(pool.len())];
            let a = rng.below(len + 1);
            let b = rng.below(other.len() + 1);
            d.truncate(a);
            d.extend_from_slice(&other[b..]);
        }
        // Append a whole input (streams of several frames).
        _ => {
            if let Some(other) = pool.get(rng.below(pool.len().max(1))) {
                d.extend_from_slice(other);
            }
        }
    }
}
