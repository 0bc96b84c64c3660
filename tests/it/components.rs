//! The degrees-of-freedom map names its components and families, and a
//! mode's description follows it: a blade model is one component, `blade`,
//! with lag, flap and torsion; each mode's energy fractions hold one value
//! per family in map order, and its dominant family names its component.

use crate::common::{model, solve, text};
use auxblade::modal::{Family, FamilyRef, Options};
use auxblade::model::dofs::ComponentKind;
use auxblade::model::Field;
use auxblade::sweep::{Grid, Sweep};
use auxblade::Blade;

#[test]
fn a_blade_model_is_one_blade_component_and_its_modes_name_it() {
    let m = model(&Blade::paper_sample());
    let dofs = m.dofs();
    let [blade] = dofs.components() else { panic!("{} components", dofs.components().len()) };
    assert_eq!((blade.name(), blade.kind()), ("blade", ComponentKind::Blade));
    let families: Vec<FamilyRef> = dofs.families_of(blade).iter().map(|d| d.family).collect();
    assert_eq!(families, Family::BLADE.map(FamilyRef::first));
    // The field accessors and the family ranges agree, and cover q.
    for f in Field::ALL {
        assert_eq!(Some(dofs.range(f)), dofs.family_range(FamilyRef::first(Family::of_field(f))));
    }
    assert_eq!(dofs.n(), m.n());

    let set = text("examples/constraints/delta3_hinge.aux");
    let sol = solve(&m, &set, &[]);
    for md in &sol.modes {
        assert_eq!(md.fractions.families(), families.as_slice());
        assert_eq!(md.fractions.values(), md.blade_fractions());
        assert_eq!(md.dominant, md.fractions.dominant());
        assert_eq!(md.dominant.component, 0);
        assert!((md.fractions.component(0) - 1.0).abs() < 1e-12, "{:?}", md.fractions);
    }
    // A sweep point names the same dominant families.
    let sw = Sweep::new(&m, &set, set.bind(&[]).unwrap(), Grid { axes: vec![] }, Options::default()).unwrap();
    let point = sw.solve_point(0, &mut sw.scratch(), &dofs).unwrap();
    for (a, b) in point.modes.iter().zip(&sol.modes) {
        assert_eq!(a.dominant, b.dominant);
    }
}
