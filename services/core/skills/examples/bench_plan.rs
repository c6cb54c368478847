//! Prints the bench report as JSON: `cargo run --release -p skillmesh-skills --example bench_plan`.
//! An optional argument is a JSON `BenchConfig` (missing fields take defaults).

fn main() {
    let config = match std::env::args().nth(1) {
        Some(json) => match serde_json::from_str(&json) {
            Ok(c) => c,
            Err(e) => {
                eprintln!("bench config: {e}");
                std::process::exit(2);
            }
        },
        None => skillmesh_skills::bench::BenchConfig::default(),
    };
    match skillmesh_skills::bench::run_bench(&config) {
        Ok(report) => println!(
            "{}",
            serde_json::to_string_pretty(&report).expect("serializable")
        ),
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(2);
        }
    }
}
