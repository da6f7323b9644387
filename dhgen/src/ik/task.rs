//! Tasks: what the user wants the frame to do, when it is less than a full pose.
//!
//! - [`Task::Pose`]: the full pose (the model's [`Ik`]);
//! - [`Task::Position`]: the frame's origin at a point;
//! - [`Task::Direction`]: one of the frame's axes along a direction (a camera, a pan-tilt head);
//! - [`Task::PositionDirection`]: both (a drill, a nozzle: the roll about the axis is free);
//! - [`Task::PositionYaw`]: the origin at a point and the frame turned about the base's `z` by an
//!   angle from its rotation at `q = 0` (SCARAs, palletizers): a full pose, solved as one.
//!
//! A task that fixes `m` of the pose's six degrees of freedom leaves `n - m` of an arm's `n`
//! joints free: given (`--free`), else searched outward from `q0`. Paul's method derives a closed
//! form in the other joints from the equations whose pose side holds only the task's entries (the
//! origin is the last column of `T(0,j)⁻¹ U`, an axis one of its rotation columns): every
//! branch, as for a pose. Where it finds none, a numeric solver of the task's equations
//! ([`runtime::ik_task_lm`]).

use super::runtime::{self, IkGoal};
use super::{Completion, Ik, JointValue, Limits, Method, Residual, Solutions, TOLERANCE};
use crate::kinematics::Kinematics;
use crate::numeric::Chain;
use crate::robot::FrameRef;
use crate::robot::JointKind;
use nalgebra::{Matrix4, Vector3};

/// An axis of a frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Axis {
    /// `x`.
    X,
    /// `y`.
    Y,
    /// `z`.
    Z,
}

impl Axis {
    /// 0, 1 or 2: the rotation column.
    pub fn index(self) -> usize {
        match self {
            Axis::X => 0,
            Axis::Y => 1,
            Axis::Z => 2,
        }
    }

    /// `x`, `y` or `z`.
    pub fn name(self) -> &'static str {
        ["x", "y", "z"][self.index()]
    }

    /// `x`, `y` or `z` (any case).
    pub fn parse(text: &str) -> Option<Axis> {
        match text.trim().to_ascii_lowercase().as_str() {
            "x" => Some(Axis::X),
            "y" => Some(Axis::Y),
            "z" => Some(Axis::Z),
            _ => None,
        }
    }
}

/// What a task gives of the frame's pose.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Task {
    /// The full pose.
    Pose,
    /// The origin.
    Position,
    /// An axis's direction.
    Direction(Axis),
    /// The origin and an axis's direction.
    PositionDirection(Axis),
    /// The origin, and the rotation about the base's `z` from the rotation at `q = 0`.
    PositionYaw,
}

impl Task {
    /// The names a robot file's `[ik] tasks` and the generated functions use (`ik_position`).
    pub const NAMES: [&'static str; 5] = ["pose", "position", "direction", "position_direction", "position_yaw"];

    /// How many of the pose's six degrees of freedom the task fixes.
    pub fn dof(self) -> usize {
        match self {
            Task::Pose => 6,
            Task::Position => 3,
            Task::Direction(_) => 2,
            Task::PositionDirection(_) => 5,
            Task::PositionYaw => 4,
        }
    }

    /// The task's name ([`Task::NAMES`]).
    pub fn name(self) -> &'static str {
        match self {
            Task::Pose => "pose",
            Task::Position => "position",
            Task::Direction(_) => "direction",
            Task::PositionDirection(_) => "position_direction",
            Task::PositionYaw => "position_yaw",
        }
    }

    /// The task of a name of [`Task::NAMES`], its axis `axis` where it has one.
    pub fn parse(name: &str, axis: Axis) -> Option<Task> {
        Some(match name {
            "pose" => Task::Pose,
            "position" => Task::Position,
            "direction" => Task::Direction(axis),
            "position_direction" => Task::PositionDirection(axis),
            "position_yaw" => Task::PositionYaw,
            _ => return None,
        })
    }

    /// The entries of the pose's 3×4 upper part (row-major) the task gives, or `None` for every
    /// one ([`Task::Pose`], and [`Task::PositionYaw`], which is solved as a pose).
    pub fn known(self) -> Option<[bool; 12]> {
        let column = |c: usize| std::array::from_fn(|k| k % 4 == c);
        let or = |a: [bool; 12], b: [bool; 12]| std::array::from_fn(|k| a[k] || b[k]);
        match self {
            Task::Pose | Task::PositionYaw => None,
            Task::Position => Some(column(3)),
            Task::Direction(a) => Some(column(a.index())),
            Task::PositionDirection(a) => Some(or(column(3), column(a.index()))),
        }
    }
}

/// A task with its values.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Goal {
    /// The full pose.
    Pose(Matrix4<f64>),
    /// The origin at a point.
    Position([f64; 3]),
    /// An axis along a direction (any length but zero).
    Direction(Axis, [f64; 3]),
    /// The origin at a point, an axis along a direction.
    PositionDirection([f64; 3], Axis, [f64; 3]),
    /// The origin at a point, the rotation about the base's `z` (radians) from the one at `q = 0`.
    PositionYaw([f64; 3], f64),
}

impl Goal {
    /// The task it gives values to.
    pub fn task(&self) -> Task {
        match self {
            Goal::Pose(_) => Task::Pose,
            Goal::Position(_) => Task::Position,
            Goal::Direction(a, _) => Task::Direction(*a),
            Goal::PositionDirection(_, a, _) => Task::PositionDirection(*a),
            Goal::PositionYaw(..) => Task::PositionYaw,
        }
    }

    /// The goal as the runtime reads it, its direction made a unit vector; `None` for a
    /// direction of zero length.
    fn runtime(&self) -> Option<IkGoal> {
        let unit = |d: &[f64; 3]| {
            let n = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
            (n > 0.0 && n.is_finite()).then(|| [d[0] / n, d[1] / n, d[2] / n])
        };
        Some(match self {
            Goal::Pose(_) | Goal::PositionYaw(..) => return None,
            Goal::Position(p) => (Some(*p), None),
            Goal::Direction(a, d) => (None, Some((a.index(), unit(d)?))),
            Goal::PositionDirection(p, a, d) => (Some(*p), Some((a.index(), unit(d)?))),
        })
    }
}

impl Ik {
    /// The inverse kinematics of the task `task` for frame `frame` (its pose in the world or in
    /// frame 0, as [`Ik::derive_for`]), with the joints `free` given: for a pose, the model's
    /// own; for a position yaw, the pose's with `free`; else a closed form over the task's
    /// equations where Paul's method gives one, else the numeric solver of the task
    /// ([`Ik::solve_goal`]). `free` takes `n - m` of the `n` joints that move the frame (`m` the
    /// task's [`Task::dof`]); `None` picks them: the first set, nearest the tip first
    /// (`q4 q5 q6`, then `q3 q5 q6`, ...), whose other joints get a closed form, else none.
    ///
    /// # Panics
    /// When `frame` is not a frame of the robot.
    pub fn derive_task(kin: &mut Kinematics, frame: &FrameRef, world: bool, task: Task, free: Option<&[usize]>) -> Ik {
        let (link, _) = kin.from_link(frame);
        let Some(known) = task.known() else {
            return match free {
                Some(f) if !f.is_empty() => Ik::derive_with(kin, frame, world, f),
                _ => Ik::derive_for(kin, frame, world),
            };
        };
        let derive = |kin: &mut Kinematics, free: &[usize]| {
            let mut free = free.to_vec();
            free.sort_unstable();
            free.dedup();
            let mut ik = Ik::derive_partial(kin, frame, world, &free, known);
            ik.task = task;
            ik
        };
        // The joints that move neither the origin nor the axis the task gives (a wrist's roll
        // about the tool's axis) are free whatever the count says; the others are chosen.
        let idle = idle_joints(kin, frame, task, link);
        if let Some(f) = free {
            let ik = derive(kin, f);
            if ik.is_analytic() {
                return ik;
            }
            let mut f = f.to_vec();
            f.sort_unstable();
            f.dedup();
            return match Ik::derive_completion(kin, frame, world, task, &idle) {
                Some(c) if c.free_joints() == f.as_slice() => c,
                _ => ik,
            };
        }
        let movers: Vec<usize> = (0..link).filter(|i| !idle.contains(i)).collect();
        let left = link.saturating_sub(task.dof()).saturating_sub(idle.len());
        let mut first = None;
        for choice in combinations_from_tip(movers.len(), left).into_iter().take(MAX_CHOICES) {
            let mut choice: Vec<usize> = choice.iter().map(|&k| movers[k]).collect();
            choice.extend(&idle);
            let ik = derive(kin, &choice);
            if ik.is_analytic() {
                return ik;
            }
            first.get_or_insert(ik);
        }
        if let Some(c) = Ik::derive_completion(kin, frame, world, task, &idle) {
            return c;
        }
        let mut ik = first.unwrap_or_else(|| derive(kin, &[]));
        // No closed form: the numeric solver moves every joint from q0.
        if let Method::Numeric(_) = ik.method {
            ik.elimination = None;
        }
        ik
    }

    /// A position and a direction solved as the pose ([`Completion`]): where a revolute joint
    /// among `idle` (the one nearest the tip) turns the frame about the task's axis and the pose
    /// has a closed form that does not take that joint as given.
    fn derive_completion(
        kin: &mut Kinematics,
        frame: &FrameRef,
        world: bool,
        task: Task,
        idle: &[usize],
    ) -> Option<Ik> {
        let Task::PositionDirection(_) = task else { return None };
        let &joint = idle.iter().rev().find(|&&j| kin.robot.joints[j].kind == JointKind::Revolute)?;
        let mut ik = Ik::derive_for(kin, frame, world);
        let Method::Analytic(a) = &ik.method else { return None };
        if a.free.contains(&joint) {
            return None;
        }
        let mut free = a.free.clone();
        free.push(joint);
        free.sort_unstable();
        ik.task = task;
        ik.completion = Some(Completion { joint, free });
        Some(ik)
    }

    /// Every solution of `goal` ([`Goal`]), with the parameters `params` (the file's order): the
    /// joints the task leaves free at their values in `q0` (every branch of the closed form
    /// there), `q0` the numeric solver's seed. A [`Goal::Pose`] is [`Ik::solve_with`]; a
    /// [`Goal::PositionYaw`] the pose it makes ([`Ik::yaw_pose`]). [`Solutions::residual`] is the
    /// distance to the point and the angle between the axis and the direction.
    ///
    /// # Panics
    /// When `params` or `q0` do not have one value per parameter and per joint.
    pub fn solve_goal(&self, kin: &Kinematics, goal: &Goal, params: &[f64], q0: &[f64], limits: Limits) -> Solutions {
        let robot = &kin.robot;
        let chain = Chain::new(robot, params).expect("the parameters were checked");
        match goal {
            Goal::Pose(m) => return self.solve_with(kin, m, params, q0, limits),
            Goal::PositionYaw(p, yaw) => {
                return self.solve_with(kin, &self.yaw_pose(&chain, *p, *yaw), params, q0, limits);
            }
            _ => {}
        }
        let mut out = Solutions {
            solutions: Vec::new(),
            outside_limits: Vec::new(),
            method: if self.is_analytic() { "analytic" } else { "numeric" },
            residual: Residual::default(),
            projected: 0.0,
        };
        let Some(g) = goal.runtime() else { return out };
        let scale = chain.scale();
        let fk = |q: &[f64]| -> [[f64; 4]; 4] {
            let m = self.pose_of(&chain, q);
            std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)]))
        };
        let jacobian_end = |q: &[f64], out: &mut [f64]| {
            let n = q.len();
            let m = self.pose_of(&chain, q);
            for (k, c) in self.jacobian(&chain, q).iter().enumerate() {
                for r in 0..3 {
                    out[r * n + k] = (0..3).map(|i| m[(i, r)] * c[i]).sum();
                    out[(r + 3) * n + k] = (0..3).map(|i| m[(i, r)] * c[3 + i]).sum();
                }
            }
        };
        let bounds: Vec<Option<[f64; 2]>> = match limits {
            Limits::Keep => robot.joints.iter().map(|j| j.limits).collect(),
            Limits::Ignore => vec![None; robot.dof()],
        };
        let flat = crate::numeric::bounds(&bounds);
        let revolute = robot.revolute_mask();
        let n = robot.dof();
        let mut work = vec![0.0; runtime::ik_task_work(n)];
        // The free joints held at their values while a candidate is polished.
        let mut held: Vec<(f64, f64)> = vec![(f64::NEG_INFINITY, f64::INFINITY); n];
        for &j in self.free_joints() {
            held[j] = (q0[j], q0[j]);
        }
        let residual = |q: &[f64]| {
            let (p, o) = runtime::ik_task_residual(&g, &fk(q));
            Residual { position: p, orientation: o }
        };
        let keep = |out: &mut Solutions, q: Vec<f64>, branch: u32| {
            let r = residual(&q);
            super::solve::keep_solution(out, q, branch, r, (&revolute, &flat, scale));
        };
        if let Some(c) = &self.completion {
            // The pose the direction completes to, every branch without the limits; then the
            // joint that turns the frame about the axis at its given value, and the limits.
            let (Some(p), Some((axis, d))) = g else { return out };
            let pose = runtime::ik_complete_pose(&p, axis, &d);
            let full = self.solve_with(kin, &Matrix4::from_fn(|i, j| pose[i][j]), params, q0, Limits::Ignore);
            for s in full.solutions {
                let mut q = s.q;
                q[c.joint] = q0[c.joint];
                keep(&mut out, q, s.branch);
            }
            super::solve::nearest_first(&mut out.solutions, q0);
            return out;
        }
        let mut polish = |q: &mut Vec<f64>, limits: &[(f64, f64)], iterations: usize| {
            runtime::ik_task_lm(&g, q, fk, jacobian_end, limits, (scale, 1e-12, iterations), &mut work)
        };
        match &self.method {
            Method::Analytic(a) => {
                let pose: [f64; 12] = std::array::from_fn(|k| {
                    let (r, c) = (k / 4, k % 4);
                    match (c, g.1) {
                        (3, _) => g.0.map_or(f64::NAN, |p| p[r]),
                        (c, Some((axis, d))) if c == axis => d[r],
                        _ => f64::NAN,
                    }
                });
                for (mut q, branch) in a.candidates(&kin.ctx, &pose, params, q0, scale) {
                    if runtime::ik_task_error(&g, &fk(&q), scale) <= TOLERANCE || polish(&mut q, &held, 30) {
                        keep(&mut out, q, branch);
                    }
                }
            }
            Method::Numeric(_) => {
                let budget = (super::RESTARTS, 200, super::RESTART_ITERATIONS, 1);
                let mut seed = q0.to_vec();
                // The joints given to the numeric solver held at their values.
                let mut bounded = flat.clone();
                for &j in &self.held {
                    bounded[j] = (q0[j], q0[j]);
                }
                runtime::ik_search(q0, (&flat, &revolute, scale), budget, &mut seed, |s, iterations| {
                    let mut q = s.to_vec();
                    let found = polish(&mut q, &bounded, iterations);
                    if found {
                        keep(&mut out, q, 0);
                    }
                    usize::from(found)
                });
            }
        }
        super::solve::nearest_first(&mut out.solutions, q0);
        out
    }

    /// [`Ik::solve_goal`] with the free joints searched outward from their values in `q0`
    /// ([`runtime::ik_free_search`], [`super::SWEEP`]) until the closed form gives a solution
    /// within the limits, as [`Ik::solve_search`] does for a pose; with those values.
    ///
    /// # Panics
    /// When `params` or `q0` do not have one value per parameter and per joint.
    pub fn solve_goal_search(
        &self,
        kin: &Kinematics,
        goal: &Goal,
        params: &[f64],
        q0: &[f64],
        limits: Limits,
    ) -> (Solutions, Vec<f64>) {
        if let Goal::Pose(m) = goal {
            return self.solve_search(kin, m, params, q0, limits);
        }
        let free = self.free_joints().to_vec();
        let first = self.solve_goal(kin, goal, params, q0, limits);
        if free.is_empty() || !first.solutions.is_empty() {
            let values = free.iter().map(|&j| q0[j]).collect();
            return (first, values);
        }
        let robot = &kin.robot;
        let chain = Chain::new(robot, params).expect("the parameters were checked");
        let bounds: Vec<Option<[f64; 2]>> = robot.joints.iter().map(|j| j.limits).collect();
        let flat = crate::numeric::bounds(&bounds);
        let revolute = robot.revolute_mask();
        let mut values = vec![0.0; free.len()];
        let mut best = None;
        runtime::ik_free_search(q0, &free, (&flat, &revolute, chain.scale()), super::SWEEP, &mut values, |v| {
            let mut at = q0.to_vec();
            for (&j, x) in free.iter().zip(v) {
                at[j] = *x;
            }
            let found = self.solve_goal(kin, goal, params, &at, limits);
            let done = !found.solutions.is_empty();
            if done {
                best = Some((found, v.to_vec()));
            }
            done
        });
        best.unwrap_or_else(|| {
            let values = free.iter().map(|&j| q0[j]).collect();
            (first, values)
        })
    }

    /// The pose of [`Goal::PositionYaw`]: the origin at `p`, the rotation `Rz(yaw)` times the
    /// frame's at `q = 0` (as this solver takes poses: in the world or in frame 0).
    pub fn yaw_pose(&self, chain: &Chain, p: [f64; 3], yaw: f64) -> Matrix4<f64> {
        let home = self.pose_of(chain, &vec![0.0; chain.dof()]);
        let (s, c) = yaw.sin_cos();
        let rz = nalgebra::Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0);
        let r = rz * home.fixed_view::<3, 3>(0, 0);
        let mut m = Matrix4::identity();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&r);
        m.fixed_view_mut::<3, 1>(0, 3).copy_from(&Vector3::from(p));
        m
    }

    /// The joints the closed form takes as given ([`JointValue::Given`]).
    pub fn given_joints(&self) -> Vec<usize> {
        match &self.method {
            Method::Analytic(a) => {
                a.joints.iter().enumerate().filter(|(_, j)| matches!(j, JointValue::Given)).map(|(i, _)| i).collect()
            }
            Method::Numeric(_) => Vec::new(),
        }
    }
}

/// At most this many choices of the free joints are derived for a task (each a derivation).
const MAX_CHOICES: usize = 12;

/// The joints among `0..link` whose turn moves neither the frame's origin nor the axis that
/// `task` gives, at two configurations (their columns of the Jacobian's task rows vanish).
fn idle_joints(kin: &Kinematics, frame: &FrameRef, task: Task, link: usize) -> Vec<usize> {
    let robot = &kin.robot;
    let Ok(chain) = Chain::new(robot, &robot.defaults()) else { return Vec::new() };
    let (position, axis) = match task {
        Task::Position => (true, None),
        Task::Direction(a) => (false, Some(a.index())),
        Task::PositionDirection(a) => (true, Some(a.index())),
        Task::Pose | Task::PositionYaw => return Vec::new(),
    };
    let tol = 1e-12 * chain.scale();
    let mut idle = vec![true; link];
    for k in 0..2 {
        let q: Vec<f64> = (0..robot.dof()).map(|i| 0.3 + 0.41 * (i + k) as f64).collect();
        let (Some(m), Some(jac)) = (chain.frame(&q, frame), chain.jacobian_of(&q, frame)) else { return Vec::new() };
        for (i, c) in jac.iter().enumerate().take(link) {
            let v = Vector3::new(c[0], c[1], c[2]);
            let w = Vector3::new(c[3], c[4], c[5]);
            let moves_origin = position && v.norm() > tol;
            let turns_axis =
                axis.is_some_and(|a| w.cross(&Vector3::new(m[(0, a)], m[(1, a)], m[(2, a)])).norm() > 1e-12);
            if moves_origin || turns_axis {
                idle[i] = false;
            }
        }
    }
    (0..link).filter(|&i| idle[i]).collect()
}

/// The sets of `k` of the joints `0..n`, nearest the tip first: `{n-k, ..., n-1}`, then the
/// sets that move the earliest joint of it one back, and so on (the reverse of the
/// lexicographic order).
pub fn combinations_from_tip(n: usize, k: usize) -> Vec<Vec<usize>> {
    fn walk(start: usize, n: usize, k: usize, cur: &mut Vec<usize>, out: &mut Vec<Vec<usize>>) {
        if cur.len() == k {
            out.push(cur.clone());
            return;
        }
        for i in start..n {
            cur.push(i);
            walk(i + 1, n, k, cur, out);
            cur.pop();
        }
    }
    if k > n {
        return Vec::new();
    }
    let mut out = Vec::new();
    walk(0, n, k, &mut Vec::new(), &mut out);
    out.reverse();
    out
}
