//! numpy arrays from the library's values: rows as one 2-D array, and a
//! table's columns ([`auxblade::sweep::table`], the modes table) filled
//! cell by cell, each as one array.

use auxblade::sweep::table::{Cell, CellKind};
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Rows of equal length `n` as a 2-D array.
pub(crate) fn matrix<'py, T, R>(py: Python<'py>, rows: impl IntoIterator<Item = R>, n: usize) -> PyResult<Bound<'py, PyArray2<T>>>
where
    T: numpy::Element + Copy,
    R: AsRef<[T]>,
{
    let mut flat = Vec::new();
    let mut count = 0;
    for r in rows {
        flat.extend_from_slice(r.as_ref());
        count += 1;
    }
    PyArray1::from_vec(py, flat).reshape([count, n])
}

/// The columns of a table as they are filled, row by row.
pub(crate) struct Table(Vec<Filled>);

/// One table column being filled: whole numbers (−1 for an untracked
/// row), numbers (NaN where missing), or names as codes into their
/// distinct values.
enum Filled {
    Int(Vec<i64>),
    Flag(Vec<bool>),
    Num(Vec<f64>),
    Name(Vec<u8>, Vec<&'static str>),
}

impl Table {
    /// An empty table with columns of cells of `kinds`.
    pub(crate) fn new(kinds: impl IntoIterator<Item = CellKind>) -> Table {
        Table(
            kinds
                .into_iter()
                .map(|kind| match kind {
                    CellKind::Index | CellKind::Track => Filled::Int(Vec::new()),
                    CellKind::Num | CellKind::Maybe => Filled::Num(Vec::new()),
                    CellKind::Name => Filled::Name(Vec::new(), Vec::new()),
                    CellKind::Flag => Filled::Flag(Vec::new()),
                })
                .collect(),
        )
    }

    /// Append one row, a cell per column (a column's cells are all of its
    /// kind).
    pub(crate) fn push(&mut self, cells: impl IntoIterator<Item = Cell>) {
        for (filled, cell) in self.0.iter_mut().zip(cells) {
            match (filled, cell) {
                (Filled::Int(v), Cell::Index(i)) => v.push(i as i64),
                (Filled::Int(v), Cell::Track(t)) => v.push(t.map_or(-1, |t| t as i64)),
                (Filled::Num(v), Cell::Num(x)) => v.push(x),
                (Filled::Num(v), Cell::Maybe(x)) => v.push(x.unwrap_or(f64::NAN)),
                (Filled::Flag(v), Cell::Flag(b)) => v.push(b),
                (Filled::Name(v, names), Cell::Name(n)) => {
                    let code = names.iter().position(|m| *m == n).unwrap_or_else(|| {
                        names.push(n);
                        names.len() - 1
                    });
                    v.push(code as u8);
                }
                _ => {}
            }
        }
    }

    /// Each column as `d[name]`, `names` in column order: an array, names
    /// as codes into the values given in `codes[name]` (or, with `codes`
    /// None, as strings).
    pub(crate) fn set_into<'py>(
        self,
        py: Python<'py>,
        d: &Bound<'py, PyDict>,
        names: impl IntoIterator<Item = &'static str>,
        codes: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<()> {
        for (filled, name) in self.0.into_iter().zip(names) {
            match filled {
                Filled::Int(v) => d.set_item(name, PyArray1::from_vec(py, v))?,
                Filled::Num(v) => d.set_item(name, PyArray1::from_vec(py, v))?,
                Filled::Flag(v) => d.set_item(name, PyArray1::from_vec(py, v))?,
                Filled::Name(v, values) => match codes {
                    Some(codes) => {
                        d.set_item(name, PyArray1::from_vec(py, v))?;
                        codes.set_item(name, values)?;
                    }
                    None => d.set_item(name, v.iter().map(|&c| values[c as usize]).collect::<Vec<_>>())?,
                },
            }
        }
        Ok(())
    }
}
