//! The linear critical speed: the lowest speed at which an eigenvalue crosses into Re λ > 0.

/// The lowest speed in `speeds` (ascending, m/s) after which `abscissa(V)` (the largest real part
/// of the eigenvalues at V, 1/s) turns positive, refined by bisection to `tolerance` (m/s);
/// `None` when it stays ≤ 0 over the grid, `Some(speeds[0])` when it is already > 0 there.
pub fn critical_speed<E>(
    speeds: &[f64],
    tolerance: f64,
    mut abscissa: impl FnMut(f64) -> Result<f64, E>,
) -> Result<Option<f64>, E> {
    critical_speed_probing(speeds, tolerance, |probe| abscissa(probe.speed()))
}

/// Where [`critical_speed_probing`] asks for the abscissa.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Probe {
    /// At `speeds[k]`, a grid speed.
    Grid(usize, f64),
    /// At a bisection speed between two grid speeds.
    Between(f64),
}

impl Probe {
    /// The speed probed, m/s.
    pub fn speed(self) -> f64 {
        match self {
            Self::Grid(_, v) | Self::Between(v) => v,
        }
    }
}

/// [`critical_speed`] with `abscissa` told whether it is asked at a grid speed (and which), so
/// that a caller holding the grid's eigenvalues already solves only the bisection's speeds.
pub fn critical_speed_probing<E>(
    speeds: &[f64],
    tolerance: f64,
    mut abscissa: impl FnMut(Probe) -> Result<f64, E>,
) -> Result<Option<f64>, E> {
    let Some(&first) = speeds.first() else { return Ok(None) };
    if abscissa(Probe::Grid(0, first))? > 0.0 {
        return Ok(Some(first));
    }
    let mut stable = first;
    for (k, &v) in speeds.iter().enumerate().skip(1) {
        if abscissa(Probe::Grid(k, v))? > 0.0 {
            let mut unstable = v;
            while unstable - stable > tolerance {
                let mid = 0.5 * (stable + unstable);
                if abscissa(Probe::Between(mid))? > 0.0 {
                    unstable = mid;
                } else {
                    stable = mid;
                }
            }
            return Ok(Some(0.5 * (stable + unstable)));
        }
        stable = v;
    }
    Ok(None)
}
