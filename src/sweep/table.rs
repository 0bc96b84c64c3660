//! One definition of a sweep's table: every column after the varied axes'
//! ([`crate::sweep::Axis::column`]), its unit and how its value comes from
//! a point's mode, with tracks numbered from 1 and the per-rev rule (none
//! at Ω = 0) here only. The CLI's CSV header and rows, its JSON keys and
//! the Python arrays are all taken from [`TABLE`] (the CLI's streaming CSV
//! writer is a hand-unrolled copy for speed, checked cell for cell against
//! [`TABLE`] by its tests); `merge` and Python's `merge` renumber tracks
//! with [`TrackOffsets`].

use crate::modal::Kind;
use crate::sweep::PointResult;

/// One cell of the table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Cell {
    /// A whole number (a point, a mode from 1).
    Index(usize),
    /// A track id from 1, or none (not tracked).
    Track(Option<usize>),
    /// A number.
    Num(f64),
    /// A number that may be missing (per-rev at Ω = 0).
    Maybe(Option<f64>),
    /// A name (a family, a kind).
    Name(&'static str),
    /// A yes or no (a mode's stability).
    Flag(bool),
}

/// The row of mode `k` of `result`, whose points are numbered from
/// `first_point` (a shard's).
#[derive(Debug, Clone, Copy)]
pub struct Row<'a> {
    pub result: &'a PointResult,
    pub k: usize,
    pub first_point: usize,
}

/// What a column's cells are (each [`Cell`] variant of it).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CellKind {
    Index,
    Track,
    Num,
    Maybe,
    Name,
    Flag,
}

/// One column: its name (the CSV header and JSON key), its unit, what its
/// cells are, and its cell in a row.
#[derive(Clone, Copy)]
pub struct Column {
    pub name: &'static str,
    pub unit: &'static str,
    pub kind: CellKind,
    pub cell: fn(&Row<'_>) -> Cell,
}

impl std::fmt::Debug for Column {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Column({}, {})", self.name, self.unit)
    }
}

/// A track id as the table shows it: from 1 (the tracker counts from 0).
pub fn track_id(track: Option<usize>) -> Option<usize> {
    track.map(|t| t + 1)
}

/// The fixed columns of every sweep table, in order.
pub const TABLE: [Column; 10] = [
    Column { name: "point", unit: "1", kind: CellKind::Index, cell: |r| Cell::Index(r.first_point + r.result.point) },
    Column { name: "mode", unit: "1", kind: CellKind::Index, cell: |r| Cell::Index(r.k + 1) },
    Column { name: "track", unit: "1", kind: CellKind::Track, cell: |r| Cell::Track(track_id(r.result.modes[r.k].track)) },
    Column { name: "eigenvalue_re", unit: "1/s", kind: CellKind::Num, cell: |r| Cell::Num(r.result.modes[r.k].s.re) },
    Column { name: "eigenvalue_im", unit: "1/s", kind: CellKind::Num, cell: |r| Cell::Num(r.result.modes[r.k].s.im) },
    Column { name: "frequency_rad_s", unit: "rad/s", kind: CellKind::Num, cell: |r| Cell::Num(r.result.modes[r.k].frequency_rad_s) },
    Column { name: "frequency_hz", unit: "Hz", kind: CellKind::Num, cell: |r| Cell::Num(r.result.modes[r.k].frequency_hz()) },
    Column {
        name: "per_rev",
        unit: "1 (frequency / rotor speed)",
        kind: CellKind::Maybe,
        cell: |r| Cell::Maybe(r.result.per_rev(&r.result.modes[r.k])),
    },
    Column { name: "damping_ratio", unit: "1", kind: CellKind::Num, cell: |r| Cell::Num(r.result.modes[r.k].damping_ratio) },
    Column { name: "dominant", unit: "", kind: CellKind::Name, cell: |r| Cell::Name(r.result.modes[r.k].dominant.name()) },
];

/// The column a table has when artefact roots are listed: `blade` or
/// `artefact`.
pub const KIND: Column = Column { name: "kind", unit: "", kind: CellKind::Name, cell: |r| Cell::Name(r.result.modes[r.k].kind.name()) };

/// The rotor's cells of a row (none for a blade's sweep).
fn rotor_cells(r: &Row<'_>) -> Option<crate::sweep::RotorCells> {
    r.result.modes[r.k].rotor
}

/// The columns a rotor's sweep has after [`TABLE`]: those of a rotor's
/// modes table, by the names and units of [`crate::rotor::ROTOR_COLUMNS`]
/// (the hub's share, the blades' pattern and its share, a translating
/// hub's whirl with its fixed-frame frequency and damping ratio).
pub const ROTOR: [Column; 6] = {
    use crate::rotor::ROTOR_COLUMNS as C;
    [
        Column { name: C[0].0, unit: C[0].1, kind: CellKind::Num, cell: |r| Cell::Num(rotor_cells(r).map_or(0.0, |c| c.hub)) },
        Column {
            name: C[1].0,
            unit: C[1].1,
            kind: CellKind::Name,
            cell: |r| Cell::Name(rotor_cells(r).and_then(|c| c.pattern).map_or("-", |p| p.label())),
        },
        Column {
            name: C[2].0,
            unit: C[2].1,
            kind: CellKind::Maybe,
            cell: |r| Cell::Maybe(rotor_cells(r).and_then(|c| c.pattern).map(|p| p.share)),
        },
        Column {
            name: C[3].0,
            unit: C[3].1,
            kind: CellKind::Name,
            cell: |r| {
                let w = rotor_cells(r).and_then(|c| c.pattern).and_then(|p| p.whirl);
                Cell::Name(crate::rotor::Whirl::name(w.as_ref()))
            },
        },
        Column {
            name: C[4].0,
            unit: C[4].1,
            kind: CellKind::Maybe,
            cell: |r| Cell::Maybe(rotor_cells(r).and_then(|c| c.pattern).and_then(|p| p.whirl).map(|w| w.frequency_rad_s)),
        },
        Column {
            name: C[5].0,
            unit: C[5].1,
            kind: CellKind::Maybe,
            cell: |r| Cell::Maybe(rotor_cells(r).and_then(|c| c.pattern).and_then(|p| p.whirl).map(|w| w.damping_ratio)),
        },
    ]
};

/// The columns of a table: [`TABLE`], a rotor's [`ROTOR`] with `rotor`,
/// and [`KIND`] with `kinds`.
pub fn columns(kinds: bool, rotor: bool) -> impl Iterator<Item = &'static Column> {
    let rotor: &'static [Column] = if rotor { &ROTOR } else { &[] };
    TABLE.iter().chain(rotor).chain(kinds.then_some(&KIND))
}

/// Whether a row is a blade mode (not an artefact root).
pub fn is_blade(r: &Row<'_>) -> bool {
    r.result.modes[r.k].kind == Kind::Blade
}

/// The renumbering of tracks when shards of one sweep are put together:
/// each shard's ids move past the largest of the shards before it, so
/// that ids are unique (the track links across a shard boundary are cut,
/// [`crate::sweep::Grid::shard`]).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct TrackOffsets {
    offset: usize,
    largest: usize,
}

impl TrackOffsets {
    /// The id in the merged table of track `id` (from 1) of this shard.
    pub fn map(&mut self, id: usize) -> usize {
        self.largest = self.largest.max(id);
        id + self.offset
    }

    /// Move on to the next shard.
    pub fn next_shard(&mut self) {
        self.offset += self.largest;
        self.largest = 0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tracks_of_later_shards_move_past_the_earlier_ones() {
        let mut t = TrackOffsets::default();
        assert_eq!([1, 3, 2].map(|i| t.map(i)), [1, 3, 2]);
        t.next_shard();
        assert_eq!([2, 1].map(|i| t.map(i)), [5, 4]);
        t.next_shard();
        // A shard with no tracked rows moves nothing.
        t.next_shard();
        assert_eq!(t.map(1), 6);
    }

    #[test]
    fn every_cell_is_of_its_column_kind() {
        use crate::modal::{Family, FamilyRef};
        let mode = |re: f64, track| crate::sweep::PointMode {
            s: faer::c64::new(re, 2.0),
            frequency_rad_s: 2.0,
            damping_ratio: 0.1,
            dominant: FamilyRef::first(Family::Flap),
            kind: Kind::Blade,
            track,
            stable: true,
            rotor: (re < -0.15).then_some(crate::sweep::RotorCells { hub: 0.25, pattern: None }),
        };
        for omega in [0.0, 3.0] {
            let r = PointResult { point: 4, values: vec![], omega, modes: vec![mode(-0.2, None), mode(-0.1, Some(0))], q: vec![] };
            for k in 0..2 {
                let row = Row { result: &r, k, first_point: 10 };
                for c in columns(true, true) {
                    let kind = match (c.cell)(&row) {
                        Cell::Index(_) => CellKind::Index,
                        Cell::Track(_) => CellKind::Track,
                        Cell::Num(_) => CellKind::Num,
                        Cell::Maybe(_) => CellKind::Maybe,
                        Cell::Name(_) => CellKind::Name,
                        Cell::Flag(_) => CellKind::Flag,
                    };
                    assert_eq!(kind, c.kind, "{}", c.name);
                }
            }
            let row = Row { result: &r, k: 1, first_point: 10 };
            assert_eq!((TABLE[0].cell)(&row), Cell::Index(14));
            assert_eq!((TABLE[2].cell)(&row), Cell::Track(Some(1)));
            assert_eq!((TABLE[7].cell)(&row), Cell::Maybe((omega > 0.0).then_some(2.0 / 3.0)));
        }
    }
}
