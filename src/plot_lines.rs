//! Plot lines decimated to the plot's width: per bucket of samples the
//! lowest and the highest value, in time order, so that a line keeps every
//! peak a pulse makes while it costs a few points per pixel column at most.
//! The app's live plots use it (on software rendering each segment is four
//! thin triangles, and the plots were most of a frame's triangles), and so
//! do the CLI's figures (`tiltlab paper`, `tiltlab replay --svg`).

/// Pixel columns per bucket: each bucket gives at most two points (plus a gap
/// marker), about one point every two columns.
pub const COLUMNS_PER_BUCKET: f32 = 4.0;

/// How many buckets a plot `width_px` wide gets.
pub fn buckets_for(width_px: f32) -> usize {
    if width_px.is_finite() && width_px > 0.0 {
        ((width_px / COLUMNS_PER_BUCKET).ceil() as usize).max(8)
    } else {
        8
    }
}

/// `points` (time-ordered `[t, value]`) reduced to at most about `buckets`
/// buckets, each giving its lowest and highest finite value in the order they
/// came. The buckets are spans of time whose width is a power of two seconds
/// (the smallest that gives no more than `buckets + 1` of them), aligned to
/// multiples of that width: as a window of history scrolls, every bucket
/// but the two at its ends keeps its samples, so a line keeps its shape from
/// frame to frame instead of shimmering. A bucket that holds a non-finite
/// value (a gap, such as a motor that did not exist yet) gives its first one
/// too, in its place in time. The first and the last point always stay, so
/// the line spans the same time. Points that already fit (at most two per
/// bucket) are returned as they are.
pub fn min_max(points: &[[f64; 2]], buckets: usize) -> Vec<[f64; 2]> {
    let buckets = buckets.max(1);
    if points.len() <= 2 * buckets + 2 {
        return points.to_vec();
    }
    let n = points.len();
    let span_s = points[n - 1][0] - points[0][0];
    // The bucket of point `i`: its time over the bucket width, or (times that
    // do not span a positive finite interval) equal counts of samples.
    let width_s = (span_s.is_finite() && span_s > 0.0)
        .then(|| (span_s / buckets as f64).log2().ceil().exp2());
    let bucket = |i: usize| match width_s {
        Some(w) => (points[i][0] / w).floor() as i64,
        None => (i * buckets / n) as i64,
    };
    let mut out = Vec::with_capacity(2 * buckets + 5);
    out.push(points[0]);
    let mut start = 0;
    while start < n {
        let key = bucket(start);
        let mut end = start + 1;
        while end < n && bucket(end) == key {
            end += 1;
        }
        let (mut lo, mut hi, mut gap) = (None::<usize>, None::<usize>, None::<usize>);
        for (i, p) in points.iter().enumerate().take(end).skip(start) {
            if !p[1].is_finite() {
                gap.get_or_insert(i);
                continue;
            }
            if lo.is_none_or(|j| p[1] < points[j][1]) {
                lo = Some(i);
            }
            if hi.is_none_or(|j| p[1] > points[j][1]) {
                hi = Some(i);
            }
        }
        let mut picked = [gap, lo, hi];
        picked.sort_unstable_by_key(|i| i.unwrap_or(usize::MAX));
        for i in picked.into_iter().flatten() {
            if i != 0 && i != n - 1 && out.last() != Some(&points[i]) {
                out.push(points[i]);
            }
        }
        start = end;
    }
    out.push(points[n - 1]);
    out
}

/// `points` (time-ordered) with each flat run cut to its two ends: a run is
/// the points after one (its anchor) whose values lie within `tolerance` of
/// the anchor's, and only its last point stays. Drawn, the line then departs
/// from the samples by at most twice `tolerance`: with a quarter of a pixel's
/// worth of value (the live plots), the same picture in far fewer segments
/// where a quantity holds still, such as a hover (each segment is triangles
/// that a software rasteriser sets up one by one). A tolerance of zero cuts
/// only runs of equal values. A non-finite value (a gap) is no run's member.
pub fn without_flat_runs(points: Vec<[f64; 2]>, tolerance: f64) -> Vec<[f64; 2]> {
    let tolerance = if tolerance.is_finite() {
        tolerance.max(0.0)
    } else {
        0.0
    };
    let mut out = Vec::with_capacity(points.len().min(64));
    let mut i = 0;
    while i < points.len() {
        let anchor = points[i];
        out.push(anchor);
        let mut end = i + 1;
        if anchor[1].is_finite() {
            while end < points.len() && (points[end][1] - anchor[1]).abs() <= tolerance {
                end += 1;
            }
            if end - 1 > i {
                out.push(points[end - 1]);
            }
        }
        i = end;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(n: usize, f: impl Fn(f64) -> f64) -> Vec<[f64; 2]> {
        (0..n)
            .map(|i| [i as f64 * 0.005, f(i as f64 * 0.005)])
            .collect()
    }

    #[test]
    fn a_line_that_fits_is_left_as_it_is() {
        let p = line(50, |t| t.sin());
        assert_eq!(min_max(&p, 30), p);
    }

    #[test]
    fn every_peak_stays_and_the_line_spans_the_same_time() {
        // 2400 samples (12 s of history), a one-sample spike either way.
        let mut p = line(2400, |t| (3.0 * t).sin());
        p[777][1] = 9.0;
        p[1501][1] = -7.0;
        let d = min_max(&p, 100);
        // At most 101 buckets of two, and the two ends.
        assert!(d.len() <= 2 * 101 + 2, "{}", d.len());
        assert!(d.len() > 100, "{}", d.len());
        assert_eq!(d.first(), p.first());
        assert_eq!(d.last(), p.last());
        assert!(d.contains(&p[777]) && d.contains(&p[1501]));
        assert!(d.windows(2).all(|w| w[0][0] < w[1][0]), "time order");
        // Every kept point is a sample, and the range is the samples' range.
        assert!(d.iter().all(|q| p.contains(q)));
        let range = |v: &[[f64; 2]]| {
            v.iter()
                .fold((f64::MAX, f64::MIN), |(a, b), q| (a.min(q[1]), b.max(q[1])))
        };
        assert_eq!(range(&d), range(&p));
    }

    #[test]
    fn a_run_of_equal_values_keeps_its_ends() {
        // Hover: constant, then a step, then constant again, with a gap.
        let mut p = line(2400, |t| if t < 6.0 { 2.5 } else { -1.0 });
        p[2000][1] = f64::NAN;
        let d = without_flat_runs(min_max(&p, 100), 0.0);
        let at = |t: f64| p[(t / 0.005).round() as usize];
        // The first sample, the last bucket's pick before the step (buckets
        // of 0.125 s here), the step's first sample, the same before the gap,
        // the gap and the sample after it, and the last sample.
        assert_eq!(d.len(), 7, "{d:?}");
        assert_eq!(d[0], p[0]);
        assert_eq!(d[1], at(5.875));
        assert_eq!(d[2], at(6.0));
        assert_eq!((d[3], d[5]), (at(9.875), p[2001]));
        assert!(d[4][1].is_nan() && d[4][0] == p[2000][0]);
        assert_eq!(d[6], p[2399]);
        // A line that varies by more than the tolerance keeps every point.
        let v = line(50, |t| t.sin());
        assert_eq!(without_flat_runs(v.clone(), 1e-6), v);
        assert_eq!(without_flat_runs(v.clone(), f64::NAN), v);
    }

    #[test]
    fn a_run_within_the_tolerance_keeps_its_ends_and_stays_within_it() {
        // A hover's last bits of noise, then a climb.
        let p = line(2000, |t| {
            if t < 5.0 {
                1e-13 * (97.0 * t).sin()
            } else {
                t - 5.0
            }
        });
        let tolerance = 1e-3;
        let d = without_flat_runs(p.clone(), tolerance);
        assert_eq!(d.first(), p.first());
        assert_eq!(d.last(), p.last());
        assert!(d.len() < 1010, "{}", d.len());
        assert!(d.iter().all(|q| p.contains(q)));
        // Every sample lies within twice the tolerance of the line drawn
        // through the kept points.
        for s in &p {
            let k = d.partition_point(|q| q[0] <= s[0]).clamp(1, d.len() - 1);
            let (a, b) = (d[k - 1], d[k]);
            let drawn = a[1] + (b[1] - a[1]) * (s[0] - a[0]) / (b[0] - a[0]);
            assert!((drawn - s[1]).abs() <= 2.0 * tolerance, "{s:?}: {drawn}");
        }
    }

    #[test]
    fn a_gap_stays_a_gap() {
        // A motor added at sample 1000: no value before.
        let p = line(2400, |t| if t < 5.0 { f64::NAN } else { t });
        let d = min_max(&p, 60);
        assert!(d[0][1].is_nan());
        let first_value = d.iter().position(|q| q[1].is_finite()).unwrap();
        assert!(
            d[first_value - 1][1].is_nan(),
            "a gap right before the line starts"
        );
        assert!(
            (d[first_value][0] - 5.0).abs() < 0.01,
            "{:?}",
            d[first_value]
        );
        assert!(d[first_value..].iter().all(|q| q[1].is_finite()));
    }

    #[test]
    fn a_scrolling_window_keeps_its_points() {
        // One more sample in, the oldest out: every point between the end
        // buckets is the same as the frame before.
        let p = line(2401, |t| (7.0 * t).sin() + (31.0 * t).cos());
        let (a, b) = (min_max(&p[..2400], 100), min_max(&p[1..], 100));
        let inner = |d: &[[f64; 2]]| -> Vec<[f64; 2]> {
            d.iter()
                .copied()
                .filter(|q| q[0] > 0.2 && q[0] < 11.8)
                .collect()
        };
        assert!(inner(&a).len() > 150, "{}", inner(&a).len());
        assert_eq!(inner(&a), inner(&b));
    }

    #[test]
    fn times_that_do_not_advance_still_give_buckets() {
        let p: Vec<[f64; 2]> = (0..1000).map(|i| [1.0, (i % 7) as f64]).collect();
        let d = min_max(&p, 10);
        assert!(d.len() <= 2 * 10 + 2, "{}", d.len());
        assert_eq!(d.iter().map(|q| q[1]).fold(f64::MIN, f64::max), 6.0);
    }

    #[test]
    fn the_bucket_count_follows_the_width() {
        assert_eq!(buckets_for(400.0), 100);
        assert_eq!(buckets_for(f32::NAN), 8);
        assert_eq!(buckets_for(-3.0), 8);
        assert_eq!(buckets_for(10.0), 8);
    }
}
