//! Deterministic mutations of text and binary inputs, driven by a xorshift generator: numbers
//! swapped for edge values (NaN, ±inf, 1e38, 2⁶⁴ …), strings for path-like names, tokens
//! inserted, spans deleted or repeated, lines swapped or spliced from another seed, bytes flipped.

/// xorshift64*: small, fast and reproducible from its seed.
pub struct Rng(u64);

impl Rng {
    /// A generator from `seed` (any value; 0 is mapped away from the fixed point).
    pub fn new(seed: u64) -> Self {
        Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }

    /// The next 64 random bits.
    pub fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    /// A uniform index below `n` (n > 0).
    pub fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }

    /// One of `items`.
    pub fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }
}

/// Numbers that break parsers and arithmetic.
const NUMBERS: &[&str] = &[
    "0",
    "-0",
    "-1",
    "1e38",
    "-1e38",
    "3.5e38",
    "1e309",
    "NaN",
    "nan",
    "inf",
    "-inf",
    "1e-45",
    "1e30",
    "-1e30",
    "4294967296",
    "18446744073709551616",
    "9223372036854775807",
    "-9223372036854775808",
    "2147483648",
    "1000000000",
    "100000",
    "0.0",
    "1",
    "2",
    "15",
    "16",
    "257",
];

/// Strings that break names and paths.
const STRINGS: &[&str] = &["", ".", "..", "../../x", "/abs", "a/b", "a\\\\b", "\\u0000", "ü", "x"];

/// Tokens of TOML, XML and JSON syntax.
const TOKENS: &[&str] = &[
    "[",
    "]",
    "{",
    "}",
    "=",
    ",",
    "\"",
    "'",
    "<",
    ">",
    "/>",
    "</",
    "\n",
    "#",
    ":",
    "[[",
    "]]",
    "<!--",
    "-->",
    "&amp;",
    "<joint name=\"j\" type=\"revolute\">",
    "<link name=\"base\"/>",
    "type=\"prismatic\"",
    "type=\"floating\"",
    "<mimic joint=\"x\" multiplier=\"NaN\"/>",
    "[ppo]\n",
    "[workspace]\n",
    "samples = ",
    "hidden = [",
];

fn span(rng: &mut Rng, len: usize) -> (usize, usize) {
    let a = rng.below(len + 1);
    let b = (a + 1 + rng.below(16)).min(len);
    (a, b)
}

/// Byte ranges of the numbers in `s` (a digit, with sign, dot and exponent around it).
fn numbers(s: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < s.len() {
        if s[i].is_ascii_digit() {
            let mut a = i;
            while a > 0 && matches!(s[a - 1], b'-' | b'+' | b'.') {
                a -= 1;
            }
            let mut b = i;
            while b < s.len() && (s[b].is_ascii_digit() || matches!(s[b], b'.' | b'e' | b'E' | b'-' | b'+')) {
                b += 1;
            }
            out.push((a, b));
            i = b;
        } else {
            i += 1;
        }
    }
    out
}

/// Byte ranges of the contents of double-quoted strings in `s`.
fn strings(s: &[u8]) -> Vec<(usize, usize)> {
    let quotes: Vec<usize> = s.iter().enumerate().filter(|(_, &c)| c == b'"').map(|(i, _)| i).collect();
    quotes.chunks_exact(2).map(|q| (q[0] + 1, q[1])).collect()
}

fn replace(input: &mut Vec<u8>, (a, b): (usize, usize), with: &[u8]) {
    input.splice(a..b, with.iter().copied());
}

/// One random edit of `input`; `other` is another seed to splice from.
fn mutate_once(rng: &mut Rng, input: &mut Vec<u8>, other: &[u8]) {
    let len = input.len();
    match rng.below(10) {
        0 | 1 => {
            let found = numbers(input);
            if !found.is_empty() {
                let at = *rng.pick(&found);
                replace(input, at, rng.pick(NUMBERS).as_bytes());
            }
        }
        2 => {
            let found = strings(input);
            if !found.is_empty() {
                let at = *rng.pick(&found);
                replace(input, at, rng.pick(STRINGS).as_bytes());
            }
        }
        3 => {
            let at = rng.below(len + 1);
            replace(input, (at, at), rng.pick(TOKENS).as_bytes());
        }
        4 => {
            let s = span(rng, len);
            replace(input, s, b"");
        }
        5 => {
            let (a, b) = span(rng, len);
            let copy = input[a..b].to_vec();
            replace(input, (b, b), &copy);
        }
        6 => {
            let lines: Vec<&[u8]> = other.split(|&c| c == b'\n').collect();
            let line = [rng.pick(&lines), &b"\n"[..]].concat();
            let at = rng.below(len + 1);
            replace(input, (at, at), &line);
        }
        7 => {
            let mut lines: Vec<Vec<u8>> = input.split(|&c| c == b'\n').map(<[u8]>::to_vec).collect();
            let (i, j) = (rng.below(lines.len()), rng.below(lines.len()));
            lines.swap(i, j);
            *input = lines.join(&b'\n');
        }
        8 => {
            if len > 0 {
                let at = rng.below(len);
                input[at] ^= 1 << rng.below(8);
            }
        }
        _ => {
            if len > 0 {
                let at = rng.below(len);
                input[at] = *rng.pick(&[0u8, 0xff, 0x7f, 0x80, b'9', b' ']);
            }
        }
    }
}

/// `seed` with one to four random edits.
pub fn mutate(rng: &mut Rng, seed: &[u8], other: &[u8]) -> Vec<u8> {
    let mut out = seed.to_vec();
    for _ in 0..1 + rng.below(4) {
        mutate_once(rng, &mut out, other);
    }
    out
}
