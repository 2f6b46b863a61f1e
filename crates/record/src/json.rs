//! Hand-written JSON for the series channels: no allocation per message once the buffer grew.

use std::fmt::Write as _;

use crate::mesh::Energies;

/// JSON Schema of `/energies` messages.
pub const ENERGIES_SCHEMA: &str = r#"{"title":"cleft.Energies","type":"object","properties":{"time":{"type":"number","description":"simulation time [s]"},"step":{"type":"integer"},"kinetic":{"type":"number","description":"[J]"},"strain":{"type":"number","description":"[J]"},"viscous":{"type":"number","description":"dissipated [J]"},"external_work":{"type":"number","description":"[J]"},"balance":{"type":"number","description":"kinetic+strain+viscous-external_work [J]"}},"required":["time","step","kinetic","strain","viscous","external_work","balance"]}"#;

/// JSON Schema of `/metrics` messages: `time`, `step`, then any named numbers.
pub const METRICS_SCHEMA: &str = r#"{"title":"cleft.Metrics","type":"object","properties":{"time":{"type":"number","description":"simulation time [s]"},"step":{"type":"integer"}},"additionalProperties":{"type":"number"},"required":["time","step"]}"#;

/// Writes a number; NaN and ±∞ (not representable in JSON) become `null`. `{:?}` prints the
/// shortest representation that round-trips, with an exponent for very large/small values.
pub(crate) fn push_number(out: &mut String, v: f64) {
    if v.is_finite() {
        let _ = write!(out, "{v:?}");
    } else {
        out.push_str("null");
    }
}

/// Writes a JSON string literal with the escapes JSON requires.
pub(crate) fn push_string(out: &mut String, s: &str) {
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            c if (c as u32) < 0x20 => {
                let _ = write!(out, "\\u{:04x}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
}

pub(crate) fn energies(out: &mut String, e: &Energies) {
    out.clear();
    out.push_str("{\"time\":");
    push_number(out, e.time);
    let _ = write!(out, ",\"step\":{}", e.step);
    for (k, v) in [
        ("kinetic", e.kinetic),
        ("strain", e.strain),
        ("viscous", e.viscous),
        ("external_work", e.external_work),
        ("balance", e.balance),
    ] {
        let _ = write!(out, ",\"{k}\":");
        push_number(out, v);
    }
    out.push('}');
}

pub(crate) fn metrics(out: &mut String, time: f64, step: u64, values: &[(&str, f64)]) {
    out.clear();
    out.push_str("{\"time\":");
    push_number(out, time);
    let _ = write!(out, ",\"step\":{step}");
    for (k, v) in values {
        out.push(',');
        push_string(out, k);
        out.push(':');
        push_number(out, *v);
    }
    out.push('}');
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn energies_and_metrics_are_valid_json_with_the_given_numbers() {
        let mut s = String::new();
        let e = Energies {
            time: 1e-7,
            step: 3,
            kinetic: 0.5,
            strain: f64::NAN,
            viscous: 1e300,
            external_work: -2.0,
            balance: 0.0,
        };
        energies(&mut s, &e);
        let v: serde_json::Value = serde_json::from_str(&s).unwrap();
        assert_eq!(v["time"], 1e-7);
        assert_eq!(v["step"], 3);
        assert!(v["strain"].is_null());
        assert_eq!(v["viscous"], 1e300);
        metrics(&mut s, 2.0, 4, &[("CF6", 0.93), ("we\"ird\n", -1.5)]);
        let v: serde_json::Value = serde_json::from_str(&s).unwrap();
        assert_eq!(v["CF6"], 0.93);
        assert_eq!(v["we\"ird\n"], -1.5);
        for schema in [ENERGIES_SCHEMA, METRICS_SCHEMA] {
            serde_json::from_str::<serde_json::Value>(schema).unwrap();
        }
    }
}
