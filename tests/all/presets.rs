//! Every preset parses and has the page's note; the failure-mode presets
//! meet the cheapest of their criteria on one seed (the others, over five
//! seeds, are measured by `make bench` in bench/failure_modes.md).
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use a2c_playground::a2c::config::{preset_names, preset_notes, presets_json, Config, PRESETS_VERSION};
use a2c_playground::a2c::trainer::Trainer;
use serde_json::json;

fn preset(name: &str) -> Config {
    Config::from_json_value(&json!({ "preset": name })).unwrap_or_else(|e| panic!("preset {name}: {e}"))
}

#[test]
fn every_preset_parses_validates_and_has_a_note() {
    for &name in preset_names() {
        let config = preset(name);
        config.validate().unwrap();
        assert_eq!(Config::preset(name).unwrap(), config);
        let note = preset_notes(name).unwrap_or_else(|| panic!("{name} has no note"));
        assert!(!note.title.is_empty() && !note.summary.is_empty(), "{name}: empty note");
        if let Some(lesson) = note.lesson {
            for text in [lesson.symptom, lesson.cause, lesson.remedy, lesson.remedy_shows] {
                assert!(text.len() > 40, "{name}: a lesson text this short explains nothing: {text:?}");
            }
            assert!([lesson.failure_preset, lesson.remedy_preset].contains(&name), "{name}: its lesson is another pair's");
            let remedy = preset_notes(lesson.remedy_preset).and_then(|n| n.lesson);
            assert_eq!(remedy, Some(lesson), "{} should share {name}'s lesson", lesson.remedy_preset);
            // A failure with a second remedy keeps its first lesson, so the page's remedy button has one target.
            let failure = preset_notes(lesson.failure_preset).and_then(|n| n.lesson);
            assert_eq!(failure.map(|l| (l.failure_preset, l.symptom, l.cause)), Some((lesson.failure_preset, lesson.symptom, lesson.cause)));
        }
    }
    assert!(preset_notes("entropy-collapse-fixd").is_none());
}

#[test]
fn presets_json_lists_every_preset_with_its_note_and_config() {
    let list = presets_json().unwrap();
    let list = list.as_array().unwrap();
    let names: Vec<&str> = list.iter().map(|p| p["name"].as_str().unwrap()).collect();
    assert_eq!(names, preset_names());
    for p in list {
        let name = p["name"].as_str().unwrap();
        assert_eq!(p["config"], preset(name).to_json_value(), "{name}");
        assert_eq!(p["title"], preset_notes(name).unwrap().title, "{name}");
    }
    let collapse = &list[names.iter().position(|&n| n == "entropy-collapse").unwrap()];
    assert_eq!(collapse["lesson"]["remedy_preset"], "entropy-collapse-fixed");
    let bonus = &list[names.iter().position(|&n| n == "entropy-collapse-bonus").unwrap()];
    assert_eq!(bonus["lesson"]["failure_preset"], "entropy-collapse");
    assert_eq!(bonus["config"]["entropy_coef"], 0.05);
    assert!(list[0]["lesson"].is_null());
}

/// FNV-1a over the name and full config of every preset, in name order so
/// that reordering the menu leaves it alone. Adding a preset changes it too;
/// then only the constant needs updating.
fn presets_fingerprint() -> u64 {
    let mut names = preset_names().to_vec();
    names.sort_unstable();
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for name in names {
        let text = format!("{name}\n{}\n", preset(name).to_json_value());
        for byte in text.bytes() {
            hash = (hash ^ u64::from(byte)).wrapping_mul(0x100_0000_01b3);
        }
    }
    hash
}

/// A run link made from a preset stores only the keys that differ from it,
/// so a preset whose values change would make old links replay another run.
#[test]
fn preset_values_change_only_with_the_presets_version() {
    assert_eq!(
        (PRESETS_VERSION, presets_fingerprint()),
        (4, 0xe74e_d44b_a4e5_6733),
        "a preset's values changed: bump PRESETS_VERSION (old run links made from preset diffs then say they cannot replay) and update this constant"
    );
}

#[test]
fn each_remedy_differs_from_its_failure() {
    for &name in preset_names() {
        if let Some(lesson) = preset_notes(name).and_then(|n| n.lesson) {
            assert_ne!(preset(lesson.failure_preset), preset(lesson.remedy_preset), "{name}");
        }
    }
}

#[test]
fn online_updates_after_every_step_and_its_advantage_is_not_zeroed() {
    let c = preset("online");
    assert_eq!((c.n_envs, c.n_steps), (1, 1));
    let mut t = Trainer::new(c).unwrap();
    let m = t.update().unwrap();
    assert_eq!(m.global_step, 1);
    // Normalising a batch of one would make the advantage, and so the policy loss, exactly 0.
    assert_ne!(m.policy_loss, 0.0);
}

/// The criterion of `entropy-collapse`, which decides soonest: within 50,000
/// steps the entropy falls below 0.1 while the 100-episode mean is below 200.
#[test]
fn entropy_collapses_before_the_reward_is_high() {
    let mut t = Trainer::new(preset("entropy-collapse")).unwrap();
    while t.metrics().global_step < 50_000 {
        let m = t.update().unwrap();
        if m.entropy < 0.1 {
            let mean = m.mean_reward.unwrap_or(0.0);
            assert!(mean < 200.0, "entropy {} at step {} with mean reward {mean}", m.entropy, m.global_step);
            return;
        }
    }
    panic!("the entropy stayed at or above 0.1 for 50,000 steps");
}

/// The mean explained variance over the updates that end between 40,000 and
/// 50,000 steps: the window the criteria of `critic-too-slow` and its remedy read.
fn explained_variance_40k_to_50k(name: &str) -> f64 {
    let mut t = Trainer::new(preset(name)).unwrap();
    let mut window = Vec::new();
    while t.metrics().global_step < 50_000 {
        let m = t.update().unwrap();
        if m.global_step > 40_000 {
            window.extend(m.explained_variance);
        }
    }
    window.iter().sum::<f64>() / window.len() as f64
}

#[test]
fn a_slow_critic_explains_little_of_the_returns_and_the_remedy_most() {
    let slow = explained_variance_40k_to_50k("critic-too-slow");
    assert!(slow < 0.2, "critic-too-slow: explained variance {slow}");
    let fixed = explained_variance_40k_to_50k("critic-too-slow-fixed");
    assert!(fixed > 0.5, "critic-too-slow-fixed: explained variance {fixed}");
}

/// The criterion of `critic-too-fast` over its 50,000 steps: the explained
/// variance averaged over 20,000–50,000 steps is at least 0.5 while the
/// entropy stays at or above 0.6, and the 100-episode mean is below 100 at
/// the end; the remedy, the same but for its critic steps, is past 100 by then.
#[test]
fn a_fast_critic_explains_the_returns_while_the_actor_stays_random() {
    let run = |name| {
        let mut t = Trainer::new(preset(name)).unwrap();
        let (mut window, mut min_entropy) = (Vec::new(), f32::INFINITY);
        while t.metrics().global_step < 50_000 {
            let m = t.update().unwrap();
            min_entropy = min_entropy.min(m.entropy);
            if m.global_step > 20_000 {
                window.extend(m.explained_variance);
            }
        }
        let ev = window.iter().sum::<f64>() / window.len() as f64;
        (ev, min_entropy, t.metrics().mean_reward.unwrap_or(0.0))
    };
    let (ev, min_entropy, mean) = run("critic-too-fast");
    let shown = ev >= 0.5 && min_entropy >= 0.6 && mean < 100.0;
    assert!(shown, "critic-too-fast: explained variance {ev}, entropy down to {min_entropy}, mean {mean}");
    let (_, _, fixed_mean) = run("critic-too-fast-fixed");
    assert!(fixed_mean > 100.0, "critic-too-fast-fixed: 100-episode mean {fixed_mean} at 50,000 steps");
}

/// What a student reads: no repository paths, and the mean the page plots.
#[test]
fn notes_name_no_repository_paths_and_speak_of_the_100_episode_mean() {
    for &name in preset_names() {
        let note = preset_notes(name).unwrap();
        let lesson = note.lesson.map_or(vec![], |l| vec![l.symptom, l.cause, l.remedy, l.remedy_shows]);
        for text in [note.title, note.summary].into_iter().chain(lesson) {
            assert!(![".md", "bench/", "src/"].iter().any(|p| text.contains(p)), "{name}: a repository path in {text:?}");
            assert!(!text.contains("20-episode"), "{name}: the page plots the 100-episode mean: {text:?}");
        }
    }
}
