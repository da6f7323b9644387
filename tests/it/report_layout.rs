//! The report of a URDF as vendors ship it (`tests/urdf/underscores.urdf`: underscore names,
//! 4-decimal angles, values of 1e-32 for 0, joint 1's axis down in the base link, six frames
//! at the wrist): names typeset as names, the snap table on the page, the arm drawn with the
//! base's z up and its labels apart; compiled with pdflatex when it is on the PATH, no box
//! overfull by more than 20pt (as `.ci/reports` requires of the generated reports), with the
//! reports of two vendor files as shipped (a Kinova Gen3, a Fanuc LR Mate 200iD).

use dhgen::Robot;
use dhgen::emit::latex::{Lang, report};
use dhgen::urdf::UrdfOptions;
use dhgen_tests::root;
use std::process::Command;

fn reports() -> Vec<(Lang, String)> {
    let robot = Robot::open(root().join("tests/urdf/underscores.urdf"), &UrdfOptions::new().with_snap(1e-5))
        .expect("the fixture");
    let model = dhgen::Model::derive(&robot).expect("derived");
    [Lang::En, Lang::Fr].into_iter().map(|l| (l, report(&model, l))).collect()
}

/// The reports of the vendor files as shipped, at the default options: a Kinova Gen3
/// (4-decimal angles, a sub-millimetre offset at the wrist), a Fanuc LR Mate 200iD (leaves
/// `base` and `tool0`), with the fixture above; by name and language.
fn vendor_reports() -> Vec<(String, Lang, String)> {
    let mut out: Vec<(String, Lang, String)> =
        reports().into_iter().map(|(l, tex)| (format!("underscores_{l:?}"), l, tex)).collect();
    for file in ["gen3", "lrmate200id"] {
        let robot =
            Robot::open(root().join(format!("tests/urdf/{file}.urdf")), &UrdfOptions::new()).expect("the fixture");
        let model = dhgen::Model::derive(&robot).expect("derived");
        for l in [Lang::En, Lang::Fr] {
            out.push((format!("{file}_{l:?}"), l, report(&model, l)));
        }
    }
    out
}

#[test]
fn the_vendor_files_reports_name_their_names_and_the_offset_in_the_way() {
    for (name, lang, tex) in vendor_reports() {
        for bad in ["\\_}_", "\\_}^", "\\__"] {
            assert!(!tex.contains(bad), "{name}: `{bad}`");
        }
        // The Gen3's 0.35 mm at joint 6 keeps its wrist from meeting: the inverse model says so,
        // with the `--snap-length` that takes it as 0.
        if name.starts_with("gen3") {
            let said = match lang {
                Lang::En => "$d_{6} = -0.0003501$ keeps axes 5, 6, 7 from meeting",
                _ => "$d_{6} = -0.0003501$ empêche les axes 5, 6, 7 de se couper",
            };
            assert!(tex.contains(said) && tex.contains("\\texttt{--snap-length 5e-4}"), "{name}: {tex}");
        }
    }
}

/// The points the picture draws (`\fill (x,y) circle`), in drawing order: frame 0 first.
fn points(tex: &str) -> Vec<(f64, f64)> {
    tex.lines()
        .filter_map(|l| l.strip_prefix("\\fill (")?.split_once(") circle"))
        .map(|(p, _)| {
            let (x, y) = p.split_once(',').expect("x,y");
            (x.parse().expect("x"), y.parse().expect("y"))
        })
        .collect()
}

#[test]
fn underscore_names_are_not_subscripts() {
    for (lang, tex) in reports() {
        // `joint_1` once rendered `\mathit{joint\_}_{1}`: an escaped underscore ending a group
        // that takes a subscript (or a superscript).
        for bad in ["\\_}_", "\\_}^", "\\__"] {
            assert!(!tex.contains(bad), "{lang:?}: `{bad}` in {tex}");
        }
        for i in 1..=6 {
            assert!(tex.contains(&format!("\\mathit{{joint\\_{i}}}")), "{lang:?}: joint_{i}");
        }
    }
}

#[test]
fn the_snap_table_breaks_over_pages_and_writes_values_short() {
    for (lang, tex) in reports() {
        assert!(tex.contains("\\usepackage{longtable}") && tex.contains("\\begin{longtable}"), "{lang:?}");
        // A value already exact to 1e-15 (a residue of 1e-32 from the file's trigonometry) is not
        // listed, written in full (47 digits) or short.
        assert!(!tex.contains("e-32"), "{lang:?}: {tex}");
        assert!(!tex.contains("0.0000000000000000000000000000000"), "{lang:?}");
    }
}

#[test]
fn the_arm_stands_on_its_base_and_its_labels_stay_apart() {
    for (lang, tex) in reports() {
        let p = points(&tex);
        // Joint 1's axis points down in the base link, so DH frame 0's z does: drawn in frame 0,
        // the shoulder (0.25 above the base) would be drawn below it.
        assert_eq!(p[0], (0.0, 0.0), "{lang:?}: frame 0 at the base link's origin");
        assert!(p[1].1 > 3.0 && p[1].0.abs() < 1e-9, "{lang:?}: the shoulder above the base: {p:?}");
        assert!(tex.contains("in the world frame") || tex.contains("dans le repère du monde"), "{lang:?}");
        // One label a point, no two points closer than a label's height (0.3 cm).
        for (i, a) in p.iter().enumerate() {
            for b in &p[..i] {
                assert!((a.0 - b.0).hypot(a.1 - b.1) > 0.3, "{lang:?}: {a:?} and {b:?}");
            }
        }
        assert_eq!(tex.matches("\\node[").count(), p.len(), "{lang:?}");
        // The six frames of the wrist in one label, stacked three a line.
        assert!(tex.contains("{$R_{4}, R_{5}, R_{6}$\\\\$R_{\\mathrm{wrist\\_1\\_link}}, "), "{lang:?}: {tex}");
    }
}

#[test]
fn the_reports_compile_with_no_box_overfull_by_more_than_20pt() {
    if !Command::new("pdflatex").arg("--version").output().is_ok_and(|o| o.status.success()) {
        eprintln!("pdflatex is not on the PATH: not compiled (.ci/reports installs it)");
        return;
    }
    let dir = std::env::temp_dir().join(format!("dhgen-report-layout-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (name, _, tex) in vendor_reports() {
        std::fs::write(dir.join(format!("{name}.tex")), &tex).unwrap();
        let out = Command::new("pdflatex")
            .args(["-interaction=nonstopmode", "-halt-on-error", &format!("{name}.tex")])
            .current_dir(&dir)
            .output()
            .unwrap();
        let log = std::fs::read_to_string(dir.join(format!("{name}.log"))).unwrap_or_default();
        assert!(out.status.success(), "{name}: pdflatex failed:\n{log}");
        let worst = log
            .lines()
            .filter_map(|l| l.strip_prefix("Overfull \\hbox (")?.split_once("pt too wide")?.0.parse::<f64>().ok())
            .fold(0.0, f64::max);
        assert!(worst <= 20.0, "{name}: a box overfull by {worst}pt:\n{log}");
    }
    std::fs::remove_dir_all(&dir).ok();
}
