//! Colour maps: a value in [0, 1] to an sRGB colour.

/// How values become colours: the smallest value of the range is drawn in the colour of 0, the
/// largest in that of 1.
///
/// ```
/// use som_plot::ColourMap;
///
/// assert_eq!(ColourMap::Viridis.colour(0.0), [68, 1, 84]); // dark purple
/// assert_eq!(ColourMap::Viridis.colour(1.0), [253, 231, 37]); // yellow
/// assert_eq!(ColourMap::Greys.colour(0.0), [255, 255, 255]);
/// assert_eq!(ColourMap::Greys.colour(1.0), [0, 0, 0]);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
#[non_exhaustive]
pub enum ColourMap {
    /// Viridis (van der Walt and Smith, matplotlib's default; perceptually uniform, readable
    /// in grey and with the common colour-vision deficiencies): dark purple (low) through
    /// blue and green to yellow (high). Drawn here from 10 samples of matplotlib's table at
    /// t = 0, 1/9, ..., 1, interpolated linearly in sRGB.
    #[default]
    Viridis,
    /// White (low) to black (high), for print: a U-matrix's cluster borders and a hit map's
    /// busy units come out dark.
    Greys,
}

/// Viridis at t = k / 9 (matplotlib's `viridis` table, resampled to 10 colours; the colours
/// R's `viridisLite::viridis(10)` gives).
const VIRIDIS: [[u8; 3]; 10] = [
    [0x44, 0x01, 0x54],
    [0x48, 0x28, 0x78],
    [0x3e, 0x4a, 0x89],
    [0x31, 0x68, 0x8e],
    [0x26, 0x82, 0x8e],
    [0x1f, 0x9e, 0x89],
    [0x35, 0xb7, 0x79],
    [0x6d, 0xcd, 0x59],
    [0xb4, 0xde, 0x2c],
    [0xfd, 0xe7, 0x25],
];

impl ColourMap {
    /// The colour of `t`, clamped to [0, 1] (a NaN is drawn as 0).
    ///
    /// ```
    /// use som_plot::ColourMap;
    /// assert_eq!(ColourMap::Viridis.colour(-3.0), ColourMap::Viridis.colour(0.0));
    /// assert_eq!(ColourMap::Greys.colour(0.5), [128, 128, 128]);
    /// ```
    pub fn colour(self, t: f64) -> [u8; 3] {
        let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
        match self {
            ColourMap::Viridis => {
                let x = t * (VIRIDIS.len() - 1) as f64;
                let k = (x.floor() as usize).min(VIRIDIS.len() - 2);
                let f = x - k as f64;
                let (a, b) = (VIRIDIS[k], VIRIDIS[k + 1]);
                std::array::from_fn(|i| {
                    (a[i] as f64 + f * (b[i] as f64 - a[i] as f64)).round() as u8
                })
            }
            ColourMap::Greys => {
                let level = (255.0 * (1.0 - t)).round() as u8;
                [level; 3]
            }
        }
    }
}
