//! The relabeling E (eq. 3): derived from ROMEO's URDF, it pairs the right joints, is an
//! involution, and maps a motion standing on the left sole onto the mirrored motion standing
//! on the right sole with mirrored torques and ground wrench: exactly on a mirror-symmetric
//! robot, and up to the known inertia asymmetry on ROMEO as written (DESIGN.md).
//!
//! Tolerances. RNEA is a few hundred operations per body with O(1) condition, so an exact
//! identity holds to ~1e-15 per operation, ~1e-13 relative on ROMEO's 32 bodies; we ask
//! 1e-11 relative (with a floor of one unit, N or N m): a hundred times the round-off, and
//! far below what a wrong sign, twin or frame gives (O(1) errors).

mod common;

use common::*;
use egait_gait::symmetry::{Mirror, mirror_name};
use egait_rbd::urdf::UrdfRobot;
use egait_rbd::{Data, Force, Model, Rooting, rnea};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;
use std::f64::consts::PI;

/// Round-off tolerance of exact identities (module comment).
const EXACT: f64 = 1e-11;

/// The central joints of ROMEO (on the sagittal plane), which E maps onto themselves.
const CENTRAL: [&str; 5] = ["NeckYaw", "NeckPitch", "HeadPitch", "HeadRoll", "TrunkYaw"];

fn romeo_mirror() -> Mirror {
    Mirror::from_urdf(romeo(), &[]).expect("ROMEO's mirror")
}

/// `Mirror::from_urdf` on ROMEO: every `L*` joint pairs with its `R*` twin, the five central
/// joints with themselves; roll and yaw joints change sign, pitch joints keep it (from the
/// axes, which must agree with ROMEO's names). The walking robot uses the same E.
#[test]
fn romeo_mirror_pairs_and_signs() {
    let mirror = romeo_mirror();
    let model = Model::new(romeo(), &Rooting::fixed("l_sole")).unwrap();
    let names: Vec<&str> = model.joint_names().collect();
    assert_eq!(names.len(), 31);
    let index = |n: &str| names.iter().position(|m| *m == n).unwrap_or_else(|| panic!("no joint {n}"));
    let mut pairs = 0;
    for (j, name) in names.iter().enumerate() {
        let twin = names[mirror.twin[j]];
        if CENTRAL.contains(name) {
            assert_eq!(twin, *name, "central joint {name} must mirror onto itself");
        } else {
            let side = &name[..1];
            let expected = format!("{}{}", if side == "L" { "R" } else { "L" }, &name[1..]);
            assert!(side == "L" || side == "R", "{name} is neither central nor sided");
            assert_eq!(twin, expected, "twin of {name}");
            pairs += 1;
        }
        let expected_sign = if name.ends_with("Pitch") {
            1.0
        } else {
            assert!(name.ends_with("Roll") || name.ends_with("Yaw"), "{name}");
            -1.0
        };
        assert_eq!(mirror.sign[j], expected_sign, "sign of {name}");
        // A pair shares its sign (E is an involution only then).
        assert_eq!(mirror.sign[mirror.twin[j]], mirror.sign[j], "{name} and {twin}");
    }
    assert_eq!(pairs, 26, "13 left/right pairs");
    assert_eq!(names[mirror.twin[index("LHipYaw")]], "RHipYaw");
    assert_eq!(names[mirror.twin[index("RWristPitch")]], "LWristPitch");
    assert_eq!(names[mirror.twin[index("TrunkYaw")]], "TrunkYaw");
    assert_eq!(names[mirror.twin[index("NeckYaw")]], "NeckYaw");
    assert_eq!(case1_robot().mirror, mirror, "the walking robot derives the same E");
}

/// E E q = q, bit for bit (E is a signed permutation: no rounding), and E q holds the same
/// magnitudes as q, rearranged (so it keeps every norm).
#[test]
fn mirror_is_an_involution() {
    let mirror = romeo_mirror();
    run_property("E is an involution", 256, prop::collection::vec(-PI..PI, 31), |q, _| {
        let eq = mirror.mirrored(&q);
        let eeq = mirror.mirrored(&eq);
        prop_assert_eq!(&eeq, &q);
        let magnitudes = |v: &[f64]| {
            let mut m: Vec<f64> = v.iter().map(|x| x.abs()).collect();
            m.sort_by(f64::total_cmp);
            m
        };
        prop_assert_eq!(magnitudes(&eq), magnitudes(&q));
        Ok(())
    });
}

// ---------------------------------------------------------------------------------------
// A mirror-symmetric ROMEO, built as URDF text
// ---------------------------------------------------------------------------------------

/// One `<inertial>` block: mass, CoM (`origin xyz`, with `rpy` zero) and the inertia about
/// the CoM `[ixx, ixy, ixz, iyy, iyz, izz]`.
#[derive(Clone, Copy, Debug)]
struct Inertial {
    mass: f64,
    com: [f64; 3],
    inertia: [f64; 6],
}

/// The value of attribute `attr` of the first `<tag ` element in `text`.
fn attribute<'a>(text: &'a str, tag: &str, attr: &str) -> &'a str {
    let start = text.find(&format!("<{tag} ")).unwrap_or_else(|| panic!("no <{tag}> in {text}"));
    let element = &text[start..start + text[start..].find('>').expect("element ends")];
    let key = format!(" {attr}=\"");
    let v = element.find(&key).unwrap_or_else(|| panic!("no {attr} in {element}")) + key.len();
    &element[v..v + element[v..].find('"').expect("attribute ends")]
}

fn numbers<const N: usize>(s: &str) -> [f64; N] {
    let v: Vec<f64> = s.split_whitespace().map(|x| x.parse().expect("a number")).collect();
    v.try_into().unwrap_or_else(|_| panic!("{N} numbers expected in {s:?}"))
}

impl Inertial {
    fn parse(block: &str) -> Inertial {
        assert_eq!(
            numbers::<3>(attribute(block, "origin", "rpy")),
            [0.0; 3],
            "inertial frames are link-aligned"
        );
        let i = |a: &str| attribute(block, "inertia", a).parse::<f64>().expect("a number");
        Inertial {
            mass: attribute(block, "mass", "value").parse().expect("a number"),
            com: numbers(attribute(block, "origin", "xyz")),
            inertia: [i("ixx"), i("ixy"), i("ixz"), i("iyy"), i("iyz"), i("izz")],
        }
    }

    /// The mirror image through the sagittal plane, in the mirrored link frame (ROMEO's
    /// twin link frames are mirror images: M = diag(1, -1, 1), I' = M I M, c' = M c).
    fn mirrored(&self) -> Inertial {
        let [xx, xy, xz, yy, yz, zz] = self.inertia;
        let [x, y, z] = self.com;
        Inertial { mass: self.mass, com: [x, -y, z], inertia: [xx, -xy, xz, yy, -yz, zz] }
    }

    fn to_urdf(self) -> String {
        let [xx, xy, xz, yy, yz, zz] = self.inertia;
        let [x, y, z] = self.com;
        let mass = self.mass;
        format!(
            "<inertial>\n      <mass value=\"{mass}\"/>\n      \
             <inertia ixx=\"{xx}\" ixy=\"{xy}\" ixz=\"{xz}\" iyy=\"{yy}\" iyz=\"{yz}\" izz=\"{zz}\"/>\n      \
             <origin rpy=\"0 0 0\" xyz=\"{x} {y} {z}\"/>\n    </inertial>"
        )
    }
}

/// ROMEO's URDF text with its mass distribution made exactly mirror-symmetric: every right
/// link gets the mirror image of its left twin's inertial, and every central link (no twin)
/// loses its xy and yz products of inertia (the ones the mirror flips). Masses and CoMs are
/// already symmetric in the URDF (asserted here).
fn symmetrised_romeo() -> String {
    let text = egait_rbd::robots::ROMEO_URDF;
    // (name, byte range of its <inertial> block)
    let mut blocks: Vec<(String, std::ops::Range<usize>)> = Vec::new();
    let mut at = 0;
    while let Some(found) = text[at..].find("<link name=\"") {
        let start = at + found + "<link name=\"".len();
        let name = &text[start..start + text[start..].find('"').unwrap()];
        let head_end = start + text[start..].find('>').unwrap();
        at = head_end;
        if text[..head_end].ends_with('/') {
            continue; // a massless frame: <link name="..."/>
        }
        let end = head_end + text[head_end..].find("</link>").unwrap();
        if let Some(i0) = text[head_end..end].find("<inertial>") {
            let i0 = head_end + i0;
            let i1 = i0 + text[i0..end].find("</inertial>").unwrap() + "</inertial>".len();
            blocks.push((name.to_owned(), i0..i1));
        }
    }
    let names: Vec<&str> = blocks.iter().map(|(n, _)| n.as_str()).collect();
    let inertial = |name: &str| {
        let (_, r) =
            blocks.iter().find(|(n, _)| n == name).unwrap_or_else(|| panic!("{name} has no inertial"));
        Inertial::parse(&text[r.clone()])
    };
    let mut replaced = Vec::new();
    for (name, range) in &blocks {
        let own = inertial(name);
        let new = match mirror_name(name, names.iter().copied()) {
            Some(twin) if name.starts_with('R') || name.starts_with("r_") => {
                let left = inertial(&twin).mirrored();
                assert_eq!(left.mass, own.mass, "{name}: masses are symmetric");
                assert_eq!(left.com, own.com, "{name}: CoMs are symmetric");
                left
            }
            Some(_) => continue, // a left link: the reference
            None => {
                assert_eq!(own.com[1], 0.0, "central link {name} has its CoM on the sagittal plane");
                let mut s = own;
                s.inertia[1] = 0.0;
                s.inertia[4] = 0.0;
                s
            }
        };
        replaced.push((range.clone(), new.to_urdf()));
    }
    assert!(replaced.len() >= 19, "13 right links and 6 central ones, got {}", replaced.len());
    let mut out = text.to_owned();
    for (range, new) in replaced.into_iter().rev() {
        out.replace_range(range, &new);
    }
    out
}

// ---------------------------------------------------------------------------------------
// E preserves the dynamics
// ---------------------------------------------------------------------------------------

/// A random motion (q, qd, qdd) of ROMEO's 31 joints: any configuration within +-1 rad (the
/// identity holds for all), rates up to 2 rad/s, accelerations up to 10 rad/s^2.
fn motion() -> impl Strategy<Value = (Vec<f64>, Vec<f64>, Vec<f64>)> {
    (
        prop::collection::vec(-1.0..1.0, 31),
        prop::collection::vec(-2.0..2.0, 31),
        prop::collection::vec(-10.0..10.0, 31),
    )
}

/// Torques and ground wrench `[Fx, Fy, Fz, Mx, My, Mz]` of `model` (fixed at a sole).
fn inverse_dynamics(model: &Model, q: &[f64], qd: &[f64], qdd: &[f64]) -> (Vec<f64>, [f64; 6]) {
    let mut data = Data::new(model);
    let tau = rnea(model, &mut data, q, qd, qdd).to_vec();
    let Force { angular: m, linear: f } = data.root_wrench;
    (tau, [f.x(), f.y(), f.z(), m.x(), m.y(), m.z()])
}

/// The mirror image of a ground wrench through the sagittal plane: a force is a vector
/// (y flips), a moment a pseudo-vector (x and z flip).
fn mirrored_wrench(w: [f64; 6]) -> [f64; 6] {
    [w[0], -w[1], w[2], -w[3], w[4], -w[5]]
}

struct MirrorPair {
    left: Model,
    right: Model,
    mirror: Mirror,
}

impl MirrorPair {
    fn new(urdf: &UrdfRobot) -> MirrorPair {
        MirrorPair {
            left: Model::new(urdf, &Rooting::fixed("l_sole")).unwrap(),
            right: Model::new(urdf, &Rooting::fixed("r_sole")).unwrap(),
            mirror: Mirror::from_urdf(urdf, &[]).unwrap(),
        }
    }

    /// (E tau_left, tau_right, mirrored W_left, W_right) for the motion on the left sole and
    /// its mirror image on the right sole.
    fn compare(&self, q: &[f64], qd: &[f64], qdd: &[f64]) -> (Vec<f64>, Vec<f64>, [f64; 6], [f64; 6]) {
        let e = &self.mirror;
        let (tau_l, w_l) = inverse_dynamics(&self.left, q, qd, qdd);
        let (tau_r, w_r) = inverse_dynamics(&self.right, &e.mirrored(q), &e.mirrored(qd), &e.mirrored(qdd));
        (e.mirrored(&tau_l), tau_r, mirrored_wrench(w_l), w_r)
    }
}

/// On the mirror-symmetric ROMEO, the mirrored motion (E q, E qd, E qdd) standing on the
/// right sole needs exactly the torques E tau and the mirrored ground wrench.
#[test]
fn mirror_preserves_the_dynamics_of_a_symmetric_robot() {
    let urdf = UrdfRobot::from_str(&symmetrised_romeo()).expect("the symmetrised URDF parses");
    // The edit changed only inertias: same links, joints, masses.
    assert_eq!(urdf.links.len(), romeo().links.len());
    assert_eq!(urdf.joints.len(), romeo().joints.len());
    // And it removed the two impossible inertias (the right arm takes the left one's).
    assert!(urdf.warnings.is_empty(), "{:?}", urdf.warnings);
    let pair = MirrorPair::new(&urdf);
    assert!(
        (pair.left.total_mass() - Model::new(romeo(), &Rooting::fixed("l_sole")).unwrap().total_mass()).abs()
            < 1e-12
    );
    run_property("E preserves the dynamics (symmetrised ROMEO)", 64, motion(), |(q, qd, qdd), worst| {
        let (e_tau, tau_r, e_w, w_r) = pair.compare(&q, &qd, &qdd);
        worst.check("torques: tau(E q, E qd, E qdd) vs E tau", rel_err(&tau_r, &e_tau), EXACT, "")?;
        worst.check("ground force: F(E ...) vs (Fx, -Fy, Fz)", rel_err(&w_r[..3], &e_w[..3]), EXACT, "")?;
        worst.check("ground moment: M(E ...) vs (-Mx, My, -Mz)", rel_err(&w_r[3..], &e_w[3..]), EXACT, "")?;
        Ok(())
    });
}

/// Frobenius norm of a 3x3 matrix.
fn frobenius(m: &egait_rbd::Mat3) -> f64 {
    m.0.iter().flatten().map(|x| x * x).sum::<f64>().sqrt()
}

/// On ROMEO as written, E is exact for everything that depends only on masses and CoMs (the
/// ground force), and off by the rotational-inertia asymmetry elsewhere (torques, ground
/// moment); the test reports the discrepancy and bounds it.
///
/// The bound. ROMEO = S + Delta, S the symmetrised robot, Delta_b = I_b - I_b(S) a pure
/// rotational inertia about each link's CoM (same mass, same CoM). RNEA is linear in the
/// inertias and S satisfies E exactly, so the discrepancy is tau_Delta(right, E q...) - E
/// tau_Delta(left, q...), where tau_Delta is RNEA with the inertias Delta_b alone: each body
/// contributes the pure moment Delta_b alpha_b + omega_b x Delta_b omega_b, passed unchanged
/// to every joint and to the ground between it and the sole. With W_b = sum |qd| and A_b =
/// sum |qdd| over the joints from the stance sole to body b, |omega_b| <= W_b and |alpha_b| <=
/// A_b + W_b^2, so every torque and moment component is off by at most
/// sum over both rootings and bodies of |Delta_b|_F (A_b + 2 W_b^2). Loose (it adds every
/// worst case), but it proves the discrepancy is the inertia typo and nothing else.
#[test]
fn mirror_on_romeo_as_written_is_off_by_its_inertia_asymmetry() {
    let real = romeo();
    let sym = UrdfRobot::from_str(&symmetrised_romeo()).unwrap();
    let pair = MirrorPair::new(real);
    // |Delta| per URDF link, accumulated per body of each rooting (fixed links merge).
    let delta_of = |model: &Model| {
        let mut per_body = vec![0.0; model.n_bodies()];
        for (i, (a, b)) in real.links.iter().zip(&sym.links).enumerate() {
            assert_eq!(a.name, b.name);
            assert_eq!(a.inertia.mass, b.inertia.mass);
            per_body[model.frames()[i].body] += frobenius(&(a.inertia.rot_at_com() - b.inertia.rot_at_com()));
        }
        per_body
    };
    let (delta_l, delta_r) = (delta_of(&pair.left), delta_of(&pair.right));
    // The two impossible inertias of DESIGN.md are among the asymmetries.
    let warned: Vec<String> = real.warnings.iter().map(|w| w.to_string()).collect();
    for link in ["RShoulderYawLink", "RElbowYawLink"] {
        assert!(warned.iter().any(|w| w.contains(link)), "{link} not warned about: {warned:?}");
    }
    let total: f64 = delta_l.iter().sum();
    println!("ROMEO's rotational-inertia asymmetry: sum |Delta_b|_F = {total:.4e} kg m^2");
    let bound_of = |model: &Model, delta: &[f64], qd: &[f64], qdd: &[f64]| {
        (1..model.n_bodies())
            .map(|b| {
                let (w, a) = model.support(b).fold((0.0, 0.0), |(w, a), c| {
                    let j = model.body_q_indices()[c];
                    (w + qd[j].abs(), a + qdd[j].abs())
                });
                delta[b] * (a + 2.0 * w * w)
            })
            .sum::<f64>()
    };
    run_property("E on ROMEO as written", 64, motion(), |(q, qd, qdd), worst| {
        let (e_tau, tau_r, e_w, w_r) = pair.compare(&q, &qd, &qdd);
        let e = &pair.mirror;
        let bound = bound_of(&pair.left, &delta_l, &qd, &qdd)
            + bound_of(&pair.right, &delta_r, &e.mirrored(&qd), &e.mirrored(&qdd));
        // The ground force depends on masses and CoM accelerations only: exact.
        worst.check(
            "ground force (masses, CoMs symmetric): exact",
            rel_err(&w_r[..3], &e_w[..3]),
            EXACT,
            "",
        )?;
        let d_tau = abs_err(&tau_r, &e_tau);
        let d_m = abs_err(&w_r[3..], &e_w[3..]);
        worst.record("torque discrepancy max |tau(E..) - E tau| [N m]", d_tau);
        worst.record("ground moment discrepancy [N m]", d_m);
        worst.record("torque discrepancy relative to max |tau|", d_tau / max_abs(&tau_r).max(1.0));
        worst.check(
            "discrepancy / inertia-asymmetry bound",
            d_tau.max(d_m) / bound,
            1.0,
            &format!("bound {bound:e}"),
        )?;
        if d_tau.max(d_m) == 0.0 {
            return Err(TestCaseError::fail("no discrepancy at all: the asymmetry should show"));
        }
        Ok(())
    });
}
