//! Numbers as text, fast: the shortest decimal that parses back to the same `f64`, laid out
//! exactly as Rust's `{}` (plain) or `{:e}` (scientific) writes it, byte for byte.
//!
//! The digits come from `zmij` (the shortest round-trip digits, as `std`'s Grisu/Dragon
//! give, several times faster), then are placed here without `fmt`'s machinery: the CSV
//! writes a quarter of a million numbers per run. The one place the two differ, a number
//! exactly halfway between two shortest decimals (`2^-25`), is found from its bits and
//! written as `fmt` writes it (the larger).

/// The shortest round-trip digits of a finite, non-zero `|x|` that `fmt` writes, with their
/// decimal exponent: `|x| = 0.d1 d2 ... dn * 10^exponent`, `d1` and `dn` not zero.
struct Digits {
    digits: [u8; 24],
    len: usize,
    exponent: i32,
}

impl Digits {
    fn of(x: f64) -> Digits {
        let mut buffer = zmij::Buffer::new();
        let text = buffer.format_finite(x.abs()).as_bytes();
        let (mantissa, exp10) = match text.iter().position(|&c| c == b'e' || c == b'E') {
            Some(e) => (&text[..e], parse_exponent(&text[e + 1..])),
            None => (text, 0),
        };
        let mut out = Digits { digits: [0; 24], len: 0, exponent: exp10 };
        let mut before_point = true;
        // Zeros after a non-zero digit, kept only if another non-zero digit follows.
        let mut zeros = 0;
        for &c in mantissa {
            match c {
                b'.' => before_point = false,
                // A leading zero: after the point, it shifts the digits right.
                b'0' if out.len == 0 && !before_point => out.exponent -= 1,
                b'0' if out.len == 0 => {}
                b'0'..=b'9' => {
                    if c == b'0' {
                        zeros += 1;
                    } else {
                        for _ in 0..zeros {
                            out.push(b'0');
                        }
                        zeros = 0;
                        out.push(c);
                    }
                    if before_point {
                        out.exponent += 1;
                    }
                }
                _ => {}
            }
        }
        if may_tie(x.abs())
            && let Some(up) = tie_rounded_up(x.abs(), out.len)
        {
            out.set(up, out.exponent);
        }
        out
    }

    /// Replaces the digits by those of `n` (no more than 17), `n` having as many digits as
    /// the current ones, or one more (a carry: the exponent grows by one).
    fn set(&mut self, n: u64, exponent: i32) {
        let old_len = self.len;
        let mut text = [0u8; 20];
        let mut len = 0;
        let mut rest = n;
        while rest > 0 {
            text[len] = b'0' + (rest % 10) as u8;
            rest /= 10;
            len += 1;
        }
        self.exponent = exponent + i32::from(len > old_len);
        self.len = 0;
        let significant = text[..len].iter().position(|&c| c != b'0').unwrap_or(0);
        for i in (significant..len).rev() {
            self.push(text[i]);
        }
    }

    fn push(&mut self, digit: u8) {
        self.digits[self.len] = digit;
        self.len += 1;
    }

    fn digits(&self) -> &[u8] {
        &self.digits[..self.len]
    }
}

/// When `x` (finite, positive) lies exactly halfway between two decimals of `len`
/// significant digits (both round-trip; `zmij` takes the even one, `fmt` the larger), the
/// larger one's digits, as an integer. Such ties need `x`'s exact expansion to end one digit
/// further, at most 18 significant digits: numbers with few bits (`2^-25`) or large ones.
fn tie_rounded_up(x: f64, len: usize) -> Option<u64> {
    let (odd, exponent) = binary(x);
    let odd = u128::from(odd);
    // The exact value's significant digits, as an integer: `odd * 5^-e` (times a power of
    // ten) with a fraction, `odd * 2^e` (stripped of its zeros) without. `5^28` has 20
    // digits: no tie (most numbers end here); `odd * 2^e` past `u128` ends in an even digit.
    let mut exact = if exponent < 0 {
        let fives = exponent.unsigned_abs();
        if fives > 27 {
            return None;
        }
        odd * 5u128.pow(fives)
    } else {
        odd.checked_shl(exponent as u32).filter(|n| n >> exponent as u32 == odd)?
    };
    while exact % 10 == 0 {
        exact /= 10;
    }
    let digits = exact.checked_ilog10()? as usize + 1;
    (digits == len + 1 && exact % 10 == 5).then(|| (exact / 10 + 1) as u64)
}

/// `x` (finite, positive) as `odd * 2^exponent`.
fn binary(x: f64) -> (u64, i32) {
    let bits = x.to_bits();
    let (fraction, biased) = (bits & ((1 << 52) - 1), (bits >> 52) as i32);
    let (mantissa, exponent) =
        if biased == 0 { (fraction, -1074) } else { (fraction | (1 << 52), biased - 1075) };
    let zeros = mantissa.trailing_zeros();
    (mantissa >> zeros, exponent + zeros as i32)
}

/// Whether `x` (finite, positive) can be a tie of [`tie_rounded_up`]: an integer, or a
/// fraction of at most 27 binary digits (most numbers have about 52).
fn may_tie(x: f64) -> bool {
    binary(x).1 >= -27
}

/// `zmij`'s own text of `x` when it is not a tie (then its digits are `fmt`'s).
fn untied(buffer: &mut zmij::Buffer, x: f64) -> Option<&[u8]> {
    (!may_tie(x.abs())).then(|| buffer.format_finite(x).as_bytes())
}

fn parse_exponent(text: &[u8]) -> i32 {
    let (negative, digits) = match text.first() {
        Some(b'-') => (true, &text[1..]),
        Some(b'+') => (false, &text[1..]),
        _ => (false, text),
    };
    let value = digits.iter().fold(0i32, |v, &c| v * 10 + i32::from(c - b'0'));
    if negative { -value } else { value }
}

/// The special values, as `fmt` writes them: `NaN`, `inf`, `-inf`, `0`, `-0`.
fn special(out: &mut Vec<u8>, x: f64) -> bool {
    let text: &[u8] = if x.is_nan() {
        b"NaN"
    } else if x == f64::INFINITY {
        b"inf"
    } else if x == f64::NEG_INFINITY {
        b"-inf"
    } else if x == 0.0 {
        if x.is_sign_negative() { b"-0" } else { b"0" }
    } else {
        return false;
    };
    out.extend_from_slice(text);
    true
}

/// Appends `x` as `format!("{x}")` writes it: the shortest round-trip digits, never an
/// exponent (`0.001`, `409.5629`, `100`).
pub fn push_plain(out: &mut Vec<u8>, x: f64) {
    if special(out, x) {
        return;
    }
    // Most numbers: `zmij`'s text is `fmt`'s but for the `.0` of integers (`100.0`), unless
    // it has an exponent.
    let mut buffer = zmij::Buffer::new();
    if let Some(text) = untied(&mut buffer, x)
        && !text.contains(&b'e')
    {
        out.extend_from_slice(text.strip_suffix(b".0").unwrap_or(text));
        return;
    }
    if x < 0.0 {
        out.push(b'-');
    }
    let d = Digits::of(x);
    let (digits, e) = (d.digits(), d.exponent);
    if e <= 0 {
        out.extend_from_slice(b"0.");
        out.resize(out.len() + e.unsigned_abs() as usize, b'0');
        out.extend_from_slice(digits);
    } else if (e as usize) < digits.len() {
        let (int, frac) = digits.split_at(e as usize);
        out.extend_from_slice(int);
        out.push(b'.');
        out.extend_from_slice(frac);
    } else {
        out.extend_from_slice(digits);
        out.resize(out.len() + (e as usize - digits.len()), b'0');
    }
}

/// Appends `x` as `format!("{x:e}")` writes it: `2.7755575615628914e-17`, `1e16`.
pub fn push_scientific(out: &mut Vec<u8>, x: f64) {
    if special(out, x) {
        if x == 0.0 {
            out.extend_from_slice(b"e0");
        }
        return;
    }
    // Most small and large numbers: `zmij`'s text is `fmt`'s but for the `+` of positive
    // exponents (`1e+16`).
    let mut buffer = zmij::Buffer::new();
    if let Some(text) = untied(&mut buffer, x)
        && let Some(e) = text.iter().position(|&c| c == b'e')
    {
        let (mantissa, exponent) = text.split_at(e + 1);
        out.extend_from_slice(mantissa);
        out.extend_from_slice(exponent.strip_prefix(b"+").unwrap_or(exponent));
        return;
    }
    if x < 0.0 {
        out.push(b'-');
    }
    let d = Digits::of(x);
    let digits = d.digits();
    out.push(digits[0]);
    if digits.len() > 1 {
        out.push(b'.');
        out.extend_from_slice(&digits[1..]);
    }
    out.push(b'e');
    let exponent = d.exponent - 1;
    if exponent < 0 {
        out.push(b'-');
    }
    let magnitude = exponent.unsigned_abs();
    // At most 324: three digits, without the leading zeros.
    for (place, digit) in [100, 10, 1].into_iter().map(|p| (p, magnitude / p % 10)) {
        if magnitude >= place || place == 1 {
            out.push(b'0' + digit as u8);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{push_plain, push_scientific};

    fn check(x: f64) {
        let mut out = Vec::new();
        push_plain(&mut out, x);
        assert_eq!(std::str::from_utf8(&out).unwrap(), format!("{x}"), "plain {x:e} ({:#x})", x.to_bits());
        out.clear();
        push_scientific(&mut out, x);
        assert_eq!(
            std::str::from_utf8(&out).unwrap(),
            format!("{x:e}"),
            "scientific {x:e} ({:#x})",
            x.to_bits()
        );
    }

    /// A small deterministic generator (SplitMix64), so a failure can be replayed.
    fn splitmix(state: &mut u64) -> u64 {
        *state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = *state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    #[test]
    fn the_special_values_and_the_edges_are_written_as_fmt_writes_them() {
        let edges = [
            0.0,
            -0.0,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::MAX,
            f64::MIN,
            f64::MIN_POSITIVE,
            f64::EPSILON,
            5e-324,
            -5e-324,
            1e-4,
            1e16,
            1e16_f64.next_down(),
            1e-4_f64.next_down(),
            1.0,
            -1.0,
            0.1,
            0.2 + 0.1,
            100.0,
            123_456_789_012_345_680.0,
            409.5629,
            2.775_557_561_562_891_4e-17,
            1e23,
            0.3,
        ];
        for x in edges {
            check(x);
        }
        for p in -324..=308 {
            for m in [1.0, 1.5, 9.999_999_999_999_998, 2.5, 7.0] {
                check(m * 10f64.powi(p));
            }
        }
        for p in -1074..=1023 {
            check(2f64.powi(p));
        }
    }

    #[test]
    fn any_bit_pattern_is_written_as_fmt_writes_it() {
        let mut state = 20_261_215;
        for _ in 0..300_000 {
            check(f64::from_bits(splitmix(&mut state)));
        }
    }

    #[test]
    fn the_numbers_of_a_gait_are_written_as_fmt_writes_them() {
        // Values of a sample's magnitudes (metres, radians, newtons), at every precision.
        let mut state = 7;
        for _ in 0..300_000 {
            let unit = (splitmix(&mut state) >> 11) as f64 / (1u64 << 53) as f64;
            let scale = 10f64.powi((splitmix(&mut state) % 12) as i32 - 6);
            let digits = 10f64.powi((splitmix(&mut state) % 17) as i32);
            let x = (unit * scale * 1000.0 - scale * 500.0) * digits;
            check(x);
            check((x.round()) / digits);
            check(((x * 1e4).round() / 1e4) * scale);
        }
    }
}
