//! Decoding: each table of a robot file (TOML) read into the model's structures, with a located
//! diagnostic for whatever is missing, mistyped or unknown.

use super::validate::all;
use super::{Loader, is_identifier};
use crate::diag::{self, Diagnostic};
use crate::robot::exact::{Exact, ExactPose};
use crate::robot::{
    Configuration, Convention, FixedFrame, Formula, FormulaKind, FrameRef, Friction, Joint, JointKind, LinkInertia,
    Param, Point, Pose, Robot, STANDARD_GRAVITY, Scope,
};
use crate::sym::num::{self, Rat};
use num_bigint::BigInt;
use std::ops::Range;
use toml::Spanned;
use toml::de::{DeTable, DeValue};

/// The keys of the top-level table.
const TOP_KEYS: &[&str] = &[
    "name",
    "title",
    "convention",
    "parameters",
    "joints",
    "configurations",
    "frames",
    "points",
    "base",
    "tool",
    "gravity",
    "ik",
];
/// The keys of the `[ik]` table.
const IK_KEYS: &[&str] = &["free", "tasks", "axis"];
/// The tasks `[ik] tasks` may list (the `ik::Task` names).
const IK_TASKS: &[&str] = &["pose", "position", "direction", "position_direction", "position_yaw"];
/// The keys of a `[[frames]]` table.
const FRAME_KEYS: &[&str] = &["name", "parent", "matrix", "xyz", "rpy"];
/// The keys of a `[[points]]` table.
const POINT_KEYS: &[&str] = &["name", "frame", "position", "in"];
/// The keys of a `[[joints]]` table.
const JOINT_KEYS: &[&str] = &[
    "type",
    "sigma",
    "a",
    "alpha",
    "d",
    "r",
    "theta",
    "name",
    "limits",
    "mass",
    "com",
    "inertia",
    "motor_inertia",
    "friction",
];

type Value<'i> = Spanned<DeValue<'i>>;

impl<'s> Loader<'s> {
    /// The whole file: the top-level keys read, then each section decoded and checked.
    pub(super) fn robot(&mut self, top: &DeTable<'_>, path: &str) -> Option<Robot> {
        let mut name = None;
        let mut title = None;
        let mut convention = None;
        let mut params = Vec::new();
        let mut joints_value = None;
        let mut configs_value = None;
        let mut frames_value = None;
        let mut base_value = None;
        let mut tool_value = None;
        let mut points_value = None;
        let mut gravity = None;
        let mut ik_value = None;
        for (key, value) in top {
            match key.get_ref().as_ref() {
                "name" => name = self.string(value, "`name`").map(|n| (n, value.span())),
                "title" => title = self.string(value, "`title`"),
                "convention" => convention = self.convention(value),
                "parameters" => params = self.parameters(value),
                "joints" => joints_value = Some(value),
                "configurations" => configs_value = Some(value),
                "frames" => frames_value = Some(value),
                "base" => base_value = Some(value),
                "tool" => tool_value = Some(value),
                "points" => points_value = Some(value),
                "gravity" => gravity = self.formulas::<3>(value, "`gravity`"),
                "ik" => ik_value = Some(value),
                _ => self.unknown_key("", key, TOP_KEYS),
            }
        }
        let whole = 0..self.src.len().min(1);
        if let Some((n, span)) = &name
            && !(is_identifier(n) && n.chars().all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_'))
        {
            self.errors.push(
                Diagnostic::new(
                    format!("`name` must be a Rust module name (lower snake case, not a keyword), found \"{n}\""),
                    span.clone(),
                )
                .with_help("for example name = \"puma560\""),
            );
        }
        if name.is_none() {
            self.errors.push(
                Diagnostic::new("missing `name`", whole.clone())
                    .with_help("add name = \"my_robot\" (the Rust module name)"),
            );
        }
        if convention.is_none() && !top.iter().any(|(k, _)| k.get_ref() == "convention") {
            self.errors.push(
                Diagnostic::new("missing `convention`", whole.clone())
                    .with_help("add convention = \"modified\" (Khalil-Kleinfinger/Craig) or \"standard\" (distal)"),
            );
        }
        let mut joints = match joints_value {
            Some(v) => self.joints(v),
            None => {
                self.errors.push(
                    Diagnostic::new("missing `joints`: the DH table", whole.clone())
                        .with_help("add one [[joints]] table per joint, base to tip"),
                );
                Vec::new()
            }
        };
        self.check_names(&params, &joints);
        for (i, j) in joints.iter_mut().enumerate() {
            self.round_to_exact(&mut j.alpha, &format!("joint {}: `alpha`", i + 1));
            self.round_to_exact(&mut j.theta, &format!("joint {}: `theta`", i + 1));
        }
        self.check_table(&params, &joints);
        self.check_inertia(&params, &joints);
        let gravity = gravity.unwrap_or_else(|| {
            let g = |k: Rat| Formula::num(k, whole.clone());
            [g(num::zero()), g(num::zero()), g(num::ratio(-STANDARD_GRAVITY.0, STANDARD_GRAVITY.1))]
        });
        self.check_gravity(&gravity, &params, &joints);
        let configurations = match configs_value {
            Some(v) => self.configurations(v, &params, &joints),
            None => Vec::new(),
        };
        let mut frames = match frames_value {
            Some(v) => self.frames(v, &params, &joints),
            None => Vec::new(),
        };
        let base = base_value.and_then(|v| self.fixed_pose(v, "`base`", &params, &joints)).map(|(pose, exact)| {
            self.exact.base = Some(exact);
            pose
        });
        if let Some(v) = tool_value
            && let Some((pose, exact)) = self.fixed_pose(v, "`tool`", &params, &joints)
        {
            frames.push(FixedFrame { name: "tool".into(), parent: FrameRef::Link(joints.len()), pose, span: v.span() });
            self.exact.frames.push(exact);
        }
        let points = match points_value {
            Some(v) => self.points(v, &params, &joints, &frames),
            None => Vec::new(),
        };
        let ik_free = ik_value.and_then(|v| self.ik_section(v, &joints));
        let (ik_tasks, ik_axis) = ik_value.map_or((Vec::new(), 2), |v| self.ik_tasks(v));
        let (name, _) = name?;
        Some(Robot {
            title: title.unwrap_or_else(|| name.clone()),
            name,
            convention: convention?,
            params,
            joints,
            configurations,
            frames,
            points,
            base,
            path: path.to_string(),
            source: self.src.to_string(),
            gravity,
            urdf: None,
            warnings: Vec::new(),
            ik_free,
            ik_tasks,
            ik_axis,
            exact: std::mem::replace(&mut self.exact, Exact::new()),
        })
    }

    /// `[ik]`: `tasks = ["position", "position_direction"]`, the tasks the generated module gets
    /// a function for (each name once), and `axis = "z"`, the frame's axis a direction gives (0,
    /// 1 or 2; default `z`).
    fn ik_tasks(&mut self, v: &Value<'_>) -> (Vec<String>, usize) {
        let DeValue::Table(t) = v.get_ref() else { return (Vec::new(), 2) };
        let axis = match t.get("axis") {
            None => 2,
            Some(a) => match self.string(a, "[ik]: `axis`").as_deref() {
                Some("x") => 0,
                Some("y") => 1,
                Some("z") => 2,
                Some(other) => {
                    let d = Diagnostic::new(format!("[ik]: `axis`: unknown axis `{other}`"), a.span());
                    self.errors.push(d.with_help("the axes are: x, y, z"));
                    2
                }
                None => 2,
            },
        };
        let Some(list) = t.get("tasks") else { return (Vec::new(), axis) };
        let DeValue::Array(items) = list.get_ref() else {
            self.err(
                format!("[ik]: `tasks` must be an array of task names, found {}", describe(list.get_ref())),
                list.span(),
            );
            return (Vec::new(), axis);
        };
        let mut tasks: Vec<String> = Vec::new();
        for item in items.iter() {
            let Some(name) = self.string(item, "[ik]: each of `tasks`") else { continue };
            if tasks.contains(&name) {
                self.err(format!("[ik]: task `{name}` is listed twice in `tasks`"), item.span());
            } else if IK_TASKS.contains(&name.as_str()) {
                tasks.push(name);
            } else {
                let d = Diagnostic::new(format!("[ik]: `tasks`: unknown task `{name}`"), item.span());
                let help = match diag::suggest(&name, IK_TASKS.iter().copied()) {
                    Some(x) => format!("did you mean `{x}`?"),
                    None => format!("the tasks are: {}", IK_TASKS.join(", ")),
                };
                self.errors.push(d.with_help(help));
            }
        }
        (tasks, axis)
    }

    /// `[ik]`: `free = ["q7"]`, the joints the closed form takes as given. A redundant arm of
    /// `n > 6` joints names exactly `n - 6` of them, each a joint of the table, once.
    fn ik_section(&mut self, v: &Value<'_>, joints: &[Joint]) -> Option<Vec<usize>> {
        let DeValue::Table(t) = v.get_ref() else {
            self.err(format!("`ik` must be a table, found {}", describe(v.get_ref())), v.span());
            return None;
        };
        for (key, _) in t {
            if !IK_KEYS.contains(&key.get_ref().as_ref()) {
                self.unknown_key("[ik]: ", key, IK_KEYS);
            }
        }
        let list = t.get("free")?;
        let DeValue::Array(items) = list.get_ref() else {
            self.err(
                format!("[ik]: `free` must be an array of joint names, found {}", describe(list.get_ref())),
                list.span(),
            );
            return None;
        };
        let names: Vec<&str> = joints.iter().map(|j| j.name.as_str()).collect();
        let mut free: Vec<usize> = Vec::new();
        let mut ok = true;
        for item in items.iter() {
            let Some(name) = self.string(item, "[ik]: each of `free`") else {
                ok = false;
                continue;
            };
            match names.iter().position(|n| *n == name) {
                Some(i) if free.contains(&i) => {
                    self.err(format!("[ik]: joint `{name}` is listed twice in `free`"), item.span());
                    ok = false;
                }
                Some(i) => free.push(i),
                None => {
                    let d = Diagnostic::new(format!("[ik]: `free`: unknown joint `{name}`"), item.span());
                    let help = match diag::suggest(&name, names.iter().copied()) {
                        Some(x) => format!("did you mean `{x}`?"),
                        None => format!("the joints are: {}", names.join(", ")),
                    };
                    self.errors.push(d.with_help(help));
                    ok = false;
                }
            }
        }
        if !ok {
            return None;
        }
        let n = joints.len();
        let want = n.saturating_sub(6);
        if !joints.is_empty() && free.len() != want {
            let (what, help) = if n <= 6 {
                (
                    format!("[ik]: `free` names {} joint(s), but an arm of {n} joints is not redundant", free.len()),
                    "free joints are for arms of more than six joints: remove `free`".to_string(),
                )
            } else if free.len() > want {
                (
                    format!(
                        "[ik]: too many free joints: {} of {n} leave {} to solve, fewer than six",
                        free.len(),
                        n - free.len()
                    ),
                    name_count(want),
                )
            } else {
                (
                    format!(
                        "[ik]: too few free joints: {} of {n} leave {} to solve, more than six",
                        free.len(),
                        n - free.len()
                    ),
                    name_count(want),
                )
            };
            self.errors.push(Diagnostic::new(what, list.span()).with_help(help));
            return None;
        }
        free.sort_unstable();
        Some(free)
    }

    fn unknown_key(&mut self, context: &str, key: &Spanned<std::borrow::Cow<'_, str>>, allowed: &[&str]) {
        let name = key.get_ref().as_ref();
        let d = Diagnostic::new(format!("{context}unknown key `{name}`"), key.span());
        self.errors.push(match diag::suggest(name, allowed.iter().copied()) {
            Some(s) => d.with_help(format!("did you mean `{s}`?")),
            None => d.with_help(format!("expected one of: {}", allowed.join(", "))),
        });
    }

    fn string(&mut self, v: &Value<'_>, what: &str) -> Option<String> {
        match v.get_ref() {
            DeValue::String(s) => Some(s.to_string()),
            other => {
                self.err(format!("{what} must be a string, found {}", describe(other)), v.span());
                None
            }
        }
    }

    /// A number or an expression string.
    fn formula(&mut self, v: &Value<'_>, what: &str) -> Option<Formula> {
        let span = v.span();
        match v.get_ref() {
            DeValue::Integer(i) => {
                let text: String = i.as_str().chars().filter(|&c| c != '_').collect();
                match BigInt::parse_bytes(text.as_bytes(), i.radix()) {
                    Some(n) => Some(Formula::num(Rat::from_integer(n), span)),
                    None => {
                        self.err(format!("{what}: `{}` is not an integer", i.as_str()), span);
                        None
                    }
                }
            }
            DeValue::Float(x) => match num::parse_decimal(x.as_str()) {
                Some(k) => Some(Formula::num(k, span)),
                None => {
                    self.errors.push(
                        Diagnostic::new(format!("{what} must be a finite number, found `{}`", x.as_str()), span)
                            .with_help("inf and nan are not lengths or angles; exponents are limited to ±400"),
                    );
                    None
                }
            },
            DeValue::String(s) => {
                let raw = &self.src[span.start.min(self.src.len())..];
                let quote = if raw.starts_with("\"\"\"") || raw.starts_with("'''") { 3 } else { 1 };
                match Formula::parse(s, span.start + quote) {
                    Ok(f) => Some(f),
                    Err(d) => {
                        self.errors.push(d.context(what));
                        None
                    }
                }
            }
            other => {
                self.err(format!("{what} must be a number or an expression string, found {}", describe(other)), span);
                None
            }
        }
    }

    fn convention(&mut self, v: &Value<'_>) -> Option<Convention> {
        let s = self.string(v, "`convention`")?;
        match s.as_str() {
            "modified" | "khalil" | "craig" | "mdh" => Some(Convention::Modified),
            "standard" | "distal" | "dh" => Some(Convention::Standard),
            _ => {
                self.errors.push(
                    Diagnostic::new(format!("unknown convention \"{s}\""), v.span())
                        .with_help("expected \"modified\" (Khalil-Kleinfinger/Craig) or \"standard\" (distal)"),
                );
                None
            }
        }
    }

    fn parameters(&mut self, v: &Value<'_>) -> Vec<Param> {
        let DeValue::Table(t) = v.get_ref() else {
            self.err(
                format!("`parameters` must be a table of name = value, found {}", describe(v.get_ref())),
                v.span(),
            );
            return Vec::new();
        };
        let mut out: Vec<Param> = Vec::new();
        for (key, value) in t {
            let name = key.get_ref().to_string();
            if !is_identifier(&name) {
                self.errors.push(
                    Diagnostic::new(
                        format!("parameter `{name}`: a parameter name must be an identifier, not a Rust keyword"),
                        key.span(),
                    )
                    .with_help("letters, digits and `_`, not starting with a digit"),
                );
                continue;
            }
            if name == "pi" {
                self.err("parameter `pi`: `pi` is reserved for π", key.span());
                continue;
            }
            let Some(f) = self.formula(value, &format!("parameter `{name}`")) else {
                continue;
            };
            let scope = Scope::new(&[], &[]);
            match scope.value(&f, &[]) {
                Ok(x) => out.push(Param { name, default: x, span: key.span() }),
                Err(d) => self.errors.push(d.context(&format!("parameter `{name}`: a default value is a number"))),
            }
        }
        out
    }

    /// Every `[[joints]]` table; a joint with a wrong field is still returned (its errors are
    /// recorded, and the robot is not built), so that its other fields and the configurations are
    /// checked too.
    fn joints(&mut self, v: &Value<'_>) -> Vec<Joint> {
        let DeValue::Array(items) = v.get_ref() else {
            self.errors.push(
                Diagnostic::new(
                    format!("`joints` must be an array of tables, found {}", describe(v.get_ref())),
                    v.span(),
                )
                .with_help("write one [[joints]] table per joint"),
            );
            return Vec::new();
        };
        if items.is_empty() {
            self.err("`joints` is empty: a robot has at least one joint", v.span());
        }
        let mut out = Vec::new();
        for (i, item) in items.iter().enumerate() {
            if let Some(j) = self.joint(i, item) {
                out.push(j);
            }
        }
        out
    }

    fn joint(&mut self, i: usize, v: &Value<'_>) -> Option<Joint> {
        let ctx = format!("joint {}", i + 1);
        let DeValue::Table(t) = v.get_ref() else {
            self.err(format!("{ctx}: must be a table, found {}", describe(v.get_ref())), v.span());
            return None;
        };
        let span = v.span();
        let zero = || Formula::num(num::zero(), span.clone());
        let (mut kind, mut sigma) = (None, None);
        let (mut a, mut alpha, mut d, mut r, mut theta) = (None, None, None, None, None);
        let (mut name, mut limits) = (None, None);
        let mut limit_formulas = Vec::new();
        let (mut mass, mut com, mut inertia, mut motor, mut friction) = (None, None, None, None, None);
        let type_given = t.iter().any(|(k, _)| matches!(k.get_ref().as_ref(), "type" | "sigma"));
        for (key, value) in t {
            let field = |k: &str| format!("{ctx}: `{k}`");
            match key.get_ref().as_ref() {
                "type" => {
                    if let Some(s) = self.string(value, &field("type")) {
                        kind = match s.as_str() {
                            "revolute" | "R" | "rotoide" => Some((JointKind::Revolute, value.span())),
                            "prismatic" | "P" | "prismatique" => Some((JointKind::Prismatic, value.span())),
                            _ => {
                                self.errors.push(
                                    Diagnostic::new(format!("{ctx}: unknown joint type \"{s}\""), value.span())
                                        .with_help("expected \"revolute\" or \"prismatic\""),
                                );
                                None
                            }
                        };
                    }
                }
                "sigma" => match value.get_ref() {
                    DeValue::Integer(n) if n.as_str() == "0" => sigma = Some((JointKind::Revolute, value.span())),
                    DeValue::Integer(n) if n.as_str() == "1" => sigma = Some((JointKind::Prismatic, value.span())),
                    other => {
                        let found = match other {
                            DeValue::Integer(n) => n.as_str().to_string(),
                            DeValue::Float(x) => x.as_str().to_string(),
                            o => describe(o).to_string(),
                        };
                        self.errors.push(Diagnostic::new(
                            format!("{ctx}: `sigma` must be 0 (revolute) or 1 (prismatic), found {found}"),
                            value.span(),
                        ));
                    }
                },
                "a" => a = self.formula(value, &field("a")),
                "alpha" => alpha = self.formula(value, &field("alpha")),
                "d" => d = self.formula(value, &field("d")).map(|f| (f, key.span())),
                "r" => r = self.formula(value, &field("r")).map(|f| (f, key.span())),
                "theta" => theta = self.formula(value, &field("theta")),
                "name" => {
                    name = self.string(value, &field("name")).map(|n| (n, value.span()));
                    if let Some((n, s)) = &name
                        && !is_identifier(n)
                    {
                        self.err(format!("{ctx}: `name` must be an identifier, found \"{n}\""), s.clone());
                    }
                }
                "limits" => limits = self.limits(&ctx, value, &mut limit_formulas),
                "mass" => mass = self.formula(value, &field("mass")),
                "com" => com = self.formulas::<3>(value, &field("com")).map(|f| (f, key.span())),
                "inertia" => inertia = self.formulas::<6>(value, &field("inertia")).map(|f| (f, key.span())),
                "motor_inertia" => motor = self.formula(value, &field("motor_inertia")),
                "friction" => friction = self.friction(value, &field("friction")),
                _ => {
                    self.unknown_key(&format!("{ctx}: "), key, JOINT_KEYS);
                }
            }
        }
        if let (Some((_, ds)), Some((_, rs))) = (&d, &r) {
            self.errors.push(
                Diagnostic::new(format!("{ctx}: both `d` and `r` are given; they are the same column"), rs.clone())
                    .with_help(format!("keep one (the other is on line {})", diag::line_col(self.src, ds.start).0)),
            );
        }
        let kind = match (kind, sigma) {
            (Some((k, _)), Some((s, ss))) if k != s => {
                self.err(format!("{ctx}: `sigma` says {} but `type` says {}", s.name(), k.name()), ss);
                k
            }
            (Some((k, _)), _) | (None, Some((k, _))) => k,
            (None, None) => {
                if !type_given {
                    self.errors.push(
                        Diagnostic::new(format!("{ctx}: missing `type`"), span.start..span.start + 1)
                            .with_help("add type = \"revolute\" or \"prismatic\" (or sigma = 0 / 1)"),
                    );
                }
                JointKind::Revolute
            }
        };
        if kind == JointKind::Revolute {
            for f in &limit_formulas {
                self.check_joint_degrees(f, &format!("{ctx}: `limits`"));
            }
        }
        if mass.is_none() {
            for (what, s) in [("com", com.as_ref().map(|c| &c.1)), ("inertia", inertia.as_ref().map(|c| &c.1))] {
                if let Some(s) = s {
                    self.errors.push(
                        Diagnostic::new(format!("{ctx}: `{what}` without `mass`"), s.clone())
                            .with_help("give the link's `mass` (kg) beside its `com` and `inertia`"),
                    );
                }
            }
        }
        let any = mass.is_some() || com.is_some() || inertia.is_some() || motor.is_some() || friction.is_some();
        let inertial = any.then(|| LinkInertia {
            mass: mass.unwrap_or_else(zero),
            com: com.map_or_else(|| [zero(), zero(), zero()], |(c, _)| c),
            inertia: inertia.map_or_else(|| std::array::from_fn(|_| zero()), |(i, _)| i),
            motor_inertia: motor,
            friction,
        });
        Some(Joint {
            kind,
            inertial,
            name: name.map_or_else(|| format!("q{}", i + 1), |(n, _)| n),
            a: a.unwrap_or_else(zero),
            alpha: alpha.unwrap_or_else(zero),
            d: d.or(r).map_or_else(zero, |(f, _)| f),
            theta: theta.unwrap_or_else(zero),
            limits,
            span,
        })
    }

    /// `[lo, hi]`; the formulas they were read from are pushed to `formulas`.
    fn limits(&mut self, ctx: &str, v: &Value<'_>, formulas: &mut Vec<Formula>) -> Option<[f64; 2]> {
        let DeValue::Array(items) = v.get_ref() else {
            self.err(format!("{ctx}: `limits` must be [lo, hi], found {}", describe(v.get_ref())), v.span());
            return None;
        };
        if items.len() != 2 {
            self.err(format!("{ctx}: `limits` must be [lo, hi], found {} values", items.len()), v.span());
            return None;
        }
        let scope = Scope::new(&[], &[]);
        let mut out = [0.0; 2];
        for (k, item) in items.iter().enumerate() {
            let f = self.formula(item, &format!("{ctx}: `limits`"))?;
            match scope.value(&f, &[]) {
                Ok(x) => {
                    out[k] = x;
                    formulas.push(f);
                }
                Err(d) => {
                    self.errors.push(d.context(&format!("{ctx}: `limits` are numbers")));
                    return None;
                }
            }
        }
        if out[0] > out[1] {
            self.errors.push(
                Diagnostic::new(format!("{ctx}: `limits` [{}, {}] has lo > hi", out[0], out[1]), v.span())
                    .with_help("write [lo, hi] with lo <= hi"),
            );
            return None;
        }
        Some(out)
    }

    fn configurations(&mut self, v: &Value<'_>, params: &[Param], joints: &[Joint]) -> Vec<Configuration> {
        let DeValue::Table(t) = v.get_ref() else {
            self.err(
                format!("`configurations` must be a table of name = [values], found {}", describe(v.get_ref())),
                v.span(),
            );
            return Vec::new();
        };
        let scope = Scope::new(params, joints);
        let defaults: Vec<f64> = params.iter().map(|p| p.default).collect();
        let mut out = Vec::new();
        for (key, value) in t {
            let name = key.get_ref().to_string();
            let what = format!("configuration `{name}`");
            let DeValue::Array(items) = value.get_ref() else {
                self.err(
                    format!("{what} must be an array of joint values, found {}", describe(value.get_ref())),
                    value.span(),
                );
                continue;
            };
            if !joints.is_empty() && items.len() != joints.len() {
                self.errors.push(
                    Diagnostic::new(
                        format!(
                            "{what} has {} value{}, but the robot has {} joint{}",
                            items.len(),
                            if items.len() == 1 { "" } else { "s" },
                            joints.len(),
                            if joints.len() == 1 { "" } else { "s" }
                        ),
                        value.span(),
                    )
                    .with_help("give one value per joint, base to tip"),
                );
                continue;
            }
            let mut values = Vec::new();
            let mut exact = Vec::new();
            for (k, item) in items.iter().enumerate() {
                let at = format!("{what}, joint {}", k + 1);
                let Some(f) = self.formula(item, &at) else {
                    continue;
                };
                let kind = joints.get(k).map_or(JointKind::Prismatic, |j| j.kind);
                let lowered = scope
                    .joint_value(&f, kind, self.exact.ctx_mut())
                    .and_then(|v| scope.value(&f, &defaults).map(|_| v));
                match lowered {
                    Ok(v) => {
                        if kind == JointKind::Revolute {
                            self.check_joint_degrees(&f, &at);
                        }
                        values.push(f);
                        exact.push(v);
                    }
                    Err(d) => self.errors.push(d.context(&at)),
                }
            }
            if values.len() == items.len() {
                out.push(Configuration { name, values, span: key.span() });
                self.exact.configurations.push(exact);
            }
        }
        out
    }
}

impl Loader<'_> {
    fn array_of_tables<'v, 'i>(&mut self, v: &'v Value<'i>, what: &str) -> Vec<(usize, &'v DeTable<'i>, Range<usize>)> {
        let DeValue::Array(items) = v.get_ref() else {
            self.errors.push(
                Diagnostic::new(
                    format!("`{what}` must be an array of tables, found {}", describe(v.get_ref())),
                    v.span(),
                )
                .with_help(format!("write one [[{what}]] table each")),
            );
            return Vec::new();
        };
        let mut out = Vec::new();
        for (i, item) in items.iter().enumerate() {
            match item.get_ref() {
                DeValue::Table(t) => out.push((i, t, item.span())),
                other => self.err(format!("{what} {}: must be a table, found {}", i + 1, describe(other)), item.span()),
            }
        }
        out
    }

    fn frame_ref(&mut self, v: &Value<'_>, what: &str) -> Option<FrameRef> {
        match v.get_ref() {
            DeValue::Integer(i) => match i.as_str().parse::<usize>() {
                Ok(k) => Some(FrameRef::Link(k)),
                Err(_) => {
                    self.err(format!("{what} must be a link index (0 = base) or a frame name"), v.span());
                    None
                }
            },
            DeValue::String(s) => Some(FrameRef::parse(s)),
            other => {
                self.err(format!("{what} must be a link index or a frame name, found {}", describe(other)), v.span());
                None
            }
        }
    }

    /// `friction = { viscous = ..., coulomb = ... }` (each 0 when left out).
    fn friction(&mut self, v: &Value<'_>, what: &str) -> Option<Friction> {
        let DeValue::Table(t) = v.get_ref() else {
            self.err(
                format!("{what} must be a table {{ viscous = ..., coulomb = ... }}, found {}", describe(v.get_ref())),
                v.span(),
            );
            return None;
        };
        let zero = || Formula::num(num::zero(), v.span());
        let (mut viscous, mut coulomb) = (None, None);
        for (key, value) in t {
            match key.get_ref().as_ref() {
                "viscous" => viscous = self.formula(value, &format!("{what}: `viscous`")),
                "coulomb" => coulomb = self.formula(value, &format!("{what}: `coulomb`")),
                _ => self.unknown_key(&format!("{what}: "), key, &["viscous", "coulomb"]),
            }
        }
        Some(Friction { viscous: viscous.unwrap_or_else(zero), coulomb: coulomb.unwrap_or_else(zero) })
    }

    fn formulas<const N: usize>(&mut self, v: &Value<'_>, what: &str) -> Option<[Formula; N]> {
        let DeValue::Array(items) = v.get_ref() else {
            self.err(
                format!("{what} must be an array of {N} numbers or expressions, found {}", describe(v.get_ref())),
                v.span(),
            );
            return None;
        };
        if items.len() != N {
            self.err(format!("{what} must have {N} entries, found {}", items.len()), v.span());
            return None;
        }
        let mut out = Vec::with_capacity(N);
        for item in items.iter() {
            out.push(self.formula(item, what));
        }
        let out: Option<Vec<Formula>> = out.into_iter().collect();
        out?.try_into().ok()
    }

    fn matrix(&mut self, v: &Value<'_>, what: &str) -> Option<Box<[[Formula; 4]; 3]>> {
        let DeValue::Array(rows) = v.get_ref() else {
            self.err(format!("{what} must be a 3x4 or 4x4 array of rows, found {}", describe(v.get_ref())), v.span());
            return None;
        };
        if rows.len() != 3 && rows.len() != 4 {
            self.err(format!("{what} must have 3 or 4 rows, found {}", rows.len()), v.span());
            return None;
        }
        let mut out: Vec<[Formula; 4]> = Vec::new();
        for (i, row) in rows.iter().enumerate() {
            let r: Option<[Formula; 4]> = self.formulas(row, &format!("{what}, row {}", i + 1));
            if i < 3 {
                out.push(r?);
            } else if let Some(r) = r {
                let want = ["0", "0", "0", "1"];
                for (k, f) in r.iter().enumerate() {
                    let ok = matches!(&f.kind, FormulaKind::Num(x) if x.to_string() == want[k]);
                    if !ok {
                        self.err(format!("{what}, row 4 must be [0, 0, 0, 1]"), f.span.clone());
                        return None;
                    }
                }
            }
        }
        out.try_into().ok().map(Box::new)
    }

    fn pose(&mut self, t: &DeTable<'_>, what: &str, span: Range<usize>) -> Option<Pose> {
        let matrix = t.get("matrix");
        let (xyz, rpy) = (t.get("xyz"), t.get("rpy"));
        match (matrix, xyz, rpy) {
            (Some(m), None, None) => self.matrix(m, &format!("{what}: `matrix`")).map(Pose::Matrix),
            (None, x, r) if x.is_some() || r.is_some() => {
                let zero = || std::array::from_fn(|_| Formula::num(num::zero(), span.clone()));
                let xyz = match x {
                    Some(x) => self.formulas::<3>(x, &format!("{what}: `xyz`"))?,
                    None => zero(),
                };
                let mut rpy = match r {
                    Some(r) => self.formulas::<3>(r, &format!("{what}: `rpy`"))?,
                    None => zero(),
                };
                // Vendor-rounded angles (`1.0472` for pi/3) as in the joints' `alpha`.
                for (f, name) in rpy.iter_mut().zip(["roll", "pitch", "yaw"]) {
                    self.round_to_exact(f, &format!("{what}: `rpy` {name}"));
                }
                Some(Pose::XyzRpy { xyz: Box::new(xyz), rpy: Box::new(rpy) })
            }
            (None, None, None) => {
                self.errors.push(
                    Diagnostic::new(format!("{what}: missing its pose"), span.start..span.start + 1)
                        .with_help("give `matrix` (3x4 or 4x4), or `xyz` and/or `rpy`"),
                );
                None
            }
            _ => {
                self.err(format!("{what}: give either `matrix` or `xyz`/`rpy`, not both"), span);
                None
            }
        }
    }

    /// A `[base]` or `[tool]` table: a pose (`matrix`, or `xyz`/`rpy`), checked.
    fn fixed_pose(
        &mut self,
        v: &Value<'_>,
        what: &str,
        params: &[Param],
        joints: &[Joint],
    ) -> Option<(Pose, ExactPose)> {
        let DeValue::Table(t) = v.get_ref() else {
            self.err(
                format!("{what} must be a table with `matrix` or `xyz`/`rpy`, found {}", describe(v.get_ref())),
                v.span(),
            );
            return None;
        };
        for (key, _) in t {
            if !["matrix", "xyz", "rpy"].contains(&key.get_ref().as_ref()) {
                self.unknown_key(&format!("{what}: "), key, &["matrix", "xyz", "rpy"]);
            }
        }
        let pose = self.pose(t, what, v.span())?;
        let scope = Scope::new(params, joints);
        let defaults: Vec<f64> = params.iter().map(|p| p.default).collect();
        let exact = self.check_pose(&pose, what, &scope, &defaults)?;
        Some((pose, exact))
    }

    fn frames(&mut self, v: &Value<'_>, params: &[Param], joints: &[Joint]) -> Vec<FixedFrame> {
        let mut out: Vec<FixedFrame> = Vec::new();
        let mut parents: Vec<Range<usize>> = Vec::new();
        for (i, t, span) in self.array_of_tables(v, "frames") {
            let ctx = format!("frame {}", i + 1);
            let name = match t.get("name") {
                Some(n) => self.string(n, &format!("{ctx}: `name`")).map(|s| (s, n.span())),
                None => {
                    self.err(format!("{ctx}: missing `name`"), span.start..span.start + 1);
                    None
                }
            };
            // Once it has a name, the frame is called by it (`frame `flange``).
            let ctx = match &name {
                Some((n, _)) => format!("frame `{n}`"),
                None => ctx,
            };
            for (key, _) in t {
                if !FRAME_KEYS.contains(&key.get_ref().as_ref()) {
                    self.unknown_key(&format!("{ctx}: "), key, FRAME_KEYS);
                }
            }
            let parent = match t.get("parent") {
                Some(p) => self.frame_ref(p, &format!("{ctx}: `parent`")).map(|r| (r, p.span())),
                None => {
                    self.errors.push(
                        Diagnostic::new(format!("{ctx}: missing `parent`"), span.start..span.start + 1)
                            .with_help("the link it is fixed to (0 = base, n = last link), or another frame's name"),
                    );
                    None
                }
            };
            // A frame without a pose is its parent frame (a flange at the last link).
            let pose = if ["matrix", "xyz", "rpy"].iter().any(|k| t.get(*k).is_some()) {
                self.pose(t, &ctx, span.clone())
            } else {
                let zero = || std::array::from_fn(|_| Formula::num(num::zero(), span.clone()));
                Some(Pose::XyzRpy { xyz: Box::new(zero()), rpy: Box::new(zero()) })
            };
            let (Some((name, name_span)), Some((parent, parent_span)), Some(pose)) = (name, parent, pose) else {
                continue;
            };
            if !is_identifier(&name) || name.chars().all(|c| c.is_ascii_digit()) {
                self.err(format!("{ctx}: a frame name must be an identifier, found \"{name}\""), name_span);
                continue;
            }
            if let Some(k) = out.iter().position(|f| f.name.eq_ignore_ascii_case(&name)) {
                let line = diag::line_col(self.src, out[k].span.start).0;
                self.err(format!("{ctx}: the name is already used by the frame on line {line}"), name_span);
                continue;
            }
            if name == "tool" {
                self.errors.push(Diagnostic::new(format!("{ctx}: the name `tool` is reserved"), name_span).with_help(
                    "give the tool's pose in a [tool] table: it is fixed to the last link and `fk` ends there",
                ));
                continue;
            }
            if matches!(name.as_str(), "base" | "world") {
                self.err(format!("{ctx}: the name `{name}` is reserved for the base frame 0"), name_span);
                continue;
            }
            // `ik_<frame>` would be another function of the generated module.
            if ["free", "numeric", "with"].iter().any(|r| name.eq_ignore_ascii_case(r)) {
                self.errors.push(
                    Diagnostic::new(format!("{ctx}: the name `{name}` is reserved"), name_span).with_help(format!(
                        "the frame's inverse kinematics `ik_{}` would be another generated function",
                        name.to_lowercase()
                    )),
                );
                continue;
            }
            out.push(FixedFrame { name, parent, pose, span });
            parents.push(parent_span);
        }
        self.check_frames(&out, &parents, params, joints);
        out
    }

    fn points(&mut self, v: &Value<'_>, params: &[Param], joints: &[Joint], frames: &[FixedFrame]) -> Vec<Point> {
        let scope = Scope::new(params, joints);
        let defaults: Vec<f64> = params.iter().map(|p| p.default).collect();
        let known = |r: &FrameRef| match r {
            FrameRef::Link(i) => *i <= joints.len(),
            FrameRef::Named(n) => frames.iter().any(|f| &f.name == n),
        };
        let frame_names: Vec<String> =
            (0..=joints.len()).map(|i| i.to_string()).chain(frames.iter().map(|f| f.name.clone())).collect();
        let mut out: Vec<Point> = Vec::new();
        for (i, t, span) in self.array_of_tables(v, "points") {
            let ctx = format!("point {}", i + 1);
            for (key, _) in t {
                if !POINT_KEYS.contains(&key.get_ref().as_ref()) {
                    self.unknown_key(&format!("{ctx}: "), key, POINT_KEYS);
                }
            }
            let name = match t.get("name") {
                Some(n) => self.string(n, &format!("{ctx}: `name`")).map(|s| (s, n.span())),
                None => {
                    self.err(format!("{ctx}: missing `name`"), span.start..span.start + 1);
                    None
                }
            };
            let bad_frame = |this: &mut Self, r: &FrameRef, s: Range<usize>| {
                let d = Diagnostic::new(format!("{ctx}: unknown frame `{}`", r.name()), s);
                let help = match diag::suggest(&r.name(), frame_names.iter().map(String::as_str)) {
                    Some(x) => format!("did you mean `{x}`?"),
                    None => format!("the frames are: {}", frame_names.join(", ")),
                };
                this.errors.push(d.with_help(help));
            };
            let frame = match t.get("frame") {
                Some(f) => match self.frame_ref(f, &format!("{ctx}: `frame`")) {
                    Some(r) if known(&r) => Some(r),
                    Some(r) => {
                        bad_frame(self, &r, f.span());
                        None
                    }
                    None => None,
                },
                None => {
                    self.err(format!("{ctx}: missing `frame`"), span.start..span.start + 1);
                    None
                }
            };
            let position = match t.get("position") {
                Some(p) => self.formulas::<3>(p, &format!("{ctx}: `position`")),
                None => {
                    self.err(format!("{ctx}: missing `position` [x, y, z]"), span.start..span.start + 1);
                    None
                }
            };
            let mut express_in = vec![FrameRef::Link(0), FrameRef::Link(joints.len())];
            if let Some(list) = t.get("in") {
                match list.get_ref() {
                    DeValue::Array(items) => {
                        express_in.clear();
                        for item in items.iter() {
                            if let Some(r) = self.frame_ref(item, &format!("{ctx}: `in`")) {
                                if known(&r) {
                                    if !express_in.contains(&r) {
                                        express_in.push(r);
                                    }
                                } else {
                                    bad_frame(self, &r, item.span());
                                }
                            }
                        }
                    }
                    other => self
                        .err(format!("{ctx}: `in` must be an array of frames, found {}", describe(other)), list.span()),
                }
            }
            let (Some((name, name_span)), Some(frame), Some(position)) = (name, frame, position) else {
                continue;
            };
            if !is_identifier(&name) {
                self.err(format!("{ctx}: a point name must be an identifier, found \"{name}\""), name_span);
                continue;
            }
            if out.iter().any(|p| p.name.eq_ignore_ascii_case(&name)) {
                self.err(format!("{ctx}: the name `{name}` is already used by another point"), name_span);
                continue;
            }
            let at = format!("point `{name}`");
            if let Some(exact) = all(position.each_ref().map(|f| self.exact_length(&scope, f, &defaults, &at))) {
                self.exact.points.push(exact.map(|(p, _)| p));
            }
            out.push(Point { name, frame, position, express_in, span });
        }
        out
    }
}

fn describe(v: &DeValue<'_>) -> &'static str {
    match v {
        DeValue::String(_) => "a string",
        DeValue::Integer(_) => "an integer",
        DeValue::Float(_) => "a float",
        DeValue::Boolean(_) => "a boolean",
        DeValue::Datetime(_) => "a date",
        DeValue::Array(_) => "an array",
        DeValue::Table(_) => "a table",
    }
}

/// The help of a wrong count of free joints.
fn name_count(want: usize) -> String {
    let joints = if want == 1 { "one joint".to_string() } else { format!("{want} joints") };
    format!("name exactly {joints}: the closed form solves the other six")
}
