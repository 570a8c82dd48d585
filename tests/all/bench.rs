//! The benchmark binaries' shared parts: seed lists, the solve window, the
//! runs over threads. Native only, like the module: it runs on threads.
#![cfg(not(target_arch = "wasm32"))]

use a2c_playground::a2c::config::Config;
use a2c_playground::bench::{parse_seeds, read_flags, seeds_text, thousands, Episodes, Runs, SOLVE_REWARD, SOLVE_WINDOW};
use serde_json::Map;

fn runs(presets: &[&str], seeds: &[u64], threads: usize) -> Runs {
    Runs {
        presets: presets.iter().map(|p| p.to_string()).collect(),
        seeds: seeds.to_vec(),
        threads,
        out: None,
        overrides: Map::new(),
    }
}

#[test]
fn seeds_are_lists_and_ranges() {
    assert_eq!(parse_seeds("0-4,7,9").unwrap(), [0, 1, 2, 3, 4, 7, 9]);
    assert_eq!(parse_seeds("3").unwrap(), [3]);
    for bad in ["", "4-2", "a", "1,,2", "-1"] {
        assert!(parse_seeds(bad).is_err(), "{bad:?}");
    }
    assert_eq!(seeds_text(&[0, 1, 2, 3, 4]), "0–4");
    assert_eq!(seeds_text(&[0, 1]), "0, 1");
    assert_eq!(seeds_text(&[0, 4, 7]), "0, 4, 7");
}

#[test]
fn thousands_groups_digits() {
    assert_eq!(thousands(0.0), "0");
    assert_eq!(thousands(999.4), "999");
    assert_eq!(thousands(45_384.0), "45,384");
    assert_eq!(thousands(1_234_567.5), "1,234,568");
}

#[test]
fn flags_take_values_switches_do_not() {
    let args: Vec<String> = ["--learning", "--seeds", "0-2", "--lr", "0.001"].map(String::from).to_vec();
    let mut seen = Vec::new();
    read_flags(&args, "usage", &["learning"], |flag, value| {
        seen.push((flag.to_string(), value.map(String::from)));
        Ok(())
    })
    .unwrap();
    assert_eq!(
        seen,
        [("learning".into(), None), ("seeds".into(), Some("0-2".into())), ("lr".into(), Some("0.001".into()))]
    );
    let ignore = |_: &str, _: Option<&str>| Ok(());
    let mut seen = None;
    read_flags(&["--lr=0.5".into()], "usage", &[], |flag, value| {
        seen = Some((flag.to_string(), value.map(String::from)));
        Ok(())
    })
    .unwrap();
    assert_eq!(seen, Some(("lr".into(), Some("0.5".into()))));
    assert!(read_flags(&["--seeds".into()], "usage", &[], ignore).unwrap_err().contains("needs a value"));
    assert!(read_flags(&["seeds".into()], "usage", &[], ignore).unwrap_err().contains("unexpected argument"));
}

#[test]
fn runs_take_their_flags_and_override_config_keys() {
    let mut r = runs(&["fast"], &[0], 2);
    r.take("seeds", "1,3").unwrap();
    r.take("threads", "1").unwrap();
    r.take("lr", "0.001").unwrap();
    assert_eq!((r.seeds.as_slice(), r.threads), (&[1, 3][..], 1));
    assert!(r.take("threads", "0").is_err());
    let config = r.config("fast", 3).unwrap();
    assert_eq!((config.lr, config.network.seed), (0.001, 3));
    r.check().unwrap();
    r.take("no_such_key", "1").unwrap();
    assert!(r.check().is_err());
}

#[test]
fn window_means_count_each_episode_at_its_update() {
    let mut episodes = Episodes::default();
    // Episodes 1..=21 of reward i, two per update of 10 steps, in windows of 20.
    for i in 1..=21_usize {
        episodes.rewards.push(i as f32);
        episodes.steps.push(10 * i.div_ceil(2) as u64);
    }
    assert_eq!(episodes.window_means(20), [(100, 10.5), (110, 11.5)]);
    assert_eq!(episodes.window_means(21), [(110, 11.0)]);
    assert!(episodes.window_means(22).is_empty());
}

#[test]
fn the_solve_test_is_gymnasiums_100_episode_mean_of_475() {
    assert_eq!((SOLVE_WINDOW, SOLVE_REWARD), (100, 475.0));
}

#[test]
fn runs_come_back_per_preset_in_seed_order_whatever_the_threads() {
    let one = runs(&["fast", "sb3"], &[0, 1, 2], 1);
    let many = runs(&["fast", "sb3"], &[0, 1, 2], 3);
    let label = |preset: &str, config: Config| Ok(format!("{preset}/{}", config.network.seed));
    let expected: Vec<Vec<String>> =
        ["fast", "sb3"].iter().map(|p| (0..3).map(|s| format!("{p}/{s}")).collect()).collect();
    assert_eq!(one.run_all(label).unwrap(), expected);
    assert_eq!(many.run_all(label).unwrap(), expected);
    let failing = many.run_all(|preset, _| if preset == "sb3" { Err("no".to_string()) } else { Ok(()) });
    assert!(failing.unwrap_err().starts_with("sb3, seed "));
}
