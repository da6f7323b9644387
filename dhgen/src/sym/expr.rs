//! Factored expression trees: how a simplified polynomial is written and computed.
//!
//! [`Ctx::factor`] pulls common factors out greedily (Horner's scheme on the atom that occurs in
//! most terms, ties going to the atom written first), which gives the textbook nesting
//! `c1 (c23 (c4 c5 c6 - s4 s6) - s23 s5 c6) - s1 (...)`.

use super::angle::Var;
use super::num::{self, Rat};
use super::poly::{AtomId, AtomKey, Ctx, Monomial, Poly};
use num_traits::{One, Signed, Zero};
use std::collections::HashMap;

/// A factored expression.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Expr {
    /// A rational constant.
    Num(Rat),
    /// An atom to a positive power.
    Pow(AtomId, u32),
    /// A coefficient (never 0) times at least one factor; atoms come first, in writing order.
    Mul(Rat, Vec<Expr>),
    /// A sum of at least two terms, in writing order.
    Add(Vec<Expr>),
}

impl std::ops::Neg for Expr {
    type Output = Expr;

    /// The expression with its sign flipped.
    fn neg(self) -> Expr {
        match self {
            Expr::Num(k) => Expr::Num(-k),
            Expr::Mul(k, f) => Expr::Mul(-k, f),
            other => Expr::Mul(-num::one(), vec![other]),
        }
    }
}

impl Expr {
    /// Whether the expression is the constant 0.
    pub fn is_zero(&self) -> bool {
        matches!(self, Expr::Num(k) if k.is_zero())
    }

    /// Whether the expression carries a leading minus sign when written.
    pub fn is_negative(&self) -> bool {
        match self {
            Expr::Num(k) | Expr::Mul(k, _) => k.is_negative(),
            _ => false,
        }
    }

    /// The value, given the values of the atoms.
    pub fn eval(&self, atom: &dyn Fn(AtomId) -> f64) -> f64 {
        match self {
            Expr::Num(k) => num::to_f64(k),
            Expr::Pow(id, e) => atom(*id).powi(i32::try_from(*e).unwrap_or(i32::MAX)),
            Expr::Mul(k, f) => f.iter().fold(num::to_f64(k), |acc, x| acc * x.eval(atom)),
            Expr::Add(t) => t.iter().map(|x| x.eval(atom)).sum(),
        }
    }
}

impl Ctx {
    /// Writes `p` as a factored expression tree.
    pub fn factor(&self, p: &Poly) -> Expr {
        let terms: Vec<(Monomial, Rat)> = p.terms().map(|(m, k)| (m.clone(), k.clone())).collect();
        self.factor_terms(terms)
    }

    fn factor_terms(&self, terms: Vec<(Monomial, Rat)>) -> Expr {
        match terms.len() {
            0 => return Expr::Num(num::zero()),
            1 => {
                let (m, k) = terms.into_iter().next().expect("one term");
                return self.monomial(&m, k);
            }
            _ => {}
        }
        // The atom in most terms; ties to the atom written first. A root (`√2`, `√3`) is a
        // number, part of the coefficients: it is pulled out only when no other atom can be
        // (`c1*(sqrt(2)/2*c2 - s2)`, not `sqrt(2)/2*c1*c2 - c1*s2` grouped around it).
        let mut count: HashMap<AtomId, usize> = HashMap::new();
        for (m, _) in &terms {
            for (id, _) in m.factors() {
                *count.entry(*id).or_default() += 1;
            }
        }
        let best = count
            .iter()
            .filter(|(_, n)| **n >= 2)
            .max_by(|(a, na), (b, nb)| {
                (!a.is_root())
                    .cmp(&!b.is_root())
                    .then_with(|| na.cmp(nb))
                    .then_with(|| self.key(**b).cmp(&self.key(**a)))
            })
            .map(|(id, _)| *id);
        let Some(best) = best else {
            let mut items: Vec<Expr> = terms.into_iter().map(|(m, k)| self.monomial(&m, k)).collect();
            self.sort_terms(&mut items);
            return self.sum(items);
        };
        let (with, without): (Vec<_>, Vec<_>) = terms.into_iter().partition(|(m, _)| m.exponent(best) > 0);
        let inner: Vec<(Monomial, Rat)> =
            with.into_iter().map(|(m, k)| (m.div_atom(best, 1).expect("contains best"), k)).collect();
        let inner = if best.is_root() { self.factor_common(inner) } else { self.factor_terms(inner) };
        let head = self.product(Expr::Pow(best, 1), inner);
        if without.is_empty() {
            return head;
        }
        let mut items = vec![head];
        match self.factor_terms(without) {
            Expr::Add(t) => items.extend(t),
            other => items.push(other),
        }
        self.sort_terms(&mut items);
        self.sum(items)
    }

    /// [`Ctx::factor_terms`], with a coefficient common to every term (up to sign) pulled out:
    /// what `√2` multiplies reads `sqrt(2)/2*(a2 - a3)`, not `sqrt(2)*(0.5*a2 - 0.5*a3)`.
    fn factor_common(&self, terms: Vec<(Monomial, Rat)>) -> Expr {
        let mag = terms.first().map_or_else(num::one, |(_, k)| k.abs());
        if terms.len() < 2 || mag.is_one() || terms.iter().any(|(_, k)| k.abs() != mag) {
            return self.factor_terms(terms);
        }
        let unit = terms.into_iter().map(|(m, k)| (m, k / &mag)).collect();
        match self.factor_terms(unit) {
            Expr::Add(t) if t.first().is_some_and(Expr::is_negative) => {
                Expr::Mul(-mag, vec![Expr::Add(t.into_iter().map(std::ops::Neg::neg).collect())])
            }
            Expr::Mul(k, f) => Expr::Mul(k * mag, f),
            other => Expr::Mul(mag, vec![other]),
        }
    }

    /// `atom · inner`, flattened and with the sign of an all-negative sum pulled out.
    fn product(&self, atom: Expr, inner: Expr) -> Expr {
        let (k, mut factors) = match inner {
            Expr::Num(k) => (k, vec![]),
            Expr::Mul(k, f) => (k, f),
            // Pull the sign out of a sum that starts with a minus: `-c1*(c23*x - s23*y)`.
            Expr::Add(t) if t.first().is_some_and(Expr::is_negative) => {
                (-num::one(), vec![Expr::Add(t.into_iter().map(std::ops::Neg::neg).collect())])
            }
            other => (num::one(), vec![other]),
        };
        factors.push(atom);
        Expr::Mul(k, self.sort_factors(factors))
    }

    /// Merges equal atoms into powers and sorts factors: atoms in writing order, sums last.
    fn sort_factors(&self, factors: Vec<Expr>) -> Vec<Expr> {
        let mut atoms: Vec<(AtomId, u32)> = Vec::new();
        let mut rest = Vec::new();
        for f in factors {
            match f {
                Expr::Pow(id, e) => match atoms.iter_mut().find(|(a, _)| *a == id) {
                    Some((_, x)) => *x += e,
                    None => atoms.push((id, e)),
                },
                other => rest.push(other),
            }
        }
        atoms.sort_by_key(|(id, _)| self.key(*id));
        atoms.into_iter().map(|(id, e)| Expr::Pow(id, e)).chain(rest).collect()
    }

    fn monomial(&self, m: &Monomial, k: Rat) -> Expr {
        if m.factors().is_empty() {
            return Expr::Num(k);
        }
        let factors = m.factors().iter().map(|(id, e)| Expr::Pow(*id, *e)).collect();
        let factors = self.sort_factors(factors);
        if k.is_one() && factors.len() == 1 {
            return factors.into_iter().next().expect("one factor");
        }
        Expr::Mul(k, factors)
    }

    fn sum(&self, items: Vec<Expr>) -> Expr {
        if items.len() == 1 {
            return items.into_iter().next().expect("one item");
        }
        Expr::Add(items)
    }

    /// The keys of the atoms `e` is written with, but the roots' (numbers, sorted as ones).
    fn collect_keys(&self, e: &Expr, out: &mut Vec<AtomKey>) {
        match e {
            Expr::Num(_) => {}
            Expr::Pow(id, _) if id.is_root() => {}
            Expr::Pow(id, _) => out.push(self.key(*id)),
            Expr::Mul(_, f) => f.iter().for_each(|x| self.collect_keys(x, out)),
            Expr::Add(t) => {
                if let Some(first) = t.first() {
                    self.collect_keys(first, out);
                }
            }
        }
    }

    /// Sorts terms by the keys of their variables' atoms, then of their parameters; constants last.
    fn sort_terms(&self, items: &mut [Expr]) {
        items.sort_by_cached_key(|e| {
            let mut keys = Vec::new();
            self.collect_keys(e, &mut keys);
            let (params, vars): (Vec<AtomKey>, Vec<AtomKey>) =
                keys.into_iter().partition(|k| matches!(k, AtomKey::Param(_)));
            (vars.is_empty() && params.is_empty(), vars, params)
        });
    }

    /// The variables that `e` depends on.
    pub fn vars_of(&self, e: &Expr, out: &mut Vec<Var>) {
        match e {
            Expr::Num(_) => {}
            Expr::Pow(id, _) => self.atom_vars(*id, out),
            Expr::Mul(_, f) | Expr::Add(f) => f.iter().for_each(|x| self.vars_of(x, out)),
        }
    }

    /// The variables of one atom, pushed onto `out`; a defined symbol's definition is searched
    /// too (once: the symbol is pushed first).
    fn atom_vars(&self, id: super::poly::AtomId, out: &mut Vec<Var>) {
        match self.atom(id) {
            super::poly::Atom::Sym(v) if out.contains(v) => {}
            super::poly::Atom::Sym(v) => {
                out.push(*v);
                if let Some(def) = self.definition(*v) {
                    for a in def.atoms() {
                        self.atom_vars(a, out);
                    }
                }
            }
            super::poly::Atom::Cos(a) | super::poly::Atom::Sin(a) => {
                for (t, _) in a.terms() {
                    if let super::angle::AngleTerm::Var(v) = t {
                        out.push(*v);
                    }
                }
            }
            super::poly::Atom::Sqrt(_) => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::angle::Angle;
    use super::*;

    #[test]
    fn factoring_keeps_the_value() {
        let mut ctx = Ctx::new();
        let c: Vec<Poly> = (0..3).map(|i| ctx.cos(&Angle::joint(i))).collect();
        let s: Vec<Poly> = (0..3).map(|i| ctx.sin(&Angle::joint(i))).collect();
        let a = ctx.var(Var::Param(0));
        let p = c[0].mul(&c[1]).mul(&a).add(&c[0].mul(&s[2])).sub(&s[1].mul(&a));
        let e = ctx.factor(&p);
        let env = |v: Var| match v {
            Var::Joint(i) => 0.3 + i as f64,
            _ => 0.7,
        };
        let x = e.eval(&|id| ctx.eval_atom(id, &env));
        assert!((x - ctx.eval(&p, &env)).abs() < 1e-14);
        // c1 is in two terms: it is pulled out.
        assert!(matches!(&e, Expr::Add(t) if t.len() == 2));
    }
}
