//! Tests of [`super`]: f64 and [`Lanes`] give glam's bits, lane by lane.

use super::*;
use glam::DMat3;

#[test]
fn f64_lanes_give_glams_bits_and_each_lane_its_own() {
    let q = DQuat::from_xyzw(0.3, -0.5, 0.2, 0.9) * 1.000_000_3;
    let a = DVec3::new(1.5, -2.25e-3, 7.0e2);
    let b = DVec3::new(-0.1, 3.3, 1.0 / 3.0);
    let m = DMat3::from_quat(q);
    let mine = M3::<f64>::from_quat(q.into());
    assert_eq!(DVec3::from(mine.mul_vec(a.into())), m * a);
    assert_eq!(
        DVec3::from(mine.transpose().mul_vec(b.into())),
        m.transpose() * b
    );
    assert_eq!(DVec3::from(V3::from(a).cross(b.into())), a.cross(b));
    assert_eq!(V3::from(a).dot(b.into()), a.dot(b));
    assert_eq!(V3::from(a).length(), a.length());
    assert_eq!(DQuat::from(Q4::from(q).normalize()), q.normalize());
    // Four lanes: each equals the same work on its own number.
    let xs = Lanes([0.1, -3.0, 1e300, f64::NAN]);
    let ys = Lanes([7.0, 0.0, -1e-300, 2.0]);
    let prod = (xs * ys + xs - ys).div(ys);
    for i in 0..4 {
        let want = (xs.0[i] * ys.0[i] + xs.0[i] - ys.0[i]) / ys.0[i];
        assert_eq!(prod.0[i].to_bits(), want.to_bits(), "lane {i}");
    }
    assert_eq!(
        xs.within(Lanes([0.0; 4]), Lanes([10.0; 4])),
        [u64::MAX, 0, 0, 0]
    );
    let yes = xs.within(Lanes([-5.0; 4]), Lanes([1e301; 4]));
    assert_eq!(yes, [u64::MAX, u64::MAX, u64::MAX, 0]);
    assert!(Lanes::<4>::any(yes) && !Lanes::<4>::any([0; 4]));
    let picked = Lanes::select(yes, xs, ys);
    assert_eq!(picked.0[..3], xs.0[..3]);
    assert_eq!(picked.0[3], 2.0);
    // Clamping: each lane as clamp_j does it, -0 and NaN kept.
    let js = [-0.0, 5.0, -5.0, 0.5, f64::NAN, 1.0, -1.0, f64::INFINITY];
    for pair in js.chunks(4) {
        let c = Lanes([pair[0], pair[1], pair[2], pair[3]])
            .clamp_between(Lanes([-1.0; 4]), Lanes([1.0; 4]));
        for (got, j) in c.0.iter().zip(pair) {
            let want = crate::propeller::clamp_j(*j, -1.0, 1.0);
            assert_eq!(got.to_bits(), want.to_bits(), "{j}");
        }
    }
}

#[test]
#[cfg(target_arch = "x86_64")]
fn four_lanes_give_the_bits_of_f64_in_every_operation() {
    crate::lanes_pair::check_each_lane_gives_the_bits_of_f64(Lanes::<4>::splat(0.0));
}
