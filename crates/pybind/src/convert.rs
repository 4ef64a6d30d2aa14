//! Python arguments → Rust vectors, with every error naming the argument.
//!
//! The bindings accept what NumPy users pass: a float64 array (used as is), an array of another
//! real dtype (integer, bool, float32: converted), a Python number or a sequence of numbers.
//! Complex, string, object and datetime data are refused with `TypeError`; a wrong number of
//! dimensions, mismatched lengths and non-finite samples with `ValueError`.

use numpy::{PyArray1, PyArrayDyn, PyArrayMethods, PyUntypedArray, PyUntypedArrayMethods};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;

/// Two output arrays (element types `A`, `B`), returned to Python as a tuple.
pub type ArrayPair<'py, A, B> = (Bound<'py, PyArray1<A>>, Bound<'py, PyArray1<B>>);

/// A real-valued argument: one number for every sample, or one value per sample.
#[derive(Clone, Debug, PartialEq)]
pub enum Samples {
    /// A 0-d input (Python number, NumPy scalar or 0-d array), broadcast to every sample.
    Scalar(f64),
    /// A 1-d input, one value per sample.
    Array(Vec<f64>),
}

impl Samples {
    /// Reads `value` as real numbers; `name` is the argument name used in error messages.
    pub fn extract(value: &Bound<'_, PyAny>, name: &str) -> PyResult<Self> {
        let py = value.py();
        let array = if value.cast::<PyUntypedArray>().is_ok() {
            value.clone()
        } else {
            py.import("numpy")?.call_method1("asarray", (value,)).map_err(|error| {
                let message =
                    format!("`{name}` must be a number or a 1-d array of numbers: {error}");
                if error.is_instance_of::<PyValueError>(py) {
                    PyValueError::new_err(message)
                } else {
                    PyTypeError::new_err(message)
                }
            })?
        };
        let untyped = array.cast::<PyUntypedArray>()?;
        let dtype = untyped.dtype();
        let kind = numpy::PyArrayDescrMethods::kind(&dtype);
        if !matches!(kind, b'f' | b'i' | b'u' | b'b') {
            return Err(PyTypeError::new_err(format!(
                "`{name}` must hold real numbers (float, int or bool), got dtype {dtype}"
            )));
        }
        let floats = match array.cast::<PyArrayDyn<f64>>() {
            Ok(floats) => floats.clone(),
            Err(_) => array.call_method1("astype", ("float64",))?.cast_into::<PyArrayDyn<f64>>()?,
        };
        let readonly = floats.readonly();
        let view = readonly.as_array();
        match view.ndim() {
            0 => Ok(Self::Scalar(view.iter().copied().next().unwrap_or(f64::NAN))),
            1 => Ok(Self::Array(view.iter().copied().collect())),
            n => Err(PyValueError::new_err(format!(
                "`{name}` must be a number or a 1-d array, got a {n}-d array of shape {:?}",
                view.shape()
            ))),
        }
    }

    /// Reads a required 1-d array of at least `min_len` samples (a scalar is refused).
    pub fn extract_array(
        value: &Bound<'_, PyAny>,
        name: &str,
        min_len: usize,
    ) -> PyResult<Vec<f64>> {
        match Self::extract(value, name)? {
            Self::Array(values) if values.len() >= min_len => Ok(values),
            Self::Array(values) => Err(PyValueError::new_err(format!(
                "`{name}` must have at least {min_len} samples, got {}",
                values.len()
            ))),
            Self::Scalar(_) => {
                Err(PyValueError::new_err(format!("`{name}` must be a 1-d array, got a scalar")))
            }
        }
    }

    /// Number of samples, `None` for a scalar.
    pub fn sample_count(&self) -> Option<usize> {
        match self {
            Self::Scalar(_) => None,
            Self::Array(values) => Some(values.len()),
        }
    }

    /// The value at sample `n` (the scalar for every `n`). `n` must be below [`Samples::len`].
    #[inline]
    pub fn at(&self, n: usize) -> f64 {
        match self {
            Self::Scalar(value) => *value,
            Self::Array(values) => values[n],
        }
    }

    /// Every value, to be checked by a predicate.
    fn values(&self) -> &[f64] {
        match self {
            Self::Scalar(value) => core::slice::from_ref(value),
            Self::Array(values) => values,
        }
    }

    /// `ValueError` naming the first sample for which `ok` fails, with the `requirement` text.
    pub fn require(&self, name: &str, requirement: &str, ok: impl Fn(f64) -> bool) -> PyResult<()> {
        let Some(index) = self.values().iter().position(|&v| !ok(v)) else {
            return Ok(());
        };
        let value = self.values()[index];
        Err(PyValueError::new_err(match self {
            Self::Scalar(_) => format!("`{name}` = {value} must be {requirement}"),
            Self::Array(_) => format!("`{name}[{index}]` = {value} must be {requirement}"),
        }))
    }

    /// Every value finite (no NaN or ±inf).
    pub fn require_finite(&self, name: &str) -> PyResult<()> {
        self.require(name, "finite", f64::is_finite)
    }
}

/// The common length of several broadcast arguments: all 1-d arrays must have the same length;
/// scalars fit any length; all-scalar inputs give 1.
pub fn common_length(arguments: &[(&str, &Samples)]) -> PyResult<usize> {
    let mut length: Option<(&str, usize)> = None;
    for &(name, samples) in arguments {
        match (samples.sample_count(), length) {
            (Some(n), None) => length = Some((name, n)),
            (Some(n), Some((first, m))) if n != m => {
                return Err(PyValueError::new_err(format!(
                    "`{name}` has {n} samples but `{first}` has {m}; arrays must have equal length"
                )));
            }
            _ => {}
        }
    }
    Ok(length.map_or(1, |(_, n)| n))
}

/// `ValueError` unless a scalar argument is finite and > 0.
pub fn require_positive(name: &str, value: f64, unit: &str) -> PyResult<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(PyValueError::new_err(format!("`{name}` = {value} {unit} must be finite and > 0")))
    }
}
