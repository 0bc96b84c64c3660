//! Which generalized coordinates belong to which component and family.
//!
//! q is the concatenation of its components' coordinates, and a
//! component's coordinates are the concatenation of its families' ranges.
//! A [`DofMap`] lists the components in q order ([`Component`]: a name, a
//! [`ComponentKind`] and its families) and each family's q range. Every
//! consumer of index ranges (energy fractions, dominant families,
//! diagnostics, coordinate names) asks a [`DofMap`] rather than writing the
//! ranges by hand, and names a family through its component
//! ([`FamilyRef`]).
//!
//! The map of a blade model has one component, `blade`, with the families
//! lag (q_v), flap (q_w) and torsion (q_φ) in the order of Eq. (10)
//! ([`DofMap::new`]). The one-blade accessors ([`DofMap::range`],
//! [`DofMap::ranges`], [`DofMap::len`]) answer for that blade.
//!
//! A **tower** is a component of kind [`ComponentKind::Tower`] over the
//! same three fields: its v family is fore-aft, its w family side-side (as
//! BModes' tower element has them), and the kind names them in every
//! output ([`FamilyRef::name`]); the families themselves stay
//! [`Family::Lag`], [`Family::Flap`] and [`Family::Torsion`], so that every
//! stage that works per field works on a tower unchanged.
//!
//! Where a new component goes:
//! - a **hub** is a component of kind `Hub` whose families are the
//!   coordinates its file declares (teeter, tilts, translations): [`Family`]
//!   gains a variant that carries the coordinate's index among the hub's
//!   declared names, and the [`Component`] holds those names;
//! - **several blades** are several components of kind
//!   [`ComponentKind::Blade`] (`blade 1`, `blade 2`, …), each with lag,
//!   flap and torsion, built with [`DofMap::from_components`].
//!
//! A family of any component is then a [`FamilyRef`] (the component's
//! index and the family), the energy fractions of a mode hold one value per
//! family in map order ([`crate::modal::describe::PerFamily`]), and its
//! dominant family is a [`FamilyRef`]. A map holds at most
//! [`MAX_FAMILIES`] families, so that those values stay inline (no heap
//! allocation per mode in a sweep).

use crate::model::basis::{Basis, Field};
use serde::Serialize;
use std::borrow::Cow;
use std::ops::Range;

/// The most families a [`DofMap`] holds (over all its components): per
/// family values of a mode live in a fixed inline array of this length.
/// A rotor of four blades on a hub with a handful of coordinates fits.
pub const MAX_FAMILIES: usize = 32;

/// What a component is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ComponentKind {
    /// A rotating blade: lag, flap and torsion.
    #[default]
    Blade,
    /// A tower: a beam that does not rotate, with fore-aft (v), side-side
    /// (w) and torsion (φ).
    Tower,
    /// A coordinate of a rotor's hub (`crate::rotor`): one family,
    /// [`Family::Hub`], the component named after the coordinate. No blade
    /// file is of this kind.
    #[serde(skip_deserializing)]
    Hub,
}

impl ComponentKind {
    pub fn name(self) -> &'static str {
        match self {
            ComponentKind::Blade => "blade",
            ComponentKind::Tower => "tower",
            ComponentKind::Hub => "hub",
        }
    }

    /// The name of family `f` on a component of this kind: a tower's v is
    /// `fore-aft`, its w `side-side`.
    pub fn family_name(self, f: Family) -> &'static str {
        match (self, f) {
            (ComponentKind::Tower, Family::Lag) => "fore-aft",
            (ComponentKind::Tower, Family::Flap) => "side-side",
            _ => f.name(),
        }
    }

    /// The short name of family `f` in column headings: `lag`, `flap`,
    /// `tor`, `ax`; a tower's `fa` and `ss`.
    pub fn family_abbreviation(self, f: Family) -> &'static str {
        match (self, f) {
            (ComponentKind::Tower, Family::Lag) => "fa",
            (ComponentKind::Tower, Family::Flap) => "ss",
            (_, Family::Torsion) => "tor",
            (_, Family::Axial) => "ax",
            _ => f.name(),
        }
    }
}

/// A family of coordinates within a component, for energy fractions and
/// labels.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Family {
    Lag,
    Flap,
    Torsion,
    /// The axial motion u of a blade that stretches
    /// ([`crate::model::basis::Basis::with_axial`]).
    Axial,
    /// A hub coordinate of a rotor (teeter, a tilt, …): the one family of a
    /// [`ComponentKind::Hub`] component.
    Hub,
}

impl Family {
    /// A blade's families in q order (Eq. 10), one per [`Field`].
    pub const BLADE: [Family; 3] = [Family::Lag, Family::Flap, Family::Torsion];

    pub fn name(self) -> &'static str {
        match self {
            Family::Lag => "lag",
            Family::Flap => "flap",
            Family::Torsion => "torsion",
            Family::Axial => "axial",
            Family::Hub => "hub",
        }
    }

    /// The field's symbol in coordinate names: `v`, `w`, `phi`, `u`.
    pub fn symbol(self) -> &'static str {
        match (self, self.field()) {
            (_, Some(f)) => f.name(),
            (Family::Hub, None) => "hub",
            (_, None) => "u",
        }
    }

    /// The blade family of field `f`: v lag, w flap, φ torsion.
    pub fn of_field(f: Field) -> Family {
        match f {
            Field::V => Family::Lag,
            Field::W => Family::Flap,
            Field::Phi => Family::Torsion,
            Field::U => Family::Axial,
        }
    }

    /// The displacement field of a blade family (the inverse of
    /// [`Family::of_field`]); none for the axial family, which no condition
    /// names.
    pub fn field(self) -> Option<Field> {
        match self {
            Family::Lag => Some(Field::V),
            Family::Flap => Some(Field::W),
            Family::Torsion => Some(Field::Phi),
            Family::Axial | Family::Hub => None,
        }
    }
}

/// One family of one component: the component's index in
/// [`DofMap::components`] and the family.
///
/// It compares equal to a bare [`Family`] when its family is that one,
/// whatever the component (`m.dominant == Family::Flap`: a flap mode).
/// The component's kind names the family and takes no part in comparisons.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct FamilyRef {
    pub component: u8,
    pub family: Family,
    /// The kind of the component, for the family's name.
    #[serde(skip)]
    pub kind: ComponentKind,
}

impl PartialEq for FamilyRef {
    fn eq(&self, other: &FamilyRef) -> bool {
        (self.component, self.family) == (other.component, other.family)
    }
}

impl Eq for FamilyRef {}

impl std::hash::Hash for FamilyRef {
    fn hash<H: std::hash::Hasher>(&self, h: &mut H) {
        (self.component, self.family).hash(h);
    }
}

impl FamilyRef {
    /// Family `family` of the first component (the blade of a one-blade
    /// map).
    pub fn first(family: Family) -> FamilyRef {
        FamilyRef { component: 0, family, kind: ComponentKind::Blade }
    }

    /// The family's name through its component's kind (`lag`, `flap`,
    /// `torsion`; a tower's `fore-aft`, `side-side`), without the
    /// component.
    pub fn name(self) -> &'static str {
        self.kind.family_name(self.family)
    }
}

impl PartialEq<Family> for FamilyRef {
    fn eq(&self, other: &Family) -> bool {
        self.family == *other
    }
}

impl PartialEq<FamilyRef> for Family {
    fn eq(&self, other: &FamilyRef) -> bool {
        *self == other.family
    }
}

/// One component of q: its name, kind and families.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Component {
    name: Cow<'static, str>,
    kind: ComponentKind,
    /// Its entries of [`DofMap::families`].
    families: Range<usize>,
}

impl Component {
    /// The component's name in outputs (`blade`).
    pub fn name(&self) -> &str {
        &self.name
    }

    pub fn kind(&self) -> ComponentKind {
        self.kind
    }
}

/// One family's coordinates: which family of which component, and its q
/// range.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FamilyDofs {
    pub family: FamilyRef,
    pub range: Range<usize>,
}

/// The components of q, each with its families and their q ranges.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DofMap {
    components: Vec<Component>,
    /// Every component's families, component after component, in q order.
    families: Vec<FamilyDofs>,
}

impl DofMap {
    /// The map of `basis`: one blade, with its axial family when it has
    /// one.
    pub fn new(basis: &Basis) -> DofMap {
        DofMap::of_kind(basis, ComponentKind::Blade)
    }

    /// [`DofMap::new`] for a component of `kind` (a tower's families are
    /// named fore-aft and side-side).
    pub fn of_kind(basis: &Basis, kind: ComponentKind) -> DofMap {
        let axial = basis.axial_range();
        let families = Family::BLADE.into_iter().zip(Field::ALL.map(|f| basis.range(f)));
        let families = families.chain((!axial.is_empty()).then_some((Family::Axial, axial)));
        DofMap::from_components([(kind.name(), kind, families)])
    }

    /// One blade from explicit ranges in field order (lag, flap, torsion).
    pub fn from_ranges(ranges: [Range<usize>; 3]) -> DofMap {
        DofMap::from_components([("blade", ComponentKind::Blade, Family::BLADE.into_iter().zip(ranges))])
    }

    /// Components in q order, each as (name, kind, its families with their
    /// q ranges in q order).
    ///
    /// # Panics
    /// With no family at all, with more than [`MAX_FAMILIES`] families or
    /// more than 256 components, or with a family named twice in one
    /// component.
    pub fn from_components<N, F>(components: impl IntoIterator<Item = (N, ComponentKind, F)>) -> DofMap
    where
        N: Into<Cow<'static, str>>,
        F: IntoIterator<Item = (Family, Range<usize>)>,
    {
        let mut map = DofMap { components: Vec::new(), families: Vec::new() };
        for (name, kind, families) in components {
            let component = u8::try_from(map.components.len()).expect("a DofMap holds at most 256 components");
            let start = map.families.len();
            for (family, range) in families {
                assert!(
                    map.families[start..].iter().all(|f| f.family.family != family),
                    "family {} given twice in one component",
                    family.name()
                );
                map.families.push(FamilyDofs { family: FamilyRef { component, family, kind }, range });
            }
            map.components.push(Component { name: name.into(), kind, families: start..map.families.len() });
        }
        assert!(!map.families.is_empty(), "a DofMap needs at least one family");
        assert!(map.families.len() <= MAX_FAMILIES, "{} families, more than MAX_FAMILIES = {MAX_FAMILIES}", map.families.len());
        map
    }

    /// The components in q order.
    pub fn components(&self) -> &[Component] {
        &self.components
    }

    /// Every family of every component, component after component: the
    /// order of a mode's per-family values.
    pub fn families(&self) -> &[FamilyDofs] {
        &self.families
    }

    /// The families of component `c`.
    pub fn families_of(&self, c: &Component) -> &[FamilyDofs] {
        &self.families[c.families.clone()]
    }

    /// The coordinates of family `f`, if the map has it.
    pub fn family_range(&self, f: FamilyRef) -> Option<Range<usize>> {
        self.families.iter().find(|d| d.family == f).map(|d| d.range.clone())
    }

    /// The first blade component.
    ///
    /// # Panics
    /// When the map has no blade (or tower).
    fn blade(&self) -> &Component {
        self.components.iter().find(|c| matches!(c.kind, ComponentKind::Blade | ComponentKind::Tower)).expect("the DofMap has no blade")
    }

    /// The coordinates of field `f` of the (first) blade.
    ///
    /// # Panics
    /// When the map has no blade (as [`DofMap::ranges`] and
    /// [`DofMap::len`]).
    pub fn range(&self, f: Field) -> Range<usize> {
        let family = Family::of_field(f);
        self.families_of(self.blade()).iter().find(|d| d.family.family == family).map_or(0..0, |d| d.range.clone())
    }

    /// The (first) blade's three ranges in field order: lag (v), flap (w),
    /// torsion (φ).
    pub fn ranges(&self) -> [Range<usize>; 3] {
        Field::ALL.map(|f| self.range(f))
    }

    /// How many coordinates field `f` of the (first) blade has.
    pub fn len(&self, f: Field) -> usize {
        self.range(f).len()
    }

    /// Total number of coordinates N, over every component.
    pub fn n(&self) -> usize {
        self.families.iter().map(|d| d.range.len()).sum()
    }

    /// True when there are no coordinates.
    pub fn is_empty(&self) -> bool {
        self.n() == 0
    }

    /// The name of every coordinate in q order: `q_v1 …`, `q_w1 …`,
    /// `q_phi1 …`, `q_u1 …` per family (numbered from 1 within it), after the
    /// component's name without spaces and `_` when the map has more than
    /// one component (`q_blade2_w1`).
    pub fn coordinate_names(&self) -> Vec<String> {
        let mut names = vec![String::new(); self.n()];
        let several = self.components.len() > 1;
        for d in &self.families {
            let prefix =
                if several { format!("{}_", self.components[d.family.component as usize].name.replace(' ', "")) } else { String::new() };
            let tag = d.family.family.symbol();
            for (k, i) in d.range.clone().enumerate() {
                if let Some(slot) = names.get_mut(i) {
                    *slot = format!("q_{prefix}{tag}{}", k + 1);
                }
            }
        }
        names
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_blade_answers_the_field_accessors() {
        let map = DofMap::from_ranges([0..2, 2..7, 7..10]);
        assert_eq!(map.components().len(), 1);
        let blade = &map.components()[0];
        assert_eq!((blade.name(), blade.kind()), ("blade", ComponentKind::Blade));
        let fams: Vec<(Family, Range<usize>)> = map.families_of(blade).iter().map(|d| (d.family.family, d.range.clone())).collect();
        assert_eq!(fams, vec![(Family::Lag, 0..2), (Family::Flap, 2..7), (Family::Torsion, 7..10)]);
        assert_eq!(map.ranges(), [0..2, 2..7, 7..10]);
        assert_eq!((map.range(Field::W), map.len(Field::Phi), map.n()), (2..7, 3, 10));
        assert_eq!(map.family_range(FamilyRef::first(Family::Torsion)), Some(7..10));
        assert_eq!(map.family_range(FamilyRef { component: 1, family: Family::Lag, kind: ComponentKind::Blade }), None);
        assert_eq!(map.coordinate_names()[..3], ["q_v1", "q_v2", "q_w1"]);
        assert_eq!(map.coordinate_names()[9], "q_phi3");
    }

    #[test]
    fn several_components_name_their_families_and_coordinates() {
        let blade = |name: &'static str, at: usize| {
            (name, ComponentKind::Blade, Family::BLADE.into_iter().zip([at..at + 1, at + 1..at + 3, at + 3..at + 4]))
        };
        let map = DofMap::from_components([blade("blade 1", 0), blade("blade 2", 4)]);
        assert_eq!(map.n(), 8);
        assert_eq!(map.families().len(), 6);
        assert_eq!(map.families()[4].family, FamilyRef { component: 1, family: Family::Flap, kind: ComponentKind::Blade });
        assert_eq!(map.family_range(FamilyRef { component: 1, family: Family::Flap, kind: ComponentKind::Blade }), Some(5..7));
        // The one-blade accessors answer for the first blade.
        assert_eq!(map.ranges(), [0..1, 1..3, 3..4]);
        assert_eq!(map.coordinate_names()[5], "q_blade2_w1");
        // A family ref is a family of that name, whichever the component.
        assert!(map.families()[4].family == Family::Flap && Family::Flap == map.families()[1].family);
    }

    #[test]
    #[should_panic(expected = "more than MAX_FAMILIES")]
    fn more_families_than_fit_inline_are_refused() {
        let blades = (0..MAX_FAMILIES / 3 + 1).map(|k| ("blade", ComponentKind::Blade, Family::BLADE.into_iter().zip([k..k, k..k, k..k])));
        DofMap::from_components(blades);
    }
}
