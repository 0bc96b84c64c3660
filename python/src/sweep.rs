//! Sweeps: the grid of `Model.sweep` as a [`SweepRequest`], run by
//! [`Sweep::run`] into the columns of the command line's CSV
//! ([`auxblade::sweep::table`]), one array each; and the shard helpers of
//! `auxblade.shard` and `auxblade.merge`.

use crate::arrays::Table;
use crate::error::{plain_error, py_error, shown, study_error};
use crate::model::Model;
use crate::response::Band;
use auxblade::front::sweep::{check_set_and_varied, point_error};
use auxblade::front::{AxisRequest, PreparedSweep, SweepRequest};
use auxblade::sweep::table::{columns, Row, TrackOffsets};
use auxblade::sweep::{Axis, AxisUnit, PointResult, RunError, RunOptions, Spec, Sweep, Written};
use numpy::PyArray1;
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The columns of a sweep as they are filled: the axes', then those of
/// [`auxblade::sweep::table::columns`], each as one array.
struct SweepColumns {
    values: Vec<Vec<f64>>,
    kinds: bool,
    /// A rotor's sweep: its hub share, pattern and whirl columns.
    rotor: bool,
    cells: Table,
    points: usize,
}

impl SweepColumns {
    fn new(n_axes: usize, kinds: bool, rotor: bool) -> SweepColumns {
        SweepColumns { values: vec![Vec::new(); n_axes], kinds, rotor, cells: Table::new(columns(kinds, rotor).map(|c| c.kind)), points: 0 }
    }

    /// The rows of one point, as the CSV's.
    fn push(&mut self, r: &PointResult, units: &[AxisUnit], first_point: usize) {
        self.points += 1;
        for k in 0..r.modes.len() {
            for ((col, v), u) in self.values.iter_mut().zip(&r.values).zip(units) {
                col.push(u.show(*v));
            }
            let row = Row { result: r, k, first_point };
            self.cells.push(columns(self.kinds, self.rotor).map(|c| (c.cell)(&row)));
        }
    }

    fn into_dict<'py>(self, py: Python<'py>, axis_columns: &[String], first_point: usize) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (name, v) in axis_columns.iter().zip(self.values) {
            d.set_item(name, PyArray1::from_vec(py, v))?;
        }
        // Names as codes and their values: the Python side makes the
        // string arrays (`SweepResult._from_raw`).
        let names = PyDict::new(py);
        self.cells.set_into(py, &d, columns(self.kinds, self.rotor).map(|c| c.name), Some(&names))?;
        d.set_item("__names__", names)?;
        d.set_item("__points__", self.points)?;
        d.set_item("__first_point__", first_point)?;
        Ok(d)
    }
}

/// `Model.sweep`: the request of `grid` (name → values, in order) with the
/// model's values bound over `params`, its columns and its notices.
pub(crate) fn run<'py>(
    model: &Model,
    py: Python<'py>,
    grid: &Bound<'py, PyDict>,
    opts: RunOptions<'_>,
    shard: Option<(usize, usize)>,
    band: Band,
    params: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let study = band.basis(py, (*model.with(py, params)?).clone())?;
    let set_name = study.set.name.clone();
    let mut axes = Vec::new();
    for (k, v) in grid.iter() {
        let name: String = k.extract()?;
        let values: Vec<f64> =
            v.extract().map_err(|_| plain_error(py, &set_name, format!("grid `{name}`: expected a sequence of numbers")))?;
        axes.push(AxisRequest { text: name.clone(), name, spec: Spec::List(values), written: Written::default() });
    }
    let given: Vec<(String, String)> = match params {
        Some(p) => p
            .iter()
            .map(|(k, v)| {
                let name: String = k.extract()?;
                let text = format!("{name}={}", v.str()?);
                Ok((name, text))
            })
            .collect::<PyResult<_>>()?,
        None => Vec::new(),
    };
    let varied: Vec<(String, String)> = axes.iter().map(|a| (a.name.clone(), a.name.clone())).collect();
    check_set_and_varied(&given, &varied).map_err(|e| py_error(py, e))?;
    let request = SweepRequest { axes, count: opts.count, shard, auto: band.auto, tol: band.tol };
    let mut prepared = request.prepare(&study).map_err(|e| py_error(py, e))?;
    // A rotor's points solve the rotor; its blade's study gives the grid's
    // parameters and the sweep's rows (as `auxblade sweep`).
    let (study, rotor, accuracy, notice) = match model.rotor_with(py, params)? {
        Some(r) => {
            let r = band.rotor_basis(py, r)?;
            let (r, accuracy, notice) = py.detach(|| request.resolve(r, &mut prepared)).map_err(|e| py_error(py, e))?;
            (r.blade.clone(), Some(r), accuracy, notice)
        }
        None => {
            let (study, accuracy, notice) = py.detach(|| request.resolve(study, &mut prepared)).map_err(|e| py_error(py, e))?;
            (study, None, accuracy, notice)
        }
    };
    let PreparedSweep { full, grid, first_point, count, mut notices, .. } = prepared;
    notices.push(notice);
    let set = &study.set;
    let units: Vec<AxisUnit> = grid.axes.iter().map(|a| a.unit).collect();
    let names: Vec<String> = grid.axes.iter().map(Axis::column).collect();
    let mut sw = Sweep::new(&study.model, set, study.params.clone(), grid, study.options).map_err(|e| study_error(py, set, e.into()))?;
    sw.show_artefacts = model.show_artefacts;
    sw.rotor = rotor.as_ref();
    let opts = RunOptions { count, ..opts };
    let mut cols = SweepColumns::new(names.len(), true, rotor.is_some());
    let res = py.detach(|| {
        sw.run(
            opts,
            |_, _| {},
            |r, _| {
                cols.push(r, &units, first_point);
                Ok(())
            },
        )
    });
    if let Err(e) = res {
        return Err(match e {
            RunError::Point(e) => py_error(py, point_error(set, &full, first_point, e)),
            other => PyRuntimeError::new_err(other.to_string()),
        });
    }
    let d = cols.into_dict(py, &names, first_point)?;
    d.set_item("__coordinates_per_series__", accuracy.per_series)?;
    d.set_item("__worst_estimate__", accuracy.worst)?;
    d.set_item("__warnings__", shown(model.notices(&study).iter().chain(&notices)))?;
    Ok(d)
}

/// Track ids of shards of one sweep, in shard order, renumbered as
/// `auxblade merge` does ([`auxblade::sweep::table::TrackOffsets`]): −1
/// (untracked) stays.
#[pyfunction]
pub(crate) fn renumber_tracks(shards: Vec<Vec<i64>>) -> Vec<Vec<i64>> {
    let mut t = TrackOffsets::default();
    shards
        .into_iter()
        .map(|ids| {
            let out = ids.into_iter().map(|i| if i > 0 { t.map(i as usize) as i64 } else { i }).collect();
            t.next_shard();
            out
        })
        .collect()
}

/// The block of the `n` values of the outermost axis `axis` that shard
/// `index` of `count` holds ([`auxblade::sweep::checked_shard_range`], the
/// split and checks `sweep --shard` uses).
#[pyfunction]
pub(crate) fn shard_range(py: Python<'_>, n: usize, index: usize, count: usize, axis: &str) -> PyResult<(usize, usize)> {
    auxblade::sweep::checked_shard_range(n, index, count, axis)
        .map(|r| (r.start, r.end))
        .map_err(|e| plain_error(py, "shard", format!("shard {index}/{count}: {e}")))
}
