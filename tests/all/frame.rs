//! What the page's frames hold: the min/max downsampled chart series
//! (exactly as the JS they replaced computed them), and the frames built of
//! them, the scatter and the trace, in bounded memory.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use a2c_playground::a2c::downsample::MinMaxSeries;
use a2c_playground::a2c::feed::{Finished, PAGE_TRACE_WIDTH, SCATTER_WIDTH};
use a2c_playground::a2c::frame::{Bounds, Frames, CHART_COLUMNS, PAGE_BOUNDS};
use a2c_playground::a2c::metrics::explained_variance;
use serde_json::Value;

/// Written by the JS MinMaxSeries (www/src/lib/downsample.js) before this
/// port replaced it, on the inputs of [`input`].
const GOLDEN: &str = include_str!("../golden/min_max_series_js.json");

/// Column `j` of raw point `i`: NaNs early on, spikes, repeats.
fn input(i: u64, j: usize) -> f64 {
    match j {
        0 if i % 97 == 0 && i < 600 => f64::NAN,
        0 => ((i * 7919) % 1000) as f64 / 10.0 - 50.0,
        1 => ((i * i) % 613) as f64,
        _ if i % 1000 == 500 => 1e6,
        _ => -((i % 7) as f64),
    }
}

#[test]
fn downsampling_matches_the_js_it_replaced_point_for_point() {
    let golden: Value = serde_json::from_str(GOLDEN).unwrap();
    for case in golden["cases"].as_array().unwrap() {
        let field = |k: &str| case[k].as_u64().unwrap() as usize;
        let (columns, capacity, points) = (field("columns"), field("capacity"), field("points"));
        let mut s = MinMaxSeries::new(columns, capacity).unwrap();
        let mut snapshots = case["snapshots"].as_array().unwrap().iter().peekable();
        for i in 0..points as u64 {
            let ys: Vec<f64> = (0..columns).map(|j| input(i, j)).collect();
            s.push(i as f64 * 3.0, &ys);
            let Some(snap) = snapshots.next_if(|snap| snap["after"].as_u64() == Some(i + 1)) else { continue };
            // JSON has no NaN: JSON.stringify wrote it as null.
            let want: Vec<Vec<f64>> = snap["columns"]
                .as_array()
                .unwrap()
                .iter()
                .map(|col| col.as_array().unwrap().iter().map(|v| v.as_f64().unwrap_or(f64::NAN)).collect())
                .collect();
            let got = s.columns();
            assert_eq!(got.len(), want.len());
            // Equal as numbers (JSON has no −0 either), NaN where the JS had NaN.
            let same = |g: &[f64], w: &[f64]| g.len() == w.len() && g.iter().zip(w).all(|(a, b)| a == b || (a.is_nan() && b.is_nan()));
            for (g, w) in got.iter().zip(&want) {
                assert!(same(g, w), "{columns} columns, capacity {capacity}, after {} points: {g:?} ≠ {w:?}", i + 1);
            }
        }
        assert!(snapshots.next().is_none(), "every snapshot was compared");
    }
}

fn fill(s: &mut MinMaxSeries, n: usize, f: impl Fn(usize) -> f64) {
    for i in 0..n {
        s.push(i as f64, &[f(i)]);
    }
}

#[test]
fn below_capacity_every_point_is_kept_exactly() {
    let mut s = MinMaxSeries::new(1, 16).unwrap();
    fill(&mut s, 11, |i| (i * i) as f64);
    let cols = s.columns();
    assert_eq!(cols[0], (0..11).map(|i| i as f64).collect::<Vec<_>>());
    assert_eq!(cols[1], (0..11).map(|i| (i * i) as f64).collect::<Vec<_>>());
}

#[test]
fn memory_stays_bounded_for_any_number_of_points() {
    let mut s = MinMaxSeries::new(2, 64).unwrap();
    for i in 0..100_000 {
        s.push(i as f64, &[(i as f64).sin(), i as f64]);
        assert!(s.len() <= 64, "length {} at point {i}", s.len());
    }
    assert!(s.len() >= 32);
    assert_eq!(s.total(), 100_000);
}

#[test]
fn every_spike_survives_downsampling_with_its_sign_and_order() {
    let mut s = MinMaxSeries::new(1, 32).unwrap();
    let n = 5000;
    // Flat line with one spike up and one dip down later.
    fill(&mut s, n, |i| if i == 1234 { 100.0 } else if i == 3210 { -50.0 } else { 0.0 });
    let cols = s.columns();
    let (x, y) = (&cols[0], &cols[1]);
    let at = |v: f64| y.iter().position(|&u| u == v).unwrap();
    assert_eq!(y.iter().cloned().fold(f64::MIN, f64::max), 100.0);
    assert_eq!(y.iter().cloned().fold(f64::MAX, f64::min), -50.0);
    assert!(at(100.0) < at(-50.0), "spike comes before the dip");
    // The spike is drawn near where it happened (within one bucket).
    let spike_x = x[at(100.0)];
    assert!((spike_x - 1234.0).abs() <= (2 * n) as f64 / 32.0, "spike at x={spike_x}");
}

#[test]
fn x_stays_non_decreasing_and_spans_first_to_last_point() {
    let mut s = MinMaxSeries::new(3, 16).unwrap();
    for i in 0..999 {
        s.push((i * 3) as f64, &[i as f64, -i as f64, (i % 7) as f64]);
    }
    let x = &s.columns()[0];
    for i in 1..x.len() {
        assert!(x[i] >= x[i - 1], "x[{i}]={} < x[{}]={}", x[i], i - 1, x[i - 1]);
    }
    assert_eq!(x[0], 0.0);
    assert_eq!(x[x.len() - 1], 998.0 * 3.0);
}

#[test]
fn each_column_keeps_its_own_extremes() {
    let mut s = MinMaxSeries::new(2, 8).unwrap();
    for i in 0..400 {
        s.push(i as f64, &[i as f64, (400 - i) as f64]);
    }
    let cols = s.columns();
    let min = |c: &[f64]| c.iter().cloned().fold(f64::MAX, f64::min);
    let max = |c: &[f64]| c.iter().cloned().fold(f64::MIN, f64::max);
    assert_eq!((min(&cols[1]), max(&cols[1])), (0.0, 399.0));
    assert_eq!((min(&cols[2]), max(&cols[2])), (1.0, 400.0));
}

#[test]
fn a_nan_inside_a_bucket_does_not_hide_its_numbers() {
    let mut s = MinMaxSeries::new(1, 8).unwrap();
    fill(&mut s, 64, |i| if i == 0 { f64::NAN } else { 1.0 });
    let y = &s.columns()[1];
    assert!(y.iter().all(|&v| v == 1.0), "got {y:?}");
}

#[test]
fn columns_are_fresh_copies_and_clear_empties_the_series() {
    let mut s = MinMaxSeries::new(1, 8).unwrap();
    fill(&mut s, 5, |i| i as f64);
    let mut x = s.columns().swap_remove(0);
    x[0] = 42.0;
    assert_eq!(s.columns()[0][0], 0.0);
    s.clear();
    assert_eq!(s.len(), 0);
    assert!(s.columns()[0].is_empty());
}

#[test]
fn bad_sizes_are_rejected_with_the_argument_named() {
    assert!(MinMaxSeries::new(0, 2048).unwrap_err().0.contains("columns"));
    assert!(MinMaxSeries::new(1, 10).unwrap_err().0.contains("capacity"));
}

/// A chart row in [`CHART_COLUMNS`] order, and a metrics row whose first value is the step.
fn row(step: f64) -> Vec<f64> {
    CHART_COLUMNS
        .iter()
        .map(|&name| match name {
            "policy_loss" => -step,
            "value_loss" => 2.0 * step,
            "entropy" => 0.69,
            "total_loss" => step,
            "explained_variance" | "grad_cosine" => f64::NAN,
            "entropy_coef" => 0.01,
            _ => 1.0,
        })
        .collect()
}

/// Feed's take_finished()'s shape.
fn finished(step: u64, rewards: &[f64], means: &[f64], scatter_rows: usize) -> Finished {
    Finished {
        first_episode: 1,
        global_step: step,
        rewards: rewards.to_vec(),
        mean100: means.to_vec(),
        scatter: vec![0.0; scatter_rows * SCATTER_WIDTH],
    }
}

fn column(name: &str) -> usize {
    1 + CHART_COLUMNS.iter().position(|&c| c == name).unwrap()
}

#[test]
fn nothing_to_hand_over_before_an_update() {
    assert_eq!(Frames::new(PAGE_BOUNDS).take(), None);
}

#[test]
fn one_frame_carries_every_update_since_the_last() {
    let mut f = Frames::new(PAGE_BOUNDS);
    for u in 1..=3 {
        let step = 40.0 * u as f64;
        f.add_metrics(step, &row(step), vec![step], 1000.0 * u as f64);
    }
    f.add_episodes(&finished(80, &[12.0], &[12.0], 5));
    f.add_episodes(&finished(120, &[30.0], &[21.0], 0));
    f.add_compare(&finished(120, &[9.0], &[9.0], 0), vec![120.0, 9.0]);
    f.add_trace(&[0.0; 2 * PAGE_TRACE_WIDTH]);
    let frame = f.take().unwrap();
    let metrics = frame.metrics.unwrap();
    assert_eq!(metrics[0], [40.0, 80.0, 120.0]);
    assert_eq!(metrics[column("value_loss")], [80.0, 160.0, 240.0]);
    assert_eq!(frame.sps, 3000.0);
    assert_eq!(frame.episodes.unwrap(), [vec![80.0, 120.0], vec![12.0, 30.0], vec![12.0, 21.0]]);
    assert_eq!(frame.compare.unwrap(), [vec![120.0], vec![9.0], vec![9.0]]);
    assert_eq!(frame.compare_latest.unwrap(), [120.0, 9.0]);
    assert_eq!(frame.scatter.unwrap().len(), 5 * SCATTER_WIDTH);
    assert_eq!(frame.trace.len(), 2 * PAGE_TRACE_WIDTH);
    assert_eq!(frame.latest.unwrap(), [120.0]);
}

#[test]
fn the_series_cover_the_whole_run_and_a_part_that_did_not_change_is_left_out() {
    let mut f = Frames::new(PAGE_BOUNDS);
    f.add_metrics(40.0, &row(40.0), vec![40.0], 1.0);
    f.add_episodes(&finished(40, &[9.0], &[9.0], 1));
    f.take().unwrap();
    assert_eq!(f.take(), None);
    f.add_metrics(80.0, &row(80.0), vec![80.0], 1.0);
    let frame = f.take().unwrap();
    assert_eq!(frame.metrics.unwrap()[0], [40.0, 80.0]);
    assert_eq!(frame.episodes, None);
    assert_eq!(frame.compare, None);
    assert_eq!(frame.scatter, None);
    assert_eq!(frame.latest.unwrap(), [80.0]);
    // A new run starts from nothing.
    let mut f = Frames::new(PAGE_BOUNDS);
    f.add_metrics(40.0, &row(40.0), vec![40.0], 1.0);
    assert_eq!(f.take().unwrap().metrics.unwrap()[0], [40.0]);
}

#[test]
fn stays_bounded_when_nobody_asks_for_a_long_time() {
    let mut f = Frames::new(Bounds { series: 64, scatter: 100, trace: 50 });
    for u in 1..=20_000u64 {
        let step = 40.0 * u as f64;
        f.add_metrics(step, &row(step), vec![step], 1.0);
        f.add_trace(&[0.0; 5 * PAGE_TRACE_WIDTH]);
        f.add_episodes(&finished(40 * u, &[1.0], &[1.0], 3));
    }
    let frame = f.take().unwrap();
    let x = &frame.metrics.unwrap()[0];
    assert!(x.len() <= 64);
    assert_eq!(x[x.len() - 1], 800_000.0);
    assert!(frame.episodes.unwrap()[0].len() <= 64);
    assert_eq!(frame.scatter.unwrap().len(), 100 * SCATTER_WIDTH);
    assert_eq!(frame.trace.len(), 50 * PAGE_TRACE_WIDTH);
}

#[test]
fn the_newest_rows_are_kept_oldest_first() {
    let mut f = Frames::new(Bounds { series: 8, scatter: 3, trace: 2 });
    let rows = |first: usize, n: usize, width: usize| (first..first + n).flat_map(|r| vec![r as f32; width]).collect::<Vec<_>>();
    f.add_trace(&rows(0, 1, PAGE_TRACE_WIDTH));
    f.add_trace(&rows(1, 2, PAGE_TRACE_WIDTH));
    let mut scatter = finished(40, &[], &[], 0);
    scatter.scatter = rows(0, 5, SCATTER_WIDTH);
    f.add_episodes(&scatter);
    let frame = f.take().unwrap();
    assert_eq!(frame.trace, rows(1, 2, PAGE_TRACE_WIDTH));
    assert_eq!(frame.scatter.unwrap(), rows(2, 3, SCATTER_WIDTH));
    // The trace is a stream: what a frame took is not sent again.
    f.add_trace(&rows(7, 1, PAGE_TRACE_WIDTH));
    assert_eq!(f.take().unwrap().trace, rows(7, 1, PAGE_TRACE_WIDTH));
}

#[test]
fn a_metric_with_no_value_yet_stays_nan_not_zero() {
    let mut f = Frames::new(PAGE_BOUNDS);
    f.add_metrics(40.0, &row(40.0), vec![40.0], f64::NAN);
    let frame = f.take().unwrap();
    assert!(frame.metrics.unwrap()[column("grad_cosine")][0].is_nan());
    assert!(frame.sps.is_nan());
}

#[test]
fn trace_rows_alone_watching_the_policy_make_a_frame_without_metrics() {
    let mut f = Frames::new(PAGE_BOUNDS);
    f.add_trace(&[0.0; PAGE_TRACE_WIDTH]);
    let frame = f.take().unwrap();
    assert_eq!(frame.latest, None);
    assert_eq!(frame.trace.len(), PAGE_TRACE_WIDTH);
    assert_eq!(frame.metrics, None);
}

#[test]
fn the_scatter_comes_with_its_explained_variance_over_the_rows_kept() {
    let mut f = Frames::new(Bounds { series: 8, scatter: 3, trace: 2 });
    // Rows [G_t, V(s_t), completed, episode]: the first is pushed out.
    let mut scatter = finished(40, &[], &[], 0);
    scatter.scatter = vec![100.0, 0.0, 0.0, 0.0, 1.0, 1.0, 0.0, 1.0, 2.0, 2.5, 0.0, 1.0, 3.0, 3.5, 0.0, 2.0];
    f.add_episodes(&scatter);
    f.add_metrics(40.0, &row(40.0), vec![40.0], 1.0);
    let frame = f.take().unwrap();
    let ev = frame.scatter_ev.unwrap();
    assert_eq!(ev.to_bits(), explained_variance(&[1.0, 2.0, 3.0], &[1.0, 2.5, 3.5]).unwrap().to_bits());
    assert!(ev < 1.0 && ev > 0.0, "{ev}");
    // Returns that do not vary explain nothing: NaN, not a number that looks like one.
    let mut flat = finished(80, &[], &[], 0);
    flat.scatter = vec![5.0, 1.0, 0.0, 3.0, 5.0, 2.0, 0.0, 3.0, 5.0, 3.0, 0.0, 4.0];
    f.add_episodes(&flat);
    f.add_metrics(80.0, &row(80.0), vec![80.0], 1.0);
    assert!(f.take().unwrap().scatter_ev.unwrap().is_nan());
    f.add_metrics(120.0, &row(120.0), vec![120.0], 1.0);
    assert_eq!(f.take().unwrap().scatter_ev, None, "no new rows, no new value");
}
