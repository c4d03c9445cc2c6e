//! Map loading: map_server semantics on hand-made images, the four shared ROS maps, and bad input.

mod common;

use navband::map::{load_map, load_ros_map, MapError};
use std::path::Path;

fn write(dir: &Path, name: &str, bytes: &[u8]) {
    std::fs::write(dir.join(name), bytes).unwrap();
}

/// A 4x1 P2 image with values 255, 200, 100, 0 (maxval 255) and a YAML with the given extras.
fn strip(dir: &Path, yaml_extra: &str) -> navband::map::OccupancyGrid {
    write(dir, "s.pgm", b"P2\n# a comment\n4 1\n255\n255 200 100 0\n");
    let yaml = format!("image: s.pgm\nresolution: 0.5\norigin: [1.0, 2.0, 0.0]\n{yaml_extra}");
    write(dir, "s.yaml", yaml.as_bytes());
    load_ros_map(&dir.join("s.yaml")).unwrap().0
}

#[test]
fn trinary_scale_raw_negate_and_thresholds() {
    let d = common::temp_dir("modes");
    // occ = (255 - c) / 255: 0.0, 0.216, 0.608, 1.0.
    let base = "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
    let g = strip(&d, &format!("negate: 0\n{base}"));
    assert_eq!(g.data, vec![0, -1, -1, 100]);
    let g = strip(&d, &format!("negate: 0\n{base}mode: scale\n"));
    let r = |occ: f64| (1.0 + 98.0 * (occ - 0.196) / (0.65 - 0.196)) as i8;
    assert_eq!(g.data, vec![0, r(55.0 / 255.0), r(155.0 / 255.0), 100]);
    // Negated, the pixels read 0, 55, 155, 255: occ 1.0, 0.784, 0.392, 0.0.
    let g = strip(&d, &format!("negate: 1\n{base}"));
    assert_eq!(g.data, vec![100, 100, -1, 0]);
    let g = strip(&d, &format!("negate: 0\n{base}mode: raw\n"));
    assert_eq!(g.data, vec![-1, 200u8 as i8, 100, 0]);
    // Thresholds move the boundaries: with free_thresh 0.25 the 0.216 pixel becomes free.
    let g = strip(&d, "negate: 0\noccupied_thresh: 0.6\nfree_thresh: 0.25\n");
    assert_eq!(g.data, vec![0, 0, 100, 100]);
    assert_eq!((g.info.resolution, g.info.origin.x, g.info.origin.y), (0.5, 1.0, 2.0));
}

#[test]
fn top_row_is_largest_y_and_maxval_is_scaled() {
    let d = common::temp_dir("rows");
    // 2x2, maxval 15: top row black/white, bottom row white/black.
    write(&d, "r.pgm", b"P5\n2 2\n15\n\x00\x0f\x0f\x00");
    write(
        &d,
        "r.yaml",
        b"image: r.pgm\nresolution: 1\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
    );
    let (g, _) = load_ros_map(&d.join("r.yaml")).unwrap();
    assert_eq!(g.get(0, 1), 100, "top-left pixel is the upper row");
    assert_eq!(g.get(1, 1), 0);
    assert_eq!(g.get(0, 0), 0);
    assert_eq!(g.get(1, 0), 100);
}

#[test]
fn png_images_load_with_alpha_as_unknown_in_scale_mode() {
    let d = common::temp_dir("png");
    let mut img = image::RgbaImage::new(2, 1);
    img.put_pixel(0, 0, image::Rgba([128, 128, 128, 255]));
    img.put_pixel(1, 0, image::Rgba([128, 128, 128, 100]));
    img.save(d.join("p.png")).unwrap();
    write(&d, "p.yaml", b"image: p.png\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\nmode: scale\n");
    let (g, _) = load_ros_map(&d.join("p.yaml")).unwrap();
    assert!(g.data[0] > 0 && g.data[0] < 100, "{:?}", g.data);
    assert_eq!(g.data[1], -1);
}

#[test]
fn shared_ros_maps_load_with_their_geometry() {
    let Some(dir) = common::shared_data("maps") else { return };
    // (name, width, height, resolution, origin x, origin y)
    let expected = [
        ("tb3_sandbox", 384, 384, 0.05, -10.0, -10.0),
        ("depot", 604, 307, 0.05, 0.0, 0.0),
        ("warehouse", 1006, 1674, 0.03, -15.1, -25.0),
        ("willow-2010-02-18-0.10", 566, 608, 0.10, 0.0, 0.0),
    ];
    for (name, w, h, res, ox, oy) in expected {
        let (g, meta) = load_ros_map(&dir.join(format!("{name}.yaml"))).unwrap();
        assert_eq!((g.info.width, g.info.height), (w, h), "{name}");
        assert_eq!(g.info.resolution, res, "{name}");
        assert_eq!((g.info.origin.x, g.info.origin.y), (ox, oy), "{name}");
        // Every value is one of the trinary outcomes, and the map has all three kinds.
        assert!(g.data.iter().all(|&v| v == 0 || v == 100 || v == -1), "{name}");
        for v in [0, 100] {
            assert!(g.data.contains(&v), "{name} has no cell of value {v}");
        }
        // The raw image agrees cell by cell: re-read the PGM and apply the rule by hand.
        let bytes = std::fs::read(&meta.image).unwrap();
        let img = navband::map::parse_pgm(&bytes).unwrap();
        for &(x, y) in &[(0usize, 0usize), (w / 2, h / 2), (w - 1, h - 1), (w / 3, 2 * h / 3)] {
            let c = img.gray[(h - 1 - y) * w + x] * 255.0;
            let occ = (255.0 - c) / 255.0;
            let want = if occ > meta.occupied_thresh {
                100
            } else if occ < meta.free_thresh {
                0
            } else {
                -1
            };
            assert_eq!(g.get(x, y), want, "{name} cell ({x},{y})");
        }
    }
}

fn yaml_error(text: &str) -> String {
    let d = common::temp_dir("bad");
    write(&d, "ok.pgm", b"P2 1 1 255\n255\n");
    write(&d, "m.yaml", text.as_bytes());
    load_ros_map(&d.join("m.yaml")).unwrap_err().to_string()
}

#[test]
fn bad_input_names_file_and_field() {
    let full =
        "image: ok.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
    let d = common::temp_dir("good");
    write(&d, "ok.pgm", b"P2 1 1 255\n255\n");
    write(&d, "m.yaml", full.as_bytes());
    assert_eq!(load_ros_map(&d.join("m.yaml")).unwrap().0.data, vec![0]);
    let e = yaml_error(&full.replace("resolution: 0.05\n", ""));
    assert!(
        e.contains("m.yaml") && e.contains("`resolution`") && e.contains("missing"),
        "{e}"
    );
    let e = yaml_error(&full.replace("0.05", ".nan"));
    assert!(e.contains("`resolution`") && e.contains("positive"), "{e}");
    let e = yaml_error(&full.replace("0.05", "-1"));
    assert!(e.contains("`resolution`"), "{e}");
    let e = yaml_error(&full.replace("ok.pgm", "missing.pgm"));
    assert!(e.contains("missing.pgm"), "{e}");
    let e = yaml_error(&full.replace("[0, 0, 0]", "[0, 0]"));
    assert!(e.contains("`origin`"), "{e}");
    let e = yaml_error(&full.replace("negate: 0", "negate: 3"));
    assert!(e.contains("`negate`"), "{e}");
    let e = yaml_error(&full.replace("free_thresh: 0.196", "free_thresh: 0.9"));
    assert!(e.contains("`free_thresh`"), "{e}");
    let e = yaml_error("image: [unclosed\n");
    assert!(e.contains("invalid YAML"), "{e}");
    let d = common::temp_dir("trunc");
    write(&d, "t.pgm", b"P5\n10 10\n255\n\x00\x00\x00");
    write(&d, "t.yaml", full.replace("ok.pgm", "t.pgm").as_bytes());
    let e = load_ros_map(&d.join("t.yaml")).unwrap_err();
    assert!(matches!(e, MapError::Image { .. }), "{e}");
    assert!(
        e.to_string().contains("t.pgm") && e.to_string().contains("truncated"),
        "{e}"
    );
}

#[test]
fn the_shipped_parking_map_is_the_generated_one() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/maps");
    let pgm = std::fs::read(dir.join("parking.pgm")).expect("scenarios/maps/parking.pgm");
    assert_eq!(
        pgm,
        navband::scenario::parking::pgm_bytes(),
        "regenerate with `navband maps`"
    );
    let yaml = std::fs::read_to_string(dir.join("parking.yaml")).unwrap();
    assert_eq!(yaml, navband::scenario::parking::yaml_text());
    let g = load_map(&dir.join("parking.yaml")).unwrap();
    assert_eq!(g, navband::scenario::parking::occupancy());
}
