//! Constant sensor bias: an offset on each signal the controller is given, the same on every
//! damper or one per damper, added at the control instants next to the noise
//! (`docs/physics.md` §5.6). It models a sensor's zero error (an accelerometer's offset, an LVDT
//! mounted off centre, a strain gauge's drift), which no filter can tell from the signal.

use mr_model::{FieldError, field};
use serde::de::{self, SeqAccess, Visitor};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use super::SimulationError;
use super::closed_loop::per_signal;

/// The bias of one signal, in the signal's unit: the same on every damper (a number in TOML/JSON,
/// the default 0), or one per damper in frame order (a list: ll, lr, tl, tr on the 15-DOF
/// vehicle; one entry on the quarter car and the damper rig).
#[derive(Clone, Debug, PartialEq)]
pub enum PerDamper {
    /// The same bias on every damper.
    Every(f64),
    /// One bias per damper, in frame order.
    Each(Vec<f64>),
}

impl Default for PerDamper {
    fn default() -> Self {
        Self::Every(0.0)
    }
}

impl PerDamper {
    /// The bias of damper `d` (for [`PerDamper::Each`], its entry; 0 past the list's end, which
    /// [`SensorBias::validate`] refuses).
    fn of(&self, d: usize) -> f64 {
        match self {
            Self::Every(bias) => *bias,
            Self::Each(biases) => biases.get(d).copied().unwrap_or(0.0),
        }
    }

    fn is_zero(&self) -> bool {
        match self {
            Self::Every(bias) => *bias == 0.0,
            Self::Each(biases) => biases.iter().all(|&bias| bias == 0.0),
        }
    }
}

impl Serialize for PerDamper {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        match self {
            Self::Every(bias) => serializer.serialize_f64(*bias),
            Self::Each(biases) => biases.serialize(serializer),
        }
    }
}

impl<'de> Deserialize<'de> for PerDamper {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct PerDamperVisitor;

        impl<'de> Visitor<'de> for PerDamperVisitor {
            type Value = PerDamper;

            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("a bias (a number: every damper) or a list of one bias per damper")
            }

            fn visit_f64<E: de::Error>(self, value: f64) -> Result<PerDamper, E> {
                Ok(PerDamper::Every(value))
            }

            fn visit_i64<E: de::Error>(self, value: i64) -> Result<PerDamper, E> {
                Ok(PerDamper::Every(value as f64))
            }

            fn visit_u64<E: de::Error>(self, value: u64) -> Result<PerDamper, E> {
                Ok(PerDamper::Every(value as f64))
            }

            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<PerDamper, A::Error> {
                let mut biases = Vec::with_capacity(seq.size_hint().unwrap_or(4).min(4));
                while let Some(bias) = seq.next_element::<f64>()? {
                    biases.push(bias);
                }
                Ok(PerDamper::Each(biases))
            }
        }

        deserializer.deserialize_any(PerDamperVisitor)
    }
}

/// Constant sensor bias per signal (0 = none, the default), the fields and units of
/// [`super::SensorNoise`]: each a number (every damper) or a list of one per damper.
///
/// In TOML, beside `[sensor_noise]`:
///
/// ```toml
/// [sensor_bias]
/// displacement_m = 1e-3                           # every LVDT reads 1 mm long
/// acceleration_m_s2 = [0.05, 0.05, -0.05, -0.05]  # leading / trailing body accelerometers
/// ```
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SensorBias {
    /// LVDT displacement bias, m.
    pub displacement_m: PerDamper,
    /// Strain-gauge force bias, N.
    pub force_n: PerDamper,
    /// Body and bogie velocity bias, m/s (one value for both velocity sensors, as the noise's).
    pub velocity_m_s: PerDamper,
    /// Body accelerometer bias, m/s².
    pub acceleration_m_s2: PerDamper,
    /// Bogie (truck-frame) accelerometer bias, m/s².
    pub bogie_acceleration_m_s2: PerDamper,
}

impl SensorBias {
    fn fields(&self) -> [(&'static str, &PerDamper); 5] {
        [
            ("sensor_bias.displacement_m", &self.displacement_m),
            ("sensor_bias.force_n", &self.force_n),
            ("sensor_bias.velocity_m_s", &self.velocity_m_s),
            ("sensor_bias.acceleration_m_s2", &self.acceleration_m_s2),
            ("sensor_bias.bogie_acceleration_m_s2", &self.bogie_acceleration_m_s2),
        ]
    }

    /// Whether every bias is 0 (the default).
    pub fn is_zero(&self) -> bool {
        self.fields().iter().all(|(_, bias)| bias.is_zero())
    }

    /// Checks the bias for a plant of `dampers` dampers: every value finite, and a list of
    /// exactly one bias per damper (errors name `sensor_bias.<field>`; a list of the wrong
    /// length gives its length as the value).
    pub fn validate(&self, dampers: usize) -> Result<(), SimulationError> {
        for (name, bias) in self.fields() {
            match bias {
                PerDamper::Every(value) => field::finite(name, *value)?,
                PerDamper::Each(values) => {
                    if values.len() != dampers {
                        let requirement = match dampers {
                            4 => {
                                "a list of 4 biases (dampers ll, lr, tl, tr), or one number \
                                  for all (the value is the list's length)"
                            }
                            1 => {
                                "a list of 1 bias (the plant has one damper), or one number \
                                  (the value is the list's length)"
                            }
                            _ => {
                                "one bias per damper, or one number for all (the value is \
                                  the list's length)"
                            }
                        };
                        return Err(FieldError::new(name, values.len(), requirement).into());
                    }
                    values.iter().try_for_each(|&value| field::finite(name, value))?;
                }
            }
        }
        Ok(())
    }

    /// The bias of each of the six signals of damper `d`, in the order of
    /// [`per_signal`] (the velocity bias on both velocities).
    pub(crate) fn of_damper(&self, d: usize) -> [f64; 6] {
        per_signal(
            self.displacement_m.of(d),
            self.force_n.of(d),
            self.velocity_m_s.of(d),
            self.acceleration_m_s2.of(d),
            self.bogie_acceleration_m_s2.of(d),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_number_is_every_damper_and_a_list_is_one_per_damper() {
        let text =
            "displacement_m = 1e-3\nforce_n = 20\nacceleration_m_s2 = [0.05, 0, -0.05, -1]\n";
        let bias: SensorBias = toml::from_str(text).unwrap();
        assert_eq!(bias.displacement_m, PerDamper::Every(1e-3));
        assert_eq!(bias.force_n, PerDamper::Every(20.0));
        assert_eq!(bias.acceleration_m_s2, PerDamper::Each(vec![0.05, 0.0, -0.05, -1.0]));
        assert_eq!(bias.velocity_m_s, PerDamper::Every(0.0));
        assert_eq!(bias.of_damper(2), [1e-3, 20.0, 0.0, -0.05, 0.0, 0.0]);
        assert!(bias.validate(4).is_ok() && !bias.is_zero());
        // JSON (the Python dicts) reads the same and round-trips.
        let json = serde_json::to_string(&bias).unwrap();
        assert_eq!(serde_json::from_str::<SensorBias>(&json).unwrap(), bias);
        assert!(SensorBias::default().is_zero());
        let zeros = SensorBias { force_n: PerDamper::Each(vec![0.0; 4]), ..Default::default() };
        assert!(zeros.is_zero());
        // Neither a string nor an unknown field.
        let error = toml::from_str::<SensorBias>("force_n = \"1\"").unwrap_err().to_string();
        assert!(error.contains("a bias (a number: every damper)"), "{error}");
        assert!(toml::from_str::<SensorBias>("force = 1.0").is_err());
    }

    #[test]
    fn a_bias_must_be_finite_and_a_list_one_per_damper() {
        let cases = [
            (SensorBias { force_n: PerDamper::Every(f64::NAN), ..Default::default() }, "force_n"),
            (
                SensorBias { velocity_m_s: PerDamper::Every(f64::INFINITY), ..Default::default() },
                "velocity_m_s",
            ),
            (
                SensorBias {
                    bogie_acceleration_m_s2: PerDamper::Each(vec![0.0, f64::NEG_INFINITY, 0., 0.]),
                    ..Default::default()
                },
                "bogie_acceleration_m_s2",
            ),
        ];
        for (bias, name) in cases {
            let error = bias.validate(4).unwrap_err().to_string();
            assert!(error.contains(&format!("`sensor_bias.{name}`")), "{error}");
            assert!(error.contains("inf") || error.contains("NaN"), "{error}");
        }
        let three = SensorBias {
            acceleration_m_s2: PerDamper::Each(vec![0.1, 0.1, 0.1]),
            ..Default::default()
        };
        let error = three.validate(4).unwrap_err().to_string();
        assert!(error.contains("`sensor_bias.acceleration_m_s2` = 3"), "{error}");
        assert!(error.contains("ll, lr, tl, tr"), "{error}");
        assert!(three.validate(1).unwrap_err().to_string().contains("one damper"));
        let one = SensorBias { displacement_m: PerDamper::Each(vec![1e-3]), ..Default::default() };
        assert!(one.validate(1).is_ok() && one.validate(4).is_err());
    }
}
