//! Wrenches between a sole frame and the reference frame it stands in: the sole flat on the
//! ground (z = 0), placed by a planar pose (x, y, yaw).

use crate::result::{GroundPose, Wrench};

/// `[fx, fy, fz, mx, my, mz]` back into a [`Wrench`] (the inverse of [`Wrench::to_array`]).
pub(crate) fn wrench_from_array(a: [f64; 6]) -> Wrench {
    Wrench { force: [a[0], a[1], a[2]], moment: [a[3], a[4], a[5]] }
}

/// `p x f` for a point `p = (x, y, 0)` on the ground.
fn ground_point_cross(x: f64, y: f64, f: [f64; 3]) -> [f64; 3] {
    [y * f[2], -x * f[2], x * f[1] - y * f[0]]
}

/// A wrench given at the sole's origin in the sole's axes, expressed about the reference
/// frame's origin in its axes: `F = R f`, `M = R m + p x F` (R the yaw rotation, p the sole's
/// origin).
#[must_use]
pub fn wrench_to_reference(sole: &GroundPose, w: &Wrench) -> Wrench {
    let [fx, fy] = sole.rotate([w.force[0], w.force[1]]);
    let [mx, my] = sole.rotate([w.moment[0], w.moment[1]]);
    let force = [fx, fy, w.force[2]];
    let lever = ground_point_cross(sole.x, sole.y, force);
    Wrench { force, moment: [mx + lever[0], my + lever[1], w.moment[2] + lever[2]] }
}

/// A wrench given about the reference frame's origin in its axes, expressed at the sole's
/// origin in the sole's axes: the inverse of [`wrench_to_reference`].
#[must_use]
pub fn wrench_from_reference(sole: &GroundPose, w: &Wrench) -> Wrench {
    let lever = ground_point_cross(sole.x, sole.y, w.force);
    let moment = [w.moment[0] - lever[0], w.moment[1] - lever[1], w.moment[2] - lever[2]];
    let (s, c) = sole.yaw.sin_cos();
    let unrotate = |v: [f64; 2]| [c * v[0] + s * v[1], -s * v[0] + c * v[1]];
    let [fx, fy] = unrotate([w.force[0], w.force[1]]);
    let [mx, my] = unrotate([moment[0], moment[1]]);
    Wrench { force: [fx, fy, w.force[2]], moment: [mx, my, moment[2]] }
}

/// The 6 x 6 matrix of [`wrench_to_reference`] on `[fx, fy, fz, mx, my, mz]`: `out[r][k]` is
/// component `r` of the image of the unit wrench `k`.
#[must_use]
pub(crate) fn wrench_to_reference_matrix(sole: &GroundPose) -> [[f64; 6]; 6] {
    let mut out = [[0.0; 6]; 6];
    for k in 0..6 {
        let mut unit = [0.0; 6];
        unit[k] = 1.0;
        let image = wrench_to_reference(sole, &wrench_from_array(unit)).to_array();
        for (r, value) in image.into_iter().enumerate() {
            out[r][k] = value;
        }
    }
    out
}

/// The ZMP `(-My/Fz, Mx/Fz)` of a wrench about a ground frame's origin, in its axes (the
/// centre of pressure for a foot's wrench in its sole frame); None unless Fz > 0.
#[must_use]
pub fn zmp_of(w: &Wrench) -> Option<[f64; 2]> {
    let fz = w.force[2];
    (fz > 0.0 && fz.is_finite()).then(|| [-w.moment[1] / fz, w.moment[0] / fz])
}

#[cfg(test)]
mod tests {
    use super::*;

    const SOLE: GroundPose = GroundPose { x: 0.3, y: -0.2, yaw: 0.7 };
    const W: Wrench = Wrench { force: [3.0, -2.0, 400.0], moment: [5.0, -7.0, 1.5] };

    #[test]
    fn there_and_back_is_the_identity() {
        let back = wrench_from_reference(&SOLE, &wrench_to_reference(&SOLE, &W));
        for (a, b) in back.to_array().iter().zip(W.to_array()) {
            assert!((a - b).abs() < 1e-12, "{back:?}");
        }
    }

    #[test]
    fn the_centre_of_pressure_moves_with_the_sole() {
        // A pure normal force at the sole's origin has its ZMP there in the reference frame.
        let push = Wrench { force: [0.0, 0.0, 100.0], moment: [0.0; 3] };
        let zmp = zmp_of(&wrench_to_reference(&SOLE, &push)).unwrap();
        assert!((zmp[0] - SOLE.x).abs() < 1e-15 && (zmp[1] - SOLE.y).abs() < 1e-15);
        // A CoP at (0.1, 0) in the sole frame lands on the sole's x axis, turned by its yaw.
        let ahead = Wrench { force: [0.0, 0.0, 100.0], moment: [0.0, -10.0, 0.0] };
        let zmp = zmp_of(&wrench_to_reference(&SOLE, &ahead)).unwrap();
        let expected = SOLE.to_world([0.1, 0.0]);
        assert!((zmp[0] - expected[0]).abs() < 1e-15 && (zmp[1] - expected[1]).abs() < 1e-15);
    }

    #[test]
    fn relative_poses_compose_back() {
        let frame = GroundPose { x: -0.1, y: 0.4, yaw: -0.3 };
        let composed = frame.compose(&frame.relative(&SOLE));
        assert!((composed.x - SOLE.x).abs() < 1e-15 && (composed.y - SOLE.y).abs() < 1e-15);
        assert!((composed.yaw - SOLE.yaw).abs() < 1e-15);
        let matrix = wrench_to_reference_matrix(&SOLE);
        let w = W.to_array();
        let direct = wrench_to_reference(&SOLE, &W).to_array();
        for r in 0..6 {
            let by_matrix: f64 = (0..6).map(|k| matrix[r][k] * w[k]).sum();
            assert!((by_matrix - direct[r]).abs() < 1e-12);
        }
    }
}
