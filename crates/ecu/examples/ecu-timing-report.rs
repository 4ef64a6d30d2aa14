//! Loop-timing figures from an `mrtrain-ecu` MCAP log: p50/p99/max of the tick compute time and
//! lateness (channel `/ecu/timing`), overruns and link-fault ticks.
//!
//! `cargo run --release -p ecu --example ecu-timing-report -- LOG.mcap`

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = std::env::args().nth(1).ok_or("usage: ecu-timing-report LOG.mcap")?;
    let log = telemetry::read_log(&path)?;
    let column = |name: &str| -> Vec<u64> {
        let mut v: Vec<u64> =
            log.topic("/ecu/timing").iter().filter_map(|m| m.value[name].as_u64()).collect();
        v.sort_unstable();
        v
    };
    let (compute, lateness) = (column("compute_ns"), column("lateness_ns"));
    let pct =
        |v: &[u64], p: f64| v.get(((v.len() as f64 - 1.0) * p) as usize).copied().unwrap_or(0);
    let us = |ns: u64| ns as f64 / 1000.0;
    let counts = log.message_counts();
    let faulted = log
        .topic("/ecu/commands")
        .iter()
        .filter(|m| m.value["status"].as_u64().unwrap_or(0) & 16 != 0)
        .count();
    println!(
        "{path}: {} ticks, {} frames controlled, {} link-fault ticks, {} events",
        compute.len(),
        counts.get("/ecu/sensors").copied().unwrap_or(0),
        faulted,
        counts.get("/ecu/events").copied().unwrap_or(0)
    );
    for (name, v) in [("compute", &compute), ("lateness", &lateness)] {
        println!(
            "  {name:9} p50 {:8.1} us  p99 {:8.1} us  p99.9 {:8.1} us  max {:8.1} us",
            us(pct(v, 0.5)),
            us(pct(v, 0.99)),
            us(pct(v, 0.999)),
            us(v.last().copied().unwrap_or(0))
        );
    }
    let over = lateness.iter().filter(|&&l| l > 1_000_000).count();
    println!("  ticks later than one period: {over}");
    let events = log.topic("/ecu/events");
    for m in events.iter().take(20) {
        println!(
            "  event {:10.3} ms: {}",
            m.log_time as f64 * 1e-6,
            m.value["message"].as_str().unwrap_or("?")
        );
    }
    if events.len() > 20 {
        println!("  … {} more events", events.len() - 20);
    }
    Ok(())
}
