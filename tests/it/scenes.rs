//! Properties of scene files over random input: any Unicode in every text field gives an SVG
//! that a strict XML parser reads back, or a refusal naming the field; every fixed-length
//! array of the file is read at exactly its length and refused, with its line, at any other.

use proptest::prelude::*;
use slerpscope::render::{scene, svg};

/// A TOML basic string holding `s` exactly (control characters as `\uXXXX`).
fn toml_string(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if (c as u32) < 0x20 || c as u32 == 0x7f => {
                out.push_str(&format!("\\u{:04X}", c as u32))
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// Characters from all of Unicode, with the ones XML 1.0 forbids and the markup characters
/// drawn often.
fn any_text() -> impl Strategy<Value = String> {
    let c = prop_oneof![
        4 => any::<char>(),
        2 => (0u32..0x20).prop_map(|u| char::from_u32(u).unwrap()),
        1 => (0x7fu32..0xa0).prop_map(|u| char::from_u32(u).unwrap()),
        1 => prop::sample::select(vec!['\u{fffe}', '\u{ffff}', '<', '&', '"', '>', '\'', ']', '\u{feff}']),
        4 => prop::char::range('a', 'z'),
    ];
    prop::collection::vec(c, 0..24).prop_map(|v| v.into_iter().collect())
}

/// The text fields of a scene, and a scene with `texts` in them (in this order).
const TEXT_FIELDS: [&str; 6] = [
    "title",
    "curve[0].label",
    "polyline[0].label",
    "point[0].label",
    "arrow[0].label",
    "plot.title",
];

fn scene_with_texts(t: &[String; 6]) -> String {
    format!(
        "title = {}\nsize = [160, 120]\n[[curve]]\nspace = \"sphere\"\nmethod = \"slerp\"\nkeys = [[1, 0, 0], [0, 1, 0]]\nsamples = 8\nlabel = {}\n[[polyline]]\npoints = [[0, 0, 0], [1, 1, 0]]\nlabel = {}\n[[point]]\nat = [0, 0, 1]\nlabel = {}\n[[arrow]]\nfrom = [0, 0, 0]\nto = [0, 1, 1]\nlabel = {}\n[plot]\ntitle = {}\n",
        toml_string(&t[0]),
        toml_string(&t[1]),
        toml_string(&t[2]),
        toml_string(&t[3]),
        toml_string(&t[4]),
        toml_string(&t[5]),
    )
}

fn allowed(s: &str) -> bool {
    s.chars().all(scene::text_char_allowed)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    /// Random Unicode in every text field: the SVG parses as XML 1.0, or the scene is refused
    /// naming the first field with a character a picture cannot show.
    #[test]
    fn any_text_gives_well_formed_svg_or_names_its_field(
        t in [any_text(), any_text(), any_text(), any_text(), any_text(), any_text()]
    ) {
        let text = scene_with_texts(&t);
        let file = scene::parse(&text).expect("the test writes valid TOML");
        let bad = t.iter().position(|s| !allowed(s));
        match scene::build(&file) {
            Ok(built) => {
                prop_assert!(bad.is_none(), "accepted {:?} in {}", t, TEXT_FIELDS[bad.unwrap_or(0)]);
                let svg = svg::scene_svg(&built).unwrap();
                if let Err(e) = roxmltree::Document::parse(&svg) {
                    prop_assert!(false, "not XML ({e}) for texts {t:?}");
                }
            }
            Err(e) => {
                let msg = e.to_string();
                let i = bad.unwrap_or_else(|| panic!("refused allowed texts {t:?}: {msg}"));
                prop_assert!(msg.starts_with(TEXT_FIELDS[i]), "{msg} (expected {})", TEXT_FIELDS[i]);
                prop_assert!(msg.contains("control character"), "{msg}");
            }
        }
    }
}

/// Every fixed-length array of a scene file: (TOML before the array, after it, its key as
/// errors name it, its length, a valid element).
fn arrays() -> Vec<(&'static str, &'static str, usize, &'static str)> {
    vec![
        ("size = ", "\n", 2, "64"),
        ("[camera]\neye = ", "\n", 3, "3"),
        ("[camera]\ndirection = ", "\n", 3, "1"),
        ("[camera]\ntarget = ", "\n", 3, "0"),
        ("[camera]\nup = ", "\n", 3, "1"),
        ("[[surface]]\nkind = \"plane\"\ncenter = ", "\n", 3, "0"),
        ("[[surface]]\nkind = \"plane\"\nu = ", "\n", 3, "1"),
        ("[[surface]]\nkind = \"plane\"\nv = ", "\n", 3, "1"),
        ("[[curve]]\nspace = \"quaternion\"\nmethod = \"slerp\"\nkeys = [[1, 0, 0, 0], [0, 1, 0, 0]]\nreference = ", "\n", 3, "1"),
        ("[[polyline]]\npoints = [[0, 0, 0], ", "]\n", 3, "1"),
        ("[[point]]\nat = ", "\n", 3, "0"),
        ("[[arrow]]\nto = [1, 0, 0]\nfrom = ", "\n", 3, "0"),
        ("[[arrow]]\nfrom = [1, 0, 0]\nto = ", "\n", 3, "0"),
        ("[model]\nposition = ", "\n", 3, "0"),
        ("[[light]]\ndirection = ", "\n", 3, "1"),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    /// An array of any length but its own is refused with its line and both lengths; at its
    /// own length it is read whole.
    #[test]
    fn fixed_length_arrays_are_read_at_exactly_their_length(
        which in 0..15usize, len in 0..9usize, pad in 0..3usize
    ) {
        let (head, tail, n, elem) = arrays()[which];
        let values = vec![elem; len].join(", ");
        // the array on line 1 + pad + the head's lines
        let text = format!("{}{head}[{values}]{tail}", "\n".repeat(pad));
        let line = 1 + pad + head.matches('\n').count();
        match scene::parse(&text) {
            Ok(_) => prop_assert_eq!(len, n, "{} values read as {}: {}", len, n, text),
            Err(e) => {
                let msg = e.to_string();
                prop_assert!(len != n, "refused the right length: {msg}\n{text}");
                let want = format!("invalid length {len}, expected an array of length {n}");
                prop_assert!(msg.contains(&want), "{msg} (want {want})");
                let at = format!("line {line}");
                prop_assert!(msg.contains(&at), "{msg} (want {at})");
            }
        }
    }
}

/// The example: `at = [0, 0, 1, 99]` drew (0, 0, 1).
#[test]
fn a_point_with_four_coordinates_is_refused() {
    let e = scene::parse("[[point]]\nat = [0, 0, 1, 99]\n")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("invalid length 4, expected an array of length 3") && e.contains("line 2"),
        "{e}"
    );
}

/// A text beyond the limit is refused before anything is laid out (a megabyte of caption
/// took 10 s per PNG).
#[test]
fn a_text_beyond_the_limit_is_refused_with_both_lengths() {
    let long = "x".repeat(slerpscope::render::limits::MAX_TEXT_CHARS + 1);
    let text = format!("title = \"{long}\"\n{}", "[[point]]\nat = [0, 0, 1]\n");
    let e = scene::build(&scene::parse(&text).unwrap())
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("title: ") && e.contains("10001 characters") && e.contains("10000"),
        "{e}"
    );
    let ok = "x".repeat(slerpscope::render::limits::MAX_TEXT_CHARS);
    let text = format!("title = \"{ok}\"\n[[point]]\nat = [0, 0, 1]\n");
    assert!(scene::build(&scene::parse(&text).unwrap()).is_ok());
}
