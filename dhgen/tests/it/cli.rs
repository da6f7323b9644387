//! The `dhgen` binary, as a user runs it.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap().to_path_buf()
}

fn dhgen(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dhgen")).args(args).current_dir(root()).output().expect("dhgen runs")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("dhgen-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn main_job_walks_the_seed() {
    let o = dhgen(&[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    for needle in ["DH table", "T01 =", "T34 =", "as multiplied", "c1·c2 - s1·s2 = c12", "c124", "a1*c1 + a2*c12"] {
        assert!(out.contains(needle), "missing `{needle}` in:\n{out}");
    }
    for c in 1..=7 {
        assert!(out.contains(&format!("\nc{c}: q = [")), "configuration c{c} missing");
    }
    // The inverse model in the textbook's forms, where the coefficients are constants or vanish.
    for needle in [
        "u1 = W / X = pz\n",
        "u2 = atan2(W1 Y2 - W2 Y1, X1 W2 - X2 W1) = atan2(-r12, r11)  (one root)",
        "X = 0: cos u3 = W / Y = (-a1^2 - a2^2 + px^2 + py^2 + pz^2 - u1^2) / (2*a1*a2), u3 = ±acos(W / Y)",
    ] {
        assert!(out.contains(needle), "missing `{needle}` in:\n{out}");
    }
    insta::assert_snapshot!("main_job", out);
    assert_eq!(stderr(&o), "", "the embedded robot has no warnings");
}

/// Angles written as whole numbers of degrees and a parameter used nowhere: the file is
/// accepted, and every command prints located warnings on stderr before its output.
#[test]
fn warnings_are_located_and_printed_first() {
    let file = "tests/warnings/degrees.toml";
    let o = dhgen(&["show", file]);
    assert!(o.status.success(), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(!err.contains("error"), "{err}");
    insta::assert_snapshot!("warnings", err);
    // `deg` and `°` are exact: 90 deg is π/2, folded away.
    // The limits column shows what the file meant: -170 radians is -9740.28°.
    assert!(stdout(&o).contains("  1  0      a1     -90       d1    q1         [-9740.28°, 170°]\n"), "{}", stdout(&o));
    assert!(stdout(&o).contains("  2  0      0.455  pi/2      0     q2 - pi/2  -\n"), "{}", stdout(&o));
    for args in [
        &["fk", file, "--q", "0,0,0"][..],
        &["ik", file, "--config", "home"],
        &["stats", file],
        &["report", file, "-o", "/dev/null"],
    ] {
        let o = dhgen(args);
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
        assert_eq!(stderr(&o), err, "{args:?}");
    }
    let dir = temp_dir("warnings");
    let o = dhgen(&["generate", file, "--out", dir.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(stderr(&o), err);
    // A file without warnings prints none.
    let o = dhgen(&["show", "robots/puma560.toml"]);
    assert_eq!(stderr(&o), "");
}

#[test]
fn fk_json_matches_the_oracle() {
    let o = dhgen(&["fk", "robots/rh5ah55.toml", "--q", "-1.5,2,0.1,0.3", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("JSON");
    assert_eq!(v["robot"], "rh5ah55");
    assert_eq!(v["frame"], "4");
    assert_eq!(v["q"], serde_json::json!([-1.5, 2.0, 0.1, 0.3]));
    let robot = dhgen::Robot::from_file(root().join("robots/rh5ah55.toml")).unwrap();
    let want = dhgen::numeric::Chain::new(&robot, &robot.defaults()).unwrap().fk(&[-1.5, 2.0, 0.1, 0.3]);
    let m = v["matrix"].as_array().unwrap();
    assert_eq!(m.len(), 4);
    for i in 0..4 {
        for j in 0..4 {
            let x = m[i][j].as_f64().unwrap();
            assert!((x - want[(i, j)]).abs() < 1e-12, "[{i}][{j}] {x} vs {}", want[(i, j)]);
        }
    }
}

#[test]
fn fk_config_params_and_frame() {
    let o = dhgen(&["fk", "robots/rh5ah55.toml", "--config", "c7", "--param", "a1=1", "--param", "a2=2", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let m = &v["matrix"];
    assert!((m[0][3].as_f64().unwrap() - 2.0).abs() < 1e-12);
    assert!((m[1][3].as_f64().unwrap() + 1.0).abs() < 1e-12);
    assert!((m[2][3].as_f64().unwrap() + 0.5).abs() < 1e-12);
    let o = dhgen(&["fk", "robots/rh5ah55.toml", "--q=pi/2,0,0,0", "--frame", "1"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).starts_with("T01 of rh5ah55"), "{}", stdout(&o));
}

#[test]
fn argument_errors_exit_2_with_a_message() {
    let cases: &[(&[&str], &str)] = &[
        (&["fk", "robots/rh5ah55.toml", "--q", "1,2"], "--q has 2 values, but rh5ah55 has 4 joints"),
        (&["fk", "robots/rh5ah55.toml", "--q", "0,0,0,0", "--param", "a3=1"], "unknown parameter `a3`"),
        (&["fk", "robots/rh5ah55.toml", "--config", "c8"], "unknown configuration `c8`"),
        (&["fk", "robots/rh5ah55.toml", "--q", "0,0,x,0"], "undefined name `x`"),
        (&["fk", "robots/rh5ah55.toml", "--q", "0,0,0,0", "--frame", "9"], "no such frame"),
        (&["fk", "robots/none.toml", "--q", "0"], "cannot access robots/none.toml"),
        (&["show"], "FILE"),
    ];
    for (args, msg) in cases {
        let o = dhgen(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(msg), "{args:?}: expected `{msg}` in {}", stderr(&o));
    }
}

#[test]
fn bad_robot_file_reports_every_error_located() {
    let dir = temp_dir("bad");
    let file = dir.join("bad.toml");
    std::fs::write(
        &file,
        "name = \"bad\"\nconvention = \"modified\"\n[[joints]]\ntype = \"revolute\"\nalpha = \"ninety\"\n\n[[joints]]\ntype = \"telescopic\"\nalpah = 0\n",
    )
    .unwrap();
    let o = dhgen(&["show", file.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(err.contains("error: joint 1: `alpha`: undefined name `ninety`"), "{err}");
    assert!(err.contains("bad.toml:5:10"), "{err}");
    assert!(err.contains("joint 2: unknown joint type \"telescopic\""), "{err}");
    assert!(err.contains("did you mean `alpha`?"), "{err}");
}

#[test]
fn generate_writes_then_checks() {
    let dir = temp_dir("gen");
    let out = dir.join("src");
    let out_s = out.to_str().unwrap();
    let index = out.join("index.rs");
    let args =
        ["generate", "robots/rh5ah55.toml", "robots/puma560.toml", "--out", out_s, "--index", index.to_str().unwrap()];
    let check: Vec<&str> = args.iter().copied().chain(["--check"]).collect();
    let o = dhgen(&check);
    assert_eq!(o.status.code(), Some(1), "stale before writing: {}", stderr(&o));
    assert!(!out.exists(), "--check writes nothing");
    let o = dhgen(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(out.join("rh5ah55.rs").exists() && out.join("puma560.rs").exists() && index.exists());
    let o = dhgen(&check);
    assert!(o.status.success(), "fresh after writing: {}", stderr(&o));
    let o = dhgen(&args);
    assert!(stdout(&o).contains("0 changed"), "{}", stdout(&o));
    std::fs::write(out.join("puma560.rs"), "// edited\n").unwrap();
    let o = dhgen(&check);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("puma560.rs"), "{}", stderr(&o));
}

#[test]
fn generate_takes_the_settings_as_flags() {
    let dir = temp_dir("gen-settings");
    let out = dir.join("src");
    let index = out.join("index.rs");
    let (out_s, index_s) = (out.to_str().unwrap(), index.to_str().unwrap());
    let args = ["generate", "robots/rh5ah55.toml", "--out", out_s, "--index", index_s, "--f32", "--fold-params"];
    let more = ["--no-std=true", "--trig", "library", "--nalgebra", "--ik=false", "--frames=false"];
    let o = dhgen(&args.iter().chain(&more).copied().collect::<Vec<_>>());
    assert!(o.status.success(), "{}", stderr(&o));
    let robot = dhgen::Robot::from_file(root().join("robots/rh5ah55.toml")).unwrap();
    let model = dhgen::Model::derive(&robot).unwrap();
    let settings = dhgen::Settings::new()
        .with_f32(true)
        .with_fold_params(true)
        .with_no_std(true)
        .with_trig(dhgen::Trig::Library)
        .with_nalgebra(true)
        .with_ik(false)
        .with_frames(false);
    let written = std::fs::read_to_string(out.join("rh5ah55.rs")).unwrap();
    assert_eq!(written, dhgen::emit::rust::module_with(&model, &settings));
    assert!(written.contains("pub fn fk_matrix(q: &[f32; DOF])") && !written.contains("fn ik"), "{written}");
    // These modules have no `Params`: the index only declares them.
    assert_eq!(std::fs::read_to_string(&index).unwrap(), dhgen::emit::rust::index_with(&[&model], &settings));
    let o = dhgen(&["generate", "robots/rh5ah55.toml", "--out", out_s, "--trig", "fast"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("inline, library"), "{}", stderr(&o));
}

#[test]
fn generate_reports_every_bad_file_and_every_name_used_twice() {
    let dir = temp_dir("gen-dup");
    let copy = dir.join("copy.toml");
    std::fs::copy(root().join("robots/rh5ah55.toml"), &copy).unwrap();
    let out = dir.join("src");
    let args =
        ["generate", "robots/rh5ah55.toml", "robots/none.toml", copy.to_str().unwrap(), "--out", out.to_str().unwrap()];
    let o = dhgen(&args);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(err.contains("error: cannot access robots/none.toml"), "{err}");
    let dup = format!("error: robots/rh5ah55.toml and {} both name their robot `rh5ah55`", copy.display());
    assert!(err.contains(&dup), "{err}");
    assert!(!out.exists(), "nothing is written");
}

/// `generate` says each module's name and where it comes from, and `--name` names it; its two
/// errors (several files, a name that is no module name), each checked true.
#[test]
fn generate_names_each_module_and_says_why() {
    let dir = temp_dir("gen-name");
    let out = dir.join("src");
    let out_s = out.to_str().unwrap();
    let urdf = ["tests/urdf/kr6r900.urdf", "--tip", "tool0"];
    let o = dhgen(&[&["generate", "robots/rh5ah55.toml"][..], &urdf, &["--out", out_s]].concat());
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(text.contains("module `rh5ah55` from robots/rh5ah55.toml (the robot file's `name`)\n"), "{text}");
    assert!(text.contains("module `kuka_kr6r900sixx` from tests/urdf/kr6r900.urdf (the URDF's <robot name>"), "{text}");
    // The URDF says `<robot name="kuka_kr6r900sixx">`; the module and its file are named so.
    let file = std::fs::read_to_string(root().join("tests/urdf/kr6r900.urdf")).unwrap();
    assert!(file.contains("<robot name=\"kuka_kr6r900sixx\">") && out.join("kuka_kr6r900sixx.rs").exists());
    let o = dhgen(&[&["generate"][..], &urdf, &["--out", out_s, "--name", "kr6"]].concat());
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("module `kr6` from tests/urdf/kr6r900.urdf (--name)"), "{}", stdout(&o));
    let kr6 = std::fs::read_to_string(out.join("kr6.rs")).unwrap();
    let kuka = std::fs::read_to_string(out.join("kuka_kr6r900sixx.rs")).unwrap();
    assert_eq!(kr6, kuka, "the name is the file's, not in the module");
    let mut errors = Vec::new();
    for args in [
        &["generate", "robots/rh5ah55.toml", "robots/puma560.toml", "--out", out_s, "--name", "arm"][..],
        &["generate", "robots/rh5ah55.toml", "--out", out_s, "--name", "Arm-2"],
    ] {
        let o = dhgen(args);
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        errors.push(stderr(&o));
    }
    assert!(!out.join("arm.rs").exists() && !out.join("Arm-2.rs").exists(), "nothing written");
    // A robot file may not say `name = "Arm-2"` either.
    let toml = std::fs::read_to_string(root().join("robots/rh5ah55.toml")).unwrap();
    assert!(dhgen::Robot::from_toml(&toml.replace("name = \"rh5ah55\"", "name = \"Arm-2\""), "x.toml").is_err());
    insta::assert_snapshot!("generate_name_errors", errors.join("\n"));
}

/// The end frame of a URDF is the tip link asked for: `ik` and the report name it so.
#[test]
fn the_ik_of_a_urdf_names_the_link_asked_for() {
    let urdf = ["tests/urdf/kr6r900.urdf", "--tip", "tool0"];
    let o = dhgen(&[&["ik"][..], &urdf, &["--pose", "1,0,0,0.5,0,1,0,0,0,0,1,0.5"]].concat());
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stdout(&o).starts_with("ik of kuka_kr6r900sixx for frame tool (the URDF's link `tool0`)"),
        "{}",
        stdout(&o)
    );
    let tex = temp_dir("ik-label").join("kr6.tex");
    let o = dhgen(&[&["report"][..], &urdf, &["-o", tex.to_str().unwrap()]].concat());
    assert!(o.status.success(), "{}", stderr(&o));
    let tex = std::fs::read_to_string(tex).unwrap();
    assert!(tex.contains("$R_{\\mathrm{tool}}$ (URDF: \\texttt{tool0})"), "{tex}");
    // True: the frame `tool` is the link `tool0` (the same pose in frame 0, at any q).
    let options = dhgen::urdf::UrdfOptions::new().with_tip("tool0");
    let robot = dhgen::Robot::open(root().join(urdf[0]), &options).unwrap();
    let chain = dhgen::numeric::Chain::new(&robot, &robot.defaults()).unwrap();
    let q = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6];
    let frame = |name: &str| chain.frame(&q, &dhgen::robot::FrameRef::Named(name.into())).unwrap();
    assert!((frame("tool") - frame("tool0")).abs().max() < 1e-12);
}

#[test]
fn frames_and_points_from_the_command_line() {
    let o = dhgen(&["fk", "robots/rh5ah55.toml", "--config", "c1", "--frame", "C", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["frame"], "C");
    let robot = dhgen::Robot::from_file(root().join("robots/rh5ah55.toml")).unwrap();
    let chain = dhgen::numeric::Chain::new(&robot, &robot.defaults()).unwrap();
    let q = [0.0; 4];
    let want = chain.frame(&q, &dhgen::robot::FrameRef::Named("C".into())).unwrap();
    for i in 0..4 {
        for j in 0..4 {
            assert!((v["matrix"][i][j].as_f64().unwrap() - want[(i, j)]).abs() < 1e-12);
        }
    }
    let o = dhgen(&[
        "point",
        "robots/rh5ah55.toml",
        "--point",
        "object",
        "--frame",
        "4",
        "--q",
        "0.3,-0.2,-0.1,0.7",
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["point"], "object");
    assert_eq!(v["frame"], "4");
    let want = chain.point(&[0.3, -0.2, -0.1, 0.7], "object", &dhgen::robot::FrameRef::Link(4)).unwrap();
    for k in 0..3 {
        assert!((v["position"][k].as_f64().unwrap() - want[k]).abs() < 1e-12);
    }
    let o = dhgen(&["point", "robots/rh5ah55.toml", "--point", "objet", "--frame", "4", "--config", "c1"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("did you mean `object`?"), "{}", stderr(&o));
    let o = dhgen(&["fk", "robots/rh5ah55.toml", "--config", "c1", "--frame", "Camera"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("no such frame"), "{}", stderr(&o));
}

#[test]
fn stats_counts_the_generated_functions() {
    let o = dhgen(&["stats", "robots/puma560.toml", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("JSON");
    assert_eq!(v["robot"], "puma560");
    let functions = v["functions"].as_array().unwrap();
    let names: Vec<&str> = functions.iter().map(|f| f["name"].as_str().unwrap()).collect();
    assert_eq!(
        names[..9],
        [
            "fk",
            "fk_with",
            "fk_with_portable",
            "fk_with_avx2",
            "fk_with_avx512",
            "fk_with_body",
            "fk_all",
            "fk_all_with",
            "jacobian"
        ]
    );
    assert!(names.contains(&"ik_with") && names.contains(&"ik_sincos_roots"), "{names:?}");
    assert_eq!(functions[0]["calls"], serde_json::json!(["fk_with"]));
    // Only the module's own functions, each once: no `iter`, `zip` or `Some`.
    let refine = functions.iter().find(|f| f["name"] == "ik_refine").expect("ik_refine");
    assert_eq!(
        refine["calls"],
        serde_json::json!(["ik_work", "fk_with", "jacobian_end_with", "ik_levenberg_marquardt"])
    );
    // `fk_with` runs one of its bodies, which share `fk_with_body`.
    assert_eq!(
        functions[1]["calls"],
        serde_json::json!(["simd", "fk_with_avx512", "fk_with_avx2", "fk_with_portable"])
    );
    assert_eq!(functions[1]["ops"], 0);
    let fk = &functions[5];
    assert_eq!(fk["sin_cos"], 6);
    assert_eq!((fk["mul"].as_u64(), fk["add"].as_u64(), fk["sub"].as_u64()), (Some(47), Some(10), Some(13)));
    let n = |k: &str| fk[k].as_u64().unwrap();
    let arithmetic = n("add") + n("sub") + n("neg") + n("mul") + n("div");
    assert_eq!(n("ops"), arithmetic + n("sqrt") + n("mul_add") + n("trig"));
    let o = dhgen(&["stats", "robots/rh5ah55.toml"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("object_in_4") && out.contains("calls fk_with"), "{out}");
    let o = dhgen(&["stats", "robots/missing.toml"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}

/// A reader that stops early (`dhgen show robot.toml | head`) closes the pipe: dhgen ends
/// quietly with success, where the standard `println!` would panic.
#[test]
fn a_closed_pipe_ends_quietly() {
    use std::io::Read as _;
    // A long chain, whose `show` (about 200 KB) is more than a pipe holds.
    let mut long = String::from("name = \"long\"\nconvention = \"standard\"\n");
    for _ in 0..32 {
        long.push_str("[[joints]]\ntype = \"revolute\"\na = 0.1\nalpha = 0.3\nd = 0.2\n");
    }
    let dir = std::env::temp_dir().join(format!("dhgen-pipe-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("long.toml");
    std::fs::write(&file, long).unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_dhgen"))
        .arg("show")
        .arg(&file)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("dhgen runs");
    let mut first = [0u8; 16];
    child.stdout.take().expect("piped").read_exact(&mut first).expect("some output");
    // The read end is dropped here, before dhgen has written its whole output.
    let out = child.wait_with_output().expect("dhgen ends");
    std::fs::remove_dir_all(&dir).ok();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "status {:?}, stderr: {stderr}", out.status);
    assert!(!stderr.contains("panicked"), "{stderr}");
}

// What follows checks the binary against plain products of DH tables typed here, not against
// dhgen's library: a file dhgen misread, or an oracle sharing its mistake, would show.

type M4 = [[f64; 4]; 4];

const ID: M4 = [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]];

fn mul(a: &M4, b: &M4) -> M4 {
    std::array::from_fn(|i| std::array::from_fn(|j| (0..4).map(|k| a[i][k] * b[k][j]).sum()))
}

/// Standard DH, `Rz(θ) Tz(d) Tx(a) Rx(α)`, in closed form.
fn dh_standard(a: f64, alpha: f64, d: f64, theta: f64) -> M4 {
    let ((st, ct), (sa, ca)) = (theta.sin_cos(), alpha.sin_cos());
    [[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st], [0.0, sa, ca, d], [0.0, 0.0, 0.0, 1.0]]
}

/// Modified DH, `Rx(α) Tx(a) Rz(θ) Tz(d)`, in closed form.
fn dh_modified(a: f64, alpha: f64, d: f64, theta: f64) -> M4 {
    let ((st, ct), (sa, ca)) = (theta.sin_cos(), alpha.sin_cos());
    [[ct, -st, 0.0, a], [st * ca, ct * ca, -sa, -d * sa], [st * sa, ct * sa, ca, d * ca], [0.0, 0.0, 0.0, 1.0]]
}

/// `T` of `[xyz]` and `[rpy]`: `Rz(yaw) Ry(pitch) Rx(roll)`, then the translation.
fn xyz_rpy(xyz: [f64; 3], [roll, pitch, yaw]: [f64; 3]) -> M4 {
    let ((sr, cr), (sp, cp), (sy, cy)) = (roll.sin_cos(), pitch.sin_cos(), yaw.sin_cos());
    let rz = [[cy, -sy, 0.0, 0.0], [sy, cy, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]];
    let ry = [[cp, 0.0, sp, 0.0], [0.0, 1.0, 0.0, 0.0], [-sp, 0.0, cp, 0.0], [0.0, 0.0, 0.0, 1.0]];
    let rx = [[1.0, 0.0, 0.0, 0.0], [0.0, cr, -sr, 0.0], [0.0, sr, cr, 0.0], [0.0, 0.0, 0.0, 1.0]];
    let mut m = mul(&mul(&rz, &ry), &rx);
    for (i, x) in xyz.into_iter().enumerate() {
        m[i][3] = x;
    }
    m
}

/// The RH-5AH55 of `robots/rh5ah55.toml`, typed from the seed's table (modified DH; arms
/// 0.325 and 0.225, joint 3 prismatic): `T0k` at `q`.
fn scara(q: &[f64], k: usize) -> M4 {
    let rows = [
        dh_modified(0.0, 0.0, 0.0, q[0]),
        dh_modified(0.325, 0.0, 0.0, q[1]),
        dh_modified(0.225, 0.0, q[2], 0.0),
        dh_modified(0.0, 0.0, 0.0, q[3]),
    ];
    rows[..k].iter().fold(ID, |acc, m| mul(&acc, m))
}

/// The RH-5AH55's camera frame C, on link 2: x and z reversed, L3 + a2 = 0.325 along x2.
fn scara_camera(q: &[f64]) -> M4 {
    let c = [[-1.0, 0.0, 0.0, 0.325], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, -1.0, 0.0], [0.0, 0.0, 0.0, 1.0]];
    mul(&scara(q, 2), &c)
}

/// The PUMA 560 of `robots/puma560.toml`, typed from Corke's `mdl_puma560` (standard DH).
fn puma(q: &[f64]) -> M4 {
    use std::f64::consts::FRAC_PI_2;
    let rows = [
        dh_standard(0.0, FRAC_PI_2, 0.0, q[0]),
        dh_standard(0.4318, 0.0, 0.0, q[1]),
        dh_standard(0.0203, -FRAC_PI_2, 0.15005, q[2]),
        dh_standard(0.0, FRAC_PI_2, 0.4318, q[3]),
        dh_standard(0.0, -FRAC_PI_2, 0.0, q[4]),
        dh_standard(0.0, 0.0, 0.0, q[5]),
    ];
    rows.iter().fold(ID, |acc, m| mul(&acc, m))
}

fn max_diff(a: &M4, b: &M4) -> f64 {
    (0..16).map(|k| (a[k / 4][k % 4] - b[k / 4][k % 4]).abs()).fold(0.0, f64::max)
}

/// `--pose` text: the first 12 (or all 16) entries, row-major, at full precision.
fn pose_arg(m: &M4, n: usize) -> String {
    m.concat()[..n].iter().map(|x| format!("{x:?}")).collect::<Vec<_>>().join(",")
}

/// The JSON matrix of `dhgen fk --json`.
fn json_matrix(v: &serde_json::Value) -> M4 {
    std::array::from_fn(|i| std::array::from_fn(|j| v["matrix"][i][j].as_f64().expect("a number")))
}

/// The solutions of `dhgen ik --json`, checked to be joint vectors of `dof` numbers.
fn json_solutions(v: &serde_json::Value, dof: usize) -> Vec<Vec<f64>> {
    let sols: Vec<Vec<f64>> = v["solutions"]
        .as_array()
        .expect("solutions")
        .iter()
        .map(|s| s.as_array().expect("a joint vector").iter().map(|x| x.as_f64().expect("a number")).collect())
        .collect();
    for s in &sols {
        assert_eq!(s.len(), dof, "{s:?}");
    }
    let branches = v["branches"].as_array().expect("branches");
    assert_eq!(branches.len(), sols.len(), "one branch label a solution: {v}");
    sols
}

/// `a` and `b` are the same angle (modulo 2π).
fn same_angle(a: f64, b: f64) -> bool {
    let d = (a - b).rem_euclid(std::f64::consts::TAU);
    d.min(std::f64::consts::TAU - d) < 1e-9
}

fn run_json(args: &[&str]) -> serde_json::Value {
    let o = dhgen(args);
    assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    serde_json::from_str(&stdout(&o)).unwrap_or_else(|e| panic!("{args:?}: {e} in {}", stdout(&o)))
}

/// A generic configuration of the SCARA, inside its joint limits.
const SCARA_Q: [f64; 4] = [0.4, 1.1, -0.2, -0.7];

#[test]
fn ik_json_solutions_reproduce_a_generic_pose() {
    let target = scara(&SCARA_Q, 4);
    for n in [12, 16] {
        let pose = pose_arg(&target, n);
        let v = run_json(&["ik", "robots/rh5ah55.toml", "--pose", &pose, "--json"]);
        assert_eq!(v["robot"], "rh5ah55");
        assert_eq!(v["frame"], "4");
        assert_eq!(v["method"], "analytic");
        let sols = json_solutions(&v, 4);
        // Both elbows: q2 and -q2 about the line from the shoulder to the wrist.
        assert_eq!(sols.len(), 2, "{n} numbers: {v}");
        assert_ne!(v["branches"][0], v["branches"][1], "{v}");
        for s in &sols {
            let d = max_diff(&scara(s, 4), &target);
            assert!(d < 1e-9, "{n} numbers: solution {s:?} is {d:e} off the pose");
        }
        let found = sols.iter().any(|s| s.iter().zip(&SCARA_Q).all(|(a, b)| same_angle(*a, *b)));
        assert!(found, "{n} numbers: q = {SCARA_Q:?} is not among {sols:?}");
    }
    // The PUMA 560, standard DH: the 8 branches at a generic pose, each one on the pose.
    let q = [0.3, -0.4, 0.5, 0.9, -0.7, 1.3];
    let target = puma(&q);
    let v = run_json(&["ik", "robots/puma560.toml", "--pose", &pose_arg(&target, 12), "--json"]);
    let sols = json_solutions(&v, 6);
    assert_eq!(sols.len(), 8, "{v}");
    for s in &sols {
        let d = max_diff(&puma(s), &target);
        assert!(d < 1e-9, "PUMA solution {s:?} is {d:e} off the pose");
    }
    assert!(sols.iter().any(|s| s.iter().zip(&q).all(|(a, b)| same_angle(*a, *b))), "{q:?} not among {sols:?}");
    // `--config`: the pose of a named configuration; every solution puts the arm there.
    let nominal = [0.0, std::f64::consts::FRAC_PI_4, -std::f64::consts::PI, 0.0, std::f64::consts::FRAC_PI_4, 0.0];
    let v = run_json(&["ik", "robots/puma560.toml", "--config", "nominal", "--json"]);
    let sols = json_solutions(&v, 6);
    assert!(!sols.is_empty(), "{v}");
    for s in &sols {
        let d = max_diff(&puma(s), &puma(&nominal));
        assert!(d < 1e-9, "solution {s:?} is {d:e} off the pose of `nominal`");
    }
}

#[test]
fn ik_of_a_general_6r_arm_gives_every_real_solution_by_elimination() {
    // The Jaco has no closed form: `dhgen ik` takes Raghavan and Roth's elimination, says so,
    // finds q among the solutions, and each puts the arm at the pose (`dhgen fk` of it).
    let fk = |q: &[f64]| {
        let q: Vec<String> = q.iter().map(|x| format!("{x:?}")).collect();
        json_matrix(&run_json(&["fk", "robots/jaco.toml", "--q", &q.join(","), "--json"]))
    };
    let q = [0.3, 0.5, -0.4, 0.2, 0.7, -0.1];
    let target = fk(&q);
    let v = run_json(&["ik", "robots/jaco.toml", "--pose", &pose_arg(&target, 12), "--json"]);
    assert_eq!(v["method"], "elimination", "{v}");
    let sols = json_solutions(&v, 6);
    assert!(sols.len() >= 2 && sols.len() <= 16, "{v}");
    for s in &sols {
        let d = max_diff(&fk(s), &target);
        assert!(d < 1e-9, "Jaco solution {s:?} is {d:e} off the pose");
    }
    assert!(sols.iter().any(|s| s.iter().zip(&q).all(|(a, b)| same_angle(*a, *b))), "{q:?} not among {sols:?}");
    let text = stdout(&dhgen(&["ik", "robots/jaco.toml", "--pose", &pose_arg(&target, 12)]));
    assert!(text.contains("(elimination)"), "{text}");
}

#[test]
fn ik_text_output_lists_the_json_solutions() {
    let pose = pose_arg(&scara(&SCARA_Q, 4), 12);
    let v = run_json(&["ik", "robots/rh5ah55.toml", "--pose", &pose, "--json"]);
    let sols = json_solutions(&v, 4);
    let o = dhgen(&["ik", "robots/rh5ah55.toml", "--pose", &pose]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    let mut lines = out.lines();
    assert_eq!(lines.next(), Some("ik of rh5ah55 for frame 4 (analytic): 2 solutions"), "{out}");
    let listed: Vec<&str> = lines.filter(|l| l.starts_with("  q = [")).collect();
    assert_eq!(listed.len(), sols.len(), "{out}");
    for ((line, s), branch) in listed.iter().zip(&sols).zip(v["branches"].as_array().unwrap()) {
        // `  q = [v1, v2, v3, v4]  (label)`
        let (values, label) = line["  q = [".len()..].split_once("]  (").expect("values, then the branch");
        assert_eq!(Some(label.trim_end_matches(')')), branch.as_str(), "{line}");
        let values: Vec<f64> = values.split(", ").map(|x| x.parse().expect("a number")).collect();
        assert_eq!(values.len(), 4, "{line}");
        for (a, b) in values.iter().zip(s) {
            assert!((a - b).abs() < 1e-11, "{line}: {a} against the JSON's {b}");
        }
    }
}

#[test]
fn ik_of_the_camera_frame_solves_the_joints_that_move_it() {
    // Frame C hangs on link 2: q1 and q2 place it (uniquely: the orientation gives q1 + q2,
    // then the position q1); q3 and q4 keep the values of --q0.
    let target = scara_camera(&SCARA_Q);
    let pose = pose_arg(&target, 12);
    let v = run_json(&["ik", "robots/rh5ah55.toml", "--pose", &pose, "--frame", "C", "--q0", "0,0,-0.3,0.9", "--json"]);
    assert_eq!(v["frame"], "C");
    let sols = json_solutions(&v, 4);
    assert_eq!(sols.len(), 1, "{v}");
    let s = &sols[0];
    assert!(same_angle(s[0], SCARA_Q[0]) && same_angle(s[1], SCARA_Q[1]), "{s:?}");
    assert_eq!(s[2..], [-0.3, 0.9], "the joints that do not move C keep --q0");
    let d = max_diff(&scara_camera(s), &target);
    assert!(d < 1e-9, "{s:?} is {d:e} off the camera's pose");
    // The pose of a configuration, for frame C: every solution puts the camera there.
    let v = run_json(&["ik", "robots/rh5ah55.toml", "--config", "c3", "--frame", "C", "--json"]);
    let c3 = [0.0, std::f64::consts::FRAC_PI_2, 0.0, 0.0];
    let sols = json_solutions(&v, 4);
    assert!(!sols.is_empty(), "{v}");
    for s in &sols {
        let d = max_diff(&scara_camera(s), &scara_camera(&c3));
        assert!(d < 1e-9, "{s:?} is {d:e} off the camera's pose at c3");
    }
}

#[test]
fn ik_argument_errors_exit_2_with_a_located_message() {
    let pose = pose_arg(&scara(&SCARA_Q, 4), 12);
    let eleven = pose_arg(&scara(&SCARA_Q, 4), 11);
    let letter = pose.replacen("-0.2", "zz", 1);
    assert!(letter.contains("zz"), "{pose}");
    let scaled = pose_arg(&[[2.0, 0.0, 0.0, 0.1], [0.0, 1.0, 0.0, 0.2], [0.0, 0.0, 1.0, 0.0], ID[3]], 12);
    let mirror = pose_arg(&[[1.0, 0.0, 0.0, 0.1], [0.0, 1.0, 0.0, 0.2], [0.0, 0.0, -1.0, 0.0], ID[3]], 12);
    let last_row = format!("{pose},0,0,0,2");
    let cases: &[(&[&str], &[&str])] = &[
        (&["--pose", &eleven], &["--pose has 11 values", "give 12 or 16 numbers"]),
        (&["--pose", &letter], &["--pose, entry 12: undefined name `zz`"]),
        (&["--pose", "1,0,0,0.3,0,1,0,0.2,0,0,1,(2"], &["--pose, entry 12", "is not closed"]),
        (&["--pose", &scaled], &["--pose: the rotation part is not a rotation", "off orthonormal by 3.00e0"]),
        (&["--pose", &mirror], &["--pose: the rotation part is not a rotation"]),
        (&["--pose", &last_row], &["--pose: the last row of a 4x4 pose must be 0,0,0,1"]),
        (&["--pose", &pose, "--frame", "Z"], &["--frame `Z`: no such frame", "the frames are: 0, 1, 2, 3, 4, C"]),
        (&["--pose", &pose, "--q0", "1,2,3"], &["--q0 has 3 values, but rh5ah55 has 4 joints"]),
        (
            &["--config", "c9"],
            &["--config: unknown configuration `c9`", "the configurations are: c1, c2, c3, c4, c5, c6, c7"],
        ),
        (&["--config", "c1", "--pose", &pose], &["cannot be used with"]),
        (&[], &["required", "--pose"]),
    ];
    for (args, msgs) in cases {
        let all: Vec<&str> = ["ik", "robots/rh5ah55.toml"].into_iter().chain(args.iter().copied()).collect();
        let o = dhgen(&all);
        assert_eq!(o.status.code(), Some(2), "{all:?}: {}", stderr(&o));
        assert!(stdout(&o).is_empty(), "{all:?}: prints nothing on stdout, got {}", stdout(&o));
        for m in *msgs {
            assert!(stderr(&o).contains(m), "{all:?}: expected `{m}` in {}", stderr(&o));
        }
    }
}

#[test]
fn report_writes_latex_in_both_languages() {
    let common = [
        "\\documentclass",
        "\\begin{document}",
        "Mitsubishi RH-5AH55 SCARA (RRPR)",
        "$a_{1}$ & 0.325",
        "T_{0,4} = T_{0,1}\\,T_{1,2}\\,T_{2,3}\\,T_{3,4}",
        "c_{124} & -s_{124} & 0 & a_{1}\\,c_{1} + a_{2}\\,c_{12}",
        "Configuration \\texttt{c7}",
    ];
    let en = ["[english]{babel}", "\\section{The inverse model}", "modified Denavit--Hartenberg convention"];
    let fr = ["[french]{babel}", "\\section{Matrices de passage}", "Le modèle géométrique inverse (MGI)", "rotoïde"];
    for (lang, words) in [(None, &en[..]), (Some("en"), &en[..]), (Some("fr"), &fr[..])] {
        let mut args = vec!["report", "robots/rh5ah55.toml"];
        args.extend(lang.map(|l| ["--lang", l]).into_iter().flatten());
        let o = dhgen(&args);
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
        let tex = stdout(&o);
        for w in common.iter().chain(words) {
            assert!(tex.contains(w), "{args:?}: missing `{w}`");
        }
        assert!(tex.trim_end().ends_with("\\end{document}"), "{args:?}: the document is not closed");
        let other = if lang == Some("fr") { en[1] } else { fr[2] };
        assert!(!tex.contains(other), "{args:?}: `{other}` is the other language's");
    }
    // A standard-convention arm of six joints.
    let o = dhgen(&["report", "robots/puma560.toml"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let tex = stdout(&o);
    assert!(tex.contains("Unimation PUMA 560") && tex.contains("standard Denavit--Hartenberg"), "PUMA report");
    assert!(tex.contains("T_{0,6} = T_{0,1}\\,T_{1,2}\\,T_{2,3}\\,T_{3,4}\\,T_{4,5}\\,T_{5,6}"), "PUMA report");
    // -o writes the file (what standard output would have shown), then leaves it alone.
    let dir = temp_dir("report");
    let out = dir.join("scara.tex");
    let out_s = out.to_str().unwrap();
    let o = dhgen(&["report", "robots/rh5ah55.toml", "-o", out_s]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(stdout(&o).trim(), format!("wrote {out_s}"));
    let en_tex = stdout(&dhgen(&["report", "robots/rh5ah55.toml"]));
    assert_eq!(std::fs::read_to_string(&out).unwrap(), en_tex, "-o writes what standard output shows");
    let o = dhgen(&["report", "robots/rh5ah55.toml", "-o", out_s]);
    assert_eq!(stdout(&o).trim(), format!("unchanged: {out_s}"));
    // Errors.
    let cases: &[(&[&str], &str)] = &[
        (&["report", "robots/rh5ah55.toml", "--lang", "de"], "--lang `de`: unknown language"),
        (&["report", "robots/rh5ah55.toml", "--pdf"], "--pdf needs -o OUT.tex"),
        (&["report", "robots/none.toml"], "cannot access robots/none.toml"),
    ];
    for (args, msg) in cases {
        let o = dhgen(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(msg), "{args:?}: expected `{msg}` in {}", stderr(&o));
    }
}

/// `dhgen fk FILE` without `--frame` is `base · T0n · tool`: checked on two small arms written
/// here, one a convention, each with a `[base]` and a `[tool]` (one as xyz/rpy, one as a
/// matrix), against the plain product of the numbers written in the file.
#[test]
fn fk_default_path_is_base_times_t0n_times_tool() {
    use std::f64::consts::FRAC_PI_2;
    let dir = temp_dir("fk-base-tool");
    let standard = dir.join("standard.toml");
    std::fs::write(
        &standard,
        r#"name = "standard_arm"
convention = "standard"
[parameters]
l = 0.3
[[joints]]
type = "revolute"
d = 0.2
a = 0.1
alpha = "pi/2"
[[joints]]
type = "revolute"
a = "l"
theta = 0.25
[[joints]]
type = "prismatic"
a = 0.05
alpha = "-pi/2"
theta = "pi/2"
[base]
xyz = [1, -0.5, 0.25]
rpy = [0.1, -0.2, 0.3]
[tool]
matrix = [[0, 0, 1, 0.02], [0, 1, 0, 0], [-1, 0, 0, 0.15]]
"#,
    )
    .unwrap();
    let modified = dir.join("modified.toml");
    std::fs::write(
        &modified,
        r#"name = "modified_arm"
convention = "modified"
[[joints]]
type = "revolute"
d = 0.4
[[joints]]
type = "prismatic"
alpha = "-pi/2"
a = 0.07
theta = 0.3
[[joints]]
type = "revolute"
alpha = "pi/2"
a = 0.12
d = -0.03
[base]
matrix = [[0, -1, 0, 0.5], [1, 0, 0, 0], [0, 0, 1, 0.8]]
[tool]
xyz = [0, 0.01, 0.2]
rpy = [0.5, 0, -0.4]
"#,
    )
    .unwrap();
    let q = [0.7, -1.2, 0.35];
    let tool_s = [[0.0, 0.0, 1.0, 0.02], [0.0, 1.0, 0.0, 0.0], [-1.0, 0.0, 0.0, 0.15], ID[3]];
    let t03_s = [
        dh_standard(0.1, FRAC_PI_2, 0.2, q[0]),
        dh_standard(0.3, 0.0, 0.0, 0.25 + q[1]),
        dh_standard(0.05, -FRAC_PI_2, q[2], FRAC_PI_2),
    ]
    .iter()
    .fold(ID, |acc, m| mul(&acc, m));
    let base_s = xyz_rpy([1.0, -0.5, 0.25], [0.1, -0.2, 0.3]);
    let base_m = [[0.0, -1.0, 0.0, 0.5], [1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.8], ID[3]];
    let t03_m = [
        dh_modified(0.0, 0.0, 0.4, q[0]),
        dh_modified(0.07, -FRAC_PI_2, q[1], 0.3),
        dh_modified(0.12, FRAC_PI_2, -0.03, q[2]),
    ]
    .iter()
    .fold(ID, |acc, m| mul(&acc, m));
    let tool_m = xyz_rpy([0.0, 0.01, 0.2], [0.5, 0.0, -0.4]);
    let qs = "0.7,-1.2,0.35";
    for (file, name, base, t03, tool) in
        [(&standard, "standard_arm", base_s, t03_s, tool_s), (&modified, "modified_arm", base_m, t03_m, tool_m)]
    {
        let file = file.to_str().unwrap();
        let v = run_json(&["fk", file, "--q", qs, "--json"]);
        assert_eq!(v["robot"], name);
        assert_eq!(v["frame"], "tool");
        let want = mul(&mul(&base, &t03), &tool);
        let d = max_diff(&json_matrix(&v), &want);
        assert!(d < 1e-12, "{name}: fk is {d:e} off base · T03 · tool");
        // `--frame` gives T0F, in frame 0: neither the base nor (for link frames) the tool.
        let v = run_json(&["fk", file, "--q", qs, "--frame", "3", "--json"]);
        let d = max_diff(&json_matrix(&v), &t03);
        assert!(d < 1e-12, "{name}: --frame 3 is {d:e} off T03");
        let v = run_json(&["fk", file, "--q", qs, "--frame", "tool", "--json"]);
        let d = max_diff(&json_matrix(&v), &mul(&t03, &tool));
        assert!(d < 1e-12, "{name}: --frame tool is {d:e} off T03 · tool");
        // The text output names the world frame.
        let o = dhgen(&["fk", file, "--q", qs]);
        assert!(o.status.success(), "{}", stderr(&o));
        assert!(
            stdout(&o).starts_with(&format!("T(world,tool) of {name} at q = [0.7, -1.2, 0.35]:")),
            "{}",
            stdout(&o)
        );
    }
}

/// A pose whose solutions all break the joint limits is said to be so, never "out of reach";
/// `--ignore-limits` lists them, and a pose whose solutions fit lists how many more do not.
#[test]
fn ik_tells_solutions_outside_the_limits_from_an_unreachable_pose() {
    // The SCARA's stroke is -0.5 <= q3 <= 0: q3 = 0.2 reaches the pose only outside it.
    let q = [0.4, 1.1, 0.2, -0.7];
    let pose = pose_arg(&scara(&q, 4), 12);
    let o = dhgen(&["ik", "robots/rh5ah55.toml", "--pose", &pose]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(
        text.starts_with("ik of rh5ah55 for frame 4 (analytic): 2 solutions, all outside the joint limits (--ignore-limits lists them)"),
        "{text}"
    );
    assert!(!text.contains("out of reach") && !text.contains("q = ["), "{text}");
    let v = run_json(&["ik", "robots/rh5ah55.toml", "--pose", &pose, "--json"]);
    assert_eq!(v["outside_limits"], 2, "{v}");
    assert!(json_solutions(&v, 4).is_empty(), "{v}");
    // --ignore-limits: both, each reproducing the pose, q among them.
    let v = run_json(&["ik", "robots/rh5ah55.toml", "--pose", &pose, "--json", "--ignore-limits"]);
    let s = json_solutions(&v, 4);
    assert_eq!(s.len(), 2, "{v}");
    assert_eq!(v["outside_limits"], 0, "{v}");
    for x in &s {
        assert!(max_diff(&scara(x, 4), &scara(&q, 4)) < 1e-9, "{x:?}");
    }
    assert!(s.iter().any(|x| x.iter().zip(&q).all(|(a, b)| same_angle(*a, *b))), "{s:?}");
    // Out of reach is still said so.
    let mut m = scara(&[0.4, 1.1, -0.2, -0.7], 4);
    m[0][3] += 5.0;
    let o = dhgen(&["ik", "robots/rh5ah55.toml", "--pose", &pose_arg(&m, 12)]);
    assert!(stdout(&o).contains("0 solutions\n  the position is out of reach"), "{}", stdout(&o));
}

/// The Stanford arm's stroke (0.3048 <= d3 <= 1.27) keeps 4 of the 8 branches of a generic pose:
/// the text says how many more there are, and --ignore-limits lists all 8.
#[test]
fn ik_counts_the_branches_the_limits_leave_out() {
    let o = dhgen(&["ik", "robots/stanford.toml", "--config", "bent"]);
    let text = stdout(&o);
    assert!(text.starts_with("ik of stanford for frame 6 (analytic): 4 solutions\n"), "{text}");
    assert!(text.contains("\n  and 4 more outside the joint limits (--ignore-limits lists them)\n"), "{text}");
    let v = run_json(&["ik", "robots/stanford.toml", "--config", "bent", "--json", "--ignore-limits"]);
    assert_eq!(json_solutions(&v, 6).len(), 8, "{v}");
}

/// A revolute joint whose limits span more than a turn gives a solution a turn inside them.
#[test]
fn ik_lists_every_turn_inside_wide_limits() {
    let dir = temp_dir("turns");
    let file = dir.join("wide.toml");
    std::fs::write(
        &file,
        "name = \"wide\"\nconvention = \"standard\"\n\
         [[joints]]\ntype = \"revolute\"\na = 0.4\nlimits = [-7, 7]\n\
         [[joints]]\ntype = \"revolute\"\na = 0.3\n",
    )
    .expect("write");
    let f = file.to_str().expect("utf-8");
    let pose = pose_arg(&planar(&[0.5, 0.8]), 12);
    let v = run_json(&["ik", f, "--pose", &pose, "--json"]);
    let s = json_solutions(&v, 2);
    // The orientation fixes q1 + q2, so one branch reaches the pose; its q1 fits in [-7, 7] at
    // three turns: 0.5 - 2π, 0.5 and 0.5 + 2π.
    let tau = std::f64::consts::TAU;
    for want in [0.5, 0.5 + tau, 0.5 - tau] {
        assert!(s.iter().any(|x| (x[0] - want).abs() < 1e-9 && (x[1] - 0.8).abs() < 1e-9), "{want}: {s:?}");
    }
    assert_eq!(s.len(), 3, "{s:?}");
}

/// The planar 2R arm of `ik_lists_every_turn_inside_wide_limits`: links 0.4 and 0.3.
fn planar(q: &[f64]) -> M4 {
    mul(&dh_standard(0.4, 0.0, 0.0, q[0]), &dh_standard(0.3, 0.0, 0.0, q[1]))
}

/// The French report says in French why an arm has no closed form (a general 7R arm: no free
/// joint leaves three consecutive axes that meet or are parallel), and names the Panda's free
/// joint in both languages.
#[test]
fn the_french_report_gives_its_reasons_in_french() {
    let dir = temp_dir("general7");
    let file = dir.join("general7.toml");
    let mut text = String::from("name = \"general7\"\nconvention = \"modified\"\n");
    for (a, alpha, d) in [
        (0.1, 0.3, 0.2),
        (0.2, -0.7, 0.1),
        (0.15, 1.1, 0.3),
        (0.3, -0.4, 0.05),
        (0.1, 0.9, 0.2),
        (0.25, -1.3, 0.1),
        (0.05, 0.6, 0.15),
    ] {
        text.push_str(&format!("[[joints]]\ntype = \"revolute\"\na = {a}\nalpha = {alpha}\nd = {d}\n"));
    }
    std::fs::write(&file, text).expect("write");
    let f = file.to_str().expect("utf-8");
    let o = dhgen(&["report", f, "--lang", "fr"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let tex = stdout(&o);
    assert!(tex.contains("7 articulations déplacent ce repère, et aucune articulation libre essayée"), "{tex}");
    assert!(!tex.contains("joints move this frame"), "{tex}");
    let o = dhgen(&["report", f]);
    assert!(stdout(&o).contains("7 joints move this frame, and no free joint tried (q7, q6, q5, q4, q3, q2, q1)"));
    let o = dhgen(&["report", "robots/panda.toml", "--lang", "fr"]);
    assert!(
        stdout(&o).contains("Les articulations libres $q_{7}$")
            || stdout(&o).contains("Les articulations libres $q_7$")
    );
    assert!(stdout(&o).contains("dhgen a choisi"));
    let o = dhgen(&["report", "robots/iiwa.toml"]);
    assert!(stdout(&o).contains("The robot file names them"), "{}", stdout(&o));
}

/// `dhgen ik --free` gives every branch at the free joint's value, `"method": "analytic"`, and
/// the original q among them; without it the free joint is searched from --q0.
#[test]
fn ik_free_gives_every_branch_at_the_free_value() {
    let v = run_json(&["ik", "robots/iiwa.toml", "--config", "bent", "--free", "q3=0", "--json", "--ignore-limits"]);
    assert_eq!(v["method"], "analytic", "{v}");
    assert_eq!(v["free"][0]["joint"], "q3", "{v}");
    let s = json_solutions(&v, 7);
    assert_eq!(s.len(), 8, "{v}");
    let bent = [0.0, 30f64.to_radians(), 0.0, -60f64.to_radians(), 0.0, 45f64.to_radians(), 0.0];
    assert!(s.iter().any(|x| x.iter().zip(&bent).all(|(a, b)| (a - b).abs() < 1e-9)), "{v}");
    let v = run_json(&["ik", "robots/panda.toml", "--config", "ready", "--free", "q7=pi/4", "--json"]);
    assert_eq!(v["method"], "analytic", "{v}");
    assert!(!json_solutions(&v, 7).is_empty(), "{v}");
    // Searched from --q0 (zeros): found at some q3, which the output gives.
    let v = run_json(&["ik", "robots/iiwa.toml", "--config", "bent", "--json"]);
    assert_eq!(v["free"][0]["value"], 0.0, "{v}");
    // Another joint than the file's: its closed form derived for that choice (q1 given leaves
    // the spherical wrist), the original q among the solutions.
    let v = run_json(&["ik", "robots/iiwa.toml", "--config", "bent", "--free", "q1=0", "--json", "--ignore-limits"]);
    assert_eq!((&v["method"], &v["free"][0]["joint"]), (&"analytic".into(), &"q1".into()), "{v}");
    assert!(json_solutions(&v, 7).iter().any(|x| x.iter().zip(&bent).all(|(a, b)| (a - b).abs() < 1e-9)), "{v}");
}

/// `--free` takes any joint of a 7R arm: on the Baxter-type arm (no closed form with any joint
/// given) the elimination of the six others, the original q among the solutions.
#[test]
fn ik_free_takes_any_joint_of_a_7r_arm() {
    let q = [0.3, 0.5, 0.7, 1.1, 0.4, 0.6, 0.2];
    for (j, name) in ["s0", "s1", "e0", "e1", "w0", "w1", "w2"].iter().enumerate() {
        let free = format!("{name}={}", q[j]);
        let v = run_json(&[
            "ik",
            "tests/robots_extra/baxter.toml",
            "--config",
            "some",
            "--free",
            &free,
            "--json",
            "--ignore-limits",
        ]);
        assert_eq!(v["method"], "elimination", "{v}");
        assert_eq!(v["free"][0]["joint"], *name, "{v}");
        assert!(
            json_solutions(&v, 7).iter().any(|x| x.iter().zip(&q).all(|(a, b)| (a - b).abs() < 1e-8)),
            "{name}: {v}"
        );
    }
}

/// Every message about free joints says what is true of the arm.
#[test]
fn ik_free_messages_are_true() {
    let fails = |args: &[&str], want: &str| {
        let o = dhgen(args);
        assert!(!o.status.success(), "{args:?}");
        assert!(stderr(&o).contains(want), "{args:?}: {}", stderr(&o));
    };
    let bent = ["ik", "robots/iiwa.toml", "--config", "bent"];
    fails(&[&bent[..], &["--free", "q9=0"]].concat(), "--free: unknown joint `q9`");
    fails(&[&bent[..], &["--free", "q9=0"]].concat(), "the joints are: q1, q2, q3, q4, q5, q6, q7");
    fails(&[&bent[..], &["--free", "q2=0", "--free", "q2=1"]].concat(), "--free gives `q2` twice");
    fails(
        &[&bent[..], &["--free", "q2=0", "--free", "q4=1"]].concat(),
        "--free gives 2 joint(s), but the pose of frame 7 leaves 1 of the 7 joints that move it free",
    );
    fails(
        &["ik", "robots/puma560.toml", "--config", "zero", "--free", "q3=0.3"],
        "no joint of puma560 is free: the pose of frame 6 fixes the 6 joints that move it",
    );
    fails(
        &["ik", "robots/iiwa.toml", "--config", "bent", "--frame", "3", "--free", "q5=0.3"],
        "--free q5: the joint does not move frame 3",
    );
}

/// `--free` takes any joint: where the others have neither a closed form nor an elimination with
/// it given (the Panda with q5 given), a note says so and the numeric solver runs from `--q0`
/// with it held: the pose's joint vector is found, q5 exactly at its value.
#[test]
fn ik_free_takes_any_joint_with_the_numeric_solver_where_no_closed_form_is_left() {
    let q = [0.3, -0.5, 0.2, -1.9, 0.1, 1.6, 0.4];
    let qs: Vec<String> = q.iter().map(f64::to_string).collect();
    let m = run_json(&["fk", "robots/panda.toml", "--q", &qs.join(","), "--json"]);
    let pose: Vec<String> =
        (0..3).flat_map(|i| (0..4).map(move |j| (i, j))).map(|(i, j)| m["matrix"][i][j].to_string()).collect();
    let seed: Vec<String> = q.iter().map(|x| (x - 0.1).to_string()).collect();
    let args = ["ik", "robots/panda.toml", "--pose", &pose.join(","), "--free", "q5=0.1", "--q0", &seed.join(",")];
    let o = dhgen(&[&args[..], &["--json"]].concat());
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o)
            .contains("note: with q5 given, the other joints of panda have neither a closed form nor an elimination"),
        "{}",
        stderr(&o)
    );
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("json");
    assert_eq!(v["method"], "numeric", "{v}");
    assert_eq!(v["free"][0]["joint"], "q5", "{v}");
    let sols = json_solutions(&v, 7);
    assert!(sols.iter().any(|s| s.iter().zip(&q).all(|(a, b)| (a - b).abs() < 1e-7)), "{v}");
    assert!(sols.iter().all(|s| s[4] == 0.1), "q5 held: {v}");
}

/// A Kinova Gen3 whose sixth offset is not zero (d6 = 0.35 mm, as a shipped file has it): its
/// file's `[ik] free = ["joint_3"]` is honoured by the elimination, `--free joint_3` gives every
/// solution there, and `show` says which IK the arm gets and the offset that rules out the
/// closed form.
#[test]
fn show_names_the_offset_that_rules_out_a_closed_form() {
    let dir = temp_dir("gen3-offset");
    let file = dir.join("gen3_offset.toml");
    let text = std::fs::read_to_string(root().join("tests/robots_extra/gen3.toml")).expect("the fixture");
    let last = text.find("name = \"joint_6\"").expect("joint 6");
    let text = format!("{}d = 0.00035\n{}", &text[..last], &text[last..]);
    std::fs::write(&file, text).expect("write");
    let f = file.to_str().expect("utf-8");
    let o = dhgen(&["show", f]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("Inverse kinematics of frame 7 (what fk returns): redundant, every real solution by the general 6R elimination with the free joint joint_3 given (from the file's [ik] free)"), "{out}");
    assert!(out.contains("d6 = 0.00035 keeps axes 5, 6, 7 from meeting"), "{out}");
    let v = run_json(&["ik", f, "--config", "some", "--free", "joint_3=0.7", "--json", "--ignore-limits"]);
    assert_eq!(v["method"], "elimination", "{v}");
    let q = [0.3, 0.5, 0.7, 1.1, 0.4, 0.6, 0.2];
    assert!(json_solutions(&v, 7).iter().any(|x| x.iter().zip(&q).all(|(a, b)| (a - b).abs() < 1e-8)), "{v}");
    let o = dhgen(&["show", "tests/robots_extra/gen3.toml"]);
    assert!(stdout(&o).contains("Inverse kinematics of frame 7 (what fk returns): redundant, closed form with the free joint joint_3 given (from the file's [ik] free)"), "{}", stdout(&o));
}

#[test]
fn dh_writes_a_robot_file_with_the_fk_of_the_urdf() {
    let dir = temp_dir("dh-round-trip");
    for (urdf, tip) in [("robots/urdf/puma560.urdf", None), ("tests/urdf/tree.urdf", Some("left_tcp"))] {
        let out = dir.join("out.toml");
        let mut args = vec!["dh", urdf, "-o", out.to_str().unwrap()];
        if let Some(t) = tip {
            args.extend(["--tip", t]);
        }
        let o = dhgen(&args);
        assert!(o.status.success(), "{}", stderr(&o));
        let written = std::fs::read_to_string(&out).unwrap();
        assert!(written.contains("# Taken as exact"), "the snaps are listed:\n{written}");
        let q = if tip.is_some() { "0.3,-0.7,1.1,0.05" } else { "0.1,-0.4,0.9,1.3,-0.2,2.1" };
        let mut from_urdf = vec!["fk", urdf, "--q", q, "--json"];
        if let Some(t) = tip {
            from_urdf.extend(["--tip", t]);
        }
        let a = dhgen(&from_urdf);
        let b = dhgen(&["fk", out.to_str().unwrap(), "--q", q, "--json"]);
        assert!(a.status.success() && b.status.success(), "{}{}", stderr(&a), stderr(&b));
        let matrix = |o: &Output| serde_json::from_str::<serde_json::Value>(&stdout(o)).unwrap()["matrix"].clone();
        assert_eq!(matrix(&a), matrix(&b), "{urdf}");
    }
    // `show` lists the snaps; URDF options are refused for a TOML robot file.
    let show = dhgen(&["show", "robots/urdf/puma560.urdf"]);
    assert!(stdout(&show).contains("joint `joint4` origin rpy roll = -1.570796325 -> -pi/2"), "{}", stdout(&show));
    let o = dhgen(&["fk", "robots/puma560.toml", "--q", "0,0,0,0,0,0", "--tip", "flange"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("read URDF files"), "{}", stderr(&o));
    let o = dhgen(&["show", "tests/urdf/tree.urdf"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("4 leaves"), "{}", stderr(&o));
}

/// A robot file's angles rounded as vendors write them (`alpha = -1.5708`) are taken as exact by
/// their digits, each with a located warning; too few or too many digits keep the value.
#[test]
fn rounded_angles_of_a_robot_file_are_exact() {
    let file = "tests/warnings/rounded.toml";
    let o = dhgen(&["show", file]);
    assert!(o.status.success(), "{}", stderr(&o));
    let err = stderr(&o);
    insta::assert_snapshot!("rounded_angles", err);
    assert_eq!(err.matches("rounded to the digits written").count(), 3, "{err}");
    assert!(err.contains("`tool`: `rpy` pitch: `1.0472` is taken as pi/3"), "{err}");
    // True: the table reads -pi/2 and pi where the warnings say, and keeps the others.
    let out = stdout(&o);
    let row =
        |i: usize| out.lines().find(|l| l.trim_start().starts_with(&format!("{i}  "))).unwrap_or_default().to_string();
    assert!(row(2).contains("-pi/2") && row(2).contains("q2 + pi"), "{out}");
    assert!(row(3).contains("1.57") && row(4).contains("1.5708"), "{out}");
    // T12 in exact entries (no cos(1.5708)); T34 keeps its 1.5708.
    let block = |from: &str, to: &str| out.split(from).nth(1).and_then(|b| b.split(to).next()).unwrap_or_default();
    let t12 = block("T12 =", "T23 =");
    assert!(!t12.contains("1.5708") && !t12.contains("cos(") && t12.contains("-c2"), "{t12}");
    assert!(block("T34 =", "T04").contains("1.5708"), "{out}");
    // The tool's rotation in exact entries: sin(pi/3) = sqrt(3)/2, no cos(1.0472).
    assert!(!out.contains("1.0472") && out.contains("sqrt(3)"), "{out}");
    // `--snap 0` keeps every number as written, without a warning; another tolerance is refused.
    let o = dhgen(&["show", file, "--snap", "0"]);
    assert!(o.status.success() && !stderr(&o).contains("rounded to the digits written"), "{}", stderr(&o));
    assert!(
        stdout(&o).contains("1.0472") && block_of(&stdout(&o), "T12 =", "T23 =").contains("1.5708"),
        "{}",
        stdout(&o)
    );
    let o = dhgen(&["show", file, "--snap", "1e-5"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("a robot file takes 0 only"), "{}", stderr(&o));
}

/// The text of `out` between `from` and `to`.
fn block_of(out: &str, from: &str, to: &str) -> String {
    out.split(from).nth(1).and_then(|b| b.split(to).next()).unwrap_or_default().to_string()
}

/// What `show` says of vendor files as shipped, each line checked true: the tip `tool0` by
/// default (a ROS-Industrial arm: leaves `base` and `tool0`), the values taken as exact by their
/// digits (Kinova's `1.5708`), FK off by the rounding only, and the offset that keeps the
/// Gen3's wrist from meeting.
#[test]
fn show_tells_what_a_vendor_file_as_shipped_needs() {
    let head = |o: &Output| stdout(o).split("\n\n").next().unwrap_or_default().to_string();
    let o = dhgen(&["show", "tests/urdf/lrmate200id.urdf"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let fanuc = head(&o);
    assert!(fanuc.contains("The tip is `tool0` by default, one of several leaves"), "{fanuc}");
    // True: the file's leaves are `base` and `tool0`, and the chain ends at `tool0`.
    assert!(fanuc.contains("the chain base_link -> tool0"), "{fanuc}");
    let given = dhgen(&["show", "tests/urdf/lrmate200id.urdf", "--tip", "tool0"]);
    assert!(!stdout(&given).contains("by default"), "{}", stdout(&given));
    insta::assert_snapshot!("show_lrmate200id_head", fanuc);

    let o = dhgen(&["show", "tests/urdf/gen3.urdf"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let gen3 = head(&o);
    for line in [
        "joint `joint_2` origin rpy roll = 1.5708 -> pi/2 (deviation 3.7e-6)",
        "d6 = -0.0003501 keeps axes 5, 6, 7 from meeting; `--snap-length 5e-4` takes it as 0.",
        "FK against the file as written differs by its rounding only (angles and axes within 7.3e-6)",
    ] {
        assert!(gen3.contains(line), "missing `{line}` in:\n{gen3}");
    }
    assert!(!gen3.contains("4.9305"), "a residue exact to 1e-15 is listed:\n{gen3}");
    insta::assert_snapshot!("show_gen3_head", gen3);
    // True: FK as dhgen reads it and as written (--snap 0) differ by less than the rounding
    // times the arm's reach (about 1.3 m), and not by nothing.
    let q = "0.3,-0.7,1.1,0.4,-1.3,0.9,2.0";
    let fk = |extra: &[&str]| {
        let mut args = vec!["fk", "tests/urdf/gen3.urdf", "--q", q, "--json"];
        args.extend(extra);
        let o = dhgen(&args);
        assert!(o.status.success(), "{}", stderr(&o));
        let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
        v["matrix"]
            .as_array()
            .unwrap()
            .iter()
            .flat_map(|r| r.as_array().unwrap().clone())
            .map(|x| x.as_f64().unwrap())
            .collect::<Vec<f64>>()
    };
    let (exact, literal) = (fk(&[]), fk(&["--snap", "0"]));
    let err = exact.iter().zip(&literal).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    assert!(err > 1e-7 && err < 7.4e-6 * 7.0 * 1.3, "{err:e}");
    // With the offset taken as 0, it is listed and no longer said to keep the axes apart.
    let o = dhgen(&["show", "tests/urdf/gen3.urdf", "--snap-length", "5e-4"]);
    let snapped = head(&o);
    assert!(snapped.contains("DH length d6 (row 6, --snap-length) = -0.0003501 -> 0 (deviation -3.5e-4)"), "{snapped}");
    assert!(!snapped.contains("keeps axes"), "{snapped}");
    let o = dhgen(&["show", "tests/urdf/gen3.urdf", "--snap-length=-1"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--snap-length"), "{}", stderr(&o));
}

/// `ik` of the shipped Gen3 has no closed form and says which offset keeps the closed form away; with
/// `--snap-length` it is analytic (the free joint given) and says nothing of it.
#[test]
fn ik_names_the_offset_that_keeps_the_closed_form_away() {
    let o = dhgen(&[
        "fk",
        "tests/urdf/gen3.urdf",
        "--snap-length",
        "5e-4",
        "--q",
        "0.3,-0.7,1.1,0.4,-1.3,0.9,2.0",
        "--json",
    ]);
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let rows = v["matrix"].as_array().unwrap();
    let pose: Vec<String> =
        rows[..3].iter().flat_map(|r| r.as_array().unwrap().clone()).map(|x| x.to_string()).collect();
    let pose = pose.join(",");
    let pose = pose.as_str();
    let o = dhgen(&["ik", "tests/urdf/gen3.urdf", "--pose", pose]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    // No closed form: the general 6R elimination of the joints but the free one.
    assert!(out.contains("(elimination)"), "{out}");
    let note = "  no closed form: d6 = -0.0003501 keeps axes 5, 6, 7 from meeting; `--snap-length 5e-4` takes it as 0";
    assert!(out.lines().any(|l| l == note), "{out}");
    let o = dhgen(&["ik", "tests/urdf/gen3.urdf", "--pose", pose, "--snap-length", "5e-4", "--free", "joint_4=0.4"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("(analytic)") && !stdout(&o).contains("no closed form"), "{}", stdout(&o));
}

/// `dynamics` of a URDF without <inertial> names the links that lack it: for each body, the link
/// its joint moves, with no <inertial> in the file.
#[test]
fn dynamics_names_the_links_without_inertial() {
    let o = dhgen(&["dynamics", "tests/urdf/lrmate200id.urdf", "--q", "0,0,0,0,0,0"]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    insta::assert_snapshot!("dynamics_without_inertial", err);
    let text = std::fs::read_to_string(root().join("tests/urdf/lrmate200id.urdf")).unwrap();
    let named: Vec<&str> = err.lines().next().unwrap().split('`').skip(1).step_by(2).collect();
    // The flange and tool0 are frames fixed to link_6 (massless by nature): not missing anything.
    assert_eq!(named, ["link_1", "link_2", "link_3", "link_4", "link_5", "link_6"], "{err}");
    for link in named {
        let at = text.find(&format!("<link name=\"{link}\"/>"));
        assert!(at.is_some(), "`{link}` is written with an <inertial>");
    }
    assert!(!err.contains("base_link"), "the base does not move: {err}");
}

#[test]
fn dynamics_prints_tau_g_and_m() {
    let o = dhgen(&["dynamics", "tests/robots_extra/inertial_arm.toml", "--q", "0.3,0.5", "--qd", "1,0", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let robot = dhgen::Robot::from_file(root().join("tests/robots_extra/inertial_arm.toml")).unwrap();
    let d = dhgen::dynamics::Dynamics::new(&robot, &robot.defaults()).unwrap();
    let tau = d.inverse_dynamics(&[0.3, 0.5], &[1.0, 0.0], &[0.0, 0.0]);
    let got: Vec<f64> = v["tau"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    assert!(got.iter().zip(&tau).all(|(a, b)| (a - b).abs() < 1e-12), "{got:?} vs {tau:?}");
    assert_eq!(v["mass_matrix"].as_array().unwrap().len(), 2);
    let o = dhgen(&["dynamics", "robots/stanford.toml", "--q", "0,0,0,0,0,0"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("no inertial data"), "{}", stderr(&o));
}

/// Inertial data as it is measured and published (#39): the PUMA 560's of Armstrong, Khatib and
/// Burdick, whose links 1 and 3 break the triangle inequality, loads with a located warning for
/// each (the joint, the principal moments, how far off), and `dynamics` gives the oracle's τ of
/// that data, not of a corrected one.
#[test]
fn measured_inertias_load_with_a_warning() {
    let file = "tests/robots_extra/puma560_measured.toml";
    let (q, qd, qdd) =
        ([0.1, -0.7, 0.4, 0.2, 0.9, -0.3], [0.5, -0.2, 0.3, 1.0, -0.4, 0.6], [0.2, 0.1, -0.3, 0.4, 0.0, 0.5]);
    let list = |x: &[f64]| x.iter().map(f64::to_string).collect::<Vec<_>>().join(",");
    let o = dhgen(&["dynamics", file, "--q", &list(&q), "--qd", &list(&qd), "--qdd", &list(&qdd), "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(!err.contains("error"), "{err}");
    assert_eq!(err.matches("breaks the triangle inequality").count(), 2, "{err}");
    insta::assert_snapshot!("measured_inertias", err);
    let robot = dhgen::Robot::from_file(root().join(file)).unwrap();
    assert_eq!(robot.warnings().len(), 2);
    let d = dhgen::dynamics::Dynamics::new(&robot, &robot.defaults()).unwrap();
    let tau = d.inverse_dynamics(&q, &qd, &qdd);
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let got: Vec<f64> = v["tau"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    assert!(got.iter().zip(&tau).all(|(a, b)| (a - b).abs() < 1e-9 * (1.0 + b.abs())), "{got:?} vs {tau:?}");
    // The data as given: link 1's rotor inertia about y only, not robots/puma560.toml's
    // physical stand-in, whose Izz of link 3 (0.02, not 0.0125) changes τ.
    let physical = dhgen::Robot::from_file(root().join("robots/puma560.toml")).unwrap();
    let other =
        dhgen::dynamics::Dynamics::new(&physical, &physical.defaults()).unwrap().inverse_dynamics(&q, &qd, &qdd);
    assert!(other.iter().zip(&tau).any(|(a, b)| (a - b).abs() > 1e-6), "{other:?} vs {tau:?}");
    // The derivatives of τ (from the symbolic model) against central differences of the oracle.
    let h = 1e-6;
    for (key, which) in [("d_tau_dq", 0), ("d_tau_dqd", 1)] {
        let rows = v[key].as_array().unwrap_or_else(|| panic!("{key} in {v}"));
        assert_eq!(rows.len(), 6);
        for j in 0..6 {
            let at = |by: f64| {
                let (mut q, mut qd) = (q, qd);
                if which == 0 {
                    q[j] += by
                } else {
                    qd[j] += by
                }
                d.inverse_dynamics(&q, &qd, &qdd)
            };
            let (up, down) = (at(h), at(-h));
            for i in 0..6 {
                let want = (up[i] - down[i]) / (2.0 * h);
                let got = rows[i][j].as_f64().unwrap();
                assert!((got - want).abs() < 1e-5 * (1.0 + want.abs()), "{key}[{i}][{j}] = {got} vs {want}");
            }
        }
    }
    // C(q, q̇) q̇: the oracle's Coriolis torques without the friction (their even part in q̇).
    let c = v["coriolis_matrix"].as_array().unwrap();
    let zero = [0.0; 6];
    let (up, down, g) = (
        d.inverse_dynamics(&q, &qd, &zero),
        d.inverse_dynamics(&q, &qd.map(|x| -x), &zero),
        d.inverse_dynamics(&q, &zero, &zero),
    );
    for i in 0..6 {
        let cqd: f64 = (0..6).map(|j| c[i][j].as_f64().unwrap() * qd[j]).sum();
        let want = (up[i] + down[i]) / 2.0 - g[i];
        assert!((cqd - want).abs() < 1e-9 * (1.0 + want.abs()), "(C qd)[{i}] = {cqd} vs {want}");
    }
    // The forward dynamics (`--tau`, the articulated-body algorithm) give back the accelerations.
    let o = dhgen(&["dynamics", file, "--q", &list(&q), "--qd", &list(&qd), "--tau", &list(&tau), "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let got: Vec<f64> = v["qdd"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    assert!(got.iter().zip(&qdd).all(|(a, b)| (a - b).abs() < 1e-9), "{got:?} vs {qdd:?}");
    // And its derivatives, against central differences of the oracle's articulated-body algorithm.
    for (key, which) in [("d_qdd_dq", 0), ("d_qdd_dqd", 1), ("d_qdd_dtau", 2)] {
        let rows = v[key].as_array().unwrap_or_else(|| panic!("{key} in {v}"));
        assert_eq!(rows.len(), 6);
        for j in 0..6 {
            let at = |by: f64| {
                let (mut q, mut qd, mut tau) = (q, qd, tau.clone());
                [&mut q[..], &mut qd[..], &mut tau[..]][which][j] += by;
                d.forward_dynamics(&q, &qd, &tau)
            };
            let (up, down) = (at(h), at(-h));
            for i in 0..6 {
                let want = (up[i] - down[i]) / (2.0 * h);
                let got = rows[i][j].as_f64().unwrap();
                assert!((got - want).abs() < 1e-5 * (1.0 + want.abs()), "{key}[{i}][{j}] = {got} vs {want}");
            }
        }
    }
    let o = dhgen(&["dynamics", file, "--q", &list(&q), "--qdd", &list(&qdd), "--tau", &list(&tau)]);
    assert_eq!(o.status.code(), Some(2), "--qdd and --tau: one or the other");
}

/// `report --pdf` builds in a directory of its own: beside the `.tex` only the PDF appears (no
/// `.aux`, no `.log`). Without pdflatex on the PATH, it says how to install it.
#[test]
fn report_pdf_leaves_only_the_pdf() {
    let dir = temp_dir("pdf");
    let robot = root().join("robots/rh5ah55.toml");
    let o = Command::new(env!("CARGO_BIN_EXE_dhgen"))
        .args(["report", robot.to_str().unwrap(), "-o", "r.tex", "--pdf"])
        .current_dir(&dir)
        .output()
        .expect("dhgen runs");
    let mut files: Vec<String> =
        std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    files.sort();
    let has_pdflatex = Command::new("pdflatex").arg("--version").output().is_ok_and(|o| o.status.success());
    if has_pdflatex {
        assert!(o.status.success(), "{}", stderr(&o));
        assert_eq!(files, ["r.pdf", "r.tex"]);
    } else {
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        assert!(stderr(&o).contains("pdflatex is not on the PATH"), "{}", stderr(&o));
        assert_eq!(files, ["r.tex"]);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// A 4-joint arm given a pose whose rotation it cannot take at that position (the AL5D's pose
/// moved 1 cm sideways): the position reached, the nearest rotation, the residual in JSON and
/// in the text; a pose it reaches: the residual of rounding. A PUMA pose pasted with 4 decimals
/// (its rotation 1e-4 off orthonormal): projected, said so, and solved.
#[test]
fn ik_of_a_four_joint_arm_reports_its_residual_and_rounded_rotations_are_projected() {
    let file = "tests/urdf/al5d.urdf";
    let mut m = json_matrix(&run_json(&["fk", file, "--q", "0.3,0.4,0.5,-0.6", "--json"]));
    let v = run_json(&["ik", file, "--pose", &pose_arg(&m, 12), "--json"]);
    assert_eq!(json_solutions(&v, 4).len(), 2, "{v}");
    let (p, o) = (v["residual"]["position"].as_f64().unwrap(), v["residual"]["orientation"].as_f64().unwrap());
    assert!(p < 1e-12 && o < 1e-12, "{v}");
    m[1][3] += 0.01;
    let v = run_json(&["ik", file, "--pose", &pose_arg(&m, 12), "--json"]);
    assert_eq!(json_solutions(&v, 4).len(), 2, "{v}");
    let (p, o) = (v["residual"]["position"].as_f64().unwrap(), v["residual"]["orientation"].as_f64().unwrap());
    assert!(p < 1e-9 && o > 1e-3 && o < 0.2, "{v}");
    let text = stdout(&dhgen(&["ik", file, "--pose", &pose_arg(&m, 12)]));
    assert!(
        text.contains("  residual: position ") && text.contains("the rotation as nearly as the joints allow"),
        "{text}"
    );
    m[2][3] += 5.0;
    let text = stdout(&dhgen(&["ik", file, "--pose", &pose_arg(&m, 12)]));
    assert!(text.contains("0 solutions\n  the position is out of reach"), "{text}");
    // Rounded to 4 decimals.
    let m = json_matrix(&run_json(&["fk", "robots/puma560.toml", "--q", "0.3,0.5,-0.4,0.2,0.7,-0.1", "--json"]));
    let rounded = m.map(|row| row.map(|x| (x * 1e4).round() / 1e4));
    let o = dhgen(&["ik", "robots/puma560.toml", "--pose", &pose_arg(&rounded, 12)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(!text.contains(": 0 solutions") && text.contains("projected onto the nearest rotation"), "{text}");
}

/// `dhgen ik --position`, `--direction`, `--yaw` (issue #36): the PUMA's tool position from the
/// plain product, its wrist given; its position and tool axis; the SCARA's position and yaw;
/// each JSON solution checked against `dhgen fk`, and the original q among them.
#[test]
fn ik_tasks_reach_the_position_the_direction_and_the_yaw() {
    let q = [0.3, -0.5, 0.4, 0.7, 0.6, -0.2];
    let qs = q.map(|x| x.to_string()).join(",");
    let fk = run_json(&["fk", "robots/puma560.toml", "--q", &qs, "--json"]);
    let m = |i: usize, j: usize| fk["matrix"][i][j].as_f64().expect("a number");
    let position = format!("{},{},{}", m(0, 3), m(1, 3), m(2, 3));
    let z = format!("{},{},{}", m(0, 2), m(1, 2), m(2, 2));
    let check = |out: &serde_json::Value, task: &str, at: &dyn Fn(&[f64]) -> bool| {
        assert_eq!(out["task"], task, "{out}");
        let sols = out["solutions"].as_array().expect("solutions");
        assert!(!sols.is_empty(), "{out}");
        let found: Vec<Vec<f64>> =
            sols.iter().map(|s| s.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()).collect();
        assert!(found.iter().any(|s| s.iter().zip(&q).all(|(a, b)| (a - b).abs() < 1e-6)), "{out}");
        for s in &found {
            assert!(at(s), "{s:?} is off the task");
        }
    };
    let on = |s: &[f64], cols: &[usize]| {
        let qs = s.iter().map(|x| x.to_string()).collect::<Vec<_>>().join(",");
        let f = run_json(&["fk", "robots/puma560.toml", "--q", &qs, "--json"]);
        cols.iter().all(|&c| (0..3).all(|i| (f["matrix"][i][c].as_f64().unwrap() - m(i, c)).abs() < 1e-9))
    };
    let out = run_json(&[
        "ik",
        "robots/puma560.toml",
        "--position",
        &position,
        "--free",
        "q4=0.7",
        "--free",
        "q5=0.6",
        "--free",
        "q6=-0.2",
        "--json",
    ]);
    check(&out, "position", &|s| on(s, &[3]));
    let out = run_json(&[
        "ik",
        "robots/puma560.toml",
        "--position",
        &position,
        "--direction",
        &z,
        "--free",
        "q6=-0.2",
        "--json",
    ]);
    check(&out, "position_direction", &|s| on(s, &[2, 3]));
    // The wrong count of free joints is refused, and says how many.
    let o = dhgen(&["ik", "robots/puma560.toml", "--position", &position, "--free", "q6=0", "--json"]);
    assert_eq!(o.status.code(), Some(2), "{}", stdout(&o));
    assert!(stderr(&o).contains("leaves 3 of the 6 joints"), "{}", stderr(&o));
    // --yaw needs --position; --axis names an axis.
    let o = dhgen(&["ik", "robots/rh5ah55.toml", "--yaw", "0.3"]);
    assert_eq!(o.status.code(), Some(2));
    let o = dhgen(&["ik", "robots/puma560.toml", "--direction", "0,0,1", "--axis", "w"]);
    assert!(stderr(&o).contains("unknown axis `w`"), "{}", stderr(&o));
    let o = dhgen(&["ik", "robots/puma560.toml", "--direction", "0,0,0"]);
    assert!(stderr(&o).contains("length zero"), "{}", stderr(&o));
    // The SCARA: its position and the turn of its gripper about the vertical.
    let (p, yaw) = {
        let f = run_json(&["fk", "robots/rh5ah55.toml", "--q", "0.4,1.1,-0.2,-0.7", "--json"]);
        let m = |i: usize, j: usize| f["matrix"][i][j].as_f64().unwrap();
        (format!("{},{},{}", m(0, 3), m(1, 3), m(2, 3)), m(1, 0).atan2(m(0, 0)))
    };
    let out = run_json(&["ik", "robots/rh5ah55.toml", "--position", &p, "--yaw", &yaw.to_string(), "--json"]);
    assert_eq!(out["task"], "position_yaw");
    let sols = out["solutions"].as_array().expect("solutions");
    let hit = sols.iter().any(|s| {
        s.as_array().unwrap().iter().zip([0.4, 1.1, -0.2, -0.7]).all(|(a, b)| (a.as_f64().unwrap() - b).abs() < 1e-6)
    });
    assert!(hit, "{out}");
}
