//! Parse + check + print of a generated model file with 10,000 rules.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "test code: a failure should stop the run"
)]

use std::hint::black_box;
use std::path::Path;

use capel::check::check_file;
use capel::syntax::{parse_domain, parse_file, print_file, source};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};

/// A model of `n` rules over the furniture domain, spread over 12 actions.
pub fn generated_model(n: usize) -> String {
    let preds = ["jointOpen", "jointClosed", "blocked", "blocking", "joint"];
    let types = ["handle", "knob", "box", "latch1", "latch2", "plane"];
    let mut s = String::from("(model generated :domain furniture :strategy capel-simul :k 12\n");
    let per_action = n.div_ceil(12);
    let mut written = 0;
    for a in 1..=12 {
        s.push_str(&format!(
            "  (action c{a} :direction (0.0 0.6 0.8) :experiences {per_action}\n"
        ));
        for r in 0..per_action {
            if written == n {
                break;
            }
            written += 1;
            let p = preds[r % preds.len()];
            let q = preds[(r / 5) % preds.len()];
            let t = types[(r / 25) % types.len()];
            s.push_str(&format!(
                "    (rule\n      :action (c{a} ?x)\n      :deictic ((?y (and (plane ?y) ({q} ?y))))\n      :context (and ({t} ?x) (not ({p} ?x)) ({q} ?y))\n      :outcomes ((0.7 (and ({p} ?x) (not ({q} ?y))))\n                 (0.2 (and))\n                 (0.1 noise)))\n"
            ));
        }
        s.push_str("    (default :outcomes ((0.95 (and)) (0.05 noise))))\n");
    }
    s.push_str(")\n");
    s
}

fn bench(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let domain_text = std::fs::read_to_string(root.join("domains/furniture/domain.capel")).unwrap();
    let domain = parse_domain(&domain_text, "domain.capel").unwrap();
    let text = generated_model(10_000);
    let src = source("generated.rules", &text);
    let path = root.join("generated.rules");

    let mut g = c.benchmark_group("syntax");
    g.throughput(Throughput::Bytes(text.len() as u64));
    g.sample_size(10);
    g.bench_function("parse_check_print_10000_rules", |b| {
        b.iter(|| {
            let file = parse_file(black_box(&text), "generated.rules").unwrap();
            let diags = check_file(&file, Some(&domain), &path, &src);
            assert!(diags.is_empty());
            black_box(print_file(&file))
        })
    });
    g.bench_function("parse_10000_rules", |b| {
        b.iter(|| parse_file(black_box(&text), "generated.rules").unwrap())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
