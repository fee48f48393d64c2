//! SART (the core library's `goalrl::goals::sart`) over numpy arrays.

use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;

use goalrl::goals::sart::{Sart, SartParams};

use crate::convert::from_py;
use crate::errors::{config, OrPy};

/// An online SART clustering (Section 4.4's goal generation).
#[pyclass(module = "goalrl._goalrl")]
pub struct SartCore {
    sart: Sart,
    dim: usize,
}

#[pymethods]
impl SartCore {
    /// A clustering with `params` (a dict of `SartParams`) over inputs whose attribute `i`
    /// ranges over `ranges[i]` (used to normalise them to `[0, 1]`).
    #[new]
    fn new(params: &Bound<'_, PyAny>, ranges: Vec<(f64, f64)>) -> PyResult<Self> {
        let p: SartParams = from_py("SART parameters", params)?;
        if ranges.is_empty() {
            return Err(config("ranges: none given; fix: one (min, max) per attribute"));
        }
        Ok(Self {
            dim: ranges.len(),
            sart: Sart::new(p, &ranges).py()?,
        })
    }

    /// Presents one input; returns its cluster.
    fn present(&mut self, x: PyReadonlyArray1<'_, f64>) -> PyResult<usize> {
        let x = x.as_slice().map_err(|_| config("x: not a contiguous array"))?;
        if x.len() != self.dim {
            return Err(config(format!("x: has {} values for {} attributes", x.len(), self.dim)));
        }
        Ok(self.sart.present(x))
    }

    /// Presents every row of `data` (`(n, d)`) in order; returns each row's cluster, `(n,)`.
    /// Stops with an error past `max_clusters` clusters.
    fn fit<'py>(
        &mut self,
        py: Python<'py>,
        data: PyReadonlyArray2<'py, f64>,
        max_clusters: usize,
    ) -> PyResult<Bound<'py, PyArray1<i64>>> {
        if data.shape()[1] != self.dim {
            return Err(config(format!(
                "X: has {} columns for {} attributes; fix: pass an array of shape (n, {})",
                data.shape()[1],
                self.dim,
                self.dim
            )));
        }
        let x = data.as_slice().map_err(|_| config("X: not a contiguous array"))?;
        let (d, sart) = (self.dim, &mut self.sart);
        let labels = py.detach(|| {
            let mut out = Vec::with_capacity(x.len() / d);
            for row in x.chunks_exact(d) {
                out.push(sart.present(row) as i64);
                if sart.len() > max_clusters {
                    return Err(out.len());
                }
            }
            Ok(out)
        });
        match labels {
            Ok(l) => Ok(l.into_pyarray(py)),
            Err(at) => Err(config(format!(
                "vigilance: more than {max_clusters} clusters after {at} inputs; fix: lower the vigilance (the documented runs use 0.85-0.93) or raise max_clusters"
            ))),
        }
    }

    /// The cluster centres, `(k, d)`, in the inputs' units.
    fn centres<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let c = self.sart.centres();
        let flat: Vec<f64> = c.iter().flatten().copied().collect();
        numpy::ndarray::Array2::from_shape_vec((c.len(), self.dim), flat)
            .expect("k × d")
            .into_pyarray(py)
    }

    /// How many inputs each cluster holds, `(k,)`.
    fn counts<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<u64>> {
        self.sart.counts().to_vec().into_pyarray(py)
    }
}
