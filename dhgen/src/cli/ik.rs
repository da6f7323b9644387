//! `dhgen ik`: a pose or a task, the solver it gets, and the solutions in text or JSON.

use super::*;
use dhgen::ik::{Axis, Goal};

/// Reads `--pose`: 12 or 16 numbers, row-major, with an orthonormal rotation.
fn pose(robot: &Robot, text: &str, params: &[f64]) -> Result<nalgebra::Matrix4<f64>, Failure> {
    let items: Vec<&str> = text.split(',').collect();
    if items.len() != 12 && items.len() != 16 {
        return Err(arg_error(
            format!("--pose has {} values", items.len()),
            Some("give 12 or 16 numbers, row-major: r11,r12,r13,px,r21,r22,r23,py,r31,r32,r33,pz[,0,0,0,1]".into()),
        ));
    }
    let mut m = nalgebra::Matrix4::identity();
    for (k, t) in items.iter().enumerate() {
        m[(k / 4, k % 4)] = value(robot, t, params, &format!("--pose, entry {}", k + 1))?;
    }
    let r = m.fixed_view::<3, 3>(0, 0).into_owned();
    let off = (r.transpose() * r - nalgebra::Matrix3::identity()).abs().max();
    if off > dhgen::ik::ORTHONORMAL || r.determinant() < 0.0 {
        return Err(arg_error(
            "--pose: the rotation part is not a rotation (orthonormal, determinant 1)".into(),
            Some(format!(
                "its columns are off orthonormal by {off:.2e}; a rotation within {:e} of one is projected onto the nearest",
                dhgen::ik::ORTHONORMAL
            )),
        ));
    }
    if items.len() == 16 && (m.row(3) - nalgebra::RowVector4::new(0.0, 0.0, 0.0, 1.0)).abs().max() > 1e-9 {
        return Err(arg_error("--pose: the last row of a 4x4 pose must be 0,0,0,1".into(), None));
    }
    Ok(m)
}

/// What `dhgen ik` is asked to reach: `--pose` or `--config`, of `--frame`.
pub(crate) struct IkTarget<'a> {
    pub pose: Option<&'a str>,
    pub config: Option<&'a str>,
    pub frame: Option<&'a str>,
    pub task: TaskArgs<'a>,
}

/// A task instead of a pose: `--position`, `--direction` (with `--axis`), `--yaw`.
pub(crate) struct TaskArgs<'a> {
    pub position: Option<&'a str>,
    pub direction: Option<&'a str>,
    pub axis: Option<&'a str>,
    pub yaw: Option<&'a str>,
}

/// Three numbers, comma-separated (`--position`, `--direction`).
fn triple(robot: &Robot, text: &str, params: &[f64], option: &str) -> Result<[f64; 3], Failure> {
    let items: Vec<&str> = text.split(',').collect();
    if items.len() != 3 {
        return Err(arg_error(format!("{option} has {} values", items.len()), Some("give three: X,Y,Z".into())));
    }
    let mut out = [0.0; 3];
    for (k, t) in items.iter().enumerate() {
        out[k] = value(robot, t, params, &format!("{option}, entry {}", k + 1))?;
    }
    Ok(out)
}

/// The goal of the task options, `None` without them (a pose).
fn task_goal(robot: &Robot, task: &TaskArgs<'_>, params: &[f64]) -> Result<Option<Goal>, Failure> {
    let axis = match task.axis {
        None => Axis::Z,
        Some(a) => Axis::parse(a).ok_or_else(|| unknown("--axis", "axis", a, &["x", "y", "z"], String::new()))?,
    };
    let position = task.position.map(|t| triple(robot, t, params, "--position")).transpose()?;
    let direction = task.direction.map(|t| triple(robot, t, params, "--direction")).transpose()?;
    if let Some(d) = direction
        && d.iter().map(|x| x * x).sum::<f64>().partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater)
    {
        return Err(arg_error("--direction: the direction has length zero".into(), None));
    }
    let yaw = task.yaw.map(|t| value(robot, t, params, "--yaw")).transpose()?;
    Ok(match (position, direction, yaw) {
        (Some(p), None, Some(y)) => Some(Goal::PositionYaw(p, y)),
        (Some(p), Some(d), _) => Some(Goal::PositionDirection(p, axis, d)),
        (Some(p), None, None) => Some(Goal::Position(p)),
        (None, Some(d), _) => Some(Goal::Direction(axis, d)),
        (None, None, _) => None,
    })
}

pub(crate) fn ik(
    file: &RobotInput,
    IkTarget { pose: pose_text, config, frame, task }: IkTarget<'_>,
    (q0, free): (Option<&str>, &[String]),
    overrides: &[String],
    limits: dhgen::ik::Limits,
    json: bool,
) -> Result<(), Failure> {
    let model = load(file)?;
    let robot = model.robot();
    let params = parameters(robot, overrides)?;
    let target_frame = match frame {
        None => robot.end_frame(),
        Some(f) => {
            let r = FrameRef::parse(f);
            if !robot.has_frame(&r) {
                return Err(unknown_frame(robot, f));
            }
            r
        }
    };
    // The model's inverse kinematics is of the end frame in the world, and of each fixed frame
    // in frame 0 (through the end frame's when it is on the last link); a link frame's is
    // derived here, on a copy of the forward kinematics (whose context its expressions use).
    let chain = dhgen::numeric::Chain::new(robot, &params)?;
    let goal = task_goal(robot, &task, &params)?;
    let frame_pose = match (pose_text, goal) {
        (Some(t), _) => pose(robot, t, &params)?,
        // A yaw is a pose: the position, and the rotation at q = 0 turned about the base's z.
        (None, Some(Goal::PositionYaw(p, yaw))) => {
            let home = vec![0.0; robot.dof()];
            let mut m = match frame {
                None => model.ik().pose_of(&chain, &home),
                Some(_) => chain.frame(&home, &target_frame).expect("the frame exists"),
            };
            let (s, c) = yaw.sin_cos();
            let rz = nalgebra::Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0);
            let r = rz * m.fixed_view::<3, 3>(0, 0);
            m.fixed_view_mut::<3, 3>(0, 0).copy_from(&r);
            m.fixed_view_mut::<3, 1>(0, 3).copy_from(&nalgebra::Vector3::from(p));
            m
        }
        (None, Some(_)) => nalgebra::Matrix4::identity(),
        (None, None) => {
            let q = joint_values(robot, None, config, &params, "--pose")?;
            // Without --frame, what `fk` returns (in the world); else T0F.
            match frame {
                None => model.ik().pose_of(&chain, &q),
                Some(_) => chain.frame(&q, &target_frame).expect("the frame exists"),
            }
        }
    };
    let partial = goal.filter(|g| g.task().known().is_some());
    let other;
    let (kin, solver, target) = match frame.map(|f| model.frame_ik(f)) {
        None => (model.kinematics(), model.ik(), frame_pose),
        Some(Some(fik)) => {
            let (solver, target) = fik.solver(model.ik(), &model.kinematics().ctx, &frame_pose, &params);
            (model.kinematics(), solver, target)
        }
        Some(None) => {
            let mut kin = model.kinematics().clone();
            let ik = dhgen::ik::Ik::derive_for(&mut kin, &target_frame, false);
            other = (kin, ik);
            (&other.0, &other.1, frame_pose)
        }
    };
    let mut q0 = match q0 {
        Some(t) => joint_values(robot, Some(t), None, &params, "--q0")?,
        None => vec![0.0; robot.dof()],
    };
    // --free: joints at values, each once: the model's free joints, or another choice of as
    // many (its closed form or elimination derived here, on a copy of the forward kinematics);
    // without --free the model's free joints are searched.
    let all: Vec<&str> = robot.joints.iter().map(|j| j.name.as_str()).collect();
    let mut given: Vec<usize> = Vec::new();
    for f in free {
        let Some((name, v)) = f.split_once('=') else {
            return Err(arg_error(format!("--free `{f}`: expected JOINT=VALUE"), None));
        };
        let name = name.trim();
        let Some(i) = all.iter().position(|n| *n == name) else {
            return Err(unknown("--free", "joint", name, &all, String::new()));
        };
        if given.contains(&i) {
            return Err(arg_error(format!("--free gives `{name}` twice"), None));
        }
        q0[i] = value(robot, v, &params, &format!("--free {name}"))?;
        given.push(i);
    }
    given.sort_unstable();
    let derived;
    let (kin, solver) = if let Some(g) = &partial {
        let task = g.task();
        let (link, frame_name) = (solver.link, target_frame.name());
        let names = |set: &[usize]| set.iter().map(|&i| all[i]).collect::<Vec<_>>().join(", ");
        if let Some(&i) = given.iter().find(|&&i| i >= link) {
            return Err(arg_error(
                format!("--free {}: the joint does not move frame {frame_name}", all[i]),
                Some(format!("the joints that move it: {}", all[..link].join(", "))),
            ));
        }
        let needed = link.saturating_sub(task.dof());
        if !given.is_empty() && given.len() != needed {
            return Err(arg_error(
                format!(
                    "--free gives {} joint(s), but the {} task fixes {} of the pose's 6 degrees of freedom and leaves {needed} of the {link} joints that move frame {frame_name} free",
                    given.len(),
                    task.name(),
                    task.dof()
                ),
                Some(format!("give {needed} of {}, or none (searched from --q0)", all[..link].join(", "))),
            ));
        }
        let mut k = kin.clone();
        let chosen = (!given.is_empty()).then_some(given.as_slice());
        let mut ik = dhgen::ik::Ik::derive_task(&mut k, &target_frame, frame.is_none(), task, chosen);
        if !given.is_empty() && !ik.is_analytic() {
            // No closed form with them given: the numeric solver, those joints held.
            if let dhgen::ik::Method::Numeric(why) = &ik.method {
                eprintln!(
                    "note: with {} given, the other joints of {} have no closed form for the {} task ({why}): solved numerically from --q0, {} held",
                    names(&given),
                    robot.name,
                    task.name(),
                    names(&given)
                );
            }
            ik.held = given.clone();
        }
        derived = (k, ik);
        (&derived.0, &derived.1)
    } else if given.is_empty() || given == solver.free_joints() {
        (kin, solver)
    } else {
        let (link, frame_name) = (solver.link, solver.frame.name());
        let names = |set: &[usize]| set.iter().map(|&i| all[i]).collect::<Vec<_>>().join(", ");
        if let Some(&i) = given.iter().find(|&&i| i >= link) {
            return Err(arg_error(
                format!("--free {}: the joint does not move frame {frame_name}", all[i]),
                Some(format!("the joints that move it: {}", all[..link].join(", "))),
            ));
        }
        let needed = link.saturating_sub(6);
        if needed == 0 {
            return Err(arg_error(
                format!(
                    "--free {}: no joint of {} is free: the pose of frame {frame_name} fixes the {link} joints that move it",
                    names(&given),
                    robot.name
                ),
                None,
            ));
        }
        if given.len() != needed {
            let model = solver.free_joints();
            let help = if model.is_empty() {
                format!("give {needed} of {}", all[..link].join(", "))
            } else {
                format!("give {needed}, e.g. the model's: {}", names(model))
            };
            return Err(arg_error(
                format!(
                    "--free gives {} joint(s), but the pose of frame {frame_name} leaves {needed} of the {link} joints that move it free",
                    given.len()
                ),
                Some(help),
            ));
        }
        let mut k = kin.clone();
        let mut ik = dhgen::ik::Ik::derive_with(&mut k, &solver.frame, solver.world, &given);
        if ik.free_joints() != given.as_slice() {
            // Neither a closed form nor an elimination with them given: the numeric solver,
            // those joints held.
            if let dhgen::ik::Method::Numeric(why) = &ik.method {
                eprintln!(
                    "note: with {} given, the other joints of {} have neither a closed form nor an elimination ({why}): solved numerically from --q0, {} held",
                    names(&given),
                    robot.name,
                    names(&given)
                );
            }
            ik.elimination = None;
            ik.held = given.clone();
        }
        derived = (k, ik);
        (&derived.0, &derived.1)
    };
    let free_joints = solver.free_joints();
    let names: Vec<&str> = free_joints.iter().map(|&i| robot.joints[i].name.as_str()).collect();
    let (found, free_values) = if let Some(g) = &partial {
        if given.is_empty() {
            solver.solve_goal_search(kin, g, &params, &q0, limits)
        } else {
            let values = free_joints.iter().map(|&i| q0[i]).collect();
            (solver.solve_goal(kin, g, &params, &q0, limits), values)
        }
    } else if given.is_empty() {
        solver.solve_search(kin, &target, &params, &q0, limits)
    } else {
        let values = free_joints.iter().map(|&i| q0[i]).collect();
        (solver.solve_with(kin, &target, &params, &q0, limits), values)
    };
    let free_text: Vec<String> =
        names.iter().zip(&free_values).map(|(n, v)| format!("{n} = {}", text::format_number(*v))).collect();
    let labels: Vec<String> = found.solutions.iter().map(|s| solver.branch_label(robot, s.branch)).collect();
    if json {
        let sols: Vec<&Vec<f64>> = found.solutions.iter().map(|s| &s.q).collect();
        let out = serde_json::json!({
            "robot": robot.name,
            "frame": target_frame.name(),
            "task": goal.map_or("pose", |g| g.task().name()),
            "method": found.method,
            "free": names.iter().zip(&free_values).map(|(n, v)| serde_json::json!({"joint": n, "value": v})).collect::<Vec<_>>(),
            "solutions": sols,
            "branches": labels,
            "outside_limits": found.outside_limits.len(),
            "residual": {"position": found.residual.position, "orientation": found.residual.orientation},
            "projected": found.projected,
        });
        println!("{out}");
    } else {
        let n = found.solutions.len();
        let outside = found.outside_limits.len();
        let plural = |n: usize| if n == 1 { "" } else { "s" };
        let what = match &goal {
            Some(g) => format!(
                "the {} task of frame {}",
                g.task().name().replace('_', " and "),
                robot.frame_title(&target_frame)
            ),
            None => format!("frame {}", robot.frame_title(&target_frame)),
        };
        let mut head = format!("ik of {} for {what} ({})", robot.name, found.method);
        if !free_text.is_empty() {
            let how = if given.is_empty() { "searched from --q0" } else { "given" };
            head = format!("{head} at {} ({how})", free_text.join(", "));
        } else if !names.is_empty() {
            head = format!("{head}, free joints {} searched from --q0", names.join(", "));
        }
        if n == 0 && outside > 0 {
            let all = if outside == 1 { "outside" } else { "all outside" };
            println!(
                "{head}: {outside} solution{}, {all} the joint limits (--ignore-limits lists them)",
                plural(outside)
            );
        } else {
            println!("{head}: {n} solution{}", plural(n));
        }
        if found.projected > 8.0 * f64::EPSILON && found.projected.is_finite() {
            println!(
                "  the rotation was off orthonormal by {:.2e}: projected onto the nearest rotation",
                found.projected
            );
        }
        for (s, l) in found.solutions.iter().zip(&labels) {
            let q: Vec<String> = s.q.iter().map(|x| text::format_number(*x)).collect();
            println!("  q = [{}]  ({l})", q.join(", "));
        }
        if n > 0 {
            let r = found.residual;
            let reached = r.position <= dhgen::ik::TOLERANCE * chain.scale() && r.orientation <= dhgen::ik::TOLERANCE;
            let how = if reached && goal.is_some() {
                "the task is reached"
            } else if reached {
                "the pose is reached"
            } else {
                "the position is reached, the rotation as nearly as the joints allow"
            };
            println!("  residual: position {:.2e}, orientation {:.2e} rad ({how})", r.position, r.orientation);
        }
        if n > 0 && outside > 0 {
            println!("  and {outside} more outside the joint limits (--ignore-limits lists them)");
        } else if n == 0 && outside == 0 && found.method == "numeric" {
            println!(
                "  no solution from --q0 nor from {} seeds spread over the joint limits: the {} is likely out of reach",
                dhgen::ik::RESTARTS,
                if partial.is_some() { "task" } else { "pose" }
            );
        } else if n == 0 && outside == 0 && partial.is_some() {
            println!("  the task is out of reach");
        } else if n == 0 && outside == 0 && solver.link < 6 && solver.is_analytic() {
            println!("  the position is out of reach");
        } else if n == 0 && outside == 0 {
            println!("  the pose is out of reach");
        }
        // A closed form a sub-millimetre offset keeps away (said on stderr too, with the JSON).
        if found.method != "analytic" {
            for m in robot.urdf.iter().flat_map(|u| &u.near_misses) {
                println!("  no closed form: {m}");
            }
        }
    }
    if json && found.method != "analytic" {
        for m in robot.urdf.iter().flat_map(|u| &u.near_misses) {
            eprintln!("note: no closed form: {m}");
        }
    }
    Ok(())
}
