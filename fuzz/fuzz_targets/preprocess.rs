//! Arbitrary images (any size from the first bytes, any pixels) through the VSAM preprocessing.
#![no_main]

use libfuzzer_sys::fuzz_target;
use robot_model::{GrayImage, Preprocessor};

fuzz_target!(|data: &[u8]| {
    if data.len() < 2 {
        return;
    }
    // The first two bytes pick a size near the camera's (so that some inputs fit it).
    let (w, h) = (150 + data[0] as usize % 20, 110 + data[1] as usize % 20);
    let mut pixels: Vec<u8> = data[2..].to_vec();
    pixels.resize(w * h, 255);
    let Ok(img) = GrayImage::from_pixels(w, h, pixels) else {
        return;
    };
    let pre = Preprocessor::vsam();
    match pre.features(&img) {
        Ok(v) => {
            assert_eq!(v.len(), 108);
            assert!(v.iter().all(|x| (0.0..=1.0).contains(x)));
        }
        Err(_) => assert!(w != 160 || h != 120),
    }
});
