//! Unit tests of the mask stage.

use super::reference::{auto_rule_reference, largest_component_reference};
use super::threshold::*;
use super::*;

fn auto() -> MaskParams {
    MaskParams::default()
}

#[test]
fn bool_and_two_valued_integers() {
    let m = binarize(Pixels::Bool(&[true, false, false, true]), 2, 2, &auto()).unwrap();
    assert_eq!(m.data(), &[true, false, false, true]);
    let m = binarize(Pixels::U8(&[0, 1, 1, 0]), 2, 2, &auto()).unwrap();
    assert_eq!(m.data(), &[false, true, true, false]);
    let m = binarize(Pixels::U8(&[0, 255, 255, 0]), 2, 2, &auto()).unwrap();
    assert_eq!(m.data(), &[false, true, true, false]);
    let m = binarize(Pixels::U16(&[7, 7, 65535, 7]), 2, 2, &auto()).unwrap();
    assert_eq!(m.data(), &[false, false, true, false]);
    let m = binarize(Pixels::I32(&[-5, 3, -5, -5]), 2, 2, &auto()).unwrap();
    assert_eq!(m.data(), &[false, true, false, false]);
    let m = binarize(Pixels::I64(&[i64::MAX, i64::MAX - 1, 0, 0]), 2, 2, &auto());
    // three values: Otsu puts the two huge values together in the bright class.
    assert_eq!(m.unwrap().data(), &[true, true, false, false]);
    let m = binarize(Pixels::U32(&[4, 9, 9, 9]), 2, 2, &auto()).unwrap();
    assert_eq!(m.count(), 3);
    assert_eq!(m.width(), 2);
    assert_eq!(m.height(), 2);
    assert!(m.get(1, 0) && !m.get(0, 0) && !m.get(5, 5));
}

#[test]
fn greyscale_otsu() {
    // Dark cluster around 20, bright cluster around 200, a gradient of noise.
    let mut v: Vec<u8> = Vec::new();
    for i in 0..50u8 {
        v.push(10 + i % 20);
        v.push(190 + i % 20);
    }
    let m = binarize(Pixels::U8(&v), 10, 10, &auto()).unwrap();
    for (i, &p) in v.iter().enumerate() {
        assert_eq!(m.data()[i], p > 100, "pixel {i} value {p}");
    }
    let f: Vec<f64> = v.iter().map(|&x| x as f64 / 100.0).collect();
    let m2 = binarize(Pixels::F64(&f), 10, 10, &auto()).unwrap();
    assert_eq!(m.data(), m2.data());
    let u: Vec<u16> = v.iter().map(|&x| x as u16 * 200).collect();
    let m3 = binarize(Pixels::U16(&u), 10, 10, &auto()).unwrap();
    assert_eq!(m.data(), m3.data());
    let u: Vec<i64> = v.iter().map(|&x| x as i64 - 1000).collect();
    let m4 = binarize(Pixels::I64(&u), 10, 10, &auto()).unwrap();
    assert_eq!(m.data(), m4.data());
}

#[test]
fn floats() {
    let m = binarize(Pixels::F32(&[0.0, 1.0, 0.0, 0.0]), 2, 2, &auto()).unwrap();
    assert_eq!(m.data(), &[false, true, false, false]);
    let m = binarize(Pixels::F64(&[0.25, 0.75, 0.25, 0.25]), 2, 2, &auto()).unwrap();
    assert_eq!(m.data(), &[false, true, false, false]);
    // outside [0, 1]: Otsu, which for two values also picks the larger.
    let m = binarize(Pixels::F64(&[-3.0, 8.0, -3.0, 8.0]), 2, 2, &auto()).unwrap();
    assert_eq!(m.data(), &[false, true, false, true]);
    let e = binarize(Pixels::F64(&[0.0, 1.0, f64::NAN, 0.0]), 2, 2, &auto()).unwrap_err();
    assert!(
        matches!(&e, Error::InvalidInput(s) if s.contains("x=0, y=1")),
        "{e}"
    );
    let e = binarize(Pixels::F32(&[0.0, f32::INFINITY, 0.0, 0.0]), 2, 2, &auto()).unwrap_err();
    assert!(
        matches!(&e, Error::InvalidInput(s) if s.contains("x=1, y=0")),
        "{e}"
    );
    // with a threshold, inf is a value like any other; NaN is still rejected.
    let p = auto().with_threshold(0.5);
    let m = binarize(Pixels::F32(&[0.0, f32::INFINITY, 0.0, 0.0]), 2, 2, &p).unwrap();
    assert_eq!(m.count(), 1);
    assert!(binarize(Pixels::F32(&[0.0, f32::NAN, 1.0, 0.0]), 2, 2, &p).is_err());
}

#[test]
fn label_threshold_invert() {
    let v: [i32; 6] = [0, 1, 2, 2, 1, 0];
    let m = binarize(Pixels::I32(&v), 3, 2, &auto().with_label(2)).unwrap();
    assert_eq!(m.data(), &[false, false, true, true, false, false]);
    let m = binarize(
        Pixels::I32(&v),
        3,
        2,
        &auto().with_label(1).with_invert(true),
    )
    .unwrap();
    assert_eq!(m.data(), &[true, false, true, true, false, true]);
    let m = binarize(Pixels::I32(&v), 3, 2, &auto().with_threshold(0.5)).unwrap();
    assert_eq!(m.data(), &[false, true, true, true, true, false]);
    let m = binarize(Pixels::U8(&[0, 255, 0, 0]), 2, 2, &auto().with_invert(true)).unwrap();
    assert_eq!(m.data(), &[true, false, true, true]);
    let m = binarize(Pixels::Bool(&[true, false]), 2, 1, &auto().with_label(0)).unwrap();
    assert_eq!(m.data(), &[false, true]);
    let e = binarize(Pixels::I32(&v), 3, 2, &auto().with_label(7)).unwrap_err();
    assert!(matches!(e, Error::EmptyMask));
    let e = binarize(Pixels::I32(&v), 3, 2, &auto().with_threshold(-1.0)).unwrap_err();
    assert!(matches!(e, Error::FullMask));
    let both = auto().with_threshold(1.0).with_label(1);
    assert!(matches!(
        binarize(Pixels::I32(&v), 3, 2, &both),
        Err(Error::InvalidParameter { name: "label", .. })
    ));
    let nan = auto().with_threshold(f64::NAN);
    assert!(matches!(
        binarize(Pixels::I32(&v), 3, 2, &nan),
        Err(Error::InvalidParameter {
            name: "threshold",
            ..
        })
    ));
}

#[test]
fn size_and_constant_errors() {
    assert!(matches!(
        binarize(Pixels::U8(&[0, 1, 1]), 2, 2, &auto()),
        Err(Error::InvalidInput(_))
    ));
    assert!(matches!(
        binarize(Pixels::U8(&[]), 0, 0, &auto()),
        Err(Error::InvalidInput(_))
    ));
    assert!(matches!(
        binarize(Pixels::U8(&[0; 4]), usize::MAX, 2, &auto()),
        Err(Error::InvalidInput(_))
    ));
    assert!(Mask::new(2, 2, vec![true; 3]).is_err());
    assert!(Mask::new(0, 3, vec![]).is_err());
    assert!(matches!(
        binarize(Pixels::U8(&[0; 4]), 2, 2, &auto()),
        Err(Error::EmptyMask)
    ));
    assert!(matches!(
        binarize(Pixels::U8(&[9; 4]), 2, 2, &auto()),
        Err(Error::FullMask)
    ));
    assert!(matches!(
        binarize(Pixels::U8(&[0; 4]), 2, 2, &auto().with_invert(true)),
        Err(Error::FullMask)
    ));
    assert!(matches!(
        binarize(Pixels::Bool(&[false; 4]), 2, 2, &auto()),
        Err(Error::EmptyMask)
    ));
    assert!(matches!(
        binarize(Pixels::F64(&[1.0; 4]), 2, 2, &auto()),
        Err(Error::FullMask)
    ));
}

#[test]
fn transparency_is_background() {
    // A black sprite (opaque) on a transparent background.
    let vals = [0u8, 0, 0, 0];
    let tr = vec![true, false, false, true];
    let fg = with_alpha(&vals, 2, tr.clone(), &auto()).unwrap();
    assert_eq!(fg, vec![false, true, true, false]);
    // white-on-black with some transparent pixels: transparent stays background.
    let vals = [255u8, 255, 0, 255];
    let fg = with_alpha(&vals, 2, vec![true, false, false, false], &auto()).unwrap();
    assert_eq!(fg, vec![false, true, false, true]);
    let inv = with_alpha(
        &vals,
        2,
        vec![true, false, false, false],
        &auto().with_invert(true),
    );
    assert_eq!(inv.unwrap(), vec![false, false, true, false]);
}

fn mask_from(rows: &[&str]) -> Mask {
    let w = rows[0].len();
    let data = rows
        .iter()
        .flat_map(|r| r.bytes().map(|b| b == b'#'))
        .collect();
    Mask::new(w, rows.len(), data).unwrap()
}

#[test]
fn largest_component_drops_specks_and_fills_holes() {
    let m = mask_from(&[
        "#.........#",
        "..#######..",
        "..#.....#.#",
        "..#..#..#.#",
        "..#.....#..",
        "..#######..",
    ]);
    let c = largest_component(&m).unwrap();
    assert_eq!(c.dropped, vec![2, 1, 1, 1]);
    // the 5x3 hole (the speck inside it included) is filled
    assert_eq!(c.holes_filled, 15);
    assert_eq!(c.mask.count(), 35);
    assert!(c.mask.get(3, 2) && c.mask.get(5, 3) && !c.mask.get(0, 0) && !c.mask.get(10, 2));
}

#[test]
fn largest_component_matches_reference() {
    let mut rng = crate::rng::SplitMix64::new(0x1234_5678);
    let mut next = || rng.next_u64();
    for trial in 0..300 {
        let w = 1 + (next() % 40) as usize;
        let h = 1 + (next() % 40) as usize;
        // densities from sparse specks to nearly full, so holes and ties both occur
        let p = (trial % 10) as u64 * 10 + 5;
        let data: Vec<bool> = (0..w * h).map(|_| next() % 100 < p).collect();
        let m = Mask::new(w, h, data).unwrap();
        match (largest_component(&m), largest_component_reference(&m)) {
            (Ok(a), Ok(b)) => {
                assert_eq!(a.mask.data(), b.mask.data(), "trial {trial}");
                assert_eq!(a.dropped, b.dropped, "trial {trial}");
                assert_eq!(a.holes_filled, b.holes_filled, "trial {trial}");
            }
            (a, b) => assert_eq!(a.is_err(), b.is_err(), "trial {trial}"),
        }
    }
}

#[test]
fn auto_rule_matches_reference() {
    let mut rng = crate::rng::SplitMix64::new(0x9876_5432);
    let mut next = || rng.next_u64();
    fn same<T: Sample>(v: &[T]) -> bool {
        let (a, b) = (auto_rule(v), auto_rule_reference(v));
        match (a, b) {
            (Some(a), Some(b)) => {
                apply(v, None, &a, false) == apply(v, None, &b, false)
                    && apply(v, None, &a, true) == apply(v, None, &b, true)
            }
            (a, b) => a.is_none() && b.is_none(),
        }
    }
    assert!(same::<u8>(&[]));
    for trial in 0..400 {
        let n = 1 + (next() % 3000) as usize;
        let k = 1 + (next() % 4); // number of distinct values
        let vals: Vec<u64> = (0..k).map(|_| next()).collect();
        let pick: Vec<usize> = (0..n)
            .map(|_| {
                // long constant stretches, so the first other value may come late
                if next() % 50 == 0 {
                    (next() % k) as usize
                } else {
                    0
                }
            })
            .collect();
        let u: Vec<u8> = pick.iter().map(|&i| vals[i] as u8).collect();
        let b: Vec<bool> = pick.iter().map(|&i| vals[i] % 2 == 1).collect();
        let i: Vec<i64> = pick.iter().map(|&i| vals[i] as i64).collect();
        let f: Vec<f64> = pick
            .iter()
            .map(|&i| {
                if trial % 2 == 0 {
                    (vals[i] % 1000) as f64 / 999.0
                } else {
                    (vals[i] % 1000) as f64 - 500.0
                }
            })
            .collect();
        let g: Vec<f32> = f.iter().map(|&x| x as f32).collect();
        assert!(same(&u) && same(&b) && same(&i), "trial {trial}");
        assert!(same(&f) && same(&g), "trial {trial}");
    }
}

#[test]
fn largest_component_matches_reference_on_blobs() {
    // wide masks of rectangles: long runs exercise the block scans of `runs`
    let mut rng = crate::rng::SplitMix64::new(0x5555_1234);
    let mut next = || rng.next_u64();
    for trial in 0..60 {
        let w = 1 + (next() % 200) as usize;
        let h = 1 + (next() % 60) as usize;
        let mut data = vec![trial % 7 == 0; w * h];
        for _ in 0..(next() % 12) {
            let (x0, y0) = ((next() % w as u64) as usize, (next() % h as u64) as usize);
            let (x1, y1) = (
                (x0 + (next() % 120) as usize).min(w),
                (y0 + (next() % 30) as usize).min(h),
            );
            let v = next() % 3 != 0;
            for y in y0..y1 {
                data[y * w + x0..y * w + x1].fill(v);
            }
        }
        let m = Mask::new(w, h, data).unwrap();
        match (largest_component(&m), largest_component_reference(&m)) {
            (Ok(a), Ok(b)) => {
                assert_eq!(a.mask.data(), b.mask.data(), "trial {trial}");
                assert_eq!(a.dropped, b.dropped, "trial {trial}");
                assert_eq!(a.holes_filled, b.holes_filled, "trial {trial}");
            }
            (a, b) => assert_eq!(a.is_err(), b.is_err(), "trial {trial}"),
        }
    }
}

#[test]
fn diagonal_bridge_is_connected_and_ties_pick_first() {
    let m = mask_from(&["##...", "##...", "..###", "..###"]);
    let c = largest_component(&m).unwrap();
    assert_eq!(c.mask.count(), 10);
    assert!(c.dropped.is_empty());
    let m = mask_from(&["##..", "....", "..##"]);
    let c = largest_component(&m).unwrap();
    assert!(c.mask.get(0, 0) && !c.mask.get(2, 2));
    assert_eq!(c.dropped, vec![2]);
    // A one-pixel diagonal gap does not let the background out (4-connected background).
    let m = mask_from(&[".#.", "#.#", ".#."]);
    let c = largest_component(&m).unwrap();
    assert_eq!((c.mask.count(), c.holes_filled), (5, 1));
    let m = mask_from(&["###", "#.#", "###"]);
    assert_eq!(largest_component(&m).unwrap().holes_filled, 1);
    assert!(matches!(
        largest_component(&mask_from(&["..."])),
        Err(Error::EmptyMask)
    ));
}

/// Writes `img` as a PNG in the system's temporary folder and reads it back with `params`.
fn read_png(img: image::DynamicImage, name: &str, params: &MaskParams) -> Result<Mask> {
    let path =
        std::env::temp_dir().join(format!("medialmark-mask-{}-{name}.png", std::process::id()));
    img.save(&path).unwrap();
    let out = read_mask(&path, params);
    let _ = std::fs::remove_file(&path);
    out
}

#[test]
fn colour_files_need_a_threshold_or_transparency() {
    use image::{DynamicImage, ImageBuffer, Rgb, Rgba};
    let inside = |x: u32, y: u32| (8..24).contains(&x) && (8..24).contains(&y);
    // A colour photo (red square on blue), opaque: refused, read as grey levels with a threshold.
    let photo = DynamicImage::ImageRgb8(ImageBuffer::from_fn(32, 32, |x, y| {
        if inside(x, y) {
            Rgb([200, 30, 30])
        } else {
            Rgb([0, 0, 255])
        }
    }));
    let err = read_png(photo.clone(), "rgb", &auto()).unwrap_err();
    assert!(matches!(err, Error::ColourImage { kind: "RGB" }), "{err:?}");
    let m = read_png(photo.clone(), "rgb-t", &auto().with_threshold(50.0)).unwrap();
    assert_eq!(m.count(), 16 * 16);
    // The same photo with an alpha channel that is opaque everywhere: still a photo.
    let opaque = DynamicImage::ImageRgba8(photo.to_rgba8());
    let err = read_png(opaque, "rgba", &auto()).unwrap_err();
    assert!(matches!(err, Error::ColourImage { .. }), "{err:?}");
    // A sprite: transparent pixels are the background, whatever the colours.
    let sprite = DynamicImage::ImageRgba8(ImageBuffer::from_fn(32, 32, |x, y| {
        Rgba([200, 30, 30, if inside(x, y) { 255 } else { 0 }])
    }));
    assert_eq!(
        read_png(sprite, "sprite", &auto()).unwrap().count(),
        16 * 16
    );
    // A mask saved as RGB (grey pixels) is a grey image.
    let grey = DynamicImage::ImageRgb8(ImageBuffer::from_fn(32, 32, |x, y| {
        Rgb([if inside(x, y) { 255 } else { 0 }; 3])
    }));
    assert_eq!(read_png(grey, "grey", &auto()).unwrap().count(), 16 * 16);
}
