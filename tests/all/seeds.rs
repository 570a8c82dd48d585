//! Several seeds of one setting, as the command line trains them: the
//! summary in the page's words, and the CSV of every seed's updates.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use a2c_playground::seeds::summary;

#[test]
fn the_summary_counts_unsolved_seeds_as_later_than_any_solved_one() {
    assert_eq!(
        summary(&[Some(300), Some(100), None], &[0, 1, 2], 1000),
        "2 of 3 seeds reached a 100-episode mean of 475; median 300 env steps to reach it; the solved ones took 100 to 300 env steps (seeds 0–2)."
    );
    assert_eq!(
        summary(&[Some(300), None, None], &[4, 7, 9], 1000),
        "1 of 3 seeds reached a 100-episode mean of 475; the median seed did not reach it within 1,000; the solved ones took 300 to 300 env steps (seeds 4, 7, 9)."
    );
    assert_eq!(summary(&[None], &[5], 2000), "No seed of 1 reached a 100-episode mean of 475 within 2,000 env steps (seeds 5).");
}

// Threads and files: native only.
#[cfg(not(target_arch = "wasm32"))]
mod native {
    use a2c_playground::a2c::config::Config;
    use a2c_playground::a2c::csv;
    use a2c_playground::a2c::trainer::Trainer;
    use a2c_playground::seeds::run;
    use serde_json::{json, Map, Value};

    /// Each CSV line without its `fps` cell, which measures the machine.
    fn without_fps(lines: &[String], header: &str) -> Vec<String> {
        let at = header.split(',').position(|c| c == "fps").expect("an fps column");
        lines.iter().map(|l| l.split(',').enumerate().filter(|&(i, _)| i != at).map(|(_, c)| c).collect::<Vec<_>>().join(",")).collect()
    }

    #[test]
    fn the_csv_holds_every_update_of_every_seed_as_each_seed_alone_gives_it() {
        let path = std::env::temp_dir().join(format!("a2c-seeds-{}.csv", std::process::id()));
        let keys: Map<String, Value> = json!({ "preset": "fast", "n_envs": 4 }).as_object().unwrap().clone();
        let text = run(&keys, vec![3, 4], 400, path.to_str()).unwrap();
        assert!(text.starts_with("No seed of 2 reached") && text.ends_with("(seeds 3, 4)."), "{text}");
        let file = std::fs::read_to_string(&path).unwrap();
        std::fs::remove_file(&path).unwrap();
        let mut lines = file.lines();
        let header = lines.next().unwrap();
        assert_eq!(header, format!("seed,{}", csv::header(&[])));
        let lines: Vec<String> = lines.map(String::from).collect();
        for seed in [3u64, 4] {
            let config = Config::from_json_value(&json!({ "preset": "fast", "n_envs": 4, "seed": seed })).unwrap();
            let mut alone = Trainer::new(config).unwrap();
            let mut expected = Vec::new();
            while alone.metrics().global_step < 400 {
                expected.push(format!("{seed},{}", csv::row(alone.update().unwrap(), 0)));
            }
            let got: Vec<String> = lines.iter().filter(|l| l.starts_with(&format!("{seed},"))).cloned().collect();
            assert_eq!(without_fps(&got, header), without_fps(&expected, header), "seed {seed}");
        }
        assert!(lines[0].starts_with("3,") && lines.last().unwrap().starts_with("4,"), "seed 3's rows, then seed 4's");
    }
}
