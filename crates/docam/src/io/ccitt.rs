//! A CCITT Group 4 (ITU-T T.6) encoder for bilevel images, as PDF's CCITTFaxDecode filter reads
//! them with `/K -1` (ISO 32000-1 §7.4.6): two-dimensional coding of each row against the row
//! above (the first against an imaginary white row), no end-of-line codes, no byte alignment,
//! the data ended by EOFB.
//!
//! Each row is the list of its changing elements, the columns where the colour differs from the
//! pixel to the left (the pixel left of column 0 being white). With a0 the current position
//! (−1 at the start of a row) and its colour, a1 and a2 the next two changing elements of the
//! row, b1 the first changing element of the reference row right of a0 whose colour is the
//! opposite of a0's, and b2 the next one after b1 (the row's width when there is none), T.6
//! §2.2 chooses: pass mode when b2 < a1 (a0 moves to b2); vertical mode when |a1 − b1| ≤ 3 (a0
//! moves to a1 and the colour flips); else horizontal mode, the runs a0a1 and a1a2 in the
//! one-dimensional codes of T.4 (Tables 2 and 3; a0 moves to a2).

/// A code: `len` bits, most significant first, the low bits of `bits`.
#[derive(Clone, Copy)]
struct Code {
    bits: u16,
    len: u8,
}

/// A code from its digits as the standard prints them.
const fn code(digits: &str) -> Code {
    let d = digits.as_bytes();
    let mut bits = 0u16;
    let mut i = 0;
    while i < d.len() {
        bits = (bits << 1) | (d[i] - b'0') as u16;
        i += 1;
    }
    Code {
        bits,
        len: d.len() as u8,
    }
}

/// The codes of a table, in order.
const fn codes<const N: usize>(digits: [&str; N]) -> [Code; N] {
    let mut out = [Code { bits: 0, len: 0 }; N];
    let mut i = 0;
    while i < N {
        out[i] = code(digits[i]);
        i += 1;
    }
    out
}

/// T.4 Table 2: white run lengths 0–63 (terminating codes).
const WHITE_TERMINATING: [Code; 64] = codes([
    "00110101", "000111", "0111", "1000", "1011", "1100", "1110", "1111", "10011", "10100",
    "00111", "01000", "001000", "000011", "110100", "110101", "101010", "101011", "0100111",
    "0001100", "0001000", "0010111", "0000011", "0000100", "0101000", "0101011", "0010011",
    "0100100", "0011000", "00000010", "00000011", "00011010", "00011011", "00010010", "00010011",
    "00010100", "00010101", "00010110", "00010111", "00101000", "00101001", "00101010", "00101011",
    "00101100", "00101101", "00000100", "00000101", "00001010", "00001011", "01010010", "01010011",
    "01010100", "01010101", "00100100", "00100101", "01011000", "01011001", "01011010", "01011011",
    "01001010", "01001011", "00110010", "00110011", "00110100",
]);

/// T.4 Table 2: black run lengths 0–63 (terminating codes).
const BLACK_TERMINATING: [Code; 64] = codes([
    "0000110111",
    "010",
    "11",
    "10",
    "011",
    "0011",
    "0010",
    "00011",
    "000101",
    "000100",
    "0000100",
    "0000101",
    "0000111",
    "00000100",
    "00000111",
    "000011000",
    "0000010111",
    "0000011000",
    "0000001000",
    "00001100111",
    "00001101000",
    "00001101100",
    "00000110111",
    "00000101000",
    "00000010111",
    "00000011000",
    "000011001010",
    "000011001011",
    "000011001100",
    "000011001101",
    "000001101000",
    "000001101001",
    "000001101010",
    "000001101011",
    "000011010010",
    "000011010011",
    "000011010100",
    "000011010101",
    "000011010110",
    "000011010111",
    "000001101100",
    "000001101101",
    "000011011010",
    "000011011011",
    "000001010100",
    "000001010101",
    "000001010110",
    "000001010111",
    "000001100100",
    "000001100101",
    "000001010010",
    "000001010011",
    "000000100100",
    "000000110111",
    "000000111000",
    "000000100111",
    "000000101000",
    "000001011000",
    "000001011001",
    "000000101011",
    "000000101100",
    "000001011010",
    "000001100110",
    "000001100111",
]);

/// T.4 Table 3: white run lengths 64, 128, …, 1728 (make-up codes).
const WHITE_MAKEUP: [Code; 27] = codes([
    "11011",
    "10010",
    "010111",
    "0110111",
    "00110110",
    "00110111",
    "01100100",
    "01100101",
    "01101000",
    "01100111",
    "011001100",
    "011001101",
    "011010010",
    "011010011",
    "011010100",
    "011010101",
    "011010110",
    "011010111",
    "011011000",
    "011011001",
    "011011010",
    "011011011",
    "010011000",
    "010011001",
    "010011010",
    "011000",
    "010011011",
]);

/// T.4 Table 3: black run lengths 64, 128, …, 1728 (make-up codes).
const BLACK_MAKEUP: [Code; 27] = codes([
    "0000001111",
    "000011001000",
    "000011001001",
    "000001011011",
    "000000110011",
    "000000110100",
    "000000110101",
    "0000001101100",
    "0000001101101",
    "0000001001010",
    "0000001001011",
    "0000001001100",
    "0000001001101",
    "0000001110010",
    "0000001110011",
    "0000001110100",
    "0000001110101",
    "0000001110110",
    "0000001110111",
    "0000001010010",
    "0000001010011",
    "0000001010100",
    "0000001010101",
    "0000001011010",
    "0000001011011",
    "0000001100100",
    "0000001100101",
]);

/// T.4 Table 3 (extended): run lengths 1792, 1856, …, 2560 of either colour.
const EXTENDED_MAKEUP: [Code; 13] = codes([
    "00000001000",
    "00000001100",
    "00000001101",
    "000000010010",
    "000000010011",
    "000000010100",
    "000000010101",
    "000000010110",
    "000000010111",
    "000000011100",
    "000000011101",
    "000000011110",
    "000000011111",
]);

/// T.6 Table 1: the mode codes.
const PASS: Code = code("0001");
const HORIZONTAL: Code = code("001");
/// Vertical modes VL3, VL2, VL1, V0, VR1, VR2, VR3: a1 − b1 = −3 … 3.
const VERTICAL: [Code; 7] = codes(["0000010", "000010", "010", "1", "011", "000011", "0000011"]);
/// End of facsimile block (T.6 §2.4).
const EOFB: Code = code("000000000001");

/// The unit of the make-up codes.
const MAKEUP_STEP: usize = 64;
/// The longest run one make-up code carries.
const MAX_MAKEUP: usize = 2560;
/// The largest |a1 − b1| of vertical mode.
const MAX_VERTICAL: usize = 3;

/// Bits written most significant first.
struct BitWriter {
    out: Vec<u8>,
    acc: u32,
    filled: u8,
}

impl BitWriter {
    fn put(&mut self, c: Code) {
        self.acc = (self.acc << c.len) | u32::from(c.bits);
        self.filled += c.len;
        while self.filled >= 8 {
            self.filled -= 8;
            self.out.push((self.acc >> self.filled) as u8);
        }
        self.acc &= (1 << self.filled) - 1;
    }

    fn finish(mut self) -> Vec<u8> {
        if self.filled > 0 {
            self.out.push((self.acc << (8 - self.filled)) as u8);
        }
        self.out
    }

    /// A run of `len` pixels of one colour: make-up codes, then the terminating code.
    fn run(&mut self, mut len: usize, black: bool) {
        while len >= MAKEUP_STEP {
            let step = len.min(MAX_MAKEUP) / MAKEUP_STEP * MAKEUP_STEP;
            let k = step / MAKEUP_STEP - 1;
            self.put(match (k, black) {
                (0..27, false) => WHITE_MAKEUP[k],
                (0..27, true) => BLACK_MAKEUP[k],
                _ => EXTENDED_MAKEUP[k - 27],
            });
            len -= step;
        }
        self.put(if black {
            BLACK_TERMINATING[len]
        } else {
            WHITE_TERMINATING[len]
        });
    }
}

/// The changing elements of a row (`black(x)` for x in 0..width), followed by `width` twice as
/// the sentinel of a1, a2, b1 and b2 past the row's end.
fn changes(width: usize, black: impl Fn(usize) -> bool, out: &mut Vec<usize>) {
    out.clear();
    let mut colour = false;
    for x in 0..width {
        let b = black(x);
        if b != colour {
            out.push(x);
            colour = b;
        }
    }
    out.extend([width, width]);
}

/// The Group 4 encoding of a `width × height` bilevel image whose pixel (x, y) is black when
/// `black(x, y)`, with EOFB at the end (PDF: `/K -1`, `/Columns width`, `/Rows height`,
/// `/BlackIs1 false`, the default `/EndOfBlock true`).
pub(crate) fn encode_g4(
    width: usize,
    height: usize,
    black: impl Fn(usize, usize) -> bool,
) -> Vec<u8> {
    let mut w = BitWriter {
        out: Vec::new(),
        acc: 0,
        filled: 0,
    };
    let mut reference = vec![width, width];
    let mut coding = Vec::new();
    for y in 0..height {
        changes(width, |x| black(x, y), &mut coding);
        // a0 as a signed position: −1 before the row's first pixel.
        let mut a0: isize = -1;
        let mut a0_black = false;
        // Changing elements alternate in colour: the even-indexed ones turn black.
        let mut i_ref = 0;
        let mut i_cod = 0;
        while a0 < width as isize {
            // a1: the first changing element of the coding row right of a0.
            while (coding[i_cod] as isize) <= a0 && coding[i_cod] < width {
                i_cod += 1;
            }
            let a1 = coding[i_cod];
            // b1: the first changing element of the reference row right of a0 that turns to the
            // colour opposite a0's (index parity), b2 the next. After a vertical mode to the
            // left of b1, b1 can lie before the previous one.
            while i_ref > 0 && reference[i_ref - 1] as isize > a0 {
                i_ref -= 1;
            }
            while (reference[i_ref] as isize) <= a0 && reference[i_ref] < width {
                i_ref += 1;
            }
            if reference[i_ref] < width && (i_ref % 2 == 1) != a0_black {
                i_ref += 1;
            }
            let b1 = reference[i_ref];
            let b2 = reference[(i_ref + 1).min(reference.len() - 1)];
            if b2 < a1 {
                w.put(PASS);
                a0 = b2 as isize;
            } else if a1.abs_diff(b1) <= MAX_VERTICAL {
                w.put(VERTICAL[(a1 as isize - b1 as isize + MAX_VERTICAL as isize) as usize]);
                a0 = a1 as isize;
                a0_black = !a0_black;
            } else {
                let a2 = coding[(i_cod + 1).min(coding.len() - 1)];
                w.put(HORIZONTAL);
                w.run(a1 - a0.max(0) as usize, a0_black);
                w.run(a2 - a1, !a0_black);
                a0 = a2 as isize;
            }
        }
        std::mem::swap(&mut reference, &mut coding);
    }
    w.put(EOFB);
    w.put(EOFB);
    w.finish()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    /// The image `fax`'s Group 4 decoder reads from `data`, as rows of black flags.
    fn decode(data: &[u8], width: usize, height: usize) -> Vec<Vec<bool>> {
        let mut rows = Vec::new();
        fax::decoder::decode_g4(
            data.iter().copied(),
            width as u32,
            Some(height as u32),
            |t| {
                rows.push(
                    fax::decoder::pels(t, width as u32)
                        .map(|c| c == fax::Color::Black)
                        .collect(),
                );
            },
        )
        .expect("the decoder reads the data");
        rows
    }

    fn round_trip(pixels: &[Vec<bool>]) {
        let (w, h) = (pixels[0].len(), pixels.len());
        let data = encode_g4(w, h, |x, y| pixels[y][x]);
        assert_eq!(decode(&data, w, h), pixels, "{w}×{h}");
    }

    #[test]
    fn uniform_and_degenerate_images() {
        for (w, h) in [(1, 1), (1, 5), (7, 1), (1728, 3), (6000, 2)] {
            round_trip(&vec![vec![false; w]; h]);
            round_trip(&vec![vec![true; w]; h]);
        }
        // Runs longer than the largest make-up code (2560), of both colours.
        let long: Vec<bool> = (0..7000).map(|x| (2600..5300).contains(&x)).collect();
        round_trip(&[long.clone(), long.iter().map(|b| !b).collect(), long]);
    }

    #[test]
    fn random_images_of_every_density() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        for density in [0.02, 0.3, 0.5, 0.9] {
            for _ in 0..8 {
                let (w, h) = (rng.random_range(1..300), rng.random_range(1..40));
                let pixels: Vec<Vec<bool>> = (0..h)
                    .map(|_| (0..w).map(|_| rng.random_bool(density)).collect())
                    .collect();
                round_trip(&pixels);
            }
        }
    }

    #[test]
    fn shapes_that_exercise_every_mode() {
        // Slanted and curved edges (vertical modes), thin gaps (pass modes), far jumps
        // (horizontal modes).
        let (w, h) = (400, 300);
        let pixels: Vec<Vec<bool>> = (0..h)
            .map(|y| {
                (0..w)
                    .map(|x| {
                        let (dx, dy) = (x as f64 - 200.0, y as f64 - 150.0);
                        let ring = (dx.hypot(dy) - 100.0).abs() < 6.0;
                        let slant = (x + y / 3) % 37 < 4;
                        let comb = y % 9 < 2 && x % 5 == 0;
                        ring || slant || comb
                    })
                    .collect()
            })
            .collect();
        round_trip(&pixels);
    }
}
