//! Reports of expectation outcomes: text for people, JSON for scripts, JUnit XML for CI.

use std::fmt::Write as _;

use super::verdict::Verdict;

/// One block per outcome: `PASS`/`FAIL`, name, observed rate and requirement, then what
/// was seen with its count and any detail, indented; a summary line last.
pub fn text(outcomes: &[Verdict]) -> String {
    let mut t = String::new();
    for o in outcomes {
        let _ = writeln!(
            t,
            "{} {} {} ({}): {}/{} = {:.2}, required {}",
            if o.passed { "PASS" } else { "FAIL" },
            o.scenario,
            o.name,
            o.kind,
            o.successes,
            o.trials,
            o.rate(),
            o.required
        );
        if !o.passed || o.kind != "settle" {
            for (what, n) in &o.seen {
                let _ = writeln!(t, "    {n:>4}  {what}");
            }
        }
        for d in &o.detail {
            for line in d.lines() {
                let _ = writeln!(t, "    {line}");
            }
        }
    }
    let failed = outcomes.iter().filter(|o| !o.passed).count();
    let _ = writeln!(t, "{} passed, {failed} failed", outcomes.len() - failed);
    t
}

/// A JSON array of outcomes (fields as in [`Verdict`], plus `rate`).
pub fn json(outcomes: &[Verdict]) -> String {
    let values: Vec<serde_json::Value> = outcomes
        .iter()
        .map(|o| {
            let mut v = serde_json::to_value(o).unwrap_or_default();
            if let Some(m) = v.as_object_mut() {
                m.insert("rate".into(), serde_json::json!(o.rate()));
            }
            v
        })
        .collect();
    let mut s = serde_json::to_string_pretty(&values).unwrap_or_else(|_| "[]".into());
    s.push('\n');
    s
}

fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// JUnit XML: one `<testsuite>` per scenario, one `<testcase>` per outcome, a
/// `<failure>` with the report's lines for a failed one.
pub fn junit(outcomes: &[Verdict]) -> String {
    let mut t = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites>\n");
    let mut scenarios: Vec<&str> = outcomes.iter().map(|o| o.scenario.as_str()).collect();
    scenarios.dedup();
    for sc in scenarios {
        let mine: Vec<&Verdict> = outcomes.iter().filter(|o| o.scenario == sc).collect();
        let failures = mine.iter().filter(|o| !o.passed).count();
        let _ = writeln!(
            t,
            "  <testsuite name=\"{}\" tests=\"{}\" failures=\"{failures}\">",
            xml_escape(sc),
            mine.len()
        );
        for o in mine {
            let _ = write!(
                t,
                "    <testcase classname=\"{}.{}\" name=\"{}\"",
                xml_escape(sc),
                o.kind,
                xml_escape(&o.name)
            );
            if o.passed {
                t.push_str("/>\n");
            } else {
                let body = text(std::slice::from_ref(o));
                let _ = write!(
                    t,
                    ">\n      <failure message=\"{}/{} = {:.2}, required {}\">{}</failure>\n    </testcase>\n",
                    o.successes,
                    o.trials,
                    o.rate(),
                    xml_escape(&o.required),
                    xml_escape(&body)
                );
            }
        }
        t.push_str("  </testsuite>\n");
    }
    t.push_str("</testsuites>\n");
    t
}
