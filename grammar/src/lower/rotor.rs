//! The rotor statements of the language (docs/rotor.md, "The language"):
//! `rotor: N blades`, `hub coordinate`, `hub translation`, blade indices
//! `Q[k]`, and the rows they give.
//!
//! A condition whose terms are all the blade's own ([`Member::Every`]) is
//! the blade's and holds on every blade. A condition that names a blade
//! (`w'[1]`) or a hub coordinate is a row of the rotor; where it names a
//! hub coordinate and quantities without an index (`w' - teeter = 0`), it
//! is expanded into one row per blade, blade k's quantities in place of the
//! plain ones ([`Cx::expand_per_blade`]). Indexed and plain quantities are
//! not mixed in one condition.

use super::{Ctx, Cx, Lin, Resolved};
use crate::ast::{self, Expr, HubOption, PairOption};
use crate::diag::{Code, Diagnostic};
use crate::ir::*;
use crate::span::Span;

/// Most blades a rotor may have.
pub const MAX_BLADES: u32 = 64;

impl Cx<'_> {
    pub(super) fn rotor_error(&mut self, span: Span, message: impl Into<String>, label: &str, help: impl Into<String>) {
        self.errors.push(Diagnostic::error(Code::Rotor, span, message).with_label(label).with_help(help));
    }

    /// `rotor: N blades`: once, before every block and hub declaration.
    pub(super) fn rotor_decl(&mut self, r: &ast::RotorDecl, seen_at: bool) {
        if let Some(prev) = &self.rotor {
            let line = prev.line;
            return self.rotor_error(
                r.span,
                "the rotor is declared twice",
                "second declaration",
                format!("the first is on line {line}; remove one"),
            );
        }
        if seen_at {
            return self.rotor_error(
                r.span,
                "`rotor:` comes after a block",
                "too late",
                "declare the rotor before the first `at x = ...:` block (with the parameters and hub coordinates)",
            );
        }
        let blades = match r.blades {
            Some(n) if (1..=MAX_BLADES).contains(&n) => n,
            _ => {
                return self.rotor_error(
                    r.count,
                    format!("a rotor has 1 to {MAX_BLADES} blades"),
                    "not a blade count",
                    "write `rotor: 2 blades`, `rotor: 4 blades`, …",
                )
            }
        };
        let (line, _) = self.line_col(r.span.start);
        self.rotor = Some(Rotor {
            blades,
            hub: Vec::new(),
            translation: None,
            tilts: Vec::new(),
            rotation: None,
            differ: Vec::new(),
            span: r.span,
            line,
        });
    }

    /// The index of hub coordinate `name`, if declared.
    pub(super) fn hub_index(&self, name: &str) -> Option<u32> {
        let r = self.rotor.as_ref()?;
        r.hub
            .iter()
            .position(|h| h.name == name)
            .map(|k| k as u32)
            .or_else(|| r.translation.as_ref().and_then(|t| t.names.iter().position(|n| n == name)).map(|k| (r.hub.len() + k) as u32))
    }

    /// A name a hub coordinate may take: not reserved, no parameter, no
    /// other hub coordinate.
    fn hub_name_free(&mut self, id: &ast::Ident) -> bool {
        let name = id.name.as_str();
        if Self::reserved(name) {
            self.rotor_error(id.span, format!("`{name}` is a reserved name"), "cannot be a hub coordinate", "choose another name");
            return false;
        }
        if self.by_name.contains_key(name) || self.hub_index(name).is_some() {
            self.rotor_error(
                id.span,
                format!("`{name}` is declared twice"),
                "second declaration",
                "a hub coordinate needs a name of its own",
            );
            return false;
        }
        true
    }

    /// The rotor a hub statement needs, or an error at `span`.
    fn need_rotor(&mut self, span: Span, what: &str) -> bool {
        if self.rotor.is_none() {
            self.rotor_error(span, format!("{what} needs a rotor"), "no `rotor:` declared", "declare it first: `rotor: 2 blades`");
            return false;
        }
        true
    }

    /// A constant of a hub declaration (≥ 0).
    fn hub_constant(&mut self, e: &Expr) -> Option<Scalar> {
        let v = self.lin(e, Ctx::Coefficient)?;
        if let Scalar::Num(x) = v.rest {
            if x < 0.0 {
                self.rotor_error(
                    e.span,
                    format!("{} is negative", fmt_num(x)),
                    "negative",
                    "a hub's inertia, mass, spring and damper are ≥ 0",
                );
                return None;
            }
        }
        Some(v.rest)
    }

    /// `hub coordinate NAME[: inertia I, spring K, damper C]`.
    pub(super) fn hub_decl(&mut self, h: &ast::HubDecl, seen_at: bool) {
        if !self.need_rotor(h.span, "a hub coordinate") || !self.before_blocks(h.span, seen_at) || !self.hub_name_free(&h.name) {
            return;
        }
        if h.rotation && self.rotor.as_ref().is_some_and(|r| r.rotation.is_some()) {
            return self.rotor_error(
                h.span,
                "the hub's rotation is declared twice",
                "second declaration",
                "a hub turns about its shaft once: declare one `hub rotation`",
            );
        }
        let [inertia, spring, damper] = self.hub_options(&h.options);
        let (line, col) = self.line_col(h.span.start);
        let text = self.src[h.span.range()].to_string();
        let r = self.rotor.as_mut().expect("checked above");
        if h.rotation {
            r.rotation = Some(r.hub.len() as u32);
        }
        r.hub.push(HubCoordinate { name: h.name.name.clone(), inertia, spring, damper, span: h.span, line, col, text });
    }

    /// `inertia I, spring K, damper C` of a hub declaration, each once
    /// (zero where not given).
    fn hub_options(&mut self, options: &[(HubOption, Expr, Span)]) -> [Scalar; 3] {
        let mut values = [None, None, None];
        for (opt, e, span) in options {
            let slot = match opt {
                HubOption::Inertia => 0,
                HubOption::Spring => 1,
                HubOption::Damper => 2,
            };
            if values[slot].is_some() {
                self.rotor_error(
                    *span,
                    format!("`{}` is given twice", opt.name()),
                    "second time",
                    "give each of inertia, spring and damper once",
                );
                continue;
            }
            values[slot] = Some(self.hub_constant(e).unwrap_or(Scalar::zero()));
        }
        values.map(|v| v.unwrap_or(Scalar::zero()))
    }

    /// `hub tilt C, S[: inertia I, spring K, damper C]`: two hub
    /// coordinates, the cosine and sine components of a tilt of the fixed
    /// frame, with one inertia, spring and damper for both.
    pub(super) fn tilt_decl(&mut self, t: &ast::TiltDecl, seen_at: bool) {
        if !self.need_rotor(t.span, "a hub tilt") || !self.before_blocks(t.span, seen_at) {
            return;
        }
        if !self.hub_name_free(&t.names[0]) || !self.hub_name_free(&t.names[1]) {
            return;
        }
        if t.names[0].name == t.names[1].name {
            return self.rotor_error(
                t.names[1].span,
                "the tilt's two components have one name",
                "same name",
                "name them apart: `hub tilt theta_1c, theta_1s`",
            );
        }
        let [inertia, spring, damper] = self.hub_options(&t.options);
        let (line, col) = self.line_col(t.span.start);
        let text = self.src[t.span.range()].to_string();
        let r = self.rotor.as_mut().expect("checked above");
        let at = r.hub.len() as u32;
        for id in &t.names {
            let (inertia, spring, damper) = (Scalar::zero(), Scalar::zero(), Scalar::zero());
            r.hub.push(HubCoordinate { name: id.name.clone(), inertia, spring, damper, span: t.span, line, col, text: text.clone() });
        }
        r.tilts.push(HubTilt { coordinates: [at, at + 1], inertia, spring, damper, span: t.span, line, col, text });
    }

    /// `psi` or `psi[k]`: a blade's azimuth ψ_k = Ωt + 2π(k − 1)/N, or
    /// (plain) the azimuth of the blade whose row it is.
    pub(super) fn azimuth(&mut self, span: Span, primes: u32, index: Option<ast::BladeIndex>) -> Option<Scalar> {
        if primes > 0 {
            self.errors.push(
                Diagnostic::error(Code::PrimesOnNonField, span, "`psi` cannot take x-derivatives")
                    .with_label("primes here")
                    .with_help("`psi` is a blade's azimuth; primes (x-derivatives) apply to v, w and phi"),
            );
            return None;
        }
        let Some(blades) = self.rotor.as_ref().map(|r| r.blades) else {
            self.rotor_error(
                span,
                "`psi` is a rotor's blade azimuth, but the file declares no rotor",
                "no rotor",
                "declare one before the first block (`rotor: 4 blades`); on one blade, write the azimuth as `Omega*t`",
            );
            return None;
        };
        match index {
            None => Some(Scalar::Azimuth { blade: Azimuth::EVERY, offset: 0.0 }),
            Some(ix) if ix.every => Some(Scalar::Azimuth { blade: Azimuth::EVERY, offset: 0.0 }),
            Some(ast::BladeIndex { k: Some(k), .. }) if (1..=blades).contains(&k) => {
                Some(Scalar::Azimuth { blade: k - 1, offset: 2.0 * std::f64::consts::PI * (k - 1) as f64 / blades as f64 })
            }
            Some(ix) => {
                self.rotor_error(
                    ix.span,
                    format!("the rotor's blades are 1 to {blades}"),
                    "no such blade",
                    format!("index a blade from 1 to {blades}: `psi[1]`"),
                );
                None
            }
        }
    }

    /// `psi` belongs to a rotor's rows: a blade's own condition, a load,
    /// a nonlinear condition or a distributed load holding it is an error;
    /// so is a plain `psi` in a row whose blades are named (`w'[2]`), where
    /// it would not say whose azimuth it is.
    pub(super) fn check_azimuths(&mut self, conditions: &[Condition], distributed: &[Distributed]) {
        for d in distributed.iter().filter(|d| d.value.uses_azimuth() || d.terms.iter().any(|t| t.coef.uses_azimuth())) {
            self.rotor_error(
                d.span,
                "`psi` in a distributed load",
                "a blade's azimuth",
                "`psi` appears in a rotor's conditions between blades and the hub",
            );
        }
        for c in conditions {
            let Body::Linear { terms, rest } = &c.body;
            let used = rest.uses_azimuth() || terms.iter().any(|t| t.coef.uses_azimuth());
            if !used {
                continue;
            }
            let rotor_row = terms.iter().any(|t| t.member != Member::Every) || matches!(c.kind, ConditionKind::Combination { .. });
            if c.nonlinear.is_some() || !rotor_row || matches!(c.kind, ConditionKind::Load { .. }) {
                self.rotor_error(
                    c.span,
                    "`psi` in a blade's own condition",
                    "a blade's azimuth",
                    "`psi` appears in a rotor's linear conditions between blades and the hub (`phi = theta_0 + theta_1c*cos(psi) + theta_1s*sin(psi)`); a blade's own condition in time uses `Omega*t`",
                );
                continue;
            }
            let indexed = terms.iter().any(|t| matches!(t.member, Member::Blade(_)));
            if indexed && (rest.uses_plain_azimuth() || terms.iter().any(|t| t.coef.uses_plain_azimuth())) {
                self.rotor_error(
                    c.span,
                    "`psi` without a blade in a condition that names its blades",
                    "whose azimuth?",
                    "write the blade's: `psi[2]`",
                );
            }
        }
    }

    /// `blade K: NAME = VALUE, …`: blade K's own values of declared
    /// parameters, each given once per blade.
    pub(super) fn blade_decl(&mut self, b: &ast::BladeDecl, seen_at: bool) {
        if !self.need_rotor(b.span, "a blade's own values") || !self.before_blocks(b.span, seen_at) {
            return;
        }
        let blades = self.rotor.as_ref().map_or(0, |r| r.blades);
        let k = match b.blade {
            Some(k) if (1..=blades).contains(&k) => k - 1,
            _ => {
                return self.rotor_error(
                    b.count,
                    format!("the rotor's blades are 1 to {blades}"),
                    "no such blade",
                    format!("name a blade from 1 to {blades}: `blade 1: NAME = VALUE`"),
                )
            }
        };
        for (id, e, span) in &b.values {
            let Some(&param) = self.by_name.get(id.name.as_str()) else {
                let names: Vec<String> = self.params.iter().map(|p| p.name.clone()).collect();
                let help = match crate::diag::did_you_mean(&id.name, names.iter().map(String::as_str)) {
                    Some(s) => format!("did you mean `{s}`?"),
                    None => {
                        "declare the parameter first (`param NAME = VALUE`): a blade's own value replaces its value on that blade".into()
                    }
                };
                self.rotor_error(id.span, format!("`{}` is not a declared parameter", id.name), "not a parameter", help);
                continue;
            };
            if self.rotor.as_ref().is_some_and(|r| r.differ.iter().any(|d| d.blade == k && d.param == param)) {
                self.rotor_error(
                    *span,
                    format!("blade {}'s `{}` is given twice", k + 1, id.name),
                    "second time",
                    "give each parameter once per blade",
                );
                continue;
            }
            let Some(v) = self.lin(e, Ctx::Coefficient) else { continue };
            let (line, col) = self.line_col(span.start);
            let text = self.src[span.range()].to_string();
            let r = self.rotor.as_mut().expect("checked above");
            r.differ.push(BladeValue { blade: k, param, value: v.rest, span: *span, line, col, text });
        }
    }

    /// Hub declarations come before the first block.
    fn before_blocks(&mut self, span: Span, seen_at: bool) -> bool {
        if seen_at {
            self.rotor_error(
                span,
                "a hub declaration after a block",
                "too late",
                "declare the hub's coordinates before the first `at x = ...:` block",
            );
            return false;
        }
        true
    }

    /// `hub translation X, Y[: mass MX, MY; spring KX, KY; damper CX, CY]`.
    pub(super) fn translation_decl(&mut self, t: &ast::TranslationDecl, seen_at: bool) {
        if !self.need_rotor(t.span, "a hub translation") || !self.before_blocks(t.span, seen_at) {
            return;
        }
        if self.rotor.as_ref().is_some_and(|r| r.translation.is_some()) {
            return self.rotor_error(
                t.span,
                "the hub translation is declared twice",
                "second declaration",
                "declare both directions in one statement",
            );
        }
        if !self.hub_name_free(&t.names[0]) || !self.hub_name_free(&t.names[1]) {
            return;
        }
        if t.names[0].name == t.names[1].name {
            return self.rotor_error(
                t.names[1].span,
                "the two directions have one name",
                "same name",
                "name them apart: `hub translation x_h, y_h`",
            );
        }
        let mut values: [Option<[Scalar; 2]>; 3] = [None, None, None];
        for (opt, a, b, span) in &t.options {
            let slot = match opt {
                PairOption::Mass => 0,
                PairOption::Spring => 1,
                PairOption::Damper => 2,
            };
            if values[slot].is_some() {
                self.rotor_error(
                    *span,
                    format!("`{}` is given twice", opt.name()),
                    "second time",
                    "give each of mass, spring and damper once, as `mass MX, MY`",
                );
                continue;
            }
            let (x, y) = (self.hub_constant(a), self.hub_constant(b));
            values[slot] = Some([x.unwrap_or(Scalar::zero()), y.unwrap_or(Scalar::zero())]);
        }
        let [mass, spring, damper] = values.map(|v| v.unwrap_or([Scalar::zero(), Scalar::zero()]));
        let (line, col) = self.line_col(t.span.start);
        let text = self.src[t.span.range()].to_string();
        let names = [t.names[0].name.clone(), t.names[1].name.clone()];
        let r = self.rotor.as_mut().expect("checked above");
        r.translation = Some(HubTranslation { names, mass, spring, damper, span: t.span, line, col, text });
    }

    /// Whose quantity a name is: a hub coordinate's, blade k's (`Q[k]`),
    /// or the blade's own. None (with an error) for a misplaced index.
    pub(super) fn member(&mut self, id: &ast::Ident, r: &Resolved, index: Option<ast::BladeIndex>) -> Option<Member> {
        if let Resolved::Hub(k) = r {
            if let Some(ix) = index {
                self.rotor_error(
                    ix.span,
                    format!("hub coordinate `{}` takes no blade index", id.name),
                    "not a blade's",
                    "a hub coordinate is the hub's: write it without `[k]`",
                );
                return None;
            }
            return Some(Member::Hub(*k));
        }
        let Some(ix) = index else { return Some(Member::Every) };
        if ix.every && matches!(r, Resolved::Field(_) | Resolved::Resultant(_)) {
            if self.rotor.is_none() {
                self.rotor_error(
                    ix.span,
                    format!("`{}[k]` names every blade, but the file declares no rotor", id.name),
                    "no rotor",
                    "declare one before the first block: `rotor: 2 blades`",
                );
                return None;
            }
            return Some(Member::Every);
        }
        if !matches!(r, Resolved::Field(_) | Resolved::Resultant(_)) {
            self.rotor_error(
                ix.span,
                format!("`{}` takes no blade index", id.name),
                "not a quantity of a blade",
                "`[k]` picks blade k's v, w, phi, u or moment; parameters and blade symbols are every blade's",
            );
            return None;
        }
        let Some(blades) = self.rotor.as_ref().map(|r| r.blades) else {
            self.rotor_error(
                ix.span,
                format!("`{}[…]` names a blade, but the file declares no rotor", id.name),
                "no rotor",
                "declare one before the first block: `rotor: 2 blades`",
            );
            return None;
        };
        match ix.k {
            Some(k) if (1..=blades).contains(&k) => Some(Member::Blade(k - 1)),
            _ => {
                self.rotor_error(
                    ix.span,
                    format!("the rotor's blades are 1 to {blades}"),
                    "no such blade",
                    format!("index a blade from 1 to {blades}: `{}[1]`", id.name),
                );
                None
            }
        }
    }

    /// Whether the linear form holds a rotor's term (a blade index or a
    /// hub coordinate); an error where its plain and indexed blade
    /// quantities mix, or a hub coordinate has a side.
    pub(super) fn rotor_terms(&mut self, lin: &Lin, span: Span) -> Option<bool> {
        let indexed = lin.terms.iter().any(|t| matches!(t.member, Member::Blade(_)));
        let plain = lin.terms.iter().any(|t| t.member == Member::Every);
        let hub = lin.terms.iter().any(|t| matches!(t.member, Member::Hub(_)));
        if let Some(t) = lin.terms.iter().find(|t| matches!(t.member, Member::Hub(_)) && t.quantity.side != Side::Plain) {
            self.rotor_error(
                t.span,
                "a hub coordinate has no sides",
                "not a joint's",
                "write the hub coordinate itself; sides belong to a blade quantity at a joint",
            );
            return None;
        }
        if indexed && plain {
            self.rotor_error(
                span,
                "blade quantities with and without an index in one condition",
                "mixed",
                "give every blade quantity its blade (`w'[1]`), or none: a condition without indices holds on every blade",
            );
            return None;
        }
        Some(indexed || hub)
    }

    /// A rotor's `spring`, `damper` or `mass` on a combination (or on one
    /// blade's quantity, or a hub coordinate): S = Σ terms, time order 0,
    /// no constant part; K a constant.
    pub(super) fn combination(&mut self, s: &ast::Statement, rate: Rate, k: &Expr, on: &Expr) -> Option<(ConditionKind, Lin)> {
        if self.rotor.is_none() {
            self.rotor_error(
                on.span,
                format!("a {} on a combination of quantities needs a rotor", rate.name()),
                "a combination",
                format!(
                    "on one blade, write it on one quantity (`{} K on w'`); a rotor's joins blades: declare `rotor: 2 blades`",
                    rate.name()
                ),
            );
            return None;
        }
        let (lin, value) = (self.lin(on, Ctx::Condition), self.lin(k, Ctx::Coefficient));
        let (lin, value) = (lin?, value?);
        if lin.is_constant() {
            self.rotor_error(
                on.span,
                format!("a {} acts on quantities", rate.name()),
                "no quantity",
                "write the combination it acts on: `v'[1] - v'[2]`",
            );
            return None;
        }
        if !matches!(lin.rest, Scalar::Num(v) if v == 0.0) {
            self.rotor_error(
                on.span,
                "a combination with a constant part",
                "a constant here",
                "a spring, damper or mass acts on a sum of quantities: drop the constant",
            );
            return None;
        }
        if let Some(t) = lin.terms.iter().find(|t| t.quantity.t_order > 0) {
            self.rotor_error(
                t.span,
                format!("`{}` in a combination", t.quantity),
                "a rate",
                "write the displacements: a damper acts on their rate, a mass on their acceleration",
            );
            return None;
        }
        if let Some(t) = lin.terms.iter().find(|t| t.quantity.side != Side::Plain) {
            self.rotor_error(
                t.span,
                "a side of a joint in a rotor's combination",
                "a side",
                "a rotor's spring, damper or mass acts on plain quantities",
            );
            return None;
        }
        self.rotor_terms(&lin, s.span)?;
        // The terms are S's; the rate K is held as the condition's rest.
        Some((ConditionKind::Combination { rate }, Lin { terms: lin.terms, rest: value.rest }))
    }

    /// Each rotor row whose blade quantities carry no index, as one row per
    /// blade (blade k's in place of the plain ones); every other condition
    /// as it is.
    pub(super) fn expand_per_blade(&self, conditions: Vec<Condition>) -> Vec<Condition> {
        let Some(blades) = self.rotor.as_ref().map(|r| r.blades) else { return conditions };
        let mut out = Vec::with_capacity(conditions.len());
        for c in conditions {
            let hub = c.terms().iter().any(|t| matches!(t.member, Member::Hub(_)));
            let plain = c.terms().iter().any(|t| t.member == Member::Every);
            let combination = matches!(c.kind, ConditionKind::Combination { .. });
            if !(plain && (hub || combination)) {
                out.push(c);
                continue;
            }
            for k in 0..blades {
                let mut ck = c.clone();
                let Body::Linear { terms, rest } = &mut ck.body;
                for t in terms.iter_mut() {
                    if t.member == Member::Every {
                        t.member = Member::Blade(k);
                    }
                    t.coef = t.coef.on_blade(k, blades);
                }
                *rest = rest.on_blade(k, blades);
                out.push(ck);
            }
        }
        out
    }
}

impl Cx<'_> {
    /// A nonlinear condition or load holds the blade's own quantities only.
    pub(super) fn linear_on_rotor(&mut self, l: &Lin) -> Option<()> {
        if let Some(t) = l.terms.iter().find(|t| t.member != Member::Every) {
            self.rotor_error(
                t.span,
                "a rotor's condition that is not linear",
                "in a nonlinear condition",
                "conditions between blades and the hub are linear in their quantities",
            );
            return None;
        }
        Some(())
    }

    /// A blade index where a statement holds on every blade (a joint, a
    /// load's target, a distributed load).
    pub(super) fn no_index(&mut self, ix: Option<ast::BladeIndex>) -> Option<()> {
        if let Some(ix) = ix {
            self.rotor_error(
                ix.span,
                "a blade index here",
                "holds on every blade",
                "joints, loads and distributed loads hold on every blade: write them without `[k]`",
            );
            return None;
        }
        Some(())
    }
}
