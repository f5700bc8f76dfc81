//! A 3 x 5 pixel font for the scale bar's numbers, so that no font file or font crate is needed.

/// Glyph rows, top first, 3 bits each (bit 2 the left pixel), for the characters a number
/// written by [`label`] can hold.
fn glyph(c: char) -> Option<[u8; 5]> {
    Some(match c {
        '0' => [0b111, 0b101, 0b101, 0b101, 0b111],
        '1' => [0b010, 0b110, 0b010, 0b010, 0b111],
        '2' => [0b111, 0b001, 0b111, 0b100, 0b111],
        '3' => [0b111, 0b001, 0b111, 0b001, 0b111],
        '4' => [0b101, 0b101, 0b111, 0b001, 0b001],
        '5' => [0b111, 0b100, 0b111, 0b001, 0b111],
        '6' => [0b111, 0b100, 0b111, 0b101, 0b111],
        '7' => [0b111, 0b001, 0b001, 0b001, 0b001],
        '8' => [0b111, 0b101, 0b111, 0b101, 0b111],
        '9' => [0b111, 0b101, 0b111, 0b001, 0b111],
        '.' => [0b000, 0b000, 0b000, 0b000, 0b010],
        '-' => [0b000, 0b000, 0b111, 0b000, 0b000],
        'e' => [0b000, 0b111, 0b101, 0b110, 0b011],
        _ => return None,
    })
}

/// Pixels per font pixel.
pub(crate) const ZOOM: usize = 2;
/// Horizontal advance of one character, in picture pixels.
pub(crate) const ADVANCE: usize = 4 * ZOOM;
/// Height of a line, in picture pixels.
pub(crate) const HEIGHT: usize = 5 * ZOOM;
/// The longest label [`label`] writes ("-1.23e-308").
pub(crate) const MAX_CHARS: usize = 10;

/// A finite number in at most [`MAX_CHARS`] characters: three decimals between 0.001 and
/// 100,000 (trailing zeros dropped), else three significant digits with an exponent.
pub(crate) fn label(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 {
        "0".to_owned()
    } else if (1e-3..1e5).contains(&a) {
        let s = format!("{v:.3}");
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        format!("{v:.2e}")
    }
}

/// Draws `text` with its top-left corner at (x, y) into an RGB buffer `width` pixels wide;
/// pixels beyond the buffer are skipped.
pub(crate) fn draw(buf: &mut [u8], width: usize, (x, y): (usize, usize), text: &str) {
    for (i, c) in text.chars().enumerate() {
        let Some(rows) = glyph(c) else { continue };
        for (r, bits) in rows.iter().enumerate() {
            for col in 0..3 {
                if bits & (0b100 >> col) == 0 {
                    continue;
                }
                for dy in 0..ZOOM {
                    for dx in 0..ZOOM {
                        let px = x + i * ADVANCE + col * ZOOM + dx;
                        let py = y + r * ZOOM + dy;
                        if px < width
                            && let Some(p) =
                                buf.get_mut(3 * (py * width + px)..3 * (py * width + px) + 3)
                        {
                            p.copy_from_slice(&[0, 0, 0]);
                        }
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_are_short_and_drawable() {
        for v in [
            0.0,
            1.0,
            -0.5,
            1234.5678,
            1e-300,
            -1.2345e-308,
            f64::MAX,
            -f64::MAX,
            99_999.999_9,
        ] {
            let s = label(v);
            assert!(s.len() <= MAX_CHARS, "{v}: {s}");
            assert!(s.chars().all(|c| glyph(c).is_some()), "{v}: {s}");
        }
        assert_eq!(label(0.25), "0.25");
        assert_eq!(label(2.0), "2");
        assert_eq!(label(1e300), "1.00e300");
    }
}
