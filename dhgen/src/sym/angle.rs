//! Angles: exact linear combinations of joint variables, parameters, one and π.
//!
//! `θ2 + θ3` is one angle (the seed's `23`), so `c23` is a single atom, not the string "c23".

use super::num::{self, Rat};
use num_traits::{Signed, Zero};

/// A symbolic variable: a joint variable `q_i` (0-based index), a parameter, or a symbol of one
/// of the caller's families.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Var {
    /// The variable of joint `i` (0-based): angles are linear combinations of them.
    Joint(usize),
    /// The parameter of index `k`: a constant, which an angle may contain too.
    Param(usize),
    /// A symbol of the family `f` with two indices (the second 0 when it has one). The engine
    /// only orders it ([`Family`]) and, when it is [defined](super::Ctx::define), expands it
    /// through its definition: what the family means is its user's.
    Of(Family, usize, usize),
}

/// A family of symbols beside the joints and the parameters, and where its symbols are written
/// in a product: with the parameters (before the joint variables), or after the trigonometric
/// factors; by `rank` among the families of its place, then by index.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Family {
    place: Place,
    rank: u8,
}

/// Where the symbols of a [`Family`] are written in a product.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Place {
    /// With the parameters, before the joint variables: `ZZ2 qdd2`, `W2_3 c3`.
    WithParams,
    /// After the trigonometric factors: `c1 px + s1 py`, `c2 qd1 qd2`.
    AfterTrig,
}

impl Family {
    /// The family of rank `rank` at `place`.
    pub const fn new(place: Place, rank: u8) -> Family {
        Family { place, rank }
    }

    /// Where its symbols are written.
    pub fn place(self) -> Place {
        self.place
    }

    /// Its rank among the families of its place.
    pub fn rank(self) -> u8 {
        self.rank
    }
}

/// The values of the variables, for evaluation: `q[i]` for joint `i`, `params[k]` for
/// parameter `k`, 0 for the symbols of a family (a defined one is never asked for, as
/// [`Ctx::eval`](super::Ctx::eval) evaluates it through its definition).
pub fn values<'a>(q: &'a [f64], params: &'a [f64]) -> impl Fn(Var) -> f64 + 'a {
    move |v| match v {
        Var::Joint(i) => q[i],
        Var::Param(k) => params[k],
        _ => 0.0,
    }
}

/// What an angle is a combination of. The order puts joints first, so that the sign of an angle
/// is fixed by its first joint (`c(q2 - q1)` is written `c(q1 - q2)`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum AngleTerm {
    /// A joint variable or a parameter.
    Var(Var),
    /// The constant 1 (radian).
    One,
    /// The constant π.
    Pi,
}

/// A linear combination `Σ k_j t_j` with exact rational coefficients, sorted, without zeros.
#[derive(Clone, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Angle {
    terms: Vec<(AngleTerm, Rat)>,
}

impl Angle {
    /// The zero angle.
    pub fn zero() -> Self {
        Self::default()
    }

    /// `k · t`.
    pub fn term(t: AngleTerm, k: Rat) -> Self {
        Self::from_terms(vec![(t, k)])
    }

    /// The angle `q_i`.
    pub fn joint(i: usize) -> Self {
        Self::term(AngleTerm::Var(Var::Joint(i)), num::one())
    }

    /// The constant `k` radians.
    pub fn constant(k: Rat) -> Self {
        Self::term(AngleTerm::One, k)
    }

    /// The constant `k π`.
    pub fn pi(k: Rat) -> Self {
        Self::term(AngleTerm::Pi, k)
    }

    /// Builds an angle from terms in any order, merging repeats and dropping zeros.
    pub fn from_terms(mut terms: Vec<(AngleTerm, Rat)>) -> Self {
        terms.sort_by_key(|t| t.0);
        let mut out: Vec<(AngleTerm, Rat)> = Vec::with_capacity(terms.len());
        for (t, k) in terms {
            match out.last_mut() {
                Some((lt, lk)) if *lt == t => *lk += k,
                _ => out.push((t, k)),
            }
        }
        out.retain(|(_, k)| !k.is_zero());
        Self { terms: out }
    }

    /// The terms, sorted by [`AngleTerm`].
    pub fn terms(&self) -> &[(AngleTerm, Rat)] {
        &self.terms
    }

    /// Whether the angle is zero.
    pub fn is_zero(&self) -> bool {
        self.terms.is_empty()
    }

    /// The coefficient of `t`.
    pub fn coeff(&self, t: AngleTerm) -> Rat {
        self.terms.iter().find(|(u, _)| *u == t).map_or_else(num::zero, |(_, k)| k.clone())
    }

    /// `self + other`.
    pub fn add(&self, other: &Angle) -> Angle {
        Self::from_terms(self.terms.iter().chain(&other.terms).cloned().collect())
    }

    /// `self - other`.
    pub fn sub(&self, other: &Angle) -> Angle {
        self.add(&other.neg())
    }

    /// `-self`.
    pub fn neg(&self) -> Angle {
        self.scale(&-num::one())
    }

    /// `k · self`.
    pub fn scale(&self, k: &Rat) -> Angle {
        Self::from_terms(self.terms.iter().map(|(t, c)| (*t, c * k)).collect())
    }

    /// Whether the angle holds no joint variable and no parameter.
    pub fn is_constant(&self) -> bool {
        self.terms.iter().all(|(t, _)| !matches!(t, AngleTerm::Var(_)))
    }

    /// Whether the angle holds no joint variable (it may hold parameters).
    pub fn is_joint_free(&self) -> bool {
        self.terms.iter().all(|(t, _)| !matches!(t, AngleTerm::Var(Var::Joint(_))))
    }

    /// Whether the angle holds no variable but parameters (no joint, no inverse-kinematics
    /// unknown).
    pub fn is_param_only(&self) -> bool {
        self.terms.iter().all(|(t, _)| matches!(t, AngleTerm::Var(Var::Param(_)) | AngleTerm::One | AngleTerm::Pi))
    }

    /// Whether `v` occurs in the angle.
    pub fn contains(&self, v: Var) -> bool {
        self.terms.iter().any(|(t, _)| *t == AngleTerm::Var(v))
    }

    /// Replaces `v` by the angle `value`.
    pub fn subst(&self, v: Var, value: &Angle) -> Angle {
        let k = self.coeff(AngleTerm::Var(v));
        let rest: Vec<_> = self.terms.iter().filter(|(t, _)| *t != AngleTerm::Var(v)).cloned().collect();
        Self::from_terms(rest).add(&value.scale(&k))
    }

    /// The value, given the values of the variables.
    pub fn eval(&self, env: &dyn Fn(Var) -> f64) -> f64 {
        self.terms
            .iter()
            .map(|(t, k)| {
                let x = match t {
                    AngleTerm::Var(v) => env(*v),
                    AngleTerm::One => 1.0,
                    AngleTerm::Pi => std::f64::consts::PI,
                };
                num::to_f64(k) * x
            })
            .sum()
    }

    /// Splits off the multiple of π/2: returns `(n mod 4, rest)` with `self = n π/2 + rest` where
    /// the π part of `rest` lies in `[0, π/2)`, so that angles equal modulo 2π get one atom.
    pub fn split_quarter_turns(&self) -> (u8, Angle) {
        let k = self.coeff(AngleTerm::Pi);
        if k.is_zero() {
            return (0, self.clone());
        }
        // k π = n π/2 + r π with n = floor(2k), 0 <= r < 1/2.
        let two_k = &k * num::int(2);
        let n = two_k.floor();
        let r = (two_k - &n) / num::int(2);
        let n4 = n.to_integer() % num_bigint::BigInt::from(4);
        let n4 = if n4.is_negative() { n4 + 4 } else { n4 };
        let quarter: u8 = n4.try_into().unwrap_or(0);
        let rest: Vec<_> = self
            .terms
            .iter()
            .filter(|(t, _)| *t != AngleTerm::Pi)
            .cloned()
            .chain(std::iter::once((AngleTerm::Pi, r)))
            .collect();
        (quarter, Self::from_terms(rest))
    }

    /// Whether the leading coefficient is negative (the angle would print better negated).
    pub fn leads_negative(&self) -> bool {
        self.terms.first().is_some_and(|(_, k)| k.is_negative())
    }

    /// The joints of the angle with their coefficients, when the angle is a plain combination of
    /// joint variables with coefficients ±1 (the seed's `c124`, or `c1-2`).
    pub fn unit_joint_combination(&self) -> Option<Vec<(usize, bool)>> {
        let one = num::one();
        self.terms
            .iter()
            .map(|(t, k)| match t {
                AngleTerm::Var(Var::Joint(i)) if *k == one => Some((*i, true)),
                AngleTerm::Var(Var::Joint(i)) if *k == -one.clone() => Some((*i, false)),
                _ => None,
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quarter_turns_reduce_modulo_two_pi() {
        let q = Angle::joint(0);
        let (n, rest) = q.add(&Angle::pi(num::ratio(1, 2))).split_quarter_turns();
        assert_eq!((n, rest), (1, Angle::joint(0)));
        let (n, rest) = q.add(&Angle::pi(num::ratio(-1, 2))).split_quarter_turns();
        assert_eq!((n, rest), (3, Angle::joint(0)));
        let (n, rest) = q.add(&Angle::pi(num::int(5))).split_quarter_turns();
        assert_eq!((n, rest), (2, Angle::joint(0)));
        let (n, rest) = Angle::pi(num::ratio(2, 3)).split_quarter_turns();
        assert_eq!((n, rest), (1, Angle::pi(num::ratio(1, 6))));
    }

    #[test]
    fn terms_merge_and_cancel() {
        let a = Angle::joint(0).add(&Angle::joint(1)).sub(&Angle::joint(0));
        assert_eq!(a, Angle::joint(1));
        assert!(Angle::joint(2).sub(&Angle::joint(2)).is_zero());
    }
}
