//! The numbers against direct computations, the PNG files decoded, the hexagons' geometry, and
//! the errors.

use som_core::{Boundary, Dataset, Float, Lattice, Som, Topology, Touzet};
use som_plot::{ColourMap, Error, Picture, UMatrix, UnitValues};

/// A map whose weights are a fixed function of the unit and the component.
fn map<T: Float>(lattice: Lattice, dim: usize, scale: f64, offset: f64) -> Som<T> {
    let weights: Vec<T> = (0..lattice.n_units() * dim)
        .map(|i| T::of(offset + scale * ((i as f64 * 0.731).sin() + (i % 7) as f64 * 0.1)))
        .collect();
    Som::with_weights(lattice, dim, Touzet::default().into(), &weights).unwrap()
}

fn lattices() -> Vec<Lattice> {
    let mut out = Vec::new();
    for topology in [Topology::Rectangular, Topology::Hexagonal] {
        for boundary in [Boundary::Planar, Boundary::Toroidal] {
            out.push(Lattice::new(4, 5, topology, boundary).unwrap());
        }
    }
    out.push(Lattice::hexagonal(1, 4).unwrap());
    out.push(Lattice::rectangular(1, 1).unwrap());
    out
}

/// The values column of a CSV written by `write_csv`, checking each line's unit, row and col.
fn csv_values(csv: &[u8], lattice: &Lattice) -> Vec<f64> {
    let text = std::str::from_utf8(csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("unit,row,col,x,y,value"));
    lines
        .enumerate()
        .map(|(u, line)| {
            let f: Vec<&str> = line.split(',').collect();
            assert_eq!(f.len(), 6, "{line}");
            assert_eq!(f[0].parse::<usize>().unwrap(), u);
            assert_eq!(
                (f[1].parse().unwrap(), f[2].parse().unwrap()),
                lattice.coords(u).unwrap()
            );
            let (x, y) = lattice.position(u);
            assert_eq!(
                (f[3].parse::<f64>().unwrap(), f[4].parse().unwrap()),
                (x, y)
            );
            f[5].parse().unwrap()
        })
        .collect()
}

/// The Euclidean distance between two units' weights, summed in f64 in component order.
fn direct_distance<T: Float>(som: &Som<T>, a: usize, b: usize) -> f64 {
    let (wa, wb) = (som.unit_weights(a).unwrap(), som.unit_weights(b).unwrap());
    let mut sum = 0.0;
    for (x, y) in wa.iter().zip(wb) {
        let d = x.as_f64() - y.as_f64();
        sum += d * d;
    }
    sum.sqrt()
}

fn check_u_matrix<T: Float>(som: &Som<T>, tolerance: f64) {
    let lattice = *som.lattice();
    let u = UMatrix::of(som).unwrap();
    let mut csv = Vec::new();
    u.write_csv(&mut csv).unwrap();
    let values = csv_values(&csv, &lattice);
    let core = som.u_matrix();
    for (unit, v) in values.iter().enumerate() {
        let ns = lattice.neighbors(unit);
        let direct = if ns.is_empty() {
            0.0
        } else {
            ns.iter()
                .map(|&n| direct_distance(som, unit, n))
                .sum::<f64>()
                / ns.len() as f64
        };
        assert_eq!(v.to_bits(), direct.to_bits(), "unit {unit} of {lattice:?}");
        // (An infinite core value would pass the comparison below: som-core's sum of squares
        // in f32 overflowed at 1e30 before it was rescaled.)
        assert!(
            core[unit].is_finite(),
            "unit {unit}: som-core {}",
            core[unit]
        );
        assert!(
            (v - core[unit]).abs() <= tolerance * core[unit].abs().max(1.0),
            "unit {unit}"
        );
    }
    let mut csv = Vec::new();
    u.write_borders_csv(&mut csv).unwrap();
    let text = String::from_utf8(csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("unit_a,unit_b,distance"));
    let mut expected = Vec::new();
    for a in 0..lattice.n_units() {
        for b in lattice.neighbors(a) {
            if b > a {
                expected.push(format!("{a},{b},{}", direct_distance(som, a, b)));
            }
        }
    }
    assert_eq!(lines.map(str::to_owned).collect::<Vec<_>>(), expected);
}

#[test]
fn u_matrix_csv_equals_a_direct_computation() {
    for lattice in lattices() {
        check_u_matrix(&map::<f64>(lattice, 3, 1.0, 0.0), 1e-12);
        check_u_matrix(&map::<f32>(lattice, 20, 1.0, 0.0), 1e-5);
        // Offsets and magnitudes: the direct f64 sum still holds.
        check_u_matrix(&map::<f64>(lattice, 3, 1.0, 1e4), 1e-9);
        check_u_matrix(&map::<f32>(lattice, 3, 1e30, 0.0), 1e-5);
    }
}

#[test]
fn huge_weights_give_finite_numbers_and_pictures() {
    for lattice in lattices() {
        let som = map::<f64>(lattice, 3, 1e300, 0.0);
        let u = UMatrix::of(&som).unwrap();
        assert!(u.units().values().iter().all(|v| v.is_finite()));
        assert!(u.borders().iter().all(|b| b.distance.is_finite()));
        // The direct sum overflows here; the scaled one is within rounding of it, in 1e300s.
        for b in u.borders() {
            let wa = som.unit_weights(b.a).unwrap();
            let wb = som.unit_weights(b.b).unwrap();
            let scaled: f64 = wa
                .iter()
                .zip(wb)
                .map(|(x, y)| (x / 1e300 - y / 1e300).powi(2))
                .sum();
            assert!((b.distance / 1e300 - scaled.sqrt()).abs() < 1e-12);
        }
        u.write_png(&mut Vec::new(), &Picture::default()).unwrap();
        let som = map::<f32>(lattice, 3, f32::MAX as f64 / 2.0, 0.0);
        let u = UMatrix::of(&som).unwrap();
        assert!(u.units().values().iter().all(|v| v.is_finite()));
        UnitValues::component_plane(&som, 0)
            .unwrap()
            .write_png(&mut Vec::new(), &Picture::default())
            .unwrap();
    }
    // A distance beyond f64::MAX is refused, not drawn as infinity.
    let lattice = Lattice::rectangular(1, 2).unwrap();
    let som =
        Som::<f64>::with_weights(lattice, 1, Touzet::default().into(), &[f64::MAX, -f64::MAX])
            .unwrap();
    assert!(matches!(UMatrix::of(&som), Err(Error::NonFinite(_))));
}

#[test]
fn hits_and_component_planes_equal_a_direct_computation() {
    for lattice in lattices() {
        let som = map::<f64>(lattice, 2, 1.0, 0.0);
        let flat: Vec<f64> = (0..301).map(|i| (i as f64 * 0.173).cos() * 1.5).collect();
        let data = Dataset::new(&flat[..300], 2).unwrap();
        let mut direct = vec![0.0; lattice.n_units()];
        for x in data.samples() {
            let best = (0..lattice.n_units())
                .min_by(|&a, &b| {
                    let d = |u: usize| -> f64 {
                        let w = som.unit_weights(u).unwrap();
                        w.iter().zip(x).map(|(w, x)| (w - x) * (w - x)).sum()
                    };
                    d(a).total_cmp(&d(b))
                })
                .unwrap();
            direct[best] += 1.0;
        }
        let hits = UnitValues::hits(&som, &data).unwrap();
        let mut csv = Vec::new();
        hits.write_csv(&mut csv).unwrap();
        assert_eq!(csv_values(&csv, &lattice), direct);
        assert_eq!(direct.iter().sum::<f64>(), 150.0);
        for c in 0..2 {
            let plane = UnitValues::component_plane(&som, c).unwrap();
            let mut csv = Vec::new();
            plane.write_csv(&mut csv).unwrap();
            let expected: Vec<f64> = (0..lattice.n_units())
                .map(|u| som.unit_weights(u).unwrap()[c])
                .collect();
            assert_eq!(csv_values(&csv, &lattice), expected);
        }
        assert_eq!(UnitValues::component_planes(&som).unwrap().len(), 2);
    }
}

/// Decodes a PNG into (width, height, RGB bytes).
fn decode(png: &[u8]) -> (usize, usize, Vec<u8>) {
    let decoder = png::Decoder::new(png);
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!(
        (info.color_type, info.bit_depth),
        (png::ColorType::Rgb, png::BitDepth::Eight)
    );
    buf.truncate(info.buffer_size());
    (info.width as usize, info.height as usize, buf)
}

fn pixel(img: &(usize, usize, Vec<u8>), (x, y): (usize, usize)) -> [u8; 3] {
    let i = 3 * (y * img.0 + x);
    [img.2[i], img.2[i + 1], img.2[i + 2]]
}

#[test]
fn png_has_the_stated_size_and_unit_centres_have_their_values_colours() {
    for lattice in lattices() {
        let som = map::<f64>(lattice, 3, 1.0, 0.0);
        for picture in [
            Picture::default(),
            Picture::builder()
                .cell_pixels(7)
                .colour_map(ColourMap::Greys)
                .scale_bar(false)
                .build()
                .unwrap(),
            Picture::builder()
                .range(0.0, 0.5)
                .border(0.0)
                .build()
                .unwrap(),
        ] {
            let layout = picture.layout(&lattice).unwrap();
            // Component plane: the range is the values' own unless given.
            let plane = UnitValues::component_plane(&som, 1).unwrap();
            let mut png = Vec::new();
            plane.write_png(&mut png, &picture).unwrap();
            let img = decode(&png);
            assert_eq!((img.0, img.1), layout.size());
            for u in 0..lattice.n_units() {
                let v = plane.values()[u];
                let range = picture.range().unwrap_or(plane.range());
                assert_eq!(pixel(&img, layout.unit_pixel(u)), picture.colour(v, range));
            }
            // The U-matrix: the range spans the unit values and the borders.
            let um = UMatrix::of(&som).unwrap();
            let mut png = Vec::new();
            um.write_png(&mut png, &picture).unwrap();
            let img = decode(&png);
            assert_eq!((img.0, img.1), layout.size());
            let own = um.borders().iter().fold(um.units().range(), |(lo, hi), b| {
                (lo.min(b.distance), hi.max(b.distance))
            });
            let range = picture.range().unwrap_or(own);
            for u in 0..lattice.n_units() {
                let v = um.units().values()[u];
                assert_eq!(pixel(&img, layout.unit_pixel(u)), picture.colour(v, range));
            }
            // Background in the corners.
            assert_eq!(pixel(&img, (0, 0)), [255, 255, 255]);
            // The same picture twice, byte for byte.
            let mut again = Vec::new();
            um.write_png(&mut again, &picture).unwrap();
            assert_eq!(png, again);
        }
    }
}

#[test]
fn u_matrix_borders_are_drawn_between_neighbours() {
    // Two units 10 apart, one unit 1 further: the border between 0 and 1 is the maximum (10).
    let lattice = Lattice::rectangular(1, 3).unwrap();
    let som =
        Som::<f64>::with_weights(lattice, 1, Touzet::default().into(), &[0.0, 10.0, 11.0]).unwrap();
    let um = UMatrix::of(&som).unwrap();
    assert_eq!(um.units().values(), &[10.0, 5.5, 1.0]);
    let picture = Picture::builder().cell_pixels(40).build().unwrap();
    let layout = picture.layout(&lattice).unwrap();
    let mut png = Vec::new();
    um.write_png(&mut png, &picture).unwrap();
    let img = decode(&png);
    let (x0, y) = layout.unit_pixel(0);
    let (x1, _) = layout.unit_pixel(1);
    let middle = (x0 + x1) / 2;
    assert_eq!(pixel(&img, (middle, y)), ColourMap::Viridis.colour(1.0));
    // Without borders, the same pixel has unit 0's or unit 1's colour.
    let plain = Picture::builder()
        .cell_pixels(40)
        .border(0.0)
        .build()
        .unwrap();
    let mut png = Vec::new();
    um.write_png(&mut png, &plain).unwrap();
    let img = decode(&png);
    let c = pixel(&img, (middle, y));
    let range = (1.0, 10.0);
    assert!(c == plain.colour(10.0, range) || c == plain.colour(5.5, range));
}

#[test]
fn hexagonal_cells_are_the_hexagons_around_the_units() {
    let circumradius = 1.0 / 3f64.sqrt();
    for boundary in [Boundary::Planar, Boundary::Toroidal] {
        let lattice = Lattice::new(4, 5, Topology::Hexagonal, boundary).unwrap();
        let cell = 30usize;
        let picture = Picture::builder()
            .cell_pixels(cell as u32)
            .scale_bar(false)
            .build()
            .unwrap();
        let layout = picture.layout(&lattice).unwrap();
        let (w, h) = layout.size();
        // Pixel centres in lattice coordinates, from unit 0's centre pixel.
        let (x0, y0) = layout.unit_pixel(0);
        let to_lattice = |x: usize, y: usize| {
            (
                (x as f64 - x0 as f64) / cell as f64,
                (y as f64 - y0 as f64) / cell as f64,
            )
        };
        let mut counted = vec![0usize; lattice.n_units()];
        for y in 0..h {
            for x in 0..w {
                let Some(u) = layout.unit_at(x, y) else {
                    continue;
                };
                counted[u] += 1;
                let p = to_lattice(x, y);
                let d2 = |v: usize| {
                    let c = lattice.position(v);
                    (p.0 - c.0).powi(2) + (p.1 - c.1).powi(2)
                };
                // Inside the unit's hexagon: within its circumradius (plus the pixel rounding)
                // and no farther from it than from any other unit.
                let slack = 1.5 / cell as f64;
                assert!(
                    d2(u).sqrt() <= circumradius + slack,
                    "pixel {x},{y} unit {u}"
                );
                for v in 0..lattice.n_units() {
                    assert!(
                        d2(u).sqrt() <= d2(v).sqrt() + slack,
                        "pixel {x},{y}: {u} vs {v}"
                    );
                }
            }
        }
        // Each hexagon's area is sqrt(3)/2 spacings^2: every cell has about that many pixels.
        let area = 3f64.sqrt() / 2.0 * (cell * cell) as f64;
        for (u, n) in counted.iter().enumerate() {
            assert!(
                (*n as f64 / area - 1.0).abs() < 0.05,
                "unit {u}: {n} pixels, {area}"
            );
        }
        // Pointy top: 0.55 spacings above a centre is inside (circumradius 0.577), 0.55 to the
        // side is outside (flats at 0.5); a square would be the other way round.
        let (cx, cy) = layout.unit_pixel(lattice.unit(2, 2).unwrap());
        let off = (0.55 * cell as f64) as usize;
        assert_eq!(layout.unit_at(cx, cy - off), lattice.unit(2, 2));
        assert_ne!(layout.unit_at(cx + off, cy), lattice.unit(2, 2));
        // Odd rows are shifted right by half a cell.
        let (ax, _) = layout.unit_pixel(lattice.unit(0, 1).unwrap());
        let (bx, _) = layout.unit_pixel(lattice.unit(1, 1).unwrap());
        assert_eq!(bx - ax, cell / 2);
    }
}

#[test]
fn squares_for_rectangular_lattices() {
    let lattice = Lattice::rectangular(3, 4).unwrap();
    let picture = Picture::builder()
        .cell_pixels(10)
        .scale_bar(false)
        .build()
        .unwrap();
    let layout = picture.layout(&lattice).unwrap();
    assert_eq!(layout.size(), (4 * 10 + 16, 3 * 10 + 16));
    for y in 0..30 {
        for x in 0..40 {
            assert_eq!(layout.unit_at(8 + x, 8 + y), lattice.unit(y / 10, x / 10));
        }
    }
}

#[test]
fn wrong_inputs_are_typed_errors() {
    let lattice = Lattice::hexagonal(3, 3).unwrap();
    let som = map::<f64>(lattice, 2, 1.0, 0.0);
    // Data of another dimension.
    let data = Dataset::new(&[1.0, 2.0, 3.0], 3).unwrap();
    assert!(matches!(
        UnitValues::hits(&som, &data),
        Err(Error::Som(som_core::Error::DimensionMismatch {
            expected: 2,
            found: 3
        }))
    ));
    // Empty data cannot become a Dataset; no values for a lattice is a count error.
    assert!(matches!(
        Dataset::<f64>::new(&[], 2),
        Err(som_core::Error::EmptyData { .. })
    ));
    assert!(matches!(
        UnitValues::new(lattice, Vec::new()),
        Err(Error::ValueCount {
            expected: 9,
            found: 0
        })
    ));
    assert!(matches!(
        UnitValues::new(lattice, vec![f64::INFINITY; 9]),
        Err(Error::NonFinite(_))
    ));
    assert!(matches!(
        UnitValues::component_plane(&som, 2),
        Err(Error::InvalidParameter(p)) if p.name == "component"
    ));
    // Absurd sizes: refused before anything is allocated, with the limits in the message.
    for (rows, cols, cell) in [
        (60_000, 60_000, 2),
        (1, 9_000, 2),
        (5, 5, 1024),
        (4_000, 4_000, 2),
    ] {
        let lattice = Lattice::rectangular(rows, cols).unwrap();
        let picture = Picture::builder().cell_pixels(cell).build().unwrap();
        let err = picture.layout(&lattice).unwrap_err();
        assert!(
            matches!(err, Error::ImageTooLarge { max_side: 8192, .. }),
            "{err}"
        );
        assert!(
            err.to_string()
                .contains("at most 8192 pixels a side and 16777216 pixels")
        );
        if lattice.n_units() <= 10_000 {
            let values = UnitValues::new(lattice, vec![0.0; lattice.n_units()]).unwrap();
            assert!(matches!(
                values.write_png(&mut Vec::new(), &picture),
                Err(Error::ImageTooLarge { .. })
            ));
        }
    }
    let biggest = Lattice::rectangular(1 << 16, 1 << 16).unwrap();
    assert!(Picture::default().layout(&biggest).is_err());
    for bad in [
        Picture::builder().cell_pixels(1).build(),
        Picture::builder().cell_pixels(1025).build(),
        Picture::builder().range(f64::NAN, 1.0).build(),
        Picture::builder().range(0.0, f64::INFINITY).build(),
        Picture::builder().range(2.0, 1.0).build(),
        Picture::builder().border(-0.1).build(),
        Picture::builder().border(f64::NAN).build(),
    ] {
        assert!(matches!(bad, Err(Error::InvalidParameter(_))));
    }
    // A failing writer is an I/O error, not a panic.
    struct Full;
    impl std::io::Write for Full {
        fn write(&mut self, _: &[u8]) -> std::io::Result<usize> {
            Err(std::io::Error::other("disk full"))
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }
    let u = UMatrix::of(&som).unwrap();
    assert!(matches!(
        u.write_png(Full, &Picture::default()),
        Err(Error::Io(_))
    ));
    assert!(matches!(u.write_csv(Full), Err(Error::Io(_))));
}

#[test]
fn colours_are_defined_for_any_finite_range() {
    let p = Picture::default();
    let mid = ColourMap::Viridis.colour(0.5);
    assert_eq!(p.colour(1.0, (1.0, 1.0)), mid);
    assert_eq!(p.colour(0.0, (0.0, 5e-324)), mid);
    assert_eq!(
        p.colour(f64::MAX, (-f64::MAX, f64::MAX)),
        ColourMap::Viridis.colour(1.0)
    );
    assert_eq!(p.colour(1e300, (0.0, 1.0)), ColourMap::Viridis.colour(1.0));
    assert_eq!(p.colour(-1e300, (0.0, 1.0)), ColourMap::Viridis.colour(0.0));
}

#[test]
fn a_constant_map_is_drawn_in_the_middle_colour() {
    let lattice = Lattice::rectangular(2, 2).unwrap();
    let values = UnitValues::new(lattice, vec![3.0; 4]).unwrap();
    let picture = Picture::default();
    let mut png = Vec::new();
    values.write_png(&mut png, &picture).unwrap();
    let img = decode(&png);
    let layout = picture.layout(&lattice).unwrap();
    for u in 0..4 {
        assert_eq!(
            pixel(&img, layout.unit_pixel(u)),
            ColourMap::Viridis.colour(0.5)
        );
    }
}
