//! From the robot file's expressions to the engine's exact forms: angles (linear combinations)
//! for α, θ and revolute joint values; polynomials for lengths and prismatic joint values.

use super::formula::{Formula, FormulaKind, Op};
use super::{Joint, JointKind, JointValue, Param};
use crate::diag::{self, Diagnostic};
use crate::sym::num::{self, Rat};
use crate::sym::{Angle, AngleTerm, Ctx, Poly, Var};
use num_traits::{ToPrimitive, Zero};

/// The names an expression may use: `pi` and the parameters.
#[derive(Clone, Copy, Debug)]
pub struct Scope<'a> {
    params: &'a [Param],
    joints: &'a [Joint],
}

/// The largest exponent accepted in `x^n`.
const MAX_EXPONENT: u32 = 64;
/// The most terms an expression of the robot file may expand to.
const MAX_TERMS: usize = 4096;
/// The most bits of a numerator or denominator an exact number may have (far beyond `f64`).
const MAX_BITS: u64 = 4096;

enum Name {
    Pi,
    Param(usize),
}

impl<'a> Scope<'a> {
    /// The scope of these parameters and joints.
    pub fn new(params: &'a [Param], joints: &'a [Joint]) -> Self {
        Self { params, joints }
    }

    fn resolve(&self, name: &str, f: &Formula) -> Result<Name, Diagnostic> {
        if name == "pi" {
            return Ok(Name::Pi);
        }
        if let Some(k) = self.params.iter().position(|p| p.name == name) {
            return Ok(Name::Param(k));
        }
        if let Some(i) = self.joints.iter().position(|j| j.name == name) {
            return Err(Diagnostic::new(
                format!("`{name}` is the variable of joint {}: it cannot appear in an expression", i + 1),
                f.span.clone(),
            )
            .with_help("the joint variable is added to θ (revolute) or d (prismatic) automatically"));
        }
        let d = Diagnostic::new(format!("undefined name `{name}`"), f.span.clone());
        let candidates = self.params.iter().map(|p| p.name.as_str()).chain(["pi"]);
        Err(match diag::suggest(name, candidates) {
            Some(s) => d.with_help(format!("did you mean `{s}`? (names are defined under [parameters])")),
            None => d.with_help("define it under [parameters], with its default value"),
        })
    }

    /// Reads an angle: a linear combination of parameters, π and numbers.
    ///
    /// # Errors
    /// When the expression is not linear, divides by zero or by a parameter, or uses an unknown
    /// name.
    pub fn angle(&self, f: &Formula) -> Result<Angle, Diagnostic> {
        Ok(match &f.kind {
            FormulaKind::Num(k) => Angle::constant(k.clone()),
            FormulaKind::Name(n) => match self.resolve(n, f)? {
                Name::Pi => Angle::pi(num::one()),
                Name::Param(k) => Angle::term(AngleTerm::Var(Var::Param(k)), num::one()),
            },
            FormulaKind::Neg(x) => self.angle(x)?.neg(),
            FormulaKind::Deg(x) => match plain_number(&self.angle(x)?) {
                Some(k) => Angle::pi(k / Rat::from_integer(180.into())),
                None => {
                    return Err(Diagnostic::new("only a number can be in degrees", f.span.clone()).with_help(
                        "write the degrees as a number (`90 deg`), or the angle in radians (`pi/2 - beta`)",
                    ));
                }
            },
            FormulaKind::Bin(op, a, b) => {
                let (x, y) = (self.angle(a)?, self.angle(b)?);
                match op {
                    Op::Add => x.add(&y),
                    Op::Sub => x.sub(&y),
                    Op::Mul => match (plain_number(&x), plain_number(&y)) {
                        (Some(k), _) => y.scale(&k),
                        (_, Some(k)) => x.scale(&k),
                        _ => {
                            return Err(Diagnostic::new(
                                "an angle must be linear: this multiplies two non-numbers",
                                f.span.clone(),
                            ));
                        }
                    },
                    Op::Div => x.scale(&inverse(&y, b)?),
                    Op::Pow => Angle::constant(power(&x, &y, f)?),
                }
            }
        })
    }

    /// Reads a joint's value: an angle for a revolute joint, a length for a prismatic one.
    ///
    /// # Errors
    /// As [`Scope::angle`] and [`Scope::poly`].
    pub fn joint_value(&self, f: &Formula, kind: JointKind, ctx: &mut Ctx) -> Result<JointValue, Diagnostic> {
        match kind {
            JointKind::Revolute => self.angle(f).map(JointValue::Angle),
            JointKind::Prismatic => self.poly(f, ctx).map(JointValue::Length),
        }
    }

    /// Reads a length: a polynomial in the parameters.
    ///
    /// # Errors
    /// When the expression divides by zero or by a parameter, uses `pi` or an unknown name.
    pub fn poly(&self, f: &Formula, ctx: &mut Ctx) -> Result<Poly, Diagnostic> {
        let p = self.poly_node(f, ctx)?;
        if p.term_count() > MAX_TERMS {
            return Err(Diagnostic::new(
                format!("this expression expands to {} terms (at most {MAX_TERMS})", p.term_count()),
                f.span.clone(),
            ));
        }
        if p.terms().any(|(_, k)| too_big(k)) {
            return Err(Diagnostic::new("this number is too large to compute with", f.span.clone()));
        }
        Ok(p)
    }

    fn poly_node(&self, f: &Formula, ctx: &mut Ctx) -> Result<Poly, Diagnostic> {
        Ok(match &f.kind {
            FormulaKind::Num(k) => Poly::constant(k.clone()),
            FormulaKind::Name(n) => match self.resolve(n, f)? {
                Name::Pi => {
                    return Err(Diagnostic::new("`pi` can only be used in angles", f.span.clone())
                        .with_help("lengths are polynomials in the parameters; write the number instead"));
                }
                Name::Param(k) => ctx.var(Var::Param(k)),
            },
            FormulaKind::Neg(x) => self.poly(x, ctx)?.neg(),
            FormulaKind::Deg(_) => {
                return Err(Diagnostic::new("`deg` is for angles, not lengths", f.span.clone())
                    .with_help("a length is a polynomial in the parameters"));
            }
            FormulaKind::Bin(op, a, b) => {
                let x = self.poly(a, ctx)?;
                match op {
                    Op::Add => x.add(&self.poly(b, ctx)?),
                    Op::Sub => x.sub(&self.poly(b, ctx)?),
                    Op::Mul => x.mul(&self.poly(b, ctx)?),
                    Op::Div => x.scale(&inverse(&self.angle(b)?, b)?),
                    Op::Pow => {
                        let e = self.angle(b)?;
                        let Some(n) = plain_number(&e).filter(num::is_integer).and_then(|n| n.to_u32()) else {
                            return Err(Diagnostic::new(
                                format!("the exponent must be a whole number from 0 to {MAX_EXPONENT}"),
                                b.span.clone(),
                            ));
                        };
                        if n > MAX_EXPONENT {
                            return Err(Diagnostic::new(
                                format!("the exponent must be a whole number from 0 to {MAX_EXPONENT}"),
                                b.span.clone(),
                            ));
                        }
                        // Stop early rather than expand a huge power.
                        let mut acc = Poly::one();
                        for _ in 0..n {
                            acc = acc.mul(&x);
                            if acc.term_count() > MAX_TERMS || acc.terms().any(|(_, k)| too_big(k)) {
                                return Err(Diagnostic::new(
                                    format!(
                                        "this power is too large (more than {MAX_TERMS} terms or {MAX_BITS}-bit numbers)"
                                    ),
                                    f.span.clone(),
                                ));
                            }
                        }
                        acc
                    }
                }
            }
        })
    }

    /// The numeric value, given the parameters' values.
    ///
    /// # Errors
    /// When a name is unknown or the value is not finite.
    pub fn value(&self, f: &Formula, params: &[f64]) -> Result<f64, Diagnostic> {
        for (n, _) in f.names() {
            self.resolve(n, f)?;
        }
        let v = f.eval(&|n| self.params.iter().position(|p| p.name == n).map(|k| params[k])).unwrap_or(f64::NAN);
        if !v.is_finite() {
            return Err(Diagnostic::new(format!("this evaluates to {v}, not a finite number"), f.span.clone()));
        }
        Ok(v)
    }
}

/// Whether an exact number has grown beyond what is worth computing with.
fn too_big(k: &Rat) -> bool {
    k.numer().bits() > MAX_BITS || k.denom().bits() > MAX_BITS
}

/// `k` when the angle is the plain number `k` (no π, no parameter).
fn plain_number(a: &Angle) -> Option<Rat> {
    match a.terms() {
        [] => Some(num::zero()),
        [(AngleTerm::One, k)] => Some(k.clone()),
        _ => None,
    }
}

fn inverse(divisor: &Angle, at: &Formula) -> Result<Rat, Diagnostic> {
    match plain_number(divisor) {
        Some(k) if k.is_zero() => Err(Diagnostic::new("division by zero", at.span.clone())),
        Some(k) => Ok(k.recip()),
        None => Err(Diagnostic::new("only division by a number is supported", at.span.clone())
            .with_help("dhgen keeps expressions polynomial in the parameters")),
    }
}

fn power(base: &Angle, exp: &Angle, at: &Formula) -> Result<Rat, Diagnostic> {
    let (Some(b), Some(e)) = (plain_number(base), plain_number(exp)) else {
        return Err(Diagnostic::new("in an angle, `^` needs numbers on both sides", at.span.clone()));
    };
    let n = e
        .to_integer()
        .to_i64()
        .filter(|n| num::is_integer(&e) && n.unsigned_abs() <= u64::from(MAX_EXPONENT))
        .ok_or_else(|| {
            Diagnostic::new(
                format!("the exponent must be a whole number from -{MAX_EXPONENT} to {MAX_EXPONENT}"),
                at.span.clone(),
            )
        })?;
    if b.is_zero() && n < 0 {
        return Err(Diagnostic::new("division by zero", at.span.clone()));
    }
    let bits = b.numer().bits().max(b.denom().bits());
    if bits.saturating_mul(n.unsigned_abs()) > MAX_BITS {
        return Err(Diagnostic::new("this number is too large to compute with", at.span.clone()));
    }
    let p = num_traits::pow(b.clone(), usize::try_from(n.unsigned_abs()).unwrap_or(0));
    Ok(if n.is_negative() { p.recip() } else { p })
}
