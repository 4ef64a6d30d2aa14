//! Configs round-trip through TOML, take the thesis defaults for missing fields and reject
//! unknown ones.
#![cfg(feature = "serde")]

use controller::{ControllerConfig, LawConfig, NsfGains, SkyhookGains, StateSource};

#[test]
fn partial_toml_takes_defaults_and_names_the_law() {
    let text = r#"
        [law.nsf]
        friction = 1800.0

        [sensing]
        state_source = "observer"

        [fail_safe.force]
        min = -1e4
        max = 1e4
        stale_ticks = 0
    "#;
    let config: ControllerConfig<f64> = toml::from_str(text).unwrap();
    assert_eq!(config.law, LawConfig::Nsf(NsfGains { stiffness: -15e3, friction: 1800.0 }));
    assert_eq!(config.sensing.state_source, StateSource::Observer);
    assert!(config.sensing.observer_fallback);
    assert_eq!(config.fail_safe.force.max_rate, None);
    assert_eq!(config.fail_safe.recovery_ticks, 100);
    assert_eq!(config.damper.stiffness, 1.26e6);
    assert_eq!(config.validate(), Ok(()));

    let unit: ControllerConfig<f64> = toml::from_str("law = \"passive_off\"").unwrap();
    assert_eq!(unit.law, LawConfig::PassiveOff);
}

#[test]
fn unknown_fields_are_rejected() {
    for text in ["[law.skyhook]\ndampin = 5e4", "[sensing]\ncutoff = 3.0", "gain = 1.0"] {
        assert!(toml::from_str::<ControllerConfig<f64>>(text).is_err(), "{text}");
    }
}

#[test]
fn round_trip() {
    let config = ControllerConfig::<f64> {
        law: LawConfig::Skyhook(SkyhookGains { damping: 50e3 }),
        ..Default::default()
    };
    let text = toml::to_string(&config).unwrap();
    assert_eq!(toml::from_str::<ControllerConfig<f64>>(&text).unwrap(), config);
}
