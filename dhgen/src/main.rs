//! The `dhgen` command-line tool. Every command is a thin layer over the library.

// `print!` and `println!` to stdout, where a closed pipe (`dhgen show robot.toml | head`) ends
// the program quietly rather than panicking as the standard macros do.
macro_rules! print {
    ($($t:tt)*) => {
        $crate::write_stdout(format_args!($($t)*))
    };
}
macro_rules! println {
    () => {
        print!("\n")
    };
    ($($t:tt)*) => {{
        print!($($t)*);
        print!("\n");
    }};
}

/// Writes to stdout: a closed pipe exits with success, any other error with failure.
fn write_stdout(args: std::fmt::Arguments<'_>) {
    use std::io::Write as _;
    if let Err(e) = std::io::stdout().lock().write_fmt(args) {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(0);
        }
        eprintln!("error: cannot write to stdout: {e}");
        std::process::exit(1);
    }
}

use clap::{Parser, Subcommand};
use dhgen::emit::text;
use dhgen::output::OutputFile;
use dhgen::robot::{Formula, FrameRef};
use dhgen::urdf::UrdfOptions;
use dhgen::{Builder, Error, Model, Robot, Settings, Trig};
use std::path::PathBuf;
use std::process::ExitCode;

#[path = "cli/ik.rs"]
mod ik_command;
use ik_command::{IkTarget, TaskArgs, ik};

/// Exact symbolic kinematics from Denavit-Hartenberg tables, and fast generated Rust.
///
/// With no command, runs the main job on the embedded default robot (the seed's Mitsubishi
/// RH-5AH55 SCARA): its DH table, every T(i-1,i), the simplified T04 and T04 at its seven
/// configurations.
#[derive(Parser)]
#[command(name = "dhgen", version, about, long_about)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    #[command(flatten)]
    urdf: UrdfArgs,
}

/// How a URDF robot file is read (`dhgen::urdf::UrdfOptions`); a TOML robot file takes none.
#[derive(clap::Args)]
struct UrdfArgs {
    /// URDF input: the chain's base link (default: the root link).
    #[arg(long, global = true, value_name = "LINK")]
    base: Option<String>,
    /// URDF input: the chain's tip link (default: the only leaf under the base, or `tool0` among several).
    #[arg(long, global = true, value_name = "LINK")]
    tip: Option<String>,
    /// URDF input: rpy angles and axis components within TOL of a multiple of pi/4, pi/6 or pi/12 (of
    /// 0, +-1, +-sqrt(2)/2, +-1/2, +-sqrt(3)/2), or within the rounding of their digits written
    /// with 4 or more significant digits (1.5708 is pi/2), are taken as exactly that [default:
    /// 1e-6; 0: keep every value]. On a robot file, 0 keeps its numbers as written (its angles
    /// are otherwise exact by their digits alone).
    #[arg(long, global = true, value_name = "TOL")]
    snap: Option<String>,
    /// URDF input: the convention of the DH table dhgen derives from it [default: modified].
    #[arg(long, global = true, value_name = "CONVENTION", value_parser = ["modified", "standard"])]
    convention: Option<String>,
    /// URDF input: DH lengths (a, d) at most TOL metres long are taken as 0, each listed (a
    /// sub-millimetre offset can keep three axes from meeting, and the closed form away: `show`
    /// says which) [default: 0, none].
    #[arg(long, global = true, value_name = "TOL")]
    snap_length: Option<String>,
}

impl UrdfArgs {
    /// The options, and whether any was given.
    fn options(&self) -> Result<(UrdfOptions, bool), Failure> {
        let mut o = UrdfOptions::new();
        let given = [
            ("base", &self.base),
            ("tip", &self.tip),
            ("snap", &self.snap),
            ("convention", &self.convention),
            ("snap_length", &self.snap_length),
        ];
        for (name, value) in given {
            if let Some(v) = value {
                o = o
                    .with_named(name, v)
                    .map_err(|e| arg_error(format!("--{}: {e}", name.replace('_', "-")), e.help()))?;
            }
        }
        // `--snap` reads robot files too (0: every number as written); the others only URDFs.
        Ok((o, given.iter().any(|(name, v)| *name != "snap" && v.is_some())))
    }
}

/// A robot file as the command line names it, and how to read it when it is a URDF.
struct RobotInput {
    path: PathBuf,
    urdf: UrdfOptions,
    /// Whether a URDF option other than `--snap` was given (refused for a TOML file, where it
    /// means nothing).
    urdf_given: bool,
}

impl RobotInput {
    fn robot(&self) -> Result<Robot, Failure> {
        if !Robot::is_urdf_path(&self.path) {
            if self.urdf_given {
                return Err(arg_error(
                    format!(
                        "--base, --tip, --snap-length and --convention read URDF files; {} is a robot file",
                        self.path.display()
                    ),
                    Some("a TOML robot file gives its chain and convention itself".into()),
                ));
            }
            if self.urdf.snap != UrdfOptions::new().snap && self.urdf.snap != 0.0 {
                return Err(arg_error(
                    format!("--snap {}: a robot file takes 0 only (every number as written)", self.urdf.snap),
                    Some("a robot file's angles are exact by their digits alone (-1.5708 is -pi/2); --snap 0 keeps them as written".into()),
                ));
            }
        }
        Ok(Robot::open(&self.path, &self.urdf)?)
    }
}

/// Where to evaluate: the joint values and the parameters.
#[derive(clap::Args)]
struct At {
    /// The joint values, comma-separated (numbers or expressions such as pi/2).
    #[arg(
        long,
        value_name = "V1,V2,...",
        allow_hyphen_values = true,
        conflicts_with = "config",
        required_unless_present = "config"
    )]
    q: Option<String>,
    /// A named configuration of the robot file, instead of --q.
    #[arg(long, value_name = "NAME")]
    config: Option<String>,
    /// Override a parameter's default value (repeatable).
    #[arg(long = "param", value_name = "NAME=VALUE", allow_hyphen_values = true)]
    params: Vec<String>,
}

#[derive(Subcommand)]
enum Command {
    /// Print the DH table and every symbolic transform, simplified.
    Show {
        /// The robot file (TOML).
        file: PathBuf,
    },
    /// Evaluate the simplified symbolic model at a joint vector.
    Fk {
        /// The robot file (TOML).
        file: PathBuf,
        #[command(flatten)]
        at: At,
        /// The frame to evaluate: a link index (0 = base; default: the last link) or a fixed
        /// frame's name.
        #[arg(long, value_name = "FRAME")]
        frame: Option<String>,
        /// Print JSON: {"robot", "frame", "q", "matrix"}.
        #[arg(long)]
        json: bool,
    },
    /// The position of a point of the robot file in a frame.
    Point {
        /// The robot file (TOML).
        file: PathBuf,
        /// The point's name.
        #[arg(long = "point", value_name = "NAME")]
        name: String,
        /// The frame to express it in (a link index, or a fixed frame's name).
        #[arg(long, value_name = "FRAME")]
        frame: String,
        #[command(flatten)]
        at: At,
        /// Print JSON: {"point", "frame", "position"}.
        #[arg(long)]
        json: bool,
    },
    /// Inverse kinematics: every joint vector that puts a frame at a pose (closed form where
    /// dhgen derives one, else numeric from --q0).
    Ik {
        /// The robot file (TOML).
        file: PathBuf,
        /// The target pose: 12 or 16 numbers, row-major (r11,r12,r13,px,r21,...,pz[,0,0,0,1]).
        #[arg(
            long,
            value_name = "R11,R12,R13,PX,...",
            allow_hyphen_values = true,
            conflicts_with = "config",
            required_unless_present_any = ["config", "position", "direction"]
        )]
        pose: Option<String>,
        /// A task instead of a pose: the frame's origin at this point (in the frame the pose
        /// would be given in). The joints it leaves free come from --free, else are searched
        /// from --q0.
        #[arg(long, value_name = "X,Y,Z", allow_hyphen_values = true, conflicts_with_all = ["pose", "config"])]
        position: Option<String>,
        /// A task: the frame's --axis along this direction (pointing; with --position, the
        /// roll about the axis left free).
        #[arg(
            long,
            value_name = "DX,DY,DZ",
            allow_hyphen_values = true,
            conflicts_with_all = ["pose", "config", "yaw"]
        )]
        direction: Option<String>,
        /// The frame's axis that --direction gives: x, y or z (default z).
        #[arg(long, value_name = "x|y|z", requires = "direction")]
        axis: Option<String>,
        /// With --position: the frame turned about the base's z by this angle (radians, or an
        /// expression such as pi/2) from its rotation at q = 0 (SCARAs, palletizers).
        #[arg(long, value_name = "ANGLE", allow_hyphen_values = true, requires = "position", conflicts_with_all = ["pose", "config"])]
        yaw: Option<String>,
        /// The pose of the frame at a named configuration, instead of --pose.
        #[arg(long, value_name = "NAME")]
        config: Option<String>,
        /// The frame whose pose is given, in frame 0 (default: the frame `fk` returns, in the
        /// world when the file has a [base]).
        #[arg(long, value_name = "FRAME")]
        frame: Option<String>,
        /// The seed of the numeric solver and the value of joints the pose leaves free
        /// (default: zeros).
        #[arg(long, value_name = "V1,V2,...", allow_hyphen_values = true)]
        q0: Option<String>,
        /// Override a parameter's default value (repeatable).
        #[arg(long = "param", value_name = "NAME=VALUE", allow_hyphen_values = true)]
        params: Vec<String>,
        /// A redundant arm's free joint at a value (repeatable): every branch of the closed
        /// form there. Without it the free joints are searched outward from --q0.
        #[arg(long = "free", value_name = "JOINT=VALUE", allow_hyphen_values = true)]
        free: Vec<String>,
        /// List the solutions that break the joint limits too.
        #[arg(long)]
        ignore_limits: bool,
        /// Print JSON: {"robot", "frame", "method", "free", "solutions", "branches", "outside_limits"}.
        #[arg(long)]
        json: bool,
    },
    /// Write the LaTeX derivation report of a robot.
    Report {
        /// The robot file (TOML).
        file: PathBuf,
        /// Where to write the report (default: standard output).
        #[arg(short = 'o', long = "output", value_name = "OUT.tex")]
        output: Option<PathBuf>,
        /// Also compile it with pdflatex (needs -o).
        #[arg(long)]
        pdf: bool,
        /// The language of the prose: en or fr (the seed's vocabulary: MGD, matrice de passage).
        #[arg(long, value_name = "LANG", default_value = "en")]
        lang: String,
    },
    /// Count the operations of every function of the robot's generated module (as `dhgen
    /// generate` writes it): add, sub, neg, mul, div, sqrt, each trigonometric call, mul_add and
    /// let temporaries.
    Stats {
        /// The robot file (TOML).
        file: PathBuf,
        /// Print JSON: {"robot", "functions": [{"name", counts..., "calls"}]}.
        #[arg(long)]
        json: bool,
    },
    /// The inverse dynamics at a state, from the robot file's inertial data (a plain numeric
    /// Newton-Euler, the oracle of the dynamic model): tau, the gravity torques g(q) and the
    /// mass matrix M(q).
    Dynamics {
        /// The robot file (TOML or URDF).
        file: PathBuf,
        #[command(flatten)]
        at: At,
        /// The joint velocities (default: zeros).
        #[arg(long, value_name = "V1,V2,...", allow_hyphen_values = true)]
        qd: Option<String>,
        /// The joint accelerations (default: zeros).
        #[arg(long, value_name = "V1,V2,...", allow_hyphen_values = true)]
        qdd: Option<String>,
        /// The joint torques (forces, for prismatic joints): the forward dynamics give the
        /// accelerations qdd they produce (the articulated-body algorithm), in place of --qdd.
        #[arg(long, value_name = "T1,T2,...", allow_hyphen_values = true, conflicts_with = "qdd")]
        tau: Option<String>,
        /// Print JSON: {"robot", "q", "qd", "qdd", "tau", "gravity", "mass_matrix", "d_tau_dq",
        /// "d_tau_dqd", "coriolis_matrix"} (with --tau, "qdd" is what the torques give, and the
        /// derivatives of the forward dynamics "d_qdd_dq", "d_qdd_dqd", "d_qdd_dtau" are added;
        /// the derivatives and C(q, qd) are rows by joint, from the symbolic model).
        #[arg(long)]
        json: bool,
    },
    /// Write the DH robot file (TOML) equivalent to a URDF's chain: the table on the common
    /// normals of the joint axes, [base] and [tool] so that fk is the tip link in the base link,
    /// one [[frames]] entry per link, and the values it took as exact.
    Dh {
        /// The URDF file.
        file: PathBuf,
        /// Where to write it (default: standard output).
        #[arg(short = 'o', long = "output", value_name = "OUT.toml")]
        output: Option<PathBuf>,
    },
    /// Write one Rust module per robot into a directory (as `dhgen::Builder` does, with the same
    /// settings).
    Generate {
        /// The robot files (TOML).
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// The directory that receives `<name>.rs` for each robot.
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
        /// Also write an index declaring the modules, beside them (e.g. generated/src/index.rs).
        #[arg(long, value_name = "FILE")]
        index: Option<PathBuf>,
        /// Also write the LaTeX report of each robot, `<DIR>/<name>.tex`.
        #[arg(long, value_name = "DIR")]
        reports: Option<PathBuf>,
        /// Write the helpers every module would hold (the trigonometric kernel, the IK's root
        /// solvers) once, to support.rs beside the modules, which import it from their parent
        /// (the index declares it).
        #[arg(long)]
        shared_support: bool,
        /// Write nothing; exit 1 if any file would change.
        #[arg(long)]
        check: bool,
        /// Name the module (and its file, NAME.rs) NAME, of one robot file only. By default a
        /// module is named by the robot file's `name`, or for a URDF by its <robot name="...">,
        /// lowercased, with `_` for each character an identifier cannot hold.
        #[arg(long, value_name = "NAME")]
        name: Option<String>,
        #[command(flatten)]
        settings: SettingsArgs,
    },
}

/// The settings of the generated modules (`dhgen::Settings`), one flag each. A flag alone means
/// `true` (`--f32` is `--f32=true`).
#[derive(clap::Args)]
struct SettingsArgs {
    /// f32 instead of f64.
    #[arg(long = "f32", value_name = "BOOL", num_args = 0..=1, require_equals = true, default_missing_value = "true", default_value_t = false, action = clap::ArgAction::Set)]
    f32: bool,
    /// Fold the parameters to the robot file's values: functions take only q, no Params.
    #[arg(long, value_name = "BOOL", num_args = 0..=1, require_equals = true, default_missing_value = "true", default_value_t = false, action = clap::ArgAction::Set)]
    fold_params: bool,
    /// no_std modules: the trigonometry that is not the module's own goes through the libm crate.
    #[arg(long, value_name = "BOOL", num_args = 0..=1, require_equals = true, default_missing_value = "true", default_value_t = false, action = clap::ArgAction::Set)]
    no_std: bool,
    /// How sines and cosines are computed: the module's own sin_cos (inline), or one call of the
    /// standard library (or libm) an angle (library).
    #[arg(long, value_name = "TRIG", value_enum, default_value_t = TrigArg::Inline)]
    trig: TrigArg,
    /// Also emit fk_matrix, returning a nalgebra::Matrix4.
    #[arg(long, value_name = "BOOL", num_args = 0..=1, require_equals = true, default_missing_value = "true", default_value_t = false, action = clap::ArgAction::Set)]
    nalgebra: bool,
    /// Emit fk_all (every link frame).
    #[arg(long, value_name = "BOOL", num_args = 0..=1, require_equals = true, default_missing_value = "true", default_value_t = true, action = clap::ArgAction::Set)]
    fk_all: bool,
    /// Emit the functions of the fixed frames and points.
    #[arg(long, value_name = "BOOL", num_args = 0..=1, require_equals = true, default_missing_value = "true", default_value_t = true, action = clap::ArgAction::Set)]
    frames: bool,
    /// Emit jacobian and jacobian_end.
    #[arg(long, value_name = "BOOL", num_args = 0..=1, require_equals = true, default_missing_value = "true", default_value_t = true, action = clap::ArgAction::Set)]
    jacobian: bool,
    /// Emit ik and ik_numeric (with jacobian_end, which they need).
    #[arg(long, value_name = "BOOL", num_args = 0..=1, require_equals = true, default_missing_value = "true", default_value_t = true, action = clap::ArgAction::Set)]
    ik: bool,
    /// Emit inverse_dynamics, gravity, coriolis, mass_matrix, forward_dynamics, coriolis_matrix
    /// and inverse_dynamics_derivatives (robots with inertial data).
    #[arg(long, value_name = "BOOL", num_args = 0..=1, require_equals = true, default_missing_value = "true", default_value_t = true, action = clap::ArgAction::Set)]
    dynamics: bool,
    /// Emit the batch functions (fk_many, fk_with_many, jacobian_many, points_many).
    #[arg(long, value_name = "BOOL", num_args = 0..=1, require_equals = true, default_missing_value = "true", default_value_t = true, action = clap::ArgAction::Set)]
    batch: bool,
}

/// `--trig`: `dhgen::Trig`.
#[derive(Clone, Copy, clap::ValueEnum)]
enum TrigArg {
    /// The module's own vectorizable sin_cos (f64).
    Inline,
    /// One call of the standard library's (or libm's) sin_cos an angle.
    Library,
}

impl SettingsArgs {
    fn settings(&self) -> Settings {
        let trig = match self.trig {
            TrigArg::Inline => Trig::Inline,
            TrigArg::Library => Trig::Library,
        };
        Settings::new()
            .with_f32(self.f32)
            .with_fold_params(self.fold_params)
            .with_no_std(self.no_std)
            .with_trig(trig)
            .with_nalgebra(self.nalgebra)
            .with_fk_all(self.fk_all)
            .with_frames(self.frames)
            .with_jacobian(self.jacobian)
            .with_ik(self.ik)
            .with_dynamics(self.dynamics)
            .with_batch(self.batch)
    }
}

/// Exit code of invalid input (as clap's usage errors).
const INPUT_ERROR: u8 = 2;

enum Failure {
    /// Already printed, or a message to print; exit 2.
    Input(String),
    /// `generate --check` found stale files.
    Stale,
}

impl From<Error> for Failure {
    fn from(e: Error) -> Self {
        Failure::Input(e.to_string())
    }
}

impl From<dhgen::Diagnostics> for Failure {
    fn from(d: dhgen::Diagnostics) -> Self {
        Failure::Input(d.to_string())
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = cli.urdf.options().and_then(|(urdf, urdf_given)| run(cli.command, urdf, urdf_given));
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Stale) => ExitCode::from(1),
        Err(Failure::Input(msg)) => {
            eprint!("{msg}");
            if !msg.ends_with('\n') {
                eprintln!();
            }
            ExitCode::from(INPUT_ERROR)
        }
    }
}

fn run(command: Option<Command>, urdf: UrdfOptions, urdf_given: bool) -> Result<(), Failure> {
    let input = |path: PathBuf| RobotInput { path, urdf: urdf.clone(), urdf_given };
    match command {
        None => main_job(),
        Some(Command::Show { file }) => show(&input(file)),
        Some(Command::Fk { file, at, frame, json }) => fk(&input(file), &at, frame.as_deref(), json),
        Some(Command::Point { file, name, frame, at, json }) => point(&input(file), &name, &frame, &at, json),
        Some(Command::Ik {
            file,
            pose,
            config,
            position,
            direction,
            axis,
            yaw,
            frame,
            q0,
            params,
            free,
            ignore_limits,
            json,
        }) => {
            let limits = if ignore_limits { dhgen::ik::Limits::Ignore } else { dhgen::ik::Limits::Keep };
            let task = TaskArgs {
                position: position.as_deref(),
                direction: direction.as_deref(),
                axis: axis.as_deref(),
                yaw: yaw.as_deref(),
            };
            let target = IkTarget { pose: pose.as_deref(), config: config.as_deref(), frame: frame.as_deref(), task };
            ik(&input(file), target, (q0.as_deref(), &free), &params, limits, json)
        }
        Some(Command::Report { file, output, pdf, lang }) => report(&input(file), output.as_ref(), pdf, &lang),
        Some(Command::Stats { file, json }) => stats(&input(file), json),
        Some(Command::Dh { file, output }) => dh(&file, output.as_ref(), &urdf),
        Some(Command::Dynamics { file, at, qd, qdd, tau, json }) => {
            dynamics(&input(file), &at, qd.as_deref(), Rates { qdd: qdd.as_deref(), tau: tau.as_deref() }, json)
        }
        Some(Command::Generate { files, out, index, reports, shared_support, check, name, settings }) => {
            let outputs = Outputs { index: index.as_ref(), reports: reports.as_ref(), shared_support };
            generate(&files, &out, outputs, check, settings.settings(), &urdf, name.as_deref())
        }
    }
}

fn load(file: &RobotInput) -> Result<Model, Failure> {
    let robot = file.robot()?;
    warn(&robot);
    Ok(Model::derive(&robot)?)
}

/// Prints the robot file's warnings to stderr, before any output.
fn warn(robot: &Robot) {
    let warnings = robot.render_warnings();
    if !warnings.is_empty() {
        eprintln!("{warnings}");
    }
}

fn main_job() -> Result<(), Failure> {
    let robot = Robot::from_toml(dhgen::DEFAULT_ROBOT_TOML, "robots/rh5ah55.toml (embedded)")?;
    warn(&robot);
    print!("{}", text::main_job(&Model::derive(&robot)?));
    Ok(())
}

fn show(file: &RobotInput) -> Result<(), Failure> {
    print!("{}", text::show(&load(file)?));
    Ok(())
}

fn arg_error(msg: String, help: Option<String>) -> Failure {
    let mut s = format!("error: {msg}\n");
    if let Some(h) = help {
        s.push_str(&format!("  = help: {h}\n"));
    }
    Failure::Input(s)
}

/// An unknown name given to an option: the message, and a hint (the nearest name, or the list).
fn unknown(option: &str, what: &str, name: &str, known: &[&str], when_none: String) -> Failure {
    let help = match dhgen::diag::suggest(name, known.iter().copied()) {
        Some(s) => format!("did you mean `{s}`?"),
        None if known.is_empty() => when_none,
        None => format!("the {what}s are: {}", known.join(", ")),
    };
    arg_error(format!("{option}: unknown {what} `{name}`"), Some(help))
}

/// Reads a command-line value: a number or an expression in the robot's parameters.
fn value(robot: &Robot, text: &str, params: &[f64], what: &str) -> Result<f64, Failure> {
    let f =
        Formula::parse(text.trim(), 0).map_err(|d| arg_error(format!("{what}: {} in `{text}`", d.message), d.help))?;
    robot.scope().value(&f, params).map_err(|d| arg_error(format!("{what}: {} in `{text}`", d.message), d.help))
}

/// The parameter values (defaults, then `--param` overrides) and the joint values (`--q` or
/// `--config`) of a command.
fn inputs(robot: &Robot, at: &At) -> Result<(Vec<f64>, Vec<f64>), Failure> {
    let params = parameters(robot, &at.params)?;
    let values = joint_values(robot, at.q.as_deref(), at.config.as_deref(), &params, "--q")?;
    Ok((values, params))
}

/// The parameter values: the defaults, then the `--param NAME=VALUE` overrides.
fn parameters(robot: &Robot, overrides: &[String]) -> Result<Vec<f64>, Failure> {
    let mut params = robot.defaults();
    for o in overrides {
        let Some((name, v)) = o.split_once('=') else {
            return Err(arg_error(format!("--param `{o}`: expected NAME=VALUE"), None));
        };
        let name = name.trim();
        let Some(k) = robot.param_index(name) else {
            let known: Vec<&str> = robot.params.iter().map(|p| p.name.as_str()).collect();
            return Err(unknown("--param", "parameter", name, &known, format!("{} has no parameters", robot.name)));
        };
        params[k] = value(robot, v, &[], &format!("--param {name}"))?;
    }
    Ok(params)
}

/// The joint values of `--q` (or of the option named `what`) or of `--config`.
fn joint_values(
    robot: &Robot,
    q: Option<&str>,
    config: Option<&str>,
    params: &[f64],
    what: &str,
) -> Result<Vec<f64>, Failure> {
    let values: Vec<f64> = match (q, config) {
        (Some(q), _) => {
            let items: Vec<&str> = q.split(',').collect();
            if items.len() != robot.dof() {
                return Err(arg_error(
                    format!("{what} has {} values, but {} has {} joints", items.len(), robot.name, robot.dof()),
                    Some(format!(
                        "give one value per joint: {}",
                        robot.joints.iter().map(|j| j.name.as_str()).collect::<Vec<_>>().join(",")
                    )),
                ));
            }
            items
                .iter()
                .enumerate()
                .map(|(i, t)| value(robot, t, params, &format!("{what}, joint {}", i + 1)))
                .collect::<Result<_, _>>()?
        }
        (None, Some(name)) => {
            let Some(c) = robot.configuration(name) else {
                let known: Vec<&str> = robot.configurations.iter().map(|c| c.name.as_str()).collect();
                let none = format!("{} defines no configurations", robot.name);
                return Err(unknown("--config", "configuration", name, &known, none));
            };
            let scope = robot.scope();
            c.values.iter().map(|f| scope.value(f, params)).collect::<Result<_, _>>().map_err(|d| robot.error(d))?
        }
        (None, None) => return Err(arg_error(format!("give {what} or --config"), None)),
    };
    Ok(values)
}

fn fk(file: &RobotInput, at: &At, frame: Option<&str>, json: bool) -> Result<(), Failure> {
    let model = load(file)?;
    let kin = model.kinematics();
    let robot = model.robot();
    let (values, params) = inputs(robot, at)?;
    // Without --frame: what the generated `fk` computes (base · T0n · tool).
    let (target, t) = match frame {
        None => (robot.end_frame(), model.fk().clone()),
        Some(f) => {
            let r = FrameRef::parse(f);
            if !robot.has_frame(&r) {
                return Err(unknown_frame(robot, f));
            }
            let t = kin.t0(&r).expect("the frame was checked");
            (r, t)
        }
    };
    let m = numeric_transform(kin, &t, &values, &params);
    if json {
        let out = serde_json::json!({
            "robot": robot.name,
            "frame": target.name(),
            "q": values,
            "matrix": m,
        });
        println!("{out}");
    } else {
        let from = if frame.is_none() && robot.base.is_some() { "world".into() } else { "0".to_string() };
        println!(
            "{} of {} at q = [{}]:",
            text::pair_name(&FrameRef::Named(from), &target),
            robot.name,
            values.iter().map(|x| text::format_number(*x)).collect::<Vec<_>>().join(", ")
        );
        print!("{}", text::numeric_text(&m, "  "));
    }
    Ok(())
}

fn stats(file: &RobotInput, json: bool) -> Result<(), Failure> {
    let model = load(file)?;
    let stats = dhgen::emit::stats::module_stats(&model);
    if json {
        let functions: Vec<serde_json::Value> = stats
            .iter()
            .map(|s| {
                let mut o = serde_json::Map::new();
                o.insert("name".into(), s.name.clone().into());
                for (name, n) in s.counts() {
                    o.insert(name.into(), n.into());
                }
                o.insert("calls".into(), s.calls.clone().into());
                o.into()
            })
            .collect();
        println!("{}", serde_json::json!({"robot": model.robot().name, "functions": functions}));
    } else {
        println!("Operations of the generated module of {} (dhgen generate, default options):", model.robot().name);
        print!("{}", dhgen::emit::stats::table(&stats));
        println!(
            "add/sub: binary + and -; neg: unary minus of a value; sin_cos counts as one call; trig: every \
             trigonometric call; temps: let temporaries; ops: every operation and call counted"
        );
    }
    Ok(())
}

/// What `dhgen generate` writes besides the modules.
struct Outputs<'a> {
    index: Option<&'a PathBuf>,
    reports: Option<&'a PathBuf>,
    shared_support: bool,
}

/// `dhgen generate`: a [`Builder`] with the flags' settings, whose files are checked or written.
fn generate(
    files: &[PathBuf],
    out: &std::path::Path,
    Outputs { index, reports, shared_support }: Outputs<'_>,
    check: bool,
    settings: Settings,
    urdf: &UrdfOptions,
    name: Option<&str>,
) -> Result<(), Failure> {
    if name.is_some() && files.len() != 1 {
        return Err(arg_error(
            format!("--name names the module of one robot file; {} are given", files.len()),
            Some("generate the others in a second call, or name them in their files".into()),
        ));
    }
    let mut builder = Builder::new();
    builder.urdf(urdf.clone());
    for f in files {
        builder.robot_with(f, |r| match name {
            Some(n) => r.name(n),
            None => r,
        });
    }
    builder.out_dir(out).settings(settings).shared_support(shared_support);
    if let Some(index) = index {
        // The builder takes the index relative to the output directory; `--index` is relative
        // to the current one.
        let index = match index.strip_prefix(out) {
            Ok(rel) => rel.to_path_buf(),
            Err(_) if index.is_absolute() => index.clone(),
            Err(_) => std::env::current_dir().map(|d| d.join(index)).unwrap_or_else(|_| index.clone()),
        };
        builder.include_file(index);
    }
    if let Some(dir) = reports {
        builder.reports(dir);
    }
    let (outputs, warnings) = builder.generate_with_warnings()?;
    for w in &warnings {
        eprintln!("{}", w.render(dhgen::diag::Severity::Warning));
    }
    if check {
        let stale: Vec<&OutputFile> = outputs.iter().filter(|o| !o.is_fresh()).collect();
        if stale.is_empty() {
            println!("dhgen generate --check: {} files up to date", outputs.len());
            return Ok(());
        }
        for o in &stale {
            eprintln!("stale: {} (run `dhgen generate` without --check)", o.path.display());
        }
        return Err(Failure::Stale);
    }
    let mut written = 0;
    for o in &outputs {
        if o.write_if_changed()? {
            written += 1;
            println!("wrote {}", o.path.display());
        }
    }
    // Each module's name, and where it comes from: the first files are the modules.
    for (f, o) in files.iter().zip(&outputs) {
        let module = o.path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
        let why = match (name, Robot::is_urdf_path(f)) {
            (Some(_), _) => "--name",
            (None, true) => {
                "the URDF's <robot name>, lowercased, `_` for what an identifier cannot hold; --name to choose"
            }
            (None, false) => "the robot file's `name`",
        };
        println!("module `{module}` from {} ({why})", f.display());
    }
    println!("dhgen generate: {} files, {written} changed", outputs.len());
    Ok(())
}

fn unknown_frame(robot: &Robot, f: &str) -> Failure {
    let names = robot.frame_names();
    let help = match dhgen::diag::suggest(f, names.iter().map(String::as_str)) {
        Some(s) => format!("did you mean `{s}`?"),
        None => format!("the frames are: {}", names.join(", ")),
    };
    arg_error(format!("--frame `{f}`: no such frame"), Some(help))
}

/// A symbolic transform evaluated at these joint and parameter values.
fn numeric_transform(kin: &dhgen::Kinematics, t: &dhgen::Transform, q: &[f64], params: &[f64]) -> [[f64; 4]; 4] {
    let env = dhgen::sym::values(q, params);
    t.eval(&kin.ctx, &env)
}

fn point(file: &RobotInput, name: &str, frame: &str, at: &At, json: bool) -> Result<(), Failure> {
    let model = load(file)?;
    let robot = model.robot();
    let Some(p) = robot.point(name).cloned() else {
        let names: Vec<&str> = robot.points.iter().map(|p| p.name.as_str()).collect();
        return Err(unknown("--point", "point", name, &names, format!("{} defines no points", robot.name)));
    };
    let target = FrameRef::parse(frame);
    if !robot.has_frame(&target) {
        return Err(unknown_frame(robot, frame));
    }
    let (values, params) = inputs(robot, at)?;
    // A frame the point asks for is in the model; another is derived on a copy of it.
    let other;
    let (kin, v) = match model
        .points()
        .iter()
        .find(|m| m.name == p.name)
        .and_then(|m| m.in_frames.iter().find(|(f, _)| *f == target))
    {
        Some((_, v)) => (model.kinematics(), v.clone()),
        None => {
            let mut kin = model.kinematics().clone();
            let v = kin.point_in(&p.name, &target).expect("the frame was checked");
            other = kin;
            (&other, v)
        }
    };
    let env = dhgen::sym::values(&values, &params);
    let position: Vec<f64> = v.iter().map(|e| kin.ctx.eval(e, &env)).collect();
    if json {
        println!("{}", serde_json::json!({"point": name, "frame": target.name(), "position": position}));
    } else {
        let shown: Vec<String> = position.iter().map(|x| text::format_number(*x)).collect();
        println!("{name} in frame {} = [{}]", target.name(), shown.join(", "));
    }
    Ok(())
}

/// What `dhgen dynamics` is given beside `q` and `qd`: the accelerations (τ is computed) or the
/// torques (q̈ is).
struct Rates<'a> {
    qdd: Option<&'a str>,
    tau: Option<&'a str>,
}

/// `dhgen dynamics`: τ (or q̈ from τ), g(q) and M(q) at a state, by the numeric Newton-Euler
/// (and the articulated-body algorithm).
fn dynamics(file: &RobotInput, at: &At, qd: Option<&str>, rates: Rates<'_>, json: bool) -> Result<(), Failure> {
    let model = load(file)?;
    let robot = model.robot();
    if robot.joints.iter().all(|j| j.inertial.is_none()) {
        if let Some(u) = &robot.urdf {
            // The links that move (the base's do not count) with nothing of a body: for each DH
            // link none of whose URDF links has an <inertial>, the one its joint moves (a
            // massless flange or tool0 fixed to a body with mass is not missing anything).
            let mut missing: Vec<&str> = Vec::new();
            for k in 1..=robot.dof() {
                let mut on = u.links.iter().filter(|l| l.link == k);
                if on.clone().all(|l| l.inertial.is_none())
                    && let Some(first) = on.next()
                {
                    missing.push(first.name.as_str());
                }
            }
            if !missing.is_empty() {
                return Err(arg_error(
                    format!(
                        "{} has no inertial data: the moving links {} have no <inertial>",
                        u.path,
                        missing.iter().map(|l| format!("`{l}`")).collect::<Vec<_>>().join(", ")
                    ),
                    Some("give them <inertial> elements (<mass>, <origin>, <inertia>) in the URDF".into()),
                ));
            }
        }
        return Err(arg_error(
            format!("{} has no inertial data: every link is massless", robot.name),
            Some("give joints a `mass`, `com` and `inertia` (see the README's robot file)".into()),
        ));
    }
    let (q, params) = inputs(robot, at)?;
    let zeros = || vec![0.0; robot.dof()];
    let qd = match qd {
        Some(v) => joint_values(robot, Some(v), None, &params, "--qd")?,
        None => zeros(),
    };
    let d = dhgen::dynamics::Dynamics::new(robot, &params)?;
    let (qdd, tau) = match (rates.qdd, rates.tau) {
        (_, Some(t)) => {
            let tau = joint_values(robot, Some(t), None, &params, "--tau")?;
            (d.forward_dynamics(&q, &qd, &tau), tau)
        }
        (qdd, None) => {
            let qdd = match qdd {
                Some(v) => joint_values(robot, Some(v), None, &params, "--qdd")?,
                None => zeros(),
            };
            let tau = d.inverse_dynamics(&q, &qd, &qdd);
            (qdd, tau)
        }
    };
    let (g, m) = (d.gravity_torques(&q), d.mass_matrix(&q));
    // The derivatives and the Coriolis matrix, from the symbolic model (the expressions the
    // generated `inverse_dynamics_derivatives` and `coriolis_matrix` compute).
    let [dq, dqd, coriolis] = match model.dynamics() {
        Some(dm) => dm.derivatives_at(&model.kinematics().ctx, &q, &qd, &qdd, &params),
        None => [Vec::new(), Vec::new(), Vec::new()],
    };
    if json {
        let mut out = serde_json::json!({
            "robot": robot.name, "q": q, "qd": qd, "qdd": qdd, "tau": tau, "gravity": g, "mass_matrix": m,
            "d_tau_dq": dq, "d_tau_dqd": dqd, "coriolis_matrix": coriolis,
        });
        if rates.tau.is_some() {
            // ∂q̈/∂τ = M⁻¹ and ∂q̈/∂x = −M⁻¹ ∂τ/∂x at the q̈ the torques give.
            let n = robot.dof();
            let matrix = |rows: &[Vec<f64>]| nalgebra::DMatrix::from_fn(n, n, |i, j| rows[i][j]);
            let minv = matrix(&m).cholesky().map(|c| c.inverse());
            let rows = |x: &nalgebra::DMatrix<f64>| -> Vec<Vec<f64>> {
                (0..n).map(|i| (0..n).map(|j| x[(i, j)]).collect()).collect()
            };
            if let (Some(minv), false) = (minv, dq.is_empty()) {
                out["d_qdd_dq"] = serde_json::json!(rows(&(-&minv * matrix(&dq))));
                out["d_qdd_dqd"] = serde_json::json!(rows(&(-&minv * matrix(&dqd))));
                out["d_qdd_dtau"] = serde_json::json!(rows(&minv));
            }
        }
        println!("{out}");
        return Ok(());
    }
    let list = |v: &[f64]| v.iter().map(|x| text::format_number(*x)).collect::<Vec<_>>().join(", ");
    println!("dynamics of {} at q = [{}], qd = [{}], qdd = [{}]:", robot.name, list(&q), list(&qd), list(&qdd));
    println!("  tau     = [{}]", list(&tau));
    println!("  g(q)    = [{}]", list(&g));
    println!("  M(q)    =");
    for row in &m {
        println!("    [{}]", list(row));
    }
    Ok(())
}

/// `dhgen dh`: the robot file equivalent to a URDF's chain.
fn dh(file: &PathBuf, output: Option<&PathBuf>, urdf: &UrdfOptions) -> Result<(), Failure> {
    let shown = file.display().to_string();
    if !Robot::is_urdf_path(file) {
        return Err(arg_error(
            format!("dhgen dh reads a URDF file (.urdf), not {shown}"),
            Some("a TOML robot file already has its DH table: `dhgen show` prints it".into()),
        ));
    }
    let text = std::fs::read_to_string(file).map_err(|source| Error::Io { path: shown.clone(), source })?;
    let converted = dhgen::urdf::to_robot_file(&text, &shown, urdf)?;
    match output {
        Some(out) => {
            std::fs::write(out, &converted.robot_file)
                .map_err(|source| Error::Io { path: out.display().to_string(), source })?;
            eprintln!("wrote {} ({} snaps)", out.display(), converted.snaps.len());
        }
        None => print!("{}", converted.robot_file),
    }
    Ok(())
}

/// Compiles the report `tex` with pdflatex in a directory of its own, then moves the PDF beside
/// it: no `.aux` or `.log` is left there (the log only when pdflatex fails, to read).
fn pdf_beside(tex: &std::path::Path) -> Result<(), Failure> {
    let build = std::env::temp_dir().join(format!("dhgen-report-{}", std::process::id()));
    std::fs::create_dir_all(&build)
        .map_err(|e| Failure::Input(format!("error: cannot create {}: {e}\n", build.display())))?;
    let status = std::process::Command::new("pdflatex")
        .args(["-interaction=nonstopmode", "-halt-on-error", "-output-directory"])
        .arg(&build)
        .arg(tex)
        .stdout(std::process::Stdio::null())
        .status();
    let stem = tex.file_stem().map(std::path::PathBuf::from).unwrap_or_default();
    let built = |ext: &str| build.join(stem.with_extension(ext));
    let result = match status {
        Ok(s) if s.success() => {
            let pdf = tex.with_extension("pdf");
            // A rename fails across file systems: copy then.
            std::fs::rename(built("pdf"), &pdf)
                .or_else(|_| std::fs::copy(built("pdf"), &pdf).map(|_| ()))
                .map_err(|e| Failure::Input(format!("error: cannot write {}: {e}\n", pdf.display())))
                .map(|()| println!("wrote {}", pdf.display()))
        }
        Ok(_) => {
            let log = tex.with_extension("log");
            let kept = std::fs::copy(built("log"), &log).is_ok();
            let see = if kept { format!(": see {}", log.display()) } else { String::new() };
            Err(Failure::Input(format!("error: pdflatex failed on {}{see}\n", tex.display())))
        }
        Err(_) => Err(arg_error(
            "--pdf: pdflatex is not on the PATH".into(),
            Some(format!(
                "install TeX Live (apt-get install texlive-latex-base texlive-latex-recommended texlive-pictures), or compile {} yourself",
                tex.display()
            )),
        )),
    };
    let _ = std::fs::remove_dir_all(&build);
    result
}

fn report(file: &RobotInput, output: Option<&PathBuf>, pdf: bool, lang: &str) -> Result<(), Failure> {
    let lang = match lang {
        "en" => dhgen::emit::latex::Lang::En,
        "fr" => dhgen::emit::latex::Lang::Fr,
        other => return Err(arg_error(format!("--lang `{other}`: unknown language"), Some("use en or fr".into()))),
    };
    if pdf && output.is_none() {
        return Err(arg_error("--pdf needs -o OUT.tex (the PDF is written beside it)".into(), None));
    }
    let tex = dhgen::emit::latex::report(&load(file)?, lang);
    let Some(out) = output else {
        print!("{tex}");
        return Ok(());
    };
    let written = OutputFile { path: out.clone(), contents: tex }.write_if_changed()?;
    println!("{} {}", if written { "wrote" } else { "unchanged:" }, out.display());
    if pdf {
        pdf_beside(out)?;
    }
    Ok(())
}
