//! Validation of the plant parameter sets ([`crate::quarter_car::QuarterCarParams`],
//! [`crate::lateral::LateralParams`]): the typed error and the two checks they share.

/// A parameter that fails validation: which config, which field, its value and what it must be.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParamError {
    /// The config section, e.g. `"quarter_car"` or `"lateral_vehicle"`.
    pub config: &'static str,
    /// The field name as spelled in the Rust struct and in TOML/JSON configs.
    pub field: &'static str,
    /// The offending value.
    pub value: f64,
    /// What the value must be.
    pub requirement: &'static str,
}

impl core::fmt::Display for ParamError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(
            f,
            "{} parameter `{}` = {} must be {}",
            self.config, self.field, self.value, self.requirement
        )
    }
}

impl std::error::Error for ParamError {}

/// Checks that every `(field, value)` is finite and strictly positive.
pub(crate) fn positive(
    config: &'static str,
    fields: &[(&'static str, f64)],
) -> Result<(), ParamError> {
    check(config, fields, "finite and > 0", |v| v > 0.0)
}

/// Checks that every `(field, value)` is finite and non-negative.
pub(crate) fn non_negative(
    config: &'static str,
    fields: &[(&'static str, f64)],
) -> Result<(), ParamError> {
    check(config, fields, "finite and >= 0", |v| v >= 0.0)
}

fn check(
    config: &'static str,
    fields: &[(&'static str, f64)],
    requirement: &'static str,
    ok: impl Fn(f64) -> bool,
) -> Result<(), ParamError> {
    match fields.iter().find(|(_, v)| !(v.is_finite() && ok(*v))) {
        Some(&(field, value)) => Err(ParamError { config, field, value, requirement }),
        None => Ok(()),
    }
}
