//! Tasks that give less than a pose (issue #36): `--position`, `--position --direction`,
//! `--direction`, `--position --yaw`. The goals come from the plain DH product
//! (`dhgen_tests::plain`, which no solver uses), and every solution is checked with it:
//! - on every robot of `robots/`, the extra ones and the vendors' small arms, each task's
//!   closed form with its free joints at the original values gives the original `q` among
//!   its solutions, each on the goal; a task without a closed form gets a numeric solution on
//!   the goal from a seed of zeros;
//! - a 5-joint arm's position with its two wrist joints given, a 6R arm's position and
//!   direction, the SCARAs' position and yaw: the original `q`;
//! - a goal moved out of reach gives no solution, never a wrong one.

use dhgen::ik::{Axis, Goal, Ik, Limits, Task};
use dhgen::urdf::UrdfOptions;
use dhgen::{Kinematics, Robot};
use dhgen_tests::plain::{M4, Plain};
use dhgen_tests::{robot_files, root, same_q};
use std::path::PathBuf;

/// Deterministic joint vectors in the middle 70% of each joint's limits.
fn configurations(robot: &Robot, n: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut state: u64 = seed;
    let mut next = move || {
        state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..n)
        .map(|_| {
            robot
                .joints
                .iter()
                .map(|j| {
                    let [lo, hi] = j.limits.unwrap_or([-3.0, 3.0]);
                    0.5 * (lo + hi) + 0.7 * (next() - 0.5) * (hi - lo)
                })
                .collect()
        })
        .collect()
}

/// Every robot the tasks are tried on.
fn robots() -> Vec<(String, Robot)> {
    let mut out: Vec<(String, Robot)> = robot_files()
        .into_iter()
        .chain(["baxter", "gen3", "rx90"].map(|n| root().join(format!("tests/robots_extra/{n}.toml"))))
        .map(|p| (p.display().to_string(), Robot::from_file(&p).unwrap_or_else(|e| panic!("{e}"))))
        .collect();
    for arm in ["al5d", "px100", "px150", "so100"] {
        let path: PathBuf = root().join(format!("tests/urdf/{arm}.urdf"));
        let robot = Robot::open(&path, &UrdfOptions::new().with_tip("tool0")).unwrap_or_else(|e| panic!("{e}"));
        out.push((arm.into(), robot));
    }
    out
}

fn column(m: &M4, c: usize) -> [f64; 3] {
    [m[0][c], m[1][c], m[2][c]]
}

/// The goal of `task` at the pose `m`.
fn goal_at(task: Task, m: &M4) -> Goal {
    match task {
        Task::Position => Goal::Position(column(m, 3)),
        Task::Direction(a) => Goal::Direction(a, column(m, a.index())),
        Task::PositionDirection(a) => Goal::PositionDirection(column(m, 3), a, column(m, a.index())),
        Task::PositionYaw | Task::Pose => unreachable!("solved as poses"),
    }
}

/// How far the pose `m` is from the goal, computed here: the distance between the origins over
/// the arm's size, and the angle between the axis and the direction.
fn miss(goal: &Goal, m: &M4, scale: f64) -> f64 {
    let dist = |p: &[f64; 3]| (0..3).map(|i| (m[i][3] - p[i]).powi(2)).sum::<f64>().sqrt() / scale;
    let angle = |a: Axis, d: &[f64; 3]| {
        let u = column(m, a.index());
        let n = d.iter().map(|x| x * x).sum::<f64>().sqrt();
        let dot: f64 = (0..3).map(|i| u[i] * d[i] / n).sum();
        let cross = [u[1] * d[2] - u[2] * d[1], u[2] * d[0] - u[0] * d[2], u[0] * d[1] - u[1] * d[0]];
        (cross.iter().map(|x| x * x).sum::<f64>().sqrt() / n).atan2(dot)
    };
    match goal {
        Goal::Position(p) => dist(p),
        Goal::Direction(a, d) => angle(*a, d),
        Goal::PositionDirection(p, a, d) => dist(p).max(angle(*a, d)),
        _ => unreachable!(),
    }
}

/// The task's solver for the end frame, in the world.
fn solver(kin: &mut Kinematics, task: Task, free: Option<&[usize]>) -> Ik {
    let end = kin.robot.end_frame();
    Ik::derive_task(kin, &end, true, task, free)
}

#[test]
fn every_task_finds_the_original_q_on_every_robot() {
    let tasks = [Task::Position, Task::PositionDirection(Axis::Z), Task::Direction(Axis::Z)];
    let mut failures = Vec::new();
    let mut closed = 0;
    for (name, robot) in robots() {
        let mut kin = Kinematics::derive(&robot).unwrap_or_else(|e| panic!("{e}"));
        let params = robot.defaults();
        let plain = Plain::new(&robot, &params);
        let scale = 1.0 + robot.joints.len() as f64;
        for task in tasks {
            let ik = solver(&mut kin, task, None);
            closed += usize::from(ik.is_analytic());
            for (k, q) in configurations(&robot, 6, 0x7a5c_0001).into_iter().enumerate() {
                let goal = goal_at(task, &plain.fk(&q));
                // The free joints at the original values, the others' seed zero.
                let mut q0 = vec![0.0; q.len()];
                for &j in ik.free_joints() {
                    q0[j] = q[j];
                }
                let found = ik.solve_goal(&kin, &goal, &params, &q0, Limits::Ignore);
                let off: Vec<f64> = found.solutions.iter().map(|s| miss(&goal, &plain.fk(&s.q), scale)).collect();
                if off.iter().any(|&e| e > 1e-9) {
                    failures.push(format!("{name} {task:?} #{k}: a solution off the goal by {off:?}"));
                }
                let hit = found.solutions.iter().any(|s| same_q(&robot, &s.q, &q, 1e-6));
                if ik.is_analytic() && !hit {
                    failures.push(format!("{name} {task:?} #{k}: q = {q:?} not among {:?}", found.solutions));
                }
                if found.solutions.is_empty() {
                    failures.push(format!("{name} {task:?} #{k} ({}): no solution", found.method));
                }
            }
        }
    }
    assert!(failures.is_empty(), "{} failures:\n{}", failures.len(), failures.join("\n"));
    // Most tasks get a closed form: the test is not only of the numeric solver.
    assert!(closed >= 30, "only {closed} tasks with a closed form");
}

#[test]
fn a_five_joint_arm_reaches_a_position_with_its_wrist_given() {
    let path = root().join("tests/urdf/px150.urdf");
    let robot = Robot::open(&path, &UrdfOptions::new().with_tip("tool0")).unwrap_or_else(|e| panic!("{e}"));
    let mut kin = Kinematics::derive(&robot).unwrap_or_else(|e| panic!("{e}"));
    let params = robot.defaults();
    let plain = Plain::new(&robot, &params);
    let wrist = [3, 4];
    let ik = solver(&mut kin, Task::Position, Some(&wrist));
    assert!(ik.is_analytic(), "{:?}", ik.method);
    assert_eq!(ik.free_joints(), &wrist);
    for q in configurations(&robot, 20, 0x7a5c_0002) {
        let goal = goal_at(Task::Position, &plain.fk(&q));
        let q0 = [0.0, 0.0, 0.0, q[3], q[4]];
        let found = ik.solve_goal(&kin, &goal, &params, &q0, Limits::Keep);
        assert!(found.solutions.iter().any(|s| same_q(&robot, &s.q, &q, 1e-6)), "{q:?}: {found:?}");
        assert!(found.residual.position < 1e-9, "{found:?}");
    }
}

#[test]
fn six_joint_arms_reach_a_position_and_a_direction() {
    for file in ["puma560", "ur5", "irb2400", "stanford", "jaco"] {
        let robot = Robot::from_file(root().join(format!("robots/{file}.toml"))).unwrap_or_else(|e| panic!("{e}"));
        let mut kin = Kinematics::derive(&robot).unwrap_or_else(|e| panic!("{e}"));
        let params = robot.defaults();
        let plain = Plain::new(&robot, &params);
        let ik = solver(&mut kin, Task::PositionDirection(Axis::Z), None);
        let whole = Ik::derive(&mut kin);
        // A spherical wrist's arm gets a closed form of the task's equations (the wrist centre
        // from the position and the axis); the UR5's offset wrist the pose's closed form at the
        // direction completed to a rotation (q6 turns the tool about its z axis alone); the
        // Jaco, whose pose has no closed form (a general 6R arm), the numeric solver.
        let closed = file != "jaco";
        assert_eq!(ik.is_analytic(), closed, "{file}: {:?}", ik.method);
        assert_eq!(ik.completion.is_some(), file == "ur5", "{file}: {:?}", ik.completion);
        if closed {
            assert_eq!(ik.free_joints(), &[5], "{file}: the roll about the tool's axis is free");
        }
        for q in configurations(&robot, 12, 0x7a5c_0003) {
            let goal = goal_at(Task::PositionDirection(Axis::Z), &plain.fk(&q));
            let mut q0 = vec![0.0; 6];
            for &j in ik.free_joints() {
                q0[j] = q[j];
            }
            let found = ik.solve_goal(&kin, &goal, &params, &q0, Limits::Ignore);
            if closed {
                assert!(found.solutions.iter().any(|s| same_q(&robot, &s.q, &q, 1e-6)), "{file} {q:?}: {found:?}");
                // Every branch: as many as the pose's closed form gives at the same pose.
                let m = plain.fk(&q);
                let pose =
                    whole.solve_with(&kin, &nalgebra::Matrix4::from_fn(|i, j| m[i][j]), &params, &q, Limits::Ignore);
                assert!(
                    found.solutions.len() >= pose.solutions.len(),
                    "{file} {q:?}: {found:?} vs the pose's {pose:?}"
                );
            }
            assert!(!found.solutions.is_empty(), "{file} {q:?}: no solution");
            for s in &found.solutions {
                assert!(miss(&goal, &plain.fk(&s.q), 7.0) < 1e-9, "{file}: {s:?} off the goal");
            }
        }
    }
}

#[test]
fn scaras_reach_a_position_and_a_yaw() {
    let robot = Robot::from_file(root().join("robots/rh5ah55.toml")).unwrap_or_else(|e| panic!("{e}"));
    let model = dhgen::Model::derive(&robot).unwrap_or_else(|e| panic!("{e}"));
    let params = robot.defaults();
    let plain = Plain::new(&robot, &params);
    let chain = dhgen::numeric::Chain::new(&robot, &params).expect("evaluates");
    for q in configurations(&robot, 20, 0x7a5c_0004) {
        let m = plain.fk(&q);
        // The frame at q = 0 is unturned: the yaw is the angle of its x axis.
        let home = plain.fk(&[0.0; 4]);
        let yaw = m[1][0].atan2(m[0][0]) - home[1][0].atan2(home[0][0]);
        let goal = Goal::PositionYaw(column(&m, 3), yaw);
        let found = model.ik().solve_goal(model.kinematics(), &goal, &params, &[0.0; 4], Limits::Keep);
        assert!(found.solutions.iter().any(|s| same_q(&robot, &s.q, &q, 1e-6)), "{q:?}: {found:?}");
        for s in &found.solutions {
            assert!(plain.error(&plain.fk(&s.q), &m) < 1e-9, "{s:?} is not on the pose");
        }
        let pose = model.ik().yaw_pose(&chain, column(&m, 3), yaw);
        assert!(plain.error(&std::array::from_fn(|i| std::array::from_fn(|j| pose[(i, j)])), &m) < 1e-12);
    }
}

#[test]
fn a_position_out_of_reach_gives_no_solution() {
    let robot = Robot::from_file(root().join("robots/puma560.toml")).unwrap_or_else(|e| panic!("{e}"));
    let mut kin = Kinematics::derive(&robot).unwrap_or_else(|e| panic!("{e}"));
    let params = robot.defaults();
    for task in [Task::Position, Task::PositionDirection(Axis::Z)] {
        let ik = solver(&mut kin, task, None);
        let goal = match task {
            Task::Position => Goal::Position([3.0, 0.0, 0.0]),
            _ => Goal::PositionDirection([3.0, 0.0, 0.0], Axis::Z, [0.0, 0.0, 1.0]),
        };
        let found = ik.solve_goal(&kin, &goal, &params, &[0.0; 6], Limits::Ignore);
        assert!(found.solutions.is_empty(), "{task:?}: {found:?}");
        let (found, _) = ik.solve_goal_search(&kin, &goal, &params, &[0.0; 6], Limits::Ignore);
        assert!(found.solutions.is_empty(), "{task:?}: {found:?}");
    }
}

/// The generated task functions of `robots/` (`[ik] tasks`): the same solutions as the
/// interpreter's at the same goals and `q0`, the original `q` among them, each on the goal by
/// the plain product.
#[test]
fn the_generated_task_functions_agree_with_the_interpreter() {
    use generated::{puma560, rh5ah55};
    let robot = Robot::from_file(root().join("robots/puma560.toml")).unwrap_or_else(|e| panic!("{e}"));
    let model = dhgen::Model::derive(&robot).unwrap_or_else(|e| panic!("{e}"));
    let params = robot.defaults();
    let plain = Plain::new(&robot, &params);
    let [position, position_direction] = model.task_iks() else { panic!("two tasks in puma560.toml") };
    assert_eq!(position.free_joints(), &puma560::IK_POSITION_FREE);
    assert_eq!(position_direction.free_joints(), &puma560::IK_POSITION_DIRECTION_FREE);
    let sorted = |s: &[[f64; 6]]| {
        let mut v: Vec<Vec<f64>> = s.iter().map(|q| q.to_vec()).collect();
        v.sort_by(|a, b| a.partial_cmp(b).expect("no NaN"));
        v
    };
    for q in configurations(&robot, 20, 0x7a5c_0005) {
        let qa: [f64; 6] = q.clone().try_into().expect("six joints");
        let m = plain.fk(&q);
        let (p, z) = (column(&m, 3), column(&m, 2));
        // 6 decimals, as pasted: the solutions within 1e-5 of q.
        for (decimals, tol) in [(None, 1e-6), (Some(6), 1e-5)] {
            let round = |v: [f64; 3]| v.map(|x| decimals.map_or(x, |d| (x * 10f64.powi(d)).round() / 10f64.powi(d)));
            let (p, z) = (round(p), round(z));
            let g = puma560::ik_position(&p, &qa);
            let i = position.solve_goal(model.kinematics(), &Goal::Position(p), &params, &q, Limits::Keep);
            let interpreted: Vec<[f64; 6]> = i.solutions.iter().map(|s| s.q.clone().try_into().unwrap()).collect();
            assert_eq!(g.len(), i.solutions.len(), "{q:?}: {g:?} vs {i:?}");
            for (a, b) in sorted(g.solutions()).iter().zip(sorted(&interpreted)) {
                assert!(a.iter().zip(&b).all(|(x, y)| (x - y).abs() < 1e-9), "{a:?} vs {b:?}");
            }
            assert!(g.solutions().iter().any(|s| same_q(&robot, s, &q, tol)), "{q:?}: {g:?}");
            let g = puma560::ik_position_direction(&p, &z, &qa);
            let goal = Goal::PositionDirection(p, Axis::Z, z);
            let i = position_direction.solve_goal(model.kinematics(), &goal, &params, &q, Limits::Keep);
            assert_eq!(g.len(), i.solutions.len(), "{q:?}: {g:?} vs {i:?}");
            assert!(g.solutions().iter().any(|s| same_q(&robot, s, &q, tol)), "{q:?}: {g:?}");
            for s in g.solutions() {
                assert!(miss(&goal, &plain.fk(s), 1.0) < 1e-9, "{s:?} off the goal");
            }
        }
    }
    // The UR5's position and direction: the pose completed about the axis, every branch.
    let robot = Robot::from_file(root().join("robots/ur5.toml")).unwrap_or_else(|e| panic!("{e}"));
    let model = dhgen::Model::derive(&robot).unwrap_or_else(|e| panic!("{e}"));
    let params = robot.defaults();
    let plain = Plain::new(&robot, &params);
    let [position_direction] = model.task_iks() else { panic!("one task in ur5.toml") };
    assert!(position_direction.completion.is_some(), "{:?}", position_direction.method);
    assert_eq!(position_direction.free_joints(), &generated::ur5::IK_POSITION_DIRECTION_FREE);
    for q in configurations(&robot, 20, 0x7a5c_0007) {
        let qa: [f64; 6] = q.clone().try_into().expect("six joints");
        let m = plain.fk(&q);
        // 6 decimals: within 1e-4 of q (near the elbow's stretch, q3 = -0.069 here, the rounding
        // of 5e-7 moves the elbow by 1.5e-5); each solution on the rounded goal within 1e-9.
        for (decimals, tol) in [(None, 1e-6), (Some(6), 1e-4)] {
            let round = |v: [f64; 3]| v.map(|x| decimals.map_or(x, |d| (x * 10f64.powi(d)).round() / 10f64.powi(d)));
            let (p, z) = (round(column(&m, 3)), round(column(&m, 2)));
            let g = generated::ur5::ik_position_direction(&p, &z, &qa);
            let goal = Goal::PositionDirection(p, Axis::Z, z);
            let i = position_direction.solve_goal(model.kinematics(), &goal, &params, &q, Limits::Keep);
            assert_eq!(g.len(), i.solutions.len(), "{q:?}: {g:?} vs {i:?}");
            let interpreted: Vec<[f64; 6]> = i.solutions.iter().map(|s| s.q.clone().try_into().unwrap()).collect();
            for (a, b) in sorted(g.solutions()).iter().zip(sorted(&interpreted)) {
                assert!(a.iter().zip(&b).all(|(x, y)| (x - y).abs() < 1e-9), "{a:?} vs {b:?}");
            }
            assert!(g.solutions().iter().any(|s| same_q(&robot, s, &q, tol)), "{q:?}: {g:?}");
            for s in g.solutions() {
                assert!(miss(&goal, &plain.fk(s), 1.0) < 1e-9, "{s:?} off the goal");
                assert_eq!(s[5], q[5], "q6 is q0's");
            }
        }
    }
    // The SCARA's position and yaw.
    let robot = Robot::from_file(root().join("robots/rh5ah55.toml")).unwrap_or_else(|e| panic!("{e}"));
    let params = robot.defaults();
    let plain = Plain::new(&robot, &params);
    for q in configurations(&robot, 20, 0x7a5c_0006) {
        let m = plain.fk(&q);
        let home = plain.fk(&[0.0; 4]);
        let yaw = m[1][0].atan2(m[0][0]) - home[1][0].atan2(home[0][0]);
        let g = rh5ah55::ik_position_yaw(&column(&m, 3), yaw, &[0.0; 4]);
        assert!(g.solutions().iter().any(|s| same_q(&robot, s, &q, 1e-6)), "{q:?}: {g:?}");
    }
}
