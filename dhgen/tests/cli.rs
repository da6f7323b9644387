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
    insta::assert_snapshot!("main_job", out);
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
    assert_eq!(names[..5], ["fk", "fk_with", "fk_all", "jacobian", "jacobian_end"]);
    assert!(names.contains(&"ik_with") && names.contains(&"ik_sincos_roots"), "{names:?}");
    assert_eq!(functions[0]["calls"], serde_json::json!(["fk_with"]));
    let fk = &functions[1];
    assert_eq!(fk["sin_cos"], 6);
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
