//! Generates, through `dhgen::Builder`, each set with its index:
//! - the modules of the random chains (`src/chains.rs`) into `$OUT_DIR/chains`, with their
//!   helpers in one shared `support.rs` (`Builder::shared_support`): the long-chain tests and
//!   the scaling curve use them;
//! - the PUMA 560 with `q6` in `[-6.5, 6.5]` into `$OUT_DIR/wide`: the generated `ik` lists
//!   every turn of a joint inside its limits;
//! - the modules of every robot of `robots/` with the library's trigonometry
//!   (`Trig::Library`) into `$OUT_DIR/library`: `tests/trig.rs` checks them against the default
//!   modules of `generated/` (the module's own `sin_cos`) and the oracle;
//! - the Panda with 59 points over its links into `$OUT_DIR/spheres` (and in `f32` into
//!   `$OUT_DIR/spheres_single`): `benches/batch.rs` times its `points_many`, `tests/batch.rs`
//!   checks it;
//! - the same robots in `f32` into `$OUT_DIR/single`, without their dynamic model:
//!   `tests/batch.rs` checks their batch functions (eight lanes of `f32`) against the oracle,
//!   and `benches/batch.rs` times them; the PUMA 560 and the SCARA in `f32` with their dynamic
//!   model into `$OUT_DIR/single_dynamics`, for `tests/batch.rs`'s dynamics batches;
//!
//! - the URDF fixtures of `robots/urdf/` and `tests/urdf/kr6r900.urdf`, from `base_link` to
//!   `tool0`, into `$OUT_DIR/urdf`: `tests/urdf.rs` checks them against the `k` crate;
//! - the arms with fewer than six joints of `tests/urdf/` (`al5d`, `px100`, `px150`, `so100`)
//!   into `$OUT_DIR/few`: `tests/ik_few.rs` checks their full-pose `ik`;
//! - the 7R arms of `robots_extra/` (`baxter.toml`, `gen3.toml`) into `$OUT_DIR/seven`:
//!   `tests/ik_seven.rs` checks their generated `ik_free` and `ik`;
//! - robots with inertial data beyond `robots/` (`robots_extra/inertial_arm.toml` and `rx90.toml`, and
//!   `urdf/tree.urdf` to `left_finger`) into `$OUT_DIR/dynamics`: `tests/dynamics.rs` checks
//!   their dynamic model against the numeric oracle;
//!
//! and, for the const-table peer of `peers/mod.rs` (`benches/fk.rs`, checked by `tests/peers.rs`),
//! `$OUT_DIR/const_tables.rs`: every robot's DH table evaluated at its default parameters, as a
//! `const` (kind, `a`, `sin α`, `cos α`, `d`, θ offset a row, `[base]` and `[tool]` as matrices).
//!
//! The sets that test no batch function leave the batch functions out (`batch(false)`): they are
//! most of each module's code, and of the build's time.

use std::path::PathBuf;

include!("src/chains.rs");

use std::fmt::Write as _;

fn main() {
    println!("cargo:rerun-if-changed=src/chains.rs");
    println!("cargo:rerun-if-changed=../robots");
    let out = PathBuf::from(std::env::var_os("OUT_DIR").expect("a build script has OUT_DIR"));
    let dir = out.join("chains");
    std::fs::create_dir_all(&dir).expect("OUT_DIR is writable");
    let chains: Vec<PathBuf> = CHAINS
        .into_iter()
        .map(|(n, general)| {
            let path = dir.join(format!("{}.toml", chain_name(n, general)));
            write(&path, &chain(n, general));
            path
        })
        .collect();
    compile_set(dhgen::Builder::new().shared_support(true), &out, "chains", &chains);

    let mut robots: Vec<PathBuf> = std::fs::read_dir("../robots")
        .expect("robots/ exists")
        .map(|e| e.expect("readable entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    robots.sort();
    for path in &robots {
        println!("cargo:rerun-if-changed={}", path.display());
    }
    // Without their dynamic model (the library's trigonometry is what this set tests, and the
    // dynamics read no sine the kinematics do not): most of a module with inertial data, and of
    // the build's time.
    compile_set(
        dhgen::Builder::new().trig(dhgen::emit::rust::Trig::Library).batch(false).dynamics(false),
        &out,
        "library",
        &robots,
    );
    // In `f32` the dynamic model (most of a module with inertial data, and of the build's time)
    // of two robots only: the 6R arm and the SCARA.
    compile_set(dhgen::Builder::new().f32(true).dynamics(false), &out, "single", &robots);
    let two: Vec<PathBuf> =
        ["puma560", "rh5ah55"].iter().map(|n| PathBuf::from(format!("../robots/{n}.toml"))).collect();
    compile_set(dhgen::Builder::new().f32(true).ik(false), &out, "single_dynamics", &two);

    // The PUMA 560 with a wrist that turns more than once (q6 in [-6.5, 6.5]): `tests/ik.rs`
    // checks that the generated `ik` lists every turn inside the limits.
    let dir = out.join("wide");
    std::fs::create_dir_all(&dir).expect("OUT_DIR is writable");
    let puma = std::fs::read_to_string("../robots/puma560.toml").expect("robots/puma560.toml");
    let last = puma.rfind("[[joints]]\n").expect("joints") + "[[joints]]\n".len();
    let wide = format!("{}limits = [-6.5, 6.5]\n{}", &puma[..last], &puma[last..]).replacen(
        "name = \"puma560\"",
        "name = \"puma560_wide\"",
        1,
    );
    let path = dir.join("puma560_wide.toml");
    write(&path, &wide);
    // And a Cartesian gantry with a spherical wrist, every joint limited: its closed form solves
    // the strokes first, each outside the main loop, so a stroke out of its limits ends the
    // whole solve (`tests/ik.rs`).
    compile_set(
        dhgen::Builder::new().batch(false).dynamics(false),
        &out,
        "wide",
        &[path, PathBuf::from("robots_extra/gantry.toml")],
    );
    write(&out.join("const_tables.rs"), &const_tables(&robots));

    // The URDF fixtures, each read from base_link to tool0: `tests/urdf.rs` checks the
    // generated modules against the `k` crate's reading of the same files.
    println!("cargo:rerun-if-changed=urdf");
    let mut urdfs: Vec<PathBuf> = std::fs::read_dir("../robots/urdf")
        .expect("robots/urdf exists")
        .map(|e| e.expect("readable entry").path())
        .chain([PathBuf::from("urdf/kr6r900.urdf")])
        .collect();
    urdfs.sort();
    // Their kinematics (their <inertial>s are the held-out check's, read by the interpreter).
    compile_set(dhgen::Builder::new().tip("tool0").batch(false).dynamics(false), &out, "urdf", &urdfs);
    // Arms with fewer than six joints, from their vendors' URDFs: `tests/ik_few.rs` checks their
    // full-pose `ik` (the position reached, the nearest rotation) against the `k` crate.
    let few: Vec<PathBuf> =
        ["al5d", "px100", "px150", "so100"].iter().map(|n| PathBuf::from(format!("urdf/{n}.urdf"))).collect();
    compile_set(dhgen::Builder::new().tip("tool0").batch(false).dynamics(false), &out, "few", &few);

    // Robots with inertial data beyond robots/ (a prismatic joint, friction, a URDF's
    // <inertial>s): `tests/dynamics.rs` checks their generated dynamics against the oracle.
    println!("cargo:rerun-if-changed=robots_extra");
    let extra = [
        PathBuf::from("robots_extra/inertial_arm.toml"),
        PathBuf::from("robots_extra/rx90.toml"),
        PathBuf::from("urdf/tree.urdf"),
    ];
    compile_set(dhgen::Builder::new().tip("left_finger").batch(false), &out, "dynamics", &extra);

    // The 7R arms of robots_extra (#36): a Baxter-type arm (no closed form with any joint given:
    // the elimination of the six others, `ik_free`) and a Kinova Gen3 from its published DH
    // table: `tests/ik_seven.rs`, `tests/alloc.rs` and `benches/ik.rs` use them.
    let seven = [PathBuf::from("robots_extra/baxter.toml"), PathBuf::from("robots_extra/gen3.toml")];
    compile_set(dhgen::Builder::new().batch(false).dynamics(false), &out, "seven", &seven);

    // The Panda with 59 points (VAMP's count of collision spheres): its `tcp` and 58 spread over
    // its seven links. `benches/batch.rs` times its `points_many`, `tests/batch.rs` checks it.
    let dir = out.join("spheres");
    std::fs::create_dir_all(&dir).expect("OUT_DIR is writable");
    let panda = std::fs::read_to_string("../robots/panda.toml").expect("robots/panda.toml");
    let mut spheres = panda.replacen("name = \"panda\"", "name = \"panda_spheres\"", 1);
    for k in 0..58 {
        let (link, j) = (1 + k * 7 / 58, k % 9);
        let xyz = [0.01 * j as f64 - 0.04, 0.02 * ((3 * j) % 5) as f64 - 0.04, 0.03 * j as f64 - 0.12];
        write!(
            spheres,
            "\n[[points]]\nname = \"s{k}\"\nframe = {link}\nposition = [{:?}, {:?}, {:?}]\nin = [0]\n",
            xyz[0], xyz[1], xyz[2]
        )
        .expect("a String takes text");
    }
    let path = dir.join("panda_spheres.toml");
    write(&path, &spheres);
    compile_set(dhgen::Builder::new().ik(false).dynamics(false), &out, "spheres", std::slice::from_ref(&path));
    compile_set(dhgen::Builder::new().ik(false).dynamics(false).f32(true), &out, "spheres_single", &[path]);
}

/// The `const` tables of the robot files `paths` at their default parameters, in the types of
/// `peers/mod.rs` (the file is included in its `tables` module): `pub mod <robot>` with
/// `TABLE: ConstTable<DOF>`, and `ALL`, each name with `fk_const` on its table over a slice.
fn const_tables(paths: &[PathBuf]) -> String {
    use dhgen::robot::{Convention, FrameRef, JointKind, Pose, Robot};
    use std::fmt::Write;
    type M4 = [[f64; 4]; 4];
    // `{:?}` writes the shortest decimal that reads back as the same f64, always a float literal.
    fn matrix(m: &M4) -> String {
        let rows: Vec<String> = m.iter().map(|r| format!("[{:?}, {:?}, {:?}, {:?}]", r[0], r[1], r[2], r[3])).collect();
        format!("[{}]", rows.join(", "))
    }
    fn pose(robot: &Robot, p: &Pose, params: &[f64]) -> M4 {
        let scope = robot.scope();
        let v = |f| scope.value(f, params).unwrap_or_else(|d| panic!("{}", robot.error(d)));
        match p {
            Pose::Matrix(m) => {
                let mut out = [[0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0]];
                for (i, row) in m.iter().enumerate() {
                    for (j, x) in row.iter().enumerate() {
                        out[i][j] = v(x);
                    }
                }
                out
            }
            Pose::XyzRpy { xyz, rpy } => {
                let m =
                    dhgen::numeric::xyz_rpy([v(&xyz[0]), v(&xyz[1]), v(&xyz[2])], [v(&rpy[0]), v(&rpy[1]), v(&rpy[2])]);
                std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)]))
            }
        }
    }
    let option = |m: Option<M4>| m.map_or_else(|| "None".to_owned(), |m| format!("Some({})", matrix(&m)));
    let mut s = String::from("// @generated by tests/build.rs from robots/*.toml, at the default parameters.\n\n");
    let mut all = String::new();
    for path in paths {
        let robot = Robot::from_file(path).unwrap_or_else(|e| panic!("{e}"));
        let params = robot.defaults();
        let scope = robot.scope();
        let v = |f| scope.value(f, &params).unwrap_or_else(|d| panic!("{}", robot.error(d)));
        let convention = match robot.convention {
            Convention::Modified => "Modified",
            Convention::Standard => "Standard",
        };
        let mut rows = String::new();
        for j in &robot.joints {
            let kind = match j.kind {
                JointKind::Revolute => "Revolute",
                JointKind::Prismatic => "Prismatic",
            };
            let (sa, ca) = v(&j.alpha).sin_cos();
            let (a, d, theta) = (v(&j.a), v(&j.d), v(&j.theta));
            writeln!(
                rows,
                "            super::super::Row {{ kind: dhgen::robot::JointKind::{kind}, a: {a:?}, sa: {sa:?}, ca: {ca:?}, d: {d:?}, theta: {theta:?} }},"
            )
            .expect("a String takes writes");
        }
        let tool = robot.frame("tool").map(|f| {
            assert_eq!(f.parent, FrameRef::Link(robot.dof()), "the tool is fixed to the last link");
            pose(&robot, &f.pose, &params)
        });
        let base = robot.base.as_ref().map(|b| pose(&robot, b, &params));
        let (name, n) = (&robot.name, robot.dof());
        writeln!(
            s,
            "/// `{name}` ({path}) at its default parameters.\npub mod {name} {{\n    pub const TABLE: super::super::ConstTable<{n}> = super::super::ConstTable {{\n        convention: dhgen::robot::Convention::{convention},\n        rows: [\n{rows}        ],\n        base: {},\n        tool: {},\n    }};\n}}\n",
            option(base),
            option(tool),
            path = path.display(),
        )
        .expect("a String takes writes");
        writeln!(
            all,
            "    (\"{name}\", |q| super::fk_const(&{name}::TABLE, q.try_into().expect(\"one value per joint\"))),"
        )
        .expect("a String takes writes");
    }
    writeln!(s, "/// Each robot's name, with `fk_const` on its table (panics on a slice of the wrong length).\npub static ALL: &[(&str, super::FkConst)] = &[\n{all}];").expect("a String takes writes");
    s
}

/// Compiles the robot files `paths` with `builder` into `$OUT_DIR/<set>`, with their index, and
/// writes `$OUT_DIR/<set>_mod.rs`, which declares that index as `pub mod <set>`.
fn compile_set(builder: &mut dhgen::Builder, out: &std::path::Path, set: &str, paths: &[PathBuf]) {
    let dir = out.join(set);
    std::fs::create_dir_all(&dir).expect("OUT_DIR is writable");
    for path in paths {
        builder.robot(path);
    }
    builder.out_dir(&dir).include_file("index.rs").compile().unwrap_or_else(|e| panic!("{e}"));
    write(&out.join(format!("{set}_mod.rs")), &format!("#[path = {:?}]\npub mod {set};\n", dir.join("index.rs")));
}

fn write(path: &std::path::Path, text: &str) {
    if std::fs::read_to_string(path).ok().as_deref() != Some(text) {
        std::fs::write(path, text).expect("OUT_DIR is writable");
    }
}
