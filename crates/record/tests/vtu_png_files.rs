//! VTU/PVD files are well-formed XML with the right counts and exact binary arrays; PNG
//! figures decode with the `png` crate at the expected size.

use cleft_record::figure::{HeatMap, LinePlot, Series, splat_to_grid};
use cleft_record::*;

fn tmpdir(name: &str) -> tempfile::TempDir {
    // Removed when the test ends, so test runs leave nothing behind in the temp folder.
    tempfile::TempDir::with_prefix(format!("cleft-record-{name}-")).unwrap()
}

/// (name, attributes, text) of one XML element.
type Element = (String, Vec<(String, String)>, String);

/// A minimal XML reader for the test: checks that tags nest and close, returns the elements
/// as (name, attributes, text).
fn parse_xml(s: &str) -> Vec<Element> {
    let mut out: Vec<Element> = Vec::new();
    let mut stack: Vec<(String, usize)> = Vec::new();
    let mut i = 0;
    let b = s.as_bytes();
    while let Some(off) = s[i..].find('<') {
        let start = i + off;
        let end = start + s[start..].find('>').expect("unclosed tag");
        let tag = &s[start + 1..end];
        i = end + 1;
        if tag.starts_with('?') {
            continue;
        }
        if let Some(name) = tag.strip_prefix('/') {
            let (open, idx) = stack.pop().expect("closing tag without opening");
            assert_eq!(open, name, "tag <{open}> closed by </{name}>");
            let text_start = out[idx].2.parse::<usize>().unwrap();
            out[idx].2 = s[text_start..start].trim().to_string();
            continue;
        }
        let self_closing = tag.ends_with('/');
        let tag = tag.trim_end_matches('/');
        let mut parts = tag.splitn(2, char::is_whitespace);
        let name = parts.next().unwrap().to_string();
        let mut attrs: Vec<(String, String)> = Vec::new();
        let mut rest = parts.next().unwrap_or("").trim();
        while !rest.is_empty() {
            let eq = rest.find("=\"").expect("attribute without =\"");
            let key = rest[..eq].trim().to_string();
            let vend = eq + 2 + rest[eq + 2..].find('"').expect("unterminated attribute");
            attrs.push((key, rest[eq + 2..vend].to_string()));
            rest = rest[vend + 1..].trim();
        }
        out.push((name.clone(), attrs, i.to_string()));
        if self_closing {
            let n = out.len() - 1;
            out[n].2 = String::new();
        } else {
            stack.push((name, out.len() - 1));
        }
        let _ = b;
    }
    assert!(stack.is_empty(), "unclosed elements: {stack:?}");
    out
}

fn attr<'a>(e: &'a Element, k: &str) -> Option<&'a str> {
    e.1.iter().find(|(a, _)| a == k).map(|(_, v)| v.as_str())
}

/// Base64 decoder written independently of the writer's encoder.
fn unbase64(s: &str) -> Vec<u8> {
    let val = |c: u8| -> u32 {
        match c {
            b'A'..=b'Z' => (c - b'A') as u32,
            b'a'..=b'z' => (c - b'a' + 26) as u32,
            b'0'..=b'9' => (c - b'0' + 52) as u32,
            b'+' => 62,
            b'/' => 63,
            _ => panic!("bad base64 {c}"),
        }
    };
    let mut out = Vec::new();
    for chunk in s.as_bytes().chunks(4) {
        let pad = chunk.iter().filter(|&&c| c == b'=').count();
        let n = chunk
            .iter()
            .map(|&c| if c == b'=' { 0 } else { val(c) })
            .fold(0u32, |a, v| a << 6 | v);
        let bytes = [(n >> 16) as u8, (n >> 8) as u8, n as u8];
        out.extend_from_slice(&bytes[..3 - pad]);
    }
    out
}

/// The payload of a binary DataArray after its u64 byte-count header (checked).
fn payload(text: &str) -> Vec<u8> {
    let raw = unbase64(text);
    let n = u64::from_le_bytes(raw[..8].try_into().unwrap()) as usize;
    assert_eq!(raw.len() - 8, n, "header byte count matches data");
    raw[8..].to_vec()
}

fn f64s(b: &[u8]) -> Vec<f64> {
    b.chunks(8)
        .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
        .collect()
}

#[test]
fn vtu_series_is_well_formed_with_counts_and_exact_arrays() {
    let tmp = tmpdir("vtu");
    let dir = tmp.path();
    let pos = vec![[0., 0., 0.], [1., 0., 0.], [1., 1., 0.], [0., 1., 0.25]];
    let tris = [[0u32, 1, 2], [0, 2, 3]];
    let bars = [[1u32, 3]];
    let topo = Topology {
        n_nodes: 4,
        triangles: &tris,
        bars: &bars,
    };
    let mut s = VtuSeries::create(dir, "run", topo).unwrap();
    let stress = [[1e6, 2.0, 3.0], [4.0, 5.0, 6.0]];
    let state = [1u8, 2];
    let force = [7.5];
    let dz: Vec<f64> = pos.iter().map(|p| p[2]).collect();
    for (k, t) in [0.0, 0.5, 0.0].into_iter().enumerate() {
        let p = s
            .write_frame(
                t,
                k as u64,
                &pos,
                &[Field::scalar("dz", &dz)],
                &[Field::triple("stress", &stress), Field::u8("state", &state)],
                &[Field::scalar("force", &force)],
            )
            .unwrap();
        assert_eq!(p, dir.join(format!("run_{k:06}.vtu")));
        assert!(!partial_path(&p).exists());
    }
    let pvd = s.finish().unwrap();
    let xml = parse_xml(&std::fs::read_to_string(&pvd).unwrap());
    let sets: Vec<_> = xml.iter().filter(|e| e.0 == "DataSet").collect();
    assert_eq!(sets.len(), 3);
    // the third frame restarted at t = 0: the timestep continues from the last (0.5)
    let ts: Vec<f64> = sets
        .iter()
        .map(|e| attr(e, "timestep").unwrap().parse().unwrap())
        .collect();
    assert_eq!(ts, vec![0.0, 0.5, 0.5]);
    assert_eq!(attr(sets[1], "file"), Some("run_000001.vtu"));

    let xml = parse_xml(&std::fs::read_to_string(dir.join("run_000001.vtu")).unwrap());
    let piece = xml.iter().find(|e| e.0 == "Piece").unwrap();
    assert_eq!(attr(piece, "NumberOfPoints"), Some("4"));
    assert_eq!(attr(piece, "NumberOfCells"), Some("3"));
    let array = |name: &str| {
        let e = xml
            .iter()
            .find(|e| e.0 == "DataArray" && attr(e, "Name") == Some(name))
            .unwrap_or_else(|| panic!("no DataArray {name}"));
        assert_eq!(attr(e, "format"), Some("binary"));
        payload(&e.2)
    };
    assert_eq!(
        f64s(&array("Points")),
        pos.iter().flatten().copied().collect::<Vec<_>>()
    );
    let conn: Vec<i64> = array("connectivity")
        .chunks(8)
        .map(|c| i64::from_le_bytes(c.try_into().unwrap()))
        .collect();
    assert_eq!(conn, vec![0, 1, 2, 0, 2, 3, 1, 3]);
    let offs: Vec<i64> = array("offsets")
        .chunks(8)
        .map(|c| i64::from_le_bytes(c.try_into().unwrap()))
        .collect();
    assert_eq!(offs, vec![3, 6, 8]);
    assert_eq!(array("types"), vec![5, 5, 3]);
    assert_eq!(array("cell_kind"), vec![0, 0, 1]);
    let st = f64s(&array("stress"));
    assert_eq!(&st[..6], &[1e6, 2.0, 3.0, 4.0, 5.0, 6.0]);
    assert!(
        st[6..].iter().all(|v| v.is_nan()),
        "bar cells get NaN stress"
    );
    assert_eq!(array("state"), vec![1, 2, 255]);
    let f = f64s(&array("force"));
    assert!(f[0].is_nan() && f[1].is_nan() && f[2] == 7.5);
    assert_eq!(f64s(&array("dz")), dz);
    assert_eq!(f64s(&array("TimeValue")), vec![0.5]);

    // a wrong length names the field
    let e = s_err(dir, topo);
    assert!(
        e.contains("film field `stress`") && e.contains("expected 2"),
        "{e}"
    );
}

fn s_err(dir: &std::path::Path, topo: Topology<'_>) -> String {
    let mut s = VtuSeries::create(dir, "bad", topo).unwrap();
    let pos = vec![[0.0; 3]; 4];
    s.write_frame(
        0.0,
        0,
        &pos,
        &[],
        &[Field::triple("stress", &[[0.0; 3]])],
        &[],
    )
    .unwrap_err()
    .to_string()
}

fn decode_png(path: &std::path::Path) -> (u32, u32, Vec<u8>) {
    let dec = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let mut r = dec.read_info().unwrap();
    let mut buf = vec![0; r.output_buffer_size().unwrap()];
    let info = r.next_frame(&mut buf).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgb);
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

#[test]
fn figures_decode_as_png_of_the_expected_size_and_show_the_data() {
    let tmp = tmpdir("png");
    let dir = tmp.path();
    let (nx, ny) = (4, 2);
    // left half low, right half high
    let vals = [0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 1.0, 1.0];
    let hm = dir.join("hm.png");
    HeatMap {
        title: "t",
        x_label: "x",
        y_label: "y",
        colorbar_label: "v",
        x_range: (0.0, 4.0),
        y_range: (0.0, 2.0),
        nx,
        ny,
        values: &vals,
        value_range: None,
    }
    .write_png(&hm)
    .unwrap();
    let (w, h, rgb) = decode_png(&hm);
    assert_eq!((w, h), (960, 600));
    let at = |x: usize, y: usize| &rgb[3 * (y * w as usize + x)..3 * (y * w as usize + x) + 3];
    // plot box is x ∈ [100, 770), y ∈ [56, 524): the low half is viridis(0) (dark purple),
    // the high half viridis(1) (yellow)
    assert_eq!(at(200, 300), &[68, 1, 84]);
    assert_eq!(at(700, 300), &[253, 231, 37]);

    let lp = dir.join("lp.png");
    let x = [0.0, 1.0, 2.0];
    LinePlot {
        title: "lines",
        x_label: "x",
        y_label: "y",
        series: &[Series {
            label: "a",
            x: &x,
            y: &[0.0, 1.0, f64::NAN],
        }],
    }
    .write_png(&lp)
    .unwrap();
    let (w, h, _) = decode_png(&lp);
    assert_eq!((w, h), (960, 600));
    assert!(!partial_path(&lp).exists());
}

#[test]
fn splat_averages_samples_and_fills_holes_from_neighbours() {
    // two samples in cell (0,0), none elsewhere on a 3×1 grid
    let g = splat_to_grid(
        &[0.1, 0.2, 2.9],
        &[0.5, 0.5, 0.5],
        &[1.0, 3.0, 10.0],
        (0.0, 3.0),
        (0.0, 1.0),
        3,
        1,
    );
    assert_eq!(g[0], 2.0);
    assert_eq!(g[2], 10.0);
    assert_eq!(g[1], 6.0); // filled with the mean of its two filled neighbours
}
