//! The prose of the report, one table of words a language ([`Lang`](super::Lang)).

pub(super) struct Words {
    pub(super) lang: &'static str,
    pub(super) robot: &'static str,
    pub(super) convention_modified: &'static str,
    pub(super) convention_standard: &'static str,
    pub(super) joints: &'static str,
    pub(super) revolute: &'static str,
    pub(super) prismatic: &'static str,
    pub(super) parameters: &'static str,
    pub(super) no_parameters: &'static str,
    /// Before the URDF's name and its chain: "Read from the URDF file".
    pub(super) from_urdf: &'static str,
    /// After the chain: how the table was obtained.
    pub(super) urdf_table: &'static str,
    /// Before the list of the values taken as exact.
    pub(super) taken_as_exact: &'static str,
    /// The header of that list: element, value as written, exact value, deviation.
    pub(super) snap_header: [&'static str; 4],
    pub(super) parameter: &'static str,
    pub(super) default_value: &'static str,
    pub(super) dh_table: &'static str,
    pub(super) with: &'static str,
    pub(super) sigma_def: &'static str,
    /// What the joint limits' rows of the DH table are.
    pub(super) limits_def: &'static str,
    pub(super) elementary: &'static str,
    pub(super) elementary_intro: &'static str,
    pub(super) transforms: &'static str,
    pub(super) product: &'static str,
    pub(super) as_multiplied: &'static str,
    pub(super) too_long: &'static str,
    pub(super) named: &'static str,
    pub(super) entries_of: &'static str,
    pub(super) symbolic_too_long: &'static str,
    pub(super) simplified: &'static str,
    pub(super) identities: &'static str,
    pub(super) no_identity: &'static str,
    pub(super) fk: &'static str,
    pub(super) fk_intro: &'static str,
    pub(super) configuration: &'static str,
    pub(super) numerically: &'static str,
    pub(super) frames: &'static str,
    pub(super) frame_fixed: &'static str,
    pub(super) point_in: &'static str,
    pub(super) picture: &'static str,
    pub(super) picture_top: &'static str,
    pub(super) picture_3d: &'static str,
    pub(super) picture_world: &'static str,
    pub(super) picture_frame0: &'static str,
    pub(super) picture_colours: &'static str,
    pub(super) generated_by: &'static str,
    pub(super) jacobian: &'static str,
    /// The dynamic model's section: its title, the recursion in words (before the number of
    /// named quantities), and what follows.
    pub(super) dynamics: &'static str,
    pub(super) dynamics_intro: &'static str,
    pub(super) dynamics_named: &'static str,
    pub(super) dynamics_written: &'static str,
    pub(super) dynamics_too_long: &'static str,
    pub(super) forward: &'static str,
    pub(super) forward_text: &'static str,
    pub(super) forward_of: &'static str,
    pub(super) forward_skipped: &'static str,
    pub(super) forward_none: &'static str,
    pub(super) forward_derivatives: &'static str,
    /// The base parameters: the paragraph's title, the sentence before their number, between
    /// it and the standard ones' number, after it; how they are regrouped (by the rules alone,
    /// or then numerically); the sentence before those kept as they are.
    pub(super) base_title: &'static str,
    pub(super) base_count: [&'static str; 3],
    pub(super) base_how: [&'static str; 2],
    pub(super) base_plain: &'static str,
    pub(super) jacobian_intro: &'static str,
    pub(super) jacobian_in: &'static str,
    pub(super) ik: &'static str,
    pub(super) ik_intro: &'static str,
    /// Before the definitions of the trigonometric atoms ("where").
    pub(super) legend_where: &'static str,
    /// A task's inverse model (`[ik] tasks`): its title (the task's name, the entries it gives,
    /// math), and the sentence on its equations.
    pub(super) ik_task: fn(&str, &str) -> String,
    /// A vendor file's sub-millimetre lengths that keep three axes from meeting (math, each
    /// `$d_{6} = ...$`), how many, the axes, the `--snap-length` that takes them as 0.
    pub(super) ik_near_miss: fn(&str, usize, [usize; 3], &str) -> String,
    /// The position-and-yaw task, solved as a pose: its subsection, given the frame's rotation
    /// at `q = 0` (math, a matrix).
    pub(super) ik_yaw: fn(&str) -> String,
    /// A position and a direction solved as the pose (`ik::Completion`): the task, the axis,
    /// the joint that turns the frame about it, the most solutions.
    pub(super) ik_completed: fn(&str, &str, &str, usize) -> String,
    /// "The frame is" (before the frame's name, for a task).
    pub(super) ik_task_frame: &'static str,
    pub(super) ik_numeric: &'static str,
    /// A general 6R arm's inverse model: the method (before the reason in parentheses), then
    /// how the elimination goes.
    pub(super) ik_elimination: [&'static str; 2],
    pub(super) ik_at_most: &'static str,
    pub(super) ik_identify: &'static str,
    pub(super) ik_solutions: &'static str,
    pub(super) ik_one_root: &'static str,
    pub(super) ik_two_roots: &'static str,
    /// "with" (the coefficients follow).
    pub(super) ik_with: &'static str,
    /// Why there is no closed form.
    pub(super) ik_why: fn(&crate::ik::NoClosedForm) -> String,
    /// "with `n` more equations of `u` (`sources`), solved together …".
    pub(super) ik_more_equations: fn(usize, &str, &str) -> String,
    pub(super) ik_joints: &'static str,
    pub(super) ik_free: &'static str,
    /// A free joint of a redundant arm: "given".
    pub(super) ik_given: &'static str,
    /// The free joints of a redundant arm (their names in math mode), and whether dhgen chose
    /// them.
    pub(super) ik_free_joints: fn(&str, bool) -> String,
    /// The joints a task leaves free (a position on a six-joint arm leaves three), given.
    pub(super) ik_task_free_joints: fn(&str) -> String,
    /// A mirror: the second root of a branching step (`u_4' = -u_4`, math) and the images of the
    /// later unknowns (`u_5' = u_5 + \pi, ...`, math).
    pub(super) ik_mirror: fn(&str, &str) -> String,
}

pub(super) const EN: Words = Words {
    lang: "english",
    robot: "The robot",
    convention_modified: "modified Denavit--Hartenberg convention (Khalil--Kleinfinger / Craig)",
    convention_standard: "standard Denavit--Hartenberg convention (distal)",
    joints: "joints",
    revolute: "revolute",
    prismatic: "prismatic",
    parameters: "Symbolic parameters and their default values",
    no_parameters: "The table has no symbolic parameter.",
    from_urdf: "Read from the URDF file",
    urdf_table: "its DH table lies on the common normals of the joint axes, and each link of the chain is a fixed frame named after it.",
    taken_as_exact: "Values of the file taken as exact",
    snap_header: ["element", "written", "taken as", "deviation"],
    parameter: "Parameter",
    default_value: "Default value",
    dh_table: "Denavit--Hartenberg table",
    with: "with",
    sigma_def: "$\\sigma_i = 1$ if joint $i$ is prismatic and $0$ if it is revolute",
    limits_def: "The joint limits are $q_i^{\\min} \\le q_i \\le q_i^{\\max}$ (in degrees for a revolute joint).",
    elementary: "Elementary transforms",
    elementary_intro: "The transform from frame $i-1$ to frame $i$ is",
    transforms: "hence the transforms of the table",
    product: "The product",
    as_multiplied: "As multiplied, entry by entry:",
    too_long: "Expanded in full, this product would be too long: once an entry of a frame passes {} terms, its entries are named, and each later frame is multiplied from the names, computed once.",
    named: "are computed once and named",
    entries_of: "The entries of",
    symbolic_too_long: "Too long to expand symbolically at this configuration.",
    simplified: "Simplified",
    identities: "The sum and difference formulas used:",
    no_identity: "No trigonometric identity applies: the product is already in its simplest form.",
    fk: "The forward model at the configurations",
    fk_intro: "Each configuration first with the parameters kept symbolic, then at their default values.",
    configuration: "Configuration",
    numerically: "numerically",
    frames: "Fixed frames and points",
    frame_fixed: "fixed to",
    point_in: "in frame",
    picture: "The arm",
    picture_top: "Top view (all joint axes are vertical), at configuration",
    picture_3d: "Oblique projection, at configuration",
    picture_world: "in the world frame (the base's $z$ up)",
    picture_frame0: "in frame $R_{0}$ ($z_0$ up)",
    picture_colours: "$x$ red, $y$ green, $z$ blue; fixed frames dashed",
    generated_by: "Generated by dhgen from",
    jacobian: "The Jacobian",
    dynamics: "The dynamic model",
    dynamics_intro: "The inverse dynamic model $\\tau = M(q)\\,\\ddot q + c(q, \\dot q) + g(q)$ comes from the recursive Newton--Euler algorithm, customized in the link frames as Khalil and Kleinfinger do. Forward, from the base (at rest, accelerated by $-g$ so that gravity is counted) to the tip: each link's angular velocity $\\omega_j$ and acceleration $\\dot\\omega_j$, the acceleration $a_j$ of its frame's origin, and $U_j = [\\dot\\omega_j]_\\times + [\\omega_j]_\\times^2$; then the force and the moment that move link $j$, from its mass $M_j$, first moments $MS_j = M_j c_j$ and inertia $J_j$ about the origin: $F_j = M_j a_j + U_j\\,MS_j$, $N_j = J_j \\dot\\omega_j + \\omega_j \\times J_j \\omega_j + MS_j \\times a_j$. Backward, the wrench each joint carries, $f_j = F_j + R_{j,j+1} f_{j+1}$ and $n_j = N_j + R_{j,j+1} n_{j+1} + P_{j+1} \\times R_{j,j+1} f_{j+1}$; $\\tau_j$ is its component on joint $j$'s axis, plus the rotor's $I_{a_j} \\ddot q_j$ and the friction $F_{v_j} \\dot q_j + F_{s_j} \\operatorname{sign}(\\dot q_j)$. Only the terms that are not zero are formed, and each quantity that is reused is named once",
    dynamics_named: "quantities are named for this robot",
    dynamics_written: "Written out, with the robot file's inertial data:",
    dynamics_too_long: "Written out, $M$, $c$ and $g$ are too long to print here; the generated \\texttt{inverse\\_dynamics}, \\texttt{gravity}, \\texttt{coriolis} and \\texttt{mass\\_matrix} compute them through the named quantities.",
    forward: "Forward dynamics",
    forward_text: "The accelerations that torques $\\tau$ give solve $M(q)\\,\\ddot q = \\tau - c(q, \\dot q) - g(q)$: the generated \\texttt{forward\\_dynamics} computes $M$ and $c + g$ in one pass, then factors $M = L D L^\\top$ ($L$ unit lower triangular, $D$ diagonal), unrolled over the structure of $M$ ($\\times$: an entry that depends on $q$ or is not zero, $0$: zero whatever $q$) and of $L$ below its diagonal:",
    forward_of: "of the",
    forward_skipped: "entries of $L$ below its diagonal are zero whatever $q$, neither computed nor read.",
    forward_none: "No entry of $L$ below its diagonal is zero whatever $q$: $L$ is computed whole.",
    forward_derivatives: "\\texttt{forward\\_\\allowbreak dynamics\\_\\allowbreak derivatives} gives $\\partial \\ddot q / \\partial q = -M^{-1} \\partial \\tau / \\partial q$, $\\partial \\ddot q / \\partial \\dot q = -M^{-1} \\partial \\tau / \\partial \\dot q$ and $\\partial \\ddot q / \\partial \\tau = M^{-1}$.",
    base_title: "Base inertial parameters.",
    base_count: [
        "The torques are linear in the",
        "standard inertial parameters, $\\tau = Y(q, \\dot q, \\ddot q)\\,\\beta$; the",
        "base parameters, combinations of them, are what the torques determine,",
    ],
    base_how: [
        "regrouped by Khalil's rules in the robot's lengths:",
        "regrouped by Khalil's rules in the robot's lengths, then numerically at the default parameters where they do not reach:",
    ],
    base_plain: "The other base parameters are standard parameters as they are:",
    jacobian_intro: "The geometric Jacobian of frame",
    jacobian_in: "in the base frame, column by column: the linear velocity $v_i$ and the angular velocity $\\omega_i$ that joint $i$ gives it at unit speed",
    ik: "The inverse model",
    legend_where: "where",
    ik_task_frame: "The frame is",
    ik_yaw: |r0| {
        format!(
            "\\subsection{{The \\texttt{{position\\_yaw}} task}}\nThe origin $p$ and a yaw $\\psi$ about the base's $z$ axis are given. The target is the pose $U = \\begin{{pmatrix}} R_z(\\psi)\\,R_0 & p \\\\ 0 & 1 \\end{{pmatrix}}$, where $R_0 = {r0}$ is the frame's rotation at $q = 0$; the inverse model above solves it, every branch.\n"
        )
    },
    ik_near_miss: |lengths, n, [i, j, k], snap| {
        let (verb, it) = if n == 1 { ("keeps", "it") } else { ("keep", "them") };
        format!(
            "In the file as written, {lengths} {verb} axes {i}, {j}, {k} from meeting in a point, and with them a closed form away: \\texttt{{--snap-length {snap}}} takes {it} as 0."
        )
    },
    ik_completed: |task, axis, joint, n| {
        format!(
            "\\subsection{{The {task} task}}\nOnly the origin $p$ and the ${axis}$ axis of the target are given. The joint ${joint}$ turns the frame about that axis without moving its origin, so the direction completed to any rotation (the two other axes taken perpendicular to it) is a pose the arm reaches whenever it reaches the task. The inverse model of the pose above gives every branch there, at most {n} solutions; ${joint}$ then takes its given value.\n"
        )
    },
    ik_task: |task, entries| {
        format!(
            "\\subsection{{The {task} task}}\nOnly ${entries}$ of the target $U$ are given. The equations are those whose target side holds only them, with the frame's offset from its link on the other side; the joints the task leaves free are given values, and each candidate is checked against the forward model.\n"
        )
    },
    ik_intro: "The target pose $U$ has the entries $r_{ij}$ and $p_x, p_y, p_z$. Paul's method identifies $T_{0j}^{-1}\\,U\\,T_{kL}^{-1}$ with $T_{jk}$ (and the squared distances $|O_jO_k|^2$ on both sides), then solves, one at a time, the equations with a single unknown $u_m$: a joint variable, or a sum of joint angles where parallel axes merge them. The pose is that of frame",
    ik_numeric: "No closed form is derived, so the inverse model is solved numerically (Levenberg--Marquardt on the forward model and the Jacobian, from a seed):",
    ik_elimination: [
        "No closed form is derived, and the inverse model gives every real solution (up to 16) by Raghavan and Roth's elimination",
        "With $T_{06} = B_0\\,R_z(q_1)\\,B_1\\,R_z(q_2) \\cdots R_z(q_6)\\,B_6$, the point and the axis of joint 6 in\n\\[ R_z(q_3)\\,B_3\\,R_z(q_4)\\,B_4\\,R_z(q_5)\\,B_5 = B_2^{-1}\\,R_z(-q_2)\\,B_1^{-1}\\,R_z(-q_1)\\,B_0^{-1}\\,U\\,B_6^{-1}\\,R_z(-q_6) \\]\ngive fourteen equations, linear in the products of the sines and cosines of $q_4, q_5$ on the left (with coefficients in $\\sin q_3$, $\\cos q_3$) and of $q_1, q_2$ on the right. Eliminating the eight products of $q_1, q_2$ leaves six equations; with $x_i = \\tan(q_i/2)$, and multiplied by $x_4$, they are twelve equations in the twelve monomials $x_4^i x_5^j$, a matrix $A x_3^2 + B x_3 + C$ that is singular at the solutions. The real eigenvalues of its $24 \\times 24$ companion matrix are the values of $x_3$; each gives $q_4, q_5$ (its null vector), $q_1, q_2$ (the eliminated products) and $q_6$ (the pose), and every candidate is checked against the forward model.",
    ],
    ik_at_most: "at most",
    ik_identify: "The forward model identified with the target, as the equations below read it:",
    ik_solutions: "solutions",
    ik_one_root: "one root",
    ik_two_roots: "two roots",
    ik_with: "with",
    ik_why: |why| why.to_string(),
    ik_more_equations: |n, u, sources| {
        format!(
            "With these, {n} more equations of ${u}$ ({sources}) are solved together for $\\sin {u}$ and $\\cos {u}$ in least squares, so that a pose where the pair degenerates (a tool pointing down, say) keeps its root."
        )
    },
    ik_mirror: |root, images| {
        format!(
            "The second root ${root}$ carries the steps after it along: their equations hold again with ${images}$, so that branch is written from the first, not solved again."
        )
    },
    ik_joints: "Hence the joints",
    ik_free: "free",
    ik_given: "given (free joint)",
    ik_free_joints: |joints, chosen| {
        let why = if chosen {
            format!("dhgen chose {joints}: the first, from the tip, whose other joints have a closed form.")
        } else {
            "The robot file names them (\\texttt{[ik] free}).".to_string()
        };
        format!(
            "The arm is redundant. The free joints {joints} are given values: known quantities of the derivation, like the parameters, so that the coefficients below are functions of them, and the other joints are solved in closed form, every branch. {why}"
        )
    },
    ik_task_free_joints: |joints| {
        format!(
            "The task fixes fewer quantities than the arm has joints: the joints it leaves free, {joints}, are given values (the generated function searches them outward from their values in its \\texttt{{q0}} until the closed form gives a solution within the limits), known quantities of the derivation like the parameters, and the other joints are solved in closed form, every branch. dhgen chose them from the tip: the first whose other joints have a closed form."
        )
    },
};

pub(super) const FR: Words = Words {
    lang: "french",
    robot: "Le robot",
    convention_modified: "convention de Denavit--Hartenberg modifiée (Khalil--Kleinfinger / Craig)",
    convention_standard: "convention de Denavit--Hartenberg standard (distale)",
    joints: "articulations",
    revolute: "rotoïde",
    prismatic: "prismatique",
    parameters: "Paramètres symboliques et leurs valeurs par défaut",
    no_parameters: "La table n'a pas de paramètre symbolique.",
    from_urdf: "Lu dans le fichier URDF",
    urdf_table: "sa table DH est placée sur les perpendiculaires communes des axes des articulations, et chaque corps de la chaîne est un repère fixe qui porte son nom.",
    taken_as_exact: "Valeurs du fichier prises comme exactes",
    snap_header: ["élément", "écrit", "pris pour", "écart"],
    parameter: "Paramètre",
    default_value: "Valeur par défaut",
    dh_table: "Table de Denavit--Hartenberg",
    with: "avec",
    sigma_def: "$\\sigma_i = 1$ si $L_i$ est prismatique et $0$ si elle est rotoïde",
    limits_def: "Les butées articulaires sont $q_i^{\\min} \\le q_i \\le q_i^{\\max}$ (en degrés pour une liaison rotoïde).",
    elementary: "Matrices de passage",
    elementary_intro: "La matrice de passage du repère $i-1$ au repère $i$ est",
    transforms: "d'où les matrices de passage",
    product: "Le produit",
    as_multiplied: "Tel que multiplié, terme à terme :",
    too_long: "Développé en entier, ce produit serait trop long : dès qu'un terme d'un repère dépasse {} monômes, ses termes sont nommés, et chaque repère suivant est calculé à partir de ces noms, évalués une fois.",
    named: "sont calculés une fois et nommés",
    entries_of: "Les termes de",
    symbolic_too_long: "Trop long pour être développé symboliquement à cette configuration.",
    simplified: "Simplifié",
    identities: "Les formules d'addition utilisées :",
    no_identity: "Aucune identité trigonométrique ne s'applique : le produit est déjà sous sa forme la plus simple.",
    fk: "Le MGD aux configurations",
    fk_intro: "Chaque configuration d'abord avec les paramètres symboliques, puis à leurs valeurs par défaut.",
    configuration: "Configuration",
    numerically: "numériquement",
    frames: "Repères fixes et points",
    frame_fixed: "lié à",
    point_in: "dans le repère",
    picture: "Le bras",
    picture_top: "Vue de dessus (tous les axes sont verticaux), dans la configuration",
    picture_3d: "Projection oblique, dans la configuration",
    picture_world: "dans le repère du monde ($z$ de la base vers le haut)",
    picture_frame0: "dans le repère $R_{0}$ ($z_0$ vers le haut)",
    picture_colours: "$x$ en rouge, $y$ en vert, $z$ en bleu ; repères fixes en tirets",
    generated_by: "Généré par dhgen à partir de",
    jacobian: "La jacobienne",
    dynamics: "Le modèle dynamique inverse (MDI)",
    dynamics_intro: "Le modèle dynamique inverse $\\tau = M(q)\\,\\ddot q + c(q, \\dot q) + g(q)$ est obtenu par l'algorithme de Newton--Euler récursif, personnalisé dans les repères des corps comme le font Khalil et Kleinfinger. En avant, de la base (immobile, accélérée de $-g$ pour tenir compte de la pesanteur) à l'organe terminal : la vitesse angulaire $\\omega_j$ et l'accélération angulaire $\\dot\\omega_j$ de chaque corps, l'accélération $a_j$ de l'origine de son repère, et $U_j = [\\dot\\omega_j]_\\times + [\\omega_j]_\\times^2$ ; puis la force et le moment qui mettent le corps $j$ en mouvement, à partir de sa masse $M_j$, de ses premiers moments $MS_j = M_j c_j$ et de son inertie $J_j$ à l'origine : $F_j = M_j a_j + U_j\\,MS_j$, $N_j = J_j \\dot\\omega_j + \\omega_j \\times J_j \\omega_j + MS_j \\times a_j$. En arrière, les efforts que transmet chaque articulation, $f_j = F_j + R_{j,j+1} f_{j+1}$ et $n_j = N_j + R_{j,j+1} n_{j+1} + P_{j+1} \\times R_{j,j+1} f_{j+1}$ ; $\\tau_j$ en est la composante sur l'axe de l'articulation $j$, plus l'inertie du rotor $I_{a_j} \\ddot q_j$ et le frottement $F_{v_j} \\dot q_j + F_{s_j} \\operatorname{sign}(\\dot q_j)$. Seuls les termes non nuls sont formés, et chaque grandeur réutilisée est nommée une fois",
    dynamics_named: "grandeurs sont nommées pour ce robot",
    dynamics_written: "Développés, avec les données inertielles du fichier du robot :",
    dynamics_too_long: "Développés, $M$, $c$ et $g$ sont trop longs pour être imprimés ici ; les fonctions générées \\texttt{inverse\\_dynamics}, \\texttt{gravity}, \\texttt{coriolis} et \\texttt{mass\\_matrix} les calculent à travers les grandeurs nommées.",
    forward: "Le modèle dynamique direct (MDD)",
    forward_text: "Les accélérations que donnent les couples $\\tau$ résolvent $M(q)\\,\\ddot q = \\tau - c(q, \\dot q) - g(q)$ : la fonction générée \\texttt{forward\\_dynamics} calcule $M$ et $c + g$ en une passe, puis factorise $M = L D L^\\top$ ($L$ triangulaire inférieure à diagonale unité, $D$ diagonale), déroulée sur la structure de $M$ ($\\times$ : un terme qui dépend de $q$ ou n'est pas nul, $0$ : nul quel que soit $q$) et de $L$ sous sa diagonale :",
    forward_of: "des",
    forward_skipped: "termes de $L$ sous sa diagonale sont nuls quel que soit $q$, ni calculés ni lus.",
    forward_none: "Aucun terme de $L$ sous sa diagonale n'est nul quel que soit $q$ : $L$ est calculée entière.",
    forward_derivatives: "\\texttt{forward\\_\\allowbreak dynamics\\_\\allowbreak derivatives} donne $\\partial \\ddot q / \\partial q = -M^{-1} \\partial \\tau / \\partial q$, $\\partial \\ddot q / \\partial \\dot q = -M^{-1} \\partial \\tau / \\partial \\dot q$ et $\\partial \\ddot q / \\partial \\tau = M^{-1}$.",
    base_title: "Paramètres inertiels de base.",
    base_count: [
        "Les couples sont linéaires en les",
        "paramètres inertiels standard, $\\tau = Y(q, \\dot q, \\ddot q)\\,\\beta$ ; les",
        "paramètres de base, des combinaisons de ceux-ci, sont ce que les couples déterminent,",
    ],
    base_how: [
        "regroupés par les règles de Khalil dans les longueurs du robot :",
        "regroupés par les règles de Khalil dans les longueurs du robot, puis numériquement aux valeurs par défaut là où elles ne suffisent pas :",
    ],
    base_plain: "Les autres paramètres de base sont des paramètres standard inchangés :",
    jacobian_intro: "La jacobienne géométrique du repère",
    jacobian_in: "dans le repère de base, colonne par colonne : la vitesse linéaire $v_i$ et la vitesse angulaire $\\omega_i$ que l'articulation $i$ lui donne à vitesse unité",
    ik: "Le modèle géométrique inverse (MGI)",
    legend_where: "où",
    ik_task_frame: "Le repère est",
    ik_yaw: |r0| {
        format!(
            "\\subsection{{La tâche \\texttt{{position\\_yaw}}}}\nL'origine $p$ et un lacet $\\psi$ autour de l'axe $z$ de la base sont donnés. La situation visée est $U = \\begin{{pmatrix}} R_z(\\psi)\\,R_0 & p \\\\ 0 & 1 \\end{{pmatrix}}$, où $R_0 = {r0}$ est la rotation du repère en $q = 0$ ; le MGI ci-dessus la résout, toutes les branches.\n"
        )
    },
    ik_near_miss: |lengths, n, [i, j, k], snap| {
        let (verb, it) = if n == 1 { ("empêche", "l'annule") } else { ("empêchent", "les annule") };
        format!(
            "Dans le fichier tel qu'il est écrit, {lengths} {verb} les axes {i}, {j}, {k} de se couper en un point, et avec eux une forme close : \\texttt{{--snap-length {snap}}} {it}."
        )
    },
    ik_completed: |task, axis, joint, n| {
        format!(
            "\\subsection{{La tâche {task}}}\nSeuls l'origine $p$ et l'axe ${axis}$ de la cible sont donnés. L'articulation ${joint}$ tourne le repère autour de cet axe sans déplacer son origine : la direction complétée en une rotation quelconque (les deux autres axes pris perpendiculaires) est une situation que le bras atteint dès qu'il atteint la tâche. Le MGI de la situation ci-dessus en donne toutes les branches, au plus {n} solutions ; ${joint}$ prend ensuite sa valeur donnée.\n"
        )
    },
    ik_task: |task, entries| {
        format!(
            "\\subsection{{La tâche {task}}}\nSeuls ${entries}$ de la situation visée $U$ sont donnés. Les équations sont celles dont le membre de la cible ne contient qu'eux, le décalage du repère sur son corps passant de l'autre côté ; les articulations que la tâche laisse libres reçoivent des valeurs, et chaque candidat est vérifié sur le modèle direct.\n"
        )
    },
    ik_intro: "La situation visée $U$ a pour termes $r_{ij}$ et $p_x, p_y, p_z$. La méthode de Paul identifie $T_{0j}^{-1}\\,U\\,T_{kL}^{-1}$ à $T_{jk}$ (ainsi que les distances $|O_jO_k|^2$ des deux membres), puis résout une à une les équations à une seule inconnue $u_m$ : une variable articulaire, ou une somme d'angles quand des axes parallèles les réunissent. La situation est celle du repère",
    ik_numeric: "Aucune forme explicite n'est obtenue : le MGI est résolu numériquement (Levenberg--Marquardt sur le MGD et la jacobienne, depuis une estimée) :",
    ik_elimination: [
        "Aucune forme explicite n'est obtenue : le MGI donne toutes les solutions réelles (au plus 16) par l'élimination de Raghavan et Roth",
        "Avec $T_{06} = B_0\\,R_z(q_1)\\,B_1\\,R_z(q_2) \\cdots R_z(q_6)\\,B_6$, le point et l'axe de l'articulation 6 dans\n\\[ R_z(q_3)\\,B_3\\,R_z(q_4)\\,B_4\\,R_z(q_5)\\,B_5 = B_2^{-1}\\,R_z(-q_2)\\,B_1^{-1}\\,R_z(-q_1)\\,B_0^{-1}\\,U\\,B_6^{-1}\\,R_z(-q_6) \\]\ndonnent quatorze équations, linéaires en les produits des sinus et cosinus de $q_4, q_5$ à gauche (de coefficients en $\\sin q_3$, $\\cos q_3$) et de $q_1, q_2$ à droite. L'élimination des huit produits de $q_1, q_2$ laisse six équations ; avec $x_i = \\tan(q_i/2)$, et multipliées par $x_4$, ce sont douze équations en les douze monômes $x_4^i x_5^j$, une matrice $A x_3^2 + B x_3 + C$ singulière aux solutions. Les valeurs propres réelles de sa matrice compagnon $24 \\times 24$ sont les valeurs de $x_3$ ; chacune donne $q_4, q_5$ (son vecteur nul), $q_1, q_2$ (les produits éliminés) et $q_6$ (la situation), et chaque candidat est vérifié sur le MGD.",
    ],
    ik_at_most: "au plus",
    ik_identify: "Le modèle géométrique direct identifié à la situation visée, dont les équations ci-dessous sont tirées :",
    ik_solutions: "solutions",
    ik_one_root: "une racine",
    ik_two_roots: "deux racines",
    ik_with: "avec",
    ik_why: |why| {
        use crate::ik::NoClosedForm as N;
        match why {
            N::NoJoint => "aucune articulation ne déplace ce repère".into(),
            N::Redundant { joints } => {
                format!(
                    "{joints} articulations déplacent ce repère : un bras redondant n'a pas un ensemble fini de solutions"
                )
            }
            N::NoSingleUnknown { joints } => format!(
                "il ne reste aucune équation à une seule inconnue pour {} (ce n'est pas une famille que la méthode de Paul résout)",
                joints.join(", ")
            ),
            N::Missed { misses, of } => {
                format!(
                    "la forme explicite n'a pas retrouvé les valeurs articulaires de {misses} situations aléatoires sur {of}"
                )
            }
            N::Unevaluable => "les paramètres ne s'évaluent pas".into(),
            N::NotPieper => {
                "six articulations rotoïdes, dont trois axes consécutifs ne sont jamais concourants ni parallèles"
                    .into()
            }
            N::NoFreeJoints { joints, tried } => format!(
                "{joints} articulations déplacent ce repère, et aucune articulation libre essayée ({}) ne laisse aux autres une forme close",
                tried.join(", ")
            ),
        }
    },
    ik_more_equations: |n, u, sources| {
        format!(
            "Avec elles, {n} autres équations en ${u}$ ({sources}) sont résolues ensemble en $\\sin {u}$ et $\\cos {u}$ au sens des moindres carrés, pour qu'une situation où la paire dégénère (un outil pointé vers le bas, par exemple) garde sa racine."
        )
    },
    ik_mirror: |root, images| {
        format!(
            "La seconde racine ${root}$ entraîne les étapes suivantes : leurs équations restent vraies avec ${images}$, si bien que cette branche s'écrit à partir de la première, sans être résolue de nouveau."
        )
    },
    ik_joints: "D'où les articulations",
    ik_free: "libre",
    ik_given: "donnée (articulation libre)",
    ik_free_joints: |joints, chosen| {
        let why = if chosen {
            format!(
                "dhgen a choisi {joints} : la première, depuis l'extrémité, dont les autres articulations ont une forme close."
            )
        } else {
            "Le fichier du robot les désigne (\\texttt{[ik] free}).".to_string()
        };
        format!(
            "Le robot est redondant. Les articulations libres {joints} reçoivent des valeurs données : ce sont des grandeurs connues de la dérivation, comme les paramètres, de sorte que les coefficients ci-dessous en dépendent, et les autres articulations sont résolues en forme close, toutes les branches. {why}"
        )
    },
    ik_task_free_joints: |joints| {
        format!(
            "La tâche fixe moins de grandeurs que le robot n'a d'articulations : celles qu'elle laisse libres, {joints}, reçoivent des valeurs données (la fonction générée les cherche autour de leurs valeurs dans son \\texttt{{q0}}, jusqu'à ce que la forme close donne une solution dans les butées), grandeurs connues de la dérivation comme les paramètres, et les autres articulations sont résolues en forme close, toutes les branches. dhgen les a choisies depuis l'extrémité : les premières dont les autres articulations ont une forme close."
        )
    },
};
